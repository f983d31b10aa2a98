// The glTF loader's materials and textures section: each glTF material as a wc::Material (with
// extras.wet_cloth as the wet parameters), and the base colour images it samples decoded once.
#include "engine/gltf/loader_internal.h"

#include "engine/core/text.h"
#include "wetcloth/material/wet_params.h"

#include <glm/gtc/type_ptr.hpp>

#include <cstdio>
#include <limits>

namespace wc::gltf {

namespace {

uint32_t be32(const unsigned char* p) {
    return uint32_t(p[0]) << 24 | uint32_t(p[1]) << 16 | uint32_t(p[2]) << 8 | uint32_t(p[3]);
}
uint32_t be16(const unsigned char* p) { return uint32_t(p[0]) << 8 | uint32_t(p[1]); }

bool is_png(const std::vector<unsigned char>& b) {
    static const unsigned char sig[8] = {0x89, 'P', 'N', 'G', 0x0D, 0x0A, 0x1A, 0x0A};
    return b.size() >= 8 && std::memcmp(b.data(), sig, 8) == 0;
}
bool is_jpeg(const std::vector<unsigned char>& b) {
    return b.size() >= 3 && b[0] == 0xFF && b[1] == 0xD8 && b[2] == 0xFF;
}

// Declared pixel size from the PNG IHDR or the JPEG SOF header, read before decoding so a
// tiny file that claims a huge image is refused without allocating it. False if not found.
bool declared_image_size(const std::vector<unsigned char>& b, uint32_t* w, uint32_t* h) {
    if (is_png(b)) {
        if (b.size() < 24 || std::memcmp(&b[12], "IHDR", 4) != 0) return false;
        *w = be32(&b[16]);
        *h = be32(&b[20]);
        return true;
    }
    if (is_jpeg(b)) {
        size_t i = 2;
        while (i + 9 < b.size()) {
            if (b[i] != 0xFF) return false;
            const unsigned char marker = b[i + 1];
            if (marker == 0xFF) {
                ++i;
                continue;
            }
            if (marker == 0x01 || (marker >= 0xD0 && marker <= 0xD8)) {
                i += 2;
                continue;
            }
            const bool sof = marker >= 0xC0 && marker <= 0xCF && marker != 0xC4 && marker != 0xC8 && marker != 0xCC;
            if (sof) {
                *h = be16(&b[i + 5]);
                *w = be16(&b[i + 7]);
                return true;
            }
            i += 2 + be16(&b[i + 2]);
        }
    }
    return false;
}

}  // namespace

// A JSON number or array of numbers as the text set_wet_param parses ("24", "0.3,0.2,0.1").
bool Loader::json_as_text(const json& v, std::string* out) {
    if (v.is_number_integer()) {
        *out = v.dump();
        return true;
    }
    if (v.is_number_float()) {
        char buffer[40];
        std::snprintf(buffer, sizeof buffer, "%.17g", v.get<double>());
        *out = buffer;
        return true;
    }
    if (!v.is_array() || v.empty()) return false;
    out->clear();
    for (size_t i = 0; i < v.size(); ++i) {
        std::string part;
        if (v[i].is_array() || !json_as_text(v[i], &part)) return false;
        if (i) *out += ",";
        *out += part;
    }
    return true;
}

// Read from the JSON itself: tinygltf's Value drops nulls and empty arrays and truncates
// integers, which would let a typo through as a default.
void Loader::read_wet_params(const json& wet, Material& m, const std::string& label) {
    if (!wet.is_object()) fail(label + ": extras.wet_cloth is not an object");
    m.wet = true;
    const auto& names = wet_param_names();
    for (auto it = wet.begin(); it != wet.end(); ++it) {
        const std::string& key = it.key();
        const json& v = it.value();
        if (key == "time") {
            const double t = v.is_number() ? v.get<double>() : std::nan("");
            if (!(std::isfinite(t) && t >= 0.0 && t <= std::numeric_limits<float>::max())) {
                fail(label + ": time: expected a finite number >= 0, got " + quoted(v.dump()));
            }
            if (!scene_.time) scene_.time = t;
            continue;
        }
        if (std::find(names.begin(), names.end(), key) == names.end()) {
            std::string known;
            for (std::string_view n : names) known.append(" ").append(n);
            fail(label + ": unknown wet_cloth field " + quoted(key) + " (known:" + known + " time)");
        }
        std::string text;
        if (!json_as_text(v, &text))
            fail(label + ": " + key + ": expected a number or an array of numbers, got " + quoted(v.dump()));
        const std::string problem = set_wet_param(m.wet_params, key, text);
        if (!problem.empty()) fail(label + ": " + one_line(problem));
    }
    const std::string problem = validate_wet_params(m.wet_params);
    if (!problem.empty()) fail(label + ": " + one_line(problem));
}

int Loader::texture_for_image(int image_index, const std::string& label) {
    auto it = image_texture_.find(image_index);
    if (it != image_texture_.end()) return it->second;
    const tinygltf::Image& image = model_.images[static_cast<size_t>(image_index)];
    std::string what = "image " + std::to_string(image_index);
    if (!image.uri.empty() && image.uri.rfind("data:", 0) != 0) {
        what += " " + quoted(image.uri);
    } else if (!image.name.empty()) {
        what += " " + quoted(image.name);
    }
    std::vector<unsigned char>& bytes = images_.bytes[static_cast<size_t>(image_index)];
    if (bytes.empty()) {
        const fs::path& p = image_paths_[static_cast<size_t>(image_index)];
        const std::string unreadable = p.empty() ? std::string() : file_problem(p);
        if (!unreadable.empty()) fail(what + " (used by " + label + ") cannot be read: " + unreadable);
        fail(what + " (used by " + label + ") has no data");
    }
    if (!is_png(bytes) && !is_jpeg(bytes)) fail(what + " is neither a PNG nor a JPEG file");
    uint32_t w = 0, h = 0;
    if (declared_image_size(bytes, &w, &h) &&
        (w == 0 || h == 0 || w > kMaxImageSide || h > kMaxImageSide || uint64_t(w) * h > kMaxImagePixels)) {
        fail(what + " declares " + std::to_string(w) + "x" + std::to_string(h) + " pixels, outside the limits (" +
             std::to_string(kMaxImageSide) + " per side, " + std::to_string(kMaxImagePixels) + " in all)");
    }
    tinygltf::Image decoded;
    std::string err, warn_text;
    const bool ok = tinygltf::LoadImageData(&decoded, image_index, &err, &warn_text, 0, 0, bytes.data(),
                                            static_cast<int>(bytes.size()), nullptr);  // null options: expand to RGBA
    std::vector<unsigned char>().swap(bytes);
    if (!ok) fail(what + " cannot be decoded (corrupt or unsupported image data)");
    const size_t pixels = static_cast<size_t>(decoded.width) * static_cast<size_t>(decoded.height);
    if (decoded.width < 1 || decoded.height < 1 || static_cast<uint64_t>(pixels) > kMaxImagePixels ||
        decoded.component != 4 || (decoded.bits != 8 && decoded.bits != 16) ||
        decoded.image.size() != pixels * 4 * static_cast<size_t>(decoded.bits / 8)) {
        fail(what + " decoded to an unexpected layout");
    }
    std::string name = image.name.empty() ? (image.uri.rfind("data:", 0) == 0 ? what : image.uri) : image.name;
    Texture texture;
    if (decoded.bits == 8) {
        texture = texture_from_rgba8(std::move(name), decoded.width, decoded.height, decoded.image.data(), true);
    } else {
        texture = texture_from_rgba16_srgb(std::move(name), decoded.width, decoded.height, decoded.image);
    }
    scene_.textures.push_back(std::move(texture));
    const int index = static_cast<int>(scene_.textures.size()) - 1;
    image_texture_[image_index] = index;
    return index;
}

Texture Loader::texture_from_rgba16_srgb(std::string name, int width, int height,
                                         const std::vector<unsigned char>& data) {
    Texture texture;
    texture.name = std::move(name);
    Texture::Level level;
    level.width = width;
    level.height = height;
    const size_t n = static_cast<size_t>(width) * static_cast<size_t>(height);
    level.texels.resize(n);
    const auto decode = [](double c) {
        return static_cast<float>(c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4));
    };
    for (size_t i = 0; i < n; ++i) {
        uint16_t v[4];
        std::memcpy(v, &data[8 * i], 8);  // stb returns native-endian 16-bit samples
        level.texels[i] =
            glm::vec4(decode(v[0] / 65535.0), decode(v[1] / 65535.0), decode(v[2] / 65535.0), v[3] / 65535.0f);
    }
    texture.levels.push_back(std::move(level));
    build_mip_chain(texture);
    return texture;
}

bool Loader::number_array(const tinygltf::Value& v, size_t n, double* out) {
    if (!v.IsArray() || v.ArrayLen() != n) return false;
    for (size_t i = 0; i < n; ++i) {
        const tinygltf::Value& e = v.Get(static_cast<int>(i));
        if (!e.IsNumber() || !std::isfinite(e.GetNumberAsDouble())) return false;
        out[i] = e.GetNumberAsDouble();
    }
    return true;
}

// The texture's sampler: wrap modes, and point sampling where the filters ask for it.
void Loader::read_sampler(int texture_index, int sampler_index, TextureRef& ref) const {
    if (static_cast<size_t>(sampler_index) >= model_.samplers.size()) {
        fail("texture " + std::to_string(texture_index) + " refers to sampler " + std::to_string(sampler_index) +
             ", which does not exist");
    }
    const tinygltf::Sampler& s = model_.samplers[static_cast<size_t>(sampler_index)];
    const auto wrap = [&](int mode, const char* axis) {
        switch (mode) {
            case TINYGLTF_TEXTURE_WRAP_REPEAT: return WrapMode::Repeat;
            case TINYGLTF_TEXTURE_WRAP_CLAMP_TO_EDGE: return WrapMode::ClampToEdge;
            case TINYGLTF_TEXTURE_WRAP_MIRRORED_REPEAT: return WrapMode::MirroredRepeat;
            default:
                fail("sampler " + std::to_string(sampler_index) + " has unknown " + axis + " " + std::to_string(mode));
        }
    };
    ref.wrap_s = wrap(s.wrapS, "wrapS");
    ref.wrap_t = wrap(s.wrapT, "wrapT");
    // Point sampling when magnification is NEAREST and minification, if given, does
    // not ask for linear filtering within a level.
    const bool min_nearest = s.minFilter == -1 || s.minFilter == TINYGLTF_TEXTURE_FILTER_NEAREST ||
                             s.minFilter == TINYGLTF_TEXTURE_FILTER_NEAREST_MIPMAP_NEAREST ||
                             s.minFilter == TINYGLTF_TEXTURE_FILTER_NEAREST_MIPMAP_LINEAR;
    ref.nearest = s.magFilter == TINYGLTF_TEXTURE_FILTER_NEAREST && min_nearest;
}

// KHR_texture_transform as a UV matrix; its texCoord, when given, replaces *tex_coord.
glm::mat3 Loader::texture_transform(const tinygltf::Value& tt, const std::string& label, int* tex_coord) const {
    double offset[2] = {0, 0}, scale[2] = {1, 1}, rotation = 0;
    if (tt.Has("offset") && !number_array(tt.Get("offset"), 2, offset))
        fail(label + ": KHR_texture_transform.offset is not 2 finite numbers");
    if (tt.Has("scale") && !number_array(tt.Get("scale"), 2, scale))
        fail(label + ": KHR_texture_transform.scale is not 2 finite numbers");
    if (tt.Has("rotation")) {
        const tinygltf::Value& r = tt.Get("rotation");
        if (!r.IsNumber() || !std::isfinite(r.GetNumberAsDouble()))
            fail(label + ": KHR_texture_transform.rotation is not a finite number");
        rotation = r.GetNumberAsDouble();
    }
    if (tt.Has("texCoord") && tt.Get("texCoord").IsInt()) *tex_coord = tt.Get("texCoord").GetNumberAsInt();
    // uv' = T R S uv. The extension's prose and example (offset [0, 1], rotation pi/2,
    // scale 0.5 picks the lower left quadrant) fix R as below, as viewers implement it.
    const float c = static_cast<float>(std::cos(rotation)), s = static_cast<float>(std::sin(rotation));
    const glm::mat3 T(1, 0, 0, 0, 1, 0, static_cast<float>(offset[0]), static_cast<float>(offset[1]), 1);
    const glm::mat3 R(c, -s, 0, s, c, 0, 0, 0, 1);
    const glm::mat3 S(static_cast<float>(scale[0]), 0, 0, 0, static_cast<float>(scale[1]), 0, 0, 0, 1);
    return T * R * S;
}

TextureRef Loader::texture_ref(const tinygltf::TextureInfo& info, const std::string& label) {
    TextureRef ref;
    if (info.index < 0) return ref;
    if (static_cast<size_t>(info.index) >= model_.textures.size()) {
        fail(label + ": baseColorTexture refers to texture " + std::to_string(info.index) + ", which does not exist");
    }
    const tinygltf::Texture& t = model_.textures[static_cast<size_t>(info.index)];
    if (t.source < 0) {
        warn(label + ": texture " + std::to_string(info.index) +
             " has no PNG/JPEG source; the base colour is untextured");
        return ref;
    }
    if (static_cast<size_t>(t.source) >= model_.images.size()) {
        fail("texture " + std::to_string(info.index) + " refers to image " + std::to_string(t.source) +
             ", which does not exist");
    }
    if (t.sampler >= 0) read_sampler(info.index, t.sampler, ref);
    int tex_coord = info.texCoord;
    auto ext = info.extensions.find("KHR_texture_transform");
    if (ext != info.extensions.end()) ref.transform = texture_transform(ext->second, label, &tex_coord);
    if (tex_coord != 0)
        warn(label + ": base colour uses TEXCOORD_" + std::to_string(tex_coord) + "; TEXCOORD_0 is used instead");
    ref.texture = texture_for_image(t.source, label);
    return ref;
}

void Loader::load_materials() {
    for (size_t i = 0; i < model_.materials.size(); ++i) {
        const tinygltf::Material& src = model_.materials[i];
        Material m;
        m.name = src.name.empty() ? "material " + std::to_string(i) : src.name;
        std::string label = "material " + std::to_string(i);
        if (!src.name.empty()) label.append(" ").append(quoted(src.name));
        const tinygltf::PbrMetallicRoughness& pbr = src.pbrMetallicRoughness;
        if (pbr.baseColorFactor.size() != 4 || !finite_all(pbr.baseColorFactor) ||
            std::any_of(pbr.baseColorFactor.begin(), pbr.baseColorFactor.end(),
                        [](double x) { return x < 0.0 || x > 1.0; })) {
            fail(label + ": baseColorFactor must be 4 numbers in [0, 1]");
        }
        m.base_color_factor = glm::vec4(glm::make_vec4(pbr.baseColorFactor.data()));
        const auto unit = [&](double x, const char* field) {
            if (!(x >= 0.0 && x <= 1.0)) fail(label + ": " + field + " must be in [0, 1]");
            return static_cast<float>(x);
        };
        m.roughness = unit(pbr.roughnessFactor, "roughnessFactor");
        m.metallic = unit(pbr.metallicFactor, "metallicFactor");
        m.double_sided = src.doubleSided;
        if (src.alphaMode != "OPAQUE")
            warn("alphaMode BLEND and MASK are not supported; such materials are drawn opaque");
        m.base_color = texture_ref(pbr.baseColorTexture, label);
        const json* extras = member(doc_.at("materials").at(i), "extras");
        if (const json* wet = extras ? member(*extras, "wet_cloth") : nullptr; wet) read_wet_params(*wet, m, label);
        scene_.materials.push_back(std::move(m));
    }
}

int Loader::default_material() {
    if (default_material_ < 0) {
        Material m;
        m.name = "default";
        m.base_color_factor = glm::vec4(1.0f);
        m.roughness = 1.0f;
        m.metallic = 1.0f;  // glTF default; recorded only, the BRDF is dielectric
        scene_.materials.push_back(std::move(m));
        default_material_ = static_cast<int>(scene_.materials.size()) - 1;
    }
    return default_material_;
}

}  // namespace wc::gltf
