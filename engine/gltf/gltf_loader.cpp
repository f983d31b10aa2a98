// glTF 2.0 loading (.gltf and .glb) through tinygltf 2.7, with every value the renderer relies
// on checked here, because tinygltf parses but does not validate ranges or graphs.
//
// Decisions:
// - Primitives of mode TRIANGLES are drawn; TRIANGLE_STRIP and TRIANGLE_FAN are converted to
//   lists; POINTS and LINE* are skipped, counted and reported once on stderr. A scene with no
//   drawable triangle is an error.
// - One wc::Mesh per (glTF primitive, skin) reached from the scene, one Instance per node.
// - Skinned meshes are posed once in the rest pose (each joint at its node's default TRS);
//   the bind-pose positions stay the noise domain. The skinned node's own transform is ignored
//   (glTF rule). Animations and morph targets are not applied.
// - A primitive without a material gets a glTF default material appended to Scene::materials.
// - Only images used as some material's baseColorTexture are read and decoded; the others are
//   never opened.
// - A primitive without NORMAL is flat shaded (glTF rule): its corners are unwelded and take
//   their face's normal. Normals in the file are normalized; zero-length ones become +Z.
// - NaN in attribute data is kept (the rasterizer drops those triangles).
// - alphaMode is ignored: every material is drawn opaque (a warning says so).
// - Limits: 1 GiB per file, 2^27 vertices and 2^27 indices in the whole scene, node depth 256,
//   images up to 16384 pixels a side and 16 Mpx.
// - File access is confined to the scene file's folder (engine/fs_guard.h).
#include "engine/core/error.h"
#include "engine/core/text.h"
#include "engine/core/fs_guard.h"
#include "engine/scene/scene.h"
#include "wetcloth/material/wet_params.h"

#include <tiny_gltf.h>
#include <nlohmann/json.hpp>

#include <glm/gtc/matrix_inverse.hpp>
#include <glm/gtc/quaternion.hpp>
#include <glm/gtc/type_ptr.hpp>
#include <glm/mat3x3.hpp>
#include <glm/mat4x4.hpp>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <limits>
#include <map>
#include <memory>
#include <set>
#include <tuple>

namespace wc {

namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;

// Limits on hostile input, checked before anything of that size is allocated.
constexpr size_t kMaxFileBytes = size_t{1} << 30;      // each file: the scene, a buffer, an image
constexpr uint64_t kMaxVertices = uint64_t{1} << 27;   // all meshes together, after unwelding
constexpr uint64_t kMaxIndices = uint64_t{1} << 27;    // all meshes together
constexpr int kMaxNodeDepth = 256;
constexpr uint32_t kMaxImageSide = 16384;
constexpr uint64_t kMaxImagePixels = uint64_t{1} << 24;  // 16 Mpx: 256 MiB as float RGBA plus mips

constexpr uint32_t kGlbMagic = 0x46546C67;  // "glTF"
constexpr uint32_t kGlbJson = 0x4E4F534A;   // "JSON"
constexpr uint32_t kGlbBin = 0x004E4942;    // "BIN\0"

// A string from the file, fit to appear in a one-line message.
std::string quoted(const std::string& text) {
    std::string s = text.size() > 120 ? text.substr(0, 117) + "..." : text;
    for (char& c : s)
        if (static_cast<unsigned char>(c) < 0x20) c = '?';
    return "'" + s + "'";
}

uint32_t le32(const unsigned char* p) {
    return uint32_t(p[0]) | uint32_t(p[1]) << 8 | uint32_t(p[2]) << 16 | uint32_t(p[3]) << 24;
}
uint32_t be32(const unsigned char* p) {
    return uint32_t(p[0]) << 24 | uint32_t(p[1]) << 16 | uint32_t(p[2]) << 8 | uint32_t(p[3]);
}
uint32_t be16(const unsigned char* p) { return uint32_t(p[0]) << 8 | uint32_t(p[1]); }

bool is_png(const std::vector<unsigned char>& b) {
    static const unsigned char sig[8] = {0x89, 'P', 'N', 'G', 0x0D, 0x0A, 0x1A, 0x0A};
    return b.size() >= 8 && std::memcmp(b.data(), sig, 8) == 0;
}
bool is_jpeg(const std::vector<unsigned char>& b) { return b.size() >= 3 && b[0] == 0xFF && b[1] == 0xD8 && b[2] == 0xFF; }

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

// ---- tinygltf callbacks --------------------------------------------------------------------

struct FsState {
    const FsGuard* guard = nullptr;
    std::set<std::string> skip;  // canonical paths of images nothing samples: never opened
};

std::string canonical_key(const std::string& path) {
    std::error_code ec;
    fs::path p = fs::weakly_canonical(fs::absolute(path, ec), ec);
    return ec ? path : p.string();
}

bool fs_exists(const std::string& path, void* user) {
    const auto* state = static_cast<const FsState*>(user);
    if (state->skip.count(canonical_key(path))) return true;
    std::error_code ec;
    return state->guard->contains(path) && fs::is_regular_file(path, ec);
}

std::string fs_expand(const std::string& path, void*) {
    // No shell-style expansion (tinygltf's default runs wordexp on the URI).
    return path;
}

bool fs_read(std::vector<unsigned char>* out, std::string* err, const std::string& path, void* user) {
    const auto* state = static_cast<const FsState*>(user);
    if (state->skip.count(canonical_key(path))) {
        // tinygltf insists on reading every image; one placeholder byte stands in for an image
        // no material samples, and keep_image_bytes drops it.
        out->assign(1, 0);
        return true;
    }
    if (!state->guard->contains(path)) {
        if (err) *err = "outside the scene folder";
        return false;
    }
    std::string problem;
    if (!read_file_bytes(path, kMaxFileBytes, out, &problem)) {
        if (err) *err = problem;
        return false;
    }
    return true;
}

bool fs_write(std::string* err, const std::string&, const std::vector<unsigned char>&, void*) {
    if (err) *err = "writing files is disabled";
    return false;
}

struct ImageBytes {
    std::vector<char> wanted;                       // per glTF image: used as a base colour
    std::vector<std::vector<unsigned char>> bytes;  // encoded bytes of the wanted ones
};

bool keep_image_bytes(tinygltf::Image*, const int index, std::string*, std::string*, int, int,
                      const unsigned char* data, int size, void* user) {
    auto* images = static_cast<ImageBytes*>(user);
    if (index >= 0 && static_cast<size_t>(index) < images->wanted.size() && images->wanted[static_cast<size_t>(index)] &&
        data && size > 0) {
        images->bytes[static_cast<size_t>(index)].assign(data, data + size);
    }
    return true;  // decoded later, and only if wanted
}

// ---- the loader ----------------------------------------------------------------------------

struct Accessor {
    const unsigned char* data = nullptr;  // null: all zeros (accessor without bufferView)
    size_t stride = 0;
    size_t count = 0;
    int component = 0;
    int components = 0;
    bool normalized = false;
};

float component_as_float(const unsigned char* p, int type, bool normalized) {
    switch (type) {
        case TINYGLTF_COMPONENT_TYPE_FLOAT: {
            float f;
            std::memcpy(&f, p, 4);
            return f;
        }
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: return normalized ? p[0] / 255.0f : p[0];
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: {
            uint16_t v;
            std::memcpy(&v, p, 2);
            return normalized ? v / 65535.0f : v;
        }
        case TINYGLTF_COMPONENT_TYPE_BYTE: {
            const int8_t v = static_cast<int8_t>(p[0]);
            return normalized ? std::max(v / 127.0f, -1.0f) : v;
        }
        case TINYGLTF_COMPONENT_TYPE_SHORT: {
            int16_t v;
            std::memcpy(&v, p, 2);
            return normalized ? std::max(v / 32767.0f, -1.0f) : v;
        }
        default: return 0.0f;
    }
}

uint32_t component_as_uint(const unsigned char* p, int type) {
    switch (type) {
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: return p[0];
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: {
            uint16_t v;
            std::memcpy(&v, p, 2);
            return v;
        }
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT: {
            uint32_t v;
            std::memcpy(&v, p, 4);
            return v;
        }
        default: return 0;
    }
}

const char* component_name(int type) {
    switch (type) {
        case TINYGLTF_COMPONENT_TYPE_BYTE: return "BYTE";
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: return "UNSIGNED_BYTE";
        case TINYGLTF_COMPONENT_TYPE_SHORT: return "SHORT";
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: return "UNSIGNED_SHORT";
        case TINYGLTF_COMPONENT_TYPE_INT: return "INT";
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT: return "UNSIGNED_INT";
        case TINYGLTF_COMPONENT_TYPE_FLOAT: return "FLOAT";
        default: return "unknown component type";
    }
}

const char* type_name(int type) {
    switch (type) {
        case TINYGLTF_TYPE_SCALAR: return "SCALAR";
        case TINYGLTF_TYPE_VEC2: return "VEC2";
        case TINYGLTF_TYPE_VEC3: return "VEC3";
        case TINYGLTF_TYPE_VEC4: return "VEC4";
        case TINYGLTF_TYPE_MAT2: return "MAT2";
        case TINYGLTF_TYPE_MAT3: return "MAT3";
        case TINYGLTF_TYPE_MAT4: return "MAT4";
        default: return "unknown type";
    }
}

bool finite_all(const std::vector<double>& v) {
    return std::all_of(v.begin(), v.end(), [](double x) { return std::isfinite(x); });
}

struct AttributeRule {
    int type;                       // TINYGLTF_TYPE_*
    std::vector<int> float_like;    // component types read as float (ints must be normalized)
    std::vector<int> integer_like;  // component types read as unsigned integers
};

class Loader {
public:
    explicit Loader(std::string path) : path_(std::move(path)) {}

    Scene run() {
        read_scene_file();
        prescan();
        load_with_tinygltf();
        scene_.source = path_;
        check_nodes();
        load_materials();
        traverse();
        read_scene_extras();
        finish();
        return std::move(scene_);
    }

private:
    [[noreturn]] void fail(const std::string& problem) const { wc::fail(path_ + ": " + problem); }

    void warn(const std::string& problem) {
        if (warned_.insert(problem).second) std::fprintf(stderr, "wetcloth: warning: %s: %s\n", path_.c_str(), problem.c_str());
    }

    // ---- bytes and JSON --------------------------------------------------------------------

    void read_scene_file() {
        std::string problem;
        if (!read_file_bytes(path_, kMaxFileBytes, &file_, &problem)) fail("cannot read the scene file: " + problem);
        std::error_code ec;
        fs::path absolute = fs::absolute(fs::path(path_), ec);
        guard_ = std::make_unique<FsGuard>(absolute.parent_path());

        const bool glb_magic = file_.size() >= 4 && le32(file_.data()) == kGlbMagic;
        std::string ext = fs::path(path_).extension().string();
        std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
        if (!glb_magic && ext == ".glb") fail("not a binary glTF file (the first 4 bytes are not 'glTF')");
        binary_ = glb_magic;
        if (binary_) {
            check_glb_layout();
        } else {
            json_begin_ = 0;
            json_size_ = file_.size();
        }
    }

    // tinygltf 2.7 reads up to 8 bytes past the end for some chunk lengths; the layout is
    // checked here first, with messages that say which length is wrong.
    void check_glb_layout() {
        const uint64_t size = file_.size();
        if (size < 20) fail("truncated GLB: " + std::to_string(size) + " bytes, the header alone is 20");
        const uint32_t version = le32(&file_[4]), length = le32(&file_[8]);
        if (version != 2) fail("GLB container version " + std::to_string(version) + " is not 2");
        if (length != size) {
            fail("GLB header says " + std::to_string(length) + " bytes but the file has " + std::to_string(size));
        }
        uint64_t offset = 12;
        int chunk = 0;
        while (offset < size) {
            if (size - offset < 8) fail("GLB chunk " + std::to_string(chunk) + " header is truncated");
            const uint32_t chunk_length = le32(&file_[offset]), chunk_type = le32(&file_[offset + 4]);
            const uint64_t body = offset + 8;
            if (uint64_t(chunk_length) > size - body) {
                fail("GLB chunk " + std::to_string(chunk) + " length " + std::to_string(chunk_length) +
                     " runs past the end of the file (" + std::to_string(size - body) + " bytes left)");
            }
            if (chunk_length % 4 != 0) {
                fail("GLB chunk " + std::to_string(chunk) + " length " + std::to_string(chunk_length) +
                     " is not a multiple of 4");
            }
            if (chunk == 0) {
                if (chunk_type != kGlbJson) fail("the first GLB chunk is not JSON");
                if (chunk_length == 0) fail("the GLB JSON chunk is empty");
                json_begin_ = static_cast<size_t>(body);
                json_size_ = chunk_length;
            } else if (chunk == 1 && chunk_type != kGlbBin) {
                fail("the second GLB chunk is not BIN");
            }
            offset = body + chunk_length;
            ++chunk;
        }
    }

    static const json* member(const json& object, const char* key) {
        if (!object.is_object()) return nullptr;
        auto it = object.find(key);
        return it == object.end() ? nullptr : &*it;
    }

    static bool as_count(const json* v, uint64_t* out) {
        if (!v) return false;
        if (v->is_number_unsigned()) {
            *out = v->get<uint64_t>();
            return true;
        }
        if (v->is_number_integer() && v->get<int64_t>() >= 0) {
            *out = static_cast<uint64_t>(v->get<int64_t>());
            return true;
        }
        return false;
    }

    // tinygltf stores every JSON integer as an int, so 4294967296 would silently become index 0.
    // No value this loader accepts needs more than 31 bits (files are at most 1 GiB). Nesting is
    // bounded too: this walk and tinygltf's parse of extras recurse.
    void check_integers(const json& v, const std::string& where, int depth = 0) const {
        constexpr int kMaxJsonDepth = 64;
        if (depth > kMaxJsonDepth) fail("the JSON nests deeper than " + std::to_string(kMaxJsonDepth) + " levels at " + where.substr(0, 200));
        if (v.is_number_unsigned()) {
            if (v.get<uint64_t>() > uint64_t(std::numeric_limits<int>::max())) fail("integer " + v.dump() + " at " + where + " is out of range");
        } else if (v.is_number_integer()) {
            const int64_t i = v.get<int64_t>();
            if (i < std::numeric_limits<int>::min() || i > std::numeric_limits<int>::max()) fail("integer " + v.dump() + " at " + where + " is out of range");
        } else if (v.is_array()) {
            for (size_t i = 0; i < v.size(); ++i) check_integers(v[i], where + "/" + std::to_string(i), depth + 1);
        } else if (v.is_object()) {
            for (auto it = v.begin(); it != v.end(); ++it) check_integers(it.value(), where + "/" + quoted(it.key()), depth + 1);
        }
    }

    // tinygltf keeps a property's default when the JSON holds something else ("mode": "TRIANGLES"
    // draws triangles, "material": -3 the default material, "mesh": -2 nothing): every index,
    // count and mode tinygltf reads as an integer must be one, in its range.
    void check_index_fields(const json& doc) const {
        const auto index = [&](const json& object, const char* key, const std::string& where, int64_t hi = INT32_MAX) {
            const json* v = member(object, key);
            if (!v) return;
            if (!v->is_number_integer() || v->get<int64_t>() < 0 || v->get<int64_t>() > hi) {
                fail(where + " " + key + " " + v->dump().substr(0, 60) + " is not " +
                     (hi == INT32_MAX ? std::string("a non-negative integer") : "an integer in 0.." + std::to_string(hi)));
            }
        };
        const auto index_list = [&](const json& object, const char* key, const std::string& where) {
            const json* v = member(object, key);
            if (!v || !v->is_array()) return;
            for (size_t k = 0; k < v->size(); ++k) {
                const json& e = (*v)[k];
                if (!e.is_number_integer()) fail(where + " " + key + "[" + std::to_string(k) + "] " + e.dump().substr(0, 60) + " is not an integer");
            }
        };
        const auto each = [&](const char* array, const char* singular, const auto& check) {
            const json* list = member(doc, array);
            if (!list || !list->is_array()) return;
            for (size_t i = 0; i < list->size(); ++i) check((*list)[i], std::string(singular) + " " + std::to_string(i));
        };
        index(doc, "scene", "the file's");
        each("scenes", "scene", [&](const json& o, const std::string& w) { index_list(o, "nodes", w); });
        each("nodes", "node", [&](const json& o, const std::string& w) {
            for (const char* k : {"mesh", "skin", "camera"}) index(o, k, w);
            index_list(o, "children", w);
        });
        each("meshes", "mesh", [&](const json& m, const std::string& w) {
            const json* primitives = member(m, "primitives");
            if (!primitives || !primitives->is_array()) return;
            for (size_t p = 0; p < primitives->size(); ++p) {
                const json& prim = (*primitives)[p];
                const std::string where = w + " primitive " + std::to_string(p);
                if (const json* mode = member(prim, "mode");
                    mode && !(mode->is_number_integer() && mode->get<int64_t>() >= 0 && mode->get<int64_t>() <= TINYGLTF_MODE_TRIANGLE_FAN)) {
                    fail(where + " has unknown mode " + mode->dump().substr(0, 60));
                }
                index(prim, "indices", where);
                index(prim, "material", where);
                if (const json* attributes = member(prim, "attributes"); attributes && attributes->is_object()) {
                    for (auto it = attributes->begin(); it != attributes->end(); ++it) index(*attributes, it.key().c_str(), where + " attribute");
                }
            }
        });
        each("accessors", "accessor", [&](const json& o, const std::string& w) {
            for (const char* k : {"bufferView", "byteOffset", "componentType", "count"}) index(o, k, w);
        });
        each("bufferViews", "bufferView", [&](const json& o, const std::string& w) {
            for (const char* k : {"buffer", "byteOffset", "byteLength", "byteStride"}) index(o, k, w);
        });
        each("buffers", "buffer", [&](const json& o, const std::string& w) { index(o, "byteLength", w); });
        each("images", "image", [&](const json& o, const std::string& w) { index(o, "bufferView", w); });
        each("textures", "texture", [&](const json& o, const std::string& w) {
            index(o, "source", w);
            index(o, "sampler", w);
        });
        each("samplers", "sampler", [&](const json& o, const std::string& w) {
            for (const char* k : {"magFilter", "minFilter", "wrapS", "wrapT"}) index(o, k, w);
        });
        each("skins", "skin", [&](const json& o, const std::string& w) {
            index(o, "inverseBindMatrices", w);
            index(o, "skeleton", w);
            index_list(o, "joints", w);
        });
        each("materials", "material", [&](const json& o, const std::string& w) {
            const json* pbr = member(o, "pbrMetallicRoughness");
            const json* info = pbr ? member(*pbr, "baseColorTexture") : nullptr;
            if (info) {
                index(*info, "index", w + " baseColorTexture");
                index(*info, "texCoord", w + " baseColorTexture");
            }
        });
    }

    // What tinygltf would open is checked before it runs: URIs (it opens any path it is given),
    // buffer view ranges (it copies image bytes from them unchecked), the version and the
    // required extensions.
    void prescan() {
        json& doc = doc_;
        try {
            doc = json::parse(file_.begin() + static_cast<std::ptrdiff_t>(json_begin_),
                              file_.begin() + static_cast<std::ptrdiff_t>(json_begin_ + json_size_));
        } catch (const json::exception& e) {
            fail("invalid JSON: " + one_line(e.what()));
        }
        if (!doc.is_object()) fail("the JSON top level is not an object");
        check_integers(doc, "");

        const json* asset = member(doc, "asset");
        const json* version = asset ? member(*asset, "version") : nullptr;
        if (!version || !version->is_string()) fail("asset.version is missing (required by glTF 2.0)");
        const std::string v = version->get<std::string>();
        if (v.size() < 3 || v[0] != '2' || v[1] != '.' ||
            !std::all_of(v.begin() + 2, v.end(), [](char c) { return c >= '0' && c <= '9'; })) {
            fail("asset.version " + quoted(v) + " is not supported (glTF 2.x only)");
        }
        if (const json* min = member(*asset, "minVersion"); min) {
            if (!min->is_string() || min->get<std::string>() != "2.0") {
                fail("asset.minVersion " + quoted(min->is_string() ? min->get<std::string>() : min->dump()) +
                     " is newer than the supported glTF 2.0");
            }
        }
        if (const json* required = member(doc, "extensionsRequired"); required && required->is_array()) {
            for (const json& e : *required) {
                const std::string name = e.is_string() ? e.get<std::string>() : e.dump();
                if (name != "KHR_texture_transform" && name != "KHR_lights_punctual") {
                    fail("requires extension " + quoted(name) + ", which is not supported");
                }
            }
        }

        check_index_fields(doc);

        std::vector<uint64_t> buffer_bytes;
        std::set<std::string> opened;  // canonical paths of files that must be read
        if (const json* buffers = member(doc, "buffers"); buffers && buffers->is_array()) {
            for (size_t i = 0; i < buffers->size(); ++i) {
                const json& b = (*buffers)[i];
                uint64_t n = 0;
                as_count(member(b, "byteLength"), &n);
                buffer_bytes.push_back(n);
                const json* uri = member(b, "uri");
                if (!uri || !uri->is_string()) continue;
                fs::path resolved;
                const std::string name = "buffer " + std::to_string(i) + " uri " + quoted(uri->get<std::string>());
                const std::string problem = guard_->check_uri(uri->get<std::string>(), &resolved);
                if (!problem.empty()) fail(name + " " + problem);
                check_data_uri(uri->get<std::string>(), name);
                if (!resolved.empty()) {
                    // tinygltf says "File not found" for a folder or a FIFO too.
                    const std::string unreadable = file_problem(resolved);
                    if (!unreadable.empty()) fail(name + ": " + unreadable);
                    opened.insert(resolved.string());
                }
            }
        }
        const json* views = member(doc, "bufferViews");
        if (views && views->is_array()) {
            for (size_t i = 0; i < views->size(); ++i) {
                const json& view = (*views)[i];
                const std::string name = "bufferView " + std::to_string(i);
                uint64_t buffer = 0, offset = 0, length = 0;
                if (!as_count(member(view, "buffer"), &buffer)) fail(name + " has no valid buffer index");
                if (member(view, "byteOffset") && !as_count(member(view, "byteOffset"), &offset)) {
                    fail(name + " byteOffset is not a non-negative integer");
                }
                if (!as_count(member(view, "byteLength"), &length)) fail(name + " byteLength is not a non-negative integer");
                if (buffer >= buffer_bytes.size()) fail(name + " refers to buffer " + std::to_string(buffer) + ", which does not exist");
                const uint64_t have = buffer_bytes[buffer];
                if (offset > have || length > have - offset) {
                    fail(name + " (byteOffset " + std::to_string(offset) + ", byteLength " + std::to_string(length) +
                         ") lies outside buffer " + std::to_string(buffer) + " (" + std::to_string(have) + " bytes)");
                }
            }
        }

        // Images sampled as a base colour: material -> texture -> source.
        const json* images = member(doc, "images");
        const size_t image_count = images && images->is_array() ? images->size() : 0;
        images_.wanted.assign(image_count, 0);
        images_.bytes.assign(image_count, {});
        const json* textures = member(doc, "textures");
        if (const json* materials = member(doc, "materials"); materials && materials->is_array()) {
            for (const json& m : *materials) {
                const json* pbr = member(m, "pbrMetallicRoughness");
                const json* info = pbr ? member(*pbr, "baseColorTexture") : nullptr;
                uint64_t t = 0, source = 0;
                if (!info || !as_count(member(*info, "index"), &t)) continue;
                if (!textures || !textures->is_array() || t >= textures->size()) continue;
                if (as_count(member((*textures)[t], "source"), &source) && source < image_count) images_.wanted[source] = 1;
            }
        }
        std::vector<std::string> unused_paths;
        image_paths_.assign(image_count, {});
        for (size_t i = 0; i < image_count; ++i) {
            const json& image = (*images)[i];
            if (const json* view = member(image, "bufferView"); view) {
                uint64_t index = 0;
                if (!as_count(view, &index) || !views || !views->is_array() || index >= views->size()) {
                    fail("image " + std::to_string(i) + " refers to a bufferView that does not exist");
                }
            }
            const json* uri = member(image, "uri");
            if (!uri || !uri->is_string()) continue;
            fs::path resolved;
            const std::string problem = guard_->check_uri(uri->get<std::string>(), &resolved);
            if (!problem.empty()) fail("image " + std::to_string(i) + " uri " + quoted(uri->get<std::string>()) + " " + problem);
            check_data_uri(uri->get<std::string>(), "image " + std::to_string(i) + " uri " + quoted(uri->get<std::string>()));
            if (resolved.empty()) continue;
            image_paths_[i] = resolved;
            if (images_.wanted[i]) {
                opened.insert(resolved.string());
            } else {
                unused_paths.push_back(resolved.string());
            }
        }
        for (const std::string& p : unused_paths)
            if (!opened.count(p)) fs_state_.skip.insert(p);
    }

    // A data: URI passes the guard, but tinygltf decodes only base64 ones with certain MIME
    // types and takes any other for a file name ("File not found : data:,hello").
    void check_data_uri(const std::string& uri, const std::string& name) const {
        if (uri.size() < 5 || !std::equal(uri.begin(), uri.begin() + 5, "data:", [](char a, char b) { return std::tolower(static_cast<unsigned char>(a)) == b; })) return;
        if (!tinygltf::IsDataURI(uri)) {
            fail(name + " is a data: URI that tinygltf cannot decode (only base64 ones of type application/octet-stream, "
                        "application/gltf-buffer, image/png or image/jpeg)");
        }
    }

    // Why a file named by a URI cannot be read, or empty when it can.
    static std::string file_problem(const fs::path& path) {
        std::error_code ec;
        const fs::file_status status = fs::status(path, ec);
        if (ec || !fs::exists(status)) return "no such file";
        if (fs::is_directory(status)) return "is a directory";
        if (!fs::is_regular_file(status)) return "is not a regular file";
        return {};
    }

    void load_with_tinygltf() {
        fs_state_.guard = guard_.get();
        tinygltf::TinyGLTF gltf;
        gltf.SetFsCallbacks(tinygltf::FsCallbacks{&fs_exists, &fs_expand, &fs_read, &fs_write, &fs_state_});
        gltf.SetImageLoader(&keep_image_bytes, &images_);
        std::string err, warn_text;
        bool ok = false;
        const std::string base = guard_->root().string();
        try {
            if (binary_) {
                ok = gltf.LoadBinaryFromMemory(&model_, &err, &warn_text, file_.data(),
                                               static_cast<unsigned int>(file_.size()), base);
            } else {
                ok = gltf.LoadASCIIFromString(&model_, &err, &warn_text, reinterpret_cast<const char*>(file_.data()),
                                              static_cast<unsigned int>(file_.size()), base);
            }
        } catch (const std::exception& e) {
            fail("tinygltf: " + one_line(e.what()));
        }
        if (!ok) {
            const std::string text = one_line(err.empty() ? warn_text : err);
            fail(text.empty() ? "tinygltf could not load the file" : text);
        }
        if (!err.empty()) warn(one_line(err));
        if (!warn_text.empty()) warn(one_line(warn_text));
        std::vector<unsigned char>().swap(file_);
    }

    // ---- nodes -----------------------------------------------------------------------------

    glm::dmat4 local_matrix(int index) const {
        const tinygltf::Node& n = model_.nodes[static_cast<size_t>(index)];
        if (n.matrix.size() == 16) return glm::make_mat4(n.matrix.data());  // column-major, as glTF
        glm::dmat4 m(1.0);
        if (n.translation.size() == 3) m = glm::translate(m, glm::dvec3(n.translation[0], n.translation[1], n.translation[2]));
        if (n.rotation.size() == 4) {
            glm::dquat q(n.rotation[3], n.rotation[0], n.rotation[1], n.rotation[2]);  // file order x, y, z, w
            m *= glm::mat4_cast(glm::normalize(q));
        }
        if (n.scale.size() == 3) m = glm::scale(m, glm::dvec3(n.scale[0], n.scale[1], n.scale[2]));
        return m;
    }

    void check_nodes() {
        const size_t count = model_.nodes.size();
        parent_.assign(count, -1);
        for (size_t i = 0; i < count; ++i) {
            const tinygltf::Node& n = model_.nodes[i];
            const std::string name = "node " + std::to_string(i);
            for (int c : n.children) {
                if (c < 0 || static_cast<size_t>(c) >= count) fail(name + " has child " + std::to_string(c) + ", which does not exist");
                if (static_cast<size_t>(c) == i) fail(name + " is its own child (the node graph has a cycle)");
                if (parent_[static_cast<size_t>(c)] >= 0) {
                    fail("node " + std::to_string(c) + " has two parents (nodes " + std::to_string(parent_[static_cast<size_t>(c)]) +
                         " and " + std::to_string(i) + ")");
                }
                parent_[static_cast<size_t>(c)] = static_cast<int>(i);
            }
            if (n.mesh >= static_cast<int>(model_.meshes.size())) fail(name + " refers to mesh " + std::to_string(n.mesh) + ", which does not exist");
            if (n.skin >= static_cast<int>(model_.skins.size())) fail(name + " refers to skin " + std::to_string(n.skin) + ", which does not exist");
            if (n.camera >= static_cast<int>(model_.cameras.size())) fail(name + " refers to camera " + std::to_string(n.camera) + ", which does not exist");
            const bool sizes_ok = (n.matrix.empty() || n.matrix.size() == 16) && (n.translation.empty() || n.translation.size() == 3) &&
                                  (n.rotation.empty() || n.rotation.size() == 4) && (n.scale.empty() || n.scale.size() == 3);
            if (!sizes_ok) fail(name + " has a transform of the wrong length");
            if (!finite_all(n.matrix) || !finite_all(n.translation) || !finite_all(n.rotation) || !finite_all(n.scale)) {
                fail(name + " has a non-finite transform");
            }
            if (n.rotation.size() == 4 && n.rotation[0] == 0 && n.rotation[1] == 0 && n.rotation[2] == 0 && n.rotation[3] == 0) {
                fail(name + " has a zero rotation quaternion");
            }
        }
        // With at most one parent each, a node that no walk down from a parentless node reaches
        // lies on a cycle.
        world_.assign(count, glm::dmat4(1.0));
        std::vector<char> seen(count, 0);
        std::vector<std::pair<int, int>> stack;  // node, depth
        for (size_t i = 0; i < count; ++i) {
            if (parent_[i] >= 0) continue;
            stack.push_back({static_cast<int>(i), 1});
            while (!stack.empty()) {
                const auto [node, depth] = stack.back();
                stack.pop_back();
                if (depth > kMaxNodeDepth) fail("the node hierarchy is deeper than " + std::to_string(kMaxNodeDepth) + " levels");
                seen[static_cast<size_t>(node)] = 1;
                const int p = parent_[static_cast<size_t>(node)];
                world_[static_cast<size_t>(node)] = (p >= 0 ? world_[static_cast<size_t>(p)] : glm::dmat4(1.0)) * local_matrix(node);
                for (int c : model_.nodes[static_cast<size_t>(node)].children) stack.push_back({c, depth + 1});
            }
        }
        for (size_t i = 0; i < count; ++i)
            if (!seen[i]) fail("node " + std::to_string(i) + " is part of a cycle in the node graph");
    }

    // ---- accessors -------------------------------------------------------------------------

    Accessor accessor(int index, const std::string& what, const AttributeRule& rule, uint64_t limit) const {
        if (index < 0 || static_cast<size_t>(index) >= model_.accessors.size()) {
            fail(what + " refers to accessor " + std::to_string(index) + ", which does not exist");
        }
        const tinygltf::Accessor& a = model_.accessors[static_cast<size_t>(index)];
        const std::string name = "accessor " + std::to_string(index) + " (" + what + ")";
        if (a.sparse.isSparse) fail(name + " is sparse, which is not supported");
        if (a.count == 0) fail(name + " has count 0");
        if (a.count > limit) fail(name + " declares " + std::to_string(a.count) + " elements, over the limit of " + std::to_string(limit));
        if (a.type != rule.type) fail(name + " has type " + type_name(a.type) + ", expected " + type_name(rule.type));
        const bool as_float = std::find(rule.float_like.begin(), rule.float_like.end(), a.componentType) != rule.float_like.end();
        const bool as_uint = std::find(rule.integer_like.begin(), rule.integer_like.end(), a.componentType) != rule.integer_like.end();
        if (!as_float && !as_uint) fail(name + " has component type " + component_name(a.componentType) + ", which is not accepted here");
        if (as_float && a.componentType != TINYGLTF_COMPONENT_TYPE_FLOAT && !a.normalized) {
            fail(name + " has " + component_name(a.componentType) + " components that are not normalized");
        }
        Accessor out;
        out.count = a.count;
        out.component = a.componentType;
        out.components = tinygltf::GetNumComponentsInType(static_cast<uint32_t>(a.type));
        out.normalized = a.normalized;
        if (a.bufferView < 0) return out;  // glTF: no bufferView means zeros
        if (static_cast<size_t>(a.bufferView) >= model_.bufferViews.size()) {
            fail(name + " refers to bufferView " + std::to_string(a.bufferView) + ", which does not exist");
        }
        const tinygltf::BufferView& view = model_.bufferViews[static_cast<size_t>(a.bufferView)];
        if (view.buffer < 0 || static_cast<size_t>(view.buffer) >= model_.buffers.size()) {
            fail("bufferView " + std::to_string(a.bufferView) + " refers to a buffer that does not exist");
        }
        const tinygltf::Buffer& buffer = model_.buffers[static_cast<size_t>(view.buffer)];
        const uint64_t have = buffer.data.size();
        if (view.byteOffset > have || view.byteLength > have - view.byteOffset) {
            fail("bufferView " + std::to_string(a.bufferView) + " lies outside buffer " + std::to_string(view.buffer) + " (" +
                 std::to_string(have) + " bytes loaded)");
        }
        const uint64_t element = uint64_t(tinygltf::GetComponentSizeInBytes(static_cast<uint32_t>(a.componentType))) * out.components;
        const uint64_t stride = view.byteStride ? view.byteStride : element;
        if (view.byteStride && (view.byteStride < element || view.byteStride > 252)) {
            fail(name + " has byteStride " + std::to_string(view.byteStride) + " for elements of " + std::to_string(element) + " bytes");
        }
        // count <= 2^27 and stride <= 252, so this cannot overflow.
        const uint64_t need = (a.count - 1) * stride + element;
        if (a.byteOffset > view.byteLength || need > view.byteLength - a.byteOffset) {
            fail(name + " reads past the end of bufferView " + std::to_string(a.bufferView) + " (needs " +
                 std::to_string(a.byteOffset + need) + " bytes, the view has " + std::to_string(view.byteLength) + ")");
        }
        out.data = buffer.data.data() + view.byteOffset + a.byteOffset;
        out.stride = static_cast<size_t>(stride);
        return out;
    }

    template <int N>
    static std::vector<glm::vec<N, float>> read_floats(const Accessor& a) {
        std::vector<glm::vec<N, float>> out(a.count, glm::vec<N, float>(0.0f));
        if (!a.data) return out;
        const size_t size = static_cast<size_t>(tinygltf::GetComponentSizeInBytes(static_cast<uint32_t>(a.component)));
        for (size_t i = 0; i < a.count; ++i) {
            const unsigned char* p = a.data + i * a.stride;
            for (int k = 0; k < N; ++k) out[i][k] = component_as_float(p + k * size, a.component, a.normalized);
        }
        return out;
    }

    static std::vector<glm::uvec4> read_uvec4(const Accessor& a) {
        std::vector<glm::uvec4> out(a.count, glm::uvec4(0));
        if (!a.data) return out;
        const size_t size = static_cast<size_t>(tinygltf::GetComponentSizeInBytes(static_cast<uint32_t>(a.component)));
        for (size_t i = 0; i < a.count; ++i) {
            const unsigned char* p = a.data + i * a.stride;
            for (int k = 0; k < 4; ++k) out[i][k] = component_as_uint(p + k * size, a.component);
        }
        return out;
    }

    void count_vertices(uint64_t n) {
        total_vertices_ += n;
        if (total_vertices_ > kMaxVertices) fail("the scene has more than " + std::to_string(kMaxVertices) + " vertices in total");
    }
    void count_indices(uint64_t n) {
        total_indices_ += n;
        if (total_indices_ > kMaxIndices) fail("the scene has more than " + std::to_string(kMaxIndices) + " indices in total");
    }

    // ---- materials and textures ------------------------------------------------------------

    // A JSON number or array of numbers as the text set_wet_param parses ("24", "0.3,0.2,0.1").
    static bool json_as_text(const json& v, std::string* out) {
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
    void read_wet_params(const json& wet, Material& m, const std::string& label) {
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
            if (!json_as_text(v, &text)) fail(label + ": " + key + ": expected a number or an array of numbers, got " + quoted(v.dump()));
            const std::string problem = set_wet_param(m.wet_params, key, text);
            if (!problem.empty()) fail(label + ": " + one_line(problem));
        }
        const std::string problem = validate_wet_params(m.wet_params);
        if (!problem.empty()) fail(label + ": " + one_line(problem));
    }

    int texture_for_image(int image_index, const std::string& label) {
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
        if (decoded.width < 1 || decoded.height < 1 || static_cast<uint64_t>(pixels) > kMaxImagePixels || decoded.component != 4 ||
            (decoded.bits != 8 && decoded.bits != 16) || decoded.image.size() != pixels * 4 * static_cast<size_t>(decoded.bits / 8)) {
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

    static Texture texture_from_rgba16_srgb(std::string name, int width, int height, const std::vector<unsigned char>& data) {
        Texture texture;
        texture.name = std::move(name);
        Texture::Level level;
        level.width = width;
        level.height = height;
        const size_t n = static_cast<size_t>(width) * static_cast<size_t>(height);
        level.texels.resize(n);
        const auto decode = [](double c) { return static_cast<float>(c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4)); };
        for (size_t i = 0; i < n; ++i) {
            uint16_t v[4];
            std::memcpy(v, &data[8 * i], 8);  // stb returns native-endian 16-bit samples
            level.texels[i] = glm::vec4(decode(v[0] / 65535.0), decode(v[1] / 65535.0), decode(v[2] / 65535.0), v[3] / 65535.0f);
        }
        texture.levels.push_back(std::move(level));
        build_mip_chain(texture);
        return texture;
    }

    static bool number_array(const tinygltf::Value& v, size_t n, double* out) {
        if (!v.IsArray() || v.ArrayLen() != n) return false;
        for (size_t i = 0; i < n; ++i) {
            const tinygltf::Value& e = v.Get(static_cast<int>(i));
            if (!e.IsNumber() || !std::isfinite(e.GetNumberAsDouble())) return false;
            out[i] = e.GetNumberAsDouble();
        }
        return true;
    }

    TextureRef texture_ref(const tinygltf::TextureInfo& info, const std::string& label) {
        TextureRef ref;
        if (info.index < 0) return ref;
        if (static_cast<size_t>(info.index) >= model_.textures.size()) {
            fail(label + ": baseColorTexture refers to texture " + std::to_string(info.index) + ", which does not exist");
        }
        const tinygltf::Texture& t = model_.textures[static_cast<size_t>(info.index)];
        if (t.source < 0) {
            warn(label + ": texture " + std::to_string(info.index) + " has no PNG/JPEG source; the base colour is untextured");
            return ref;
        }
        if (static_cast<size_t>(t.source) >= model_.images.size()) {
            fail("texture " + std::to_string(info.index) + " refers to image " + std::to_string(t.source) + ", which does not exist");
        }
        if (t.sampler >= 0) {
            if (static_cast<size_t>(t.sampler) >= model_.samplers.size()) {
                fail("texture " + std::to_string(info.index) + " refers to sampler " + std::to_string(t.sampler) + ", which does not exist");
            }
            const tinygltf::Sampler& s = model_.samplers[static_cast<size_t>(t.sampler)];
            const auto wrap = [&](int mode, const char* axis) {
                switch (mode) {
                    case TINYGLTF_TEXTURE_WRAP_REPEAT: return WrapMode::Repeat;
                    case TINYGLTF_TEXTURE_WRAP_CLAMP_TO_EDGE: return WrapMode::ClampToEdge;
                    case TINYGLTF_TEXTURE_WRAP_MIRRORED_REPEAT: return WrapMode::MirroredRepeat;
                    default: fail("sampler " + std::to_string(t.sampler) + " has unknown " + axis + " " + std::to_string(mode));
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
        int tex_coord = info.texCoord;
        auto ext = info.extensions.find("KHR_texture_transform");
        if (ext != info.extensions.end()) {
            const tinygltf::Value& tt = ext->second;
            double offset[2] = {0, 0}, scale[2] = {1, 1}, rotation = 0;
            if (tt.Has("offset") && !number_array(tt.Get("offset"), 2, offset)) fail(label + ": KHR_texture_transform.offset is not 2 finite numbers");
            if (tt.Has("scale") && !number_array(tt.Get("scale"), 2, scale)) fail(label + ": KHR_texture_transform.scale is not 2 finite numbers");
            if (tt.Has("rotation")) {
                const tinygltf::Value& r = tt.Get("rotation");
                if (!r.IsNumber() || !std::isfinite(r.GetNumberAsDouble())) fail(label + ": KHR_texture_transform.rotation is not a finite number");
                rotation = r.GetNumberAsDouble();
            }
            if (tt.Has("texCoord") && tt.Get("texCoord").IsInt()) tex_coord = tt.Get("texCoord").GetNumberAsInt();
            // uv' = T R S uv. The extension's prose and example (offset [0, 1], rotation pi/2,
            // scale 0.5 picks the lower left quadrant) fix R as below, as viewers implement it.
            const float c = static_cast<float>(std::cos(rotation)), s = static_cast<float>(std::sin(rotation));
            const glm::mat3 T(1, 0, 0, 0, 1, 0, static_cast<float>(offset[0]), static_cast<float>(offset[1]), 1);
            const glm::mat3 R(c, -s, 0, s, c, 0, 0, 0, 1);
            const glm::mat3 S(static_cast<float>(scale[0]), 0, 0, 0, static_cast<float>(scale[1]), 0, 0, 0, 1);
            ref.transform = T * R * S;
        }
        if (tex_coord != 0) warn(label + ": base colour uses TEXCOORD_" + std::to_string(tex_coord) + "; TEXCOORD_0 is used instead");
        ref.texture = texture_for_image(t.source, label);
        return ref;
    }

    void load_materials() {
        for (size_t i = 0; i < model_.materials.size(); ++i) {
            const tinygltf::Material& src = model_.materials[i];
            Material m;
            m.name = src.name.empty() ? "material " + std::to_string(i) : src.name;
            std::string label = "material " + std::to_string(i);
            if (!src.name.empty()) label.append(" ").append(quoted(src.name));
            const tinygltf::PbrMetallicRoughness& pbr = src.pbrMetallicRoughness;
            if (pbr.baseColorFactor.size() != 4 || !finite_all(pbr.baseColorFactor) ||
                std::any_of(pbr.baseColorFactor.begin(), pbr.baseColorFactor.end(), [](double x) { return x < 0.0 || x > 1.0; })) {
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
            if (src.alphaMode != "OPAQUE") warn("alphaMode BLEND and MASK are not supported; such materials are drawn opaque");
            m.base_color = texture_ref(pbr.baseColorTexture, label);
            const json* extras = member(doc_.at("materials").at(i), "extras");
            if (const json* wet = extras ? member(*extras, "wet_cloth") : nullptr; wet) read_wet_params(*wet, m, label);
            scene_.materials.push_back(std::move(m));
        }
    }

    int default_material() {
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

    // ---- meshes ----------------------------------------------------------------------------

    const std::vector<glm::mat4>& joint_matrices(int skin_index) {
        auto it = joint_matrices_.find(skin_index);
        if (it != joint_matrices_.end()) return it->second;
        const tinygltf::Skin& skin = model_.skins[static_cast<size_t>(skin_index)];
        const std::string name = "skin " + std::to_string(skin_index);
        if (skin.joints.empty()) fail(name + " has no joints");
        std::vector<glm::mat4> ibm(skin.joints.size(), glm::mat4(1.0f));
        if (skin.inverseBindMatrices >= 0) {
            const Accessor a = accessor(skin.inverseBindMatrices, name + " inverseBindMatrices",
                                        {TINYGLTF_TYPE_MAT4, {TINYGLTF_COMPONENT_TYPE_FLOAT}, {}}, kMaxVertices);
            if (a.count < skin.joints.size()) fail(name + " has fewer inverse bind matrices than joints");
            if (a.data) {
                for (size_t j = 0; j < skin.joints.size(); ++j) {
                    const unsigned char* p = a.data + j * a.stride;
                    for (int k = 0; k < 16; ++k) ibm[j][k / 4][k % 4] = component_as_float(p + 4 * k, a.component, false);
                }
            }
        }
        std::vector<glm::mat4> out(skin.joints.size());
        for (size_t j = 0; j < skin.joints.size(); ++j) {
            const int node = skin.joints[j];
            if (node < 0 || static_cast<size_t>(node) >= model_.nodes.size()) fail(name + " joint " + std::to_string(j) + " is not a node");
            out[j] = glm::mat4(world_[static_cast<size_t>(node)] * glm::dmat4(ibm[j]));
        }
        return joint_matrices_.emplace(skin_index, std::move(out)).first->second;
    }

    static glm::vec3 face_normal(const glm::vec3& a, const glm::vec3& b, const glm::vec3& c) {
        const glm::vec3 n = glm::cross(b - a, c - a);
        const float len = glm::length(n);
        // Degenerate faces draw nothing; any unit vector keeps the data free of zero normals.
        return len > 0.0f ? n / len : (len == 0.0f ? glm::vec3(0, 0, 1) : n);
    }

    static void normalize_all(std::vector<glm::vec3>& normals) {
        for (glm::vec3& n : normals) {
            const float len = glm::length(n);
            if (len > 0.0f && std::isfinite(len)) {
                n /= len;
            } else if (len == 0.0f) {
                n = glm::vec3(0, 0, 1);
            }
        }
    }

    int attribute(const tinygltf::Primitive& p, const char* name) const {
        auto it = p.attributes.find(name);
        return it == p.attributes.end() ? -1 : it->second;
    }

    // Returns the scene mesh index, or -1 when the primitive draws no triangles.
    int build_primitive(int mesh_index, int prim_index, int skin_index) {
        const auto key = std::make_tuple(mesh_index, prim_index, skin_index);
        auto found = built_.find(key);
        if (found != built_.end()) return found->second;
        const int result = build_primitive_uncached(mesh_index, prim_index, skin_index);
        built_[key] = result;
        return result;
    }

    int build_primitive_uncached(int mesh_index, int prim_index, int skin_index) {
        const tinygltf::Mesh& gm = model_.meshes[static_cast<size_t>(mesh_index)];
        const tinygltf::Primitive& prim = gm.primitives[static_cast<size_t>(prim_index)];
        const std::string where = "mesh " + std::to_string(mesh_index) + " primitive " + std::to_string(prim_index);
        const int mode = prim.mode < 0 ? TINYGLTF_MODE_TRIANGLES : prim.mode;
        if (mode >= TINYGLTF_MODE_POINTS && mode <= TINYGLTF_MODE_LINE_STRIP) {
            ++skipped_primitives_;
            return -1;
        }
        if (mode > TINYGLTF_MODE_TRIANGLE_FAN) fail(where + " has unknown mode " + std::to_string(mode));
        if (!prim.targets.empty()) warn("morph targets are ignored; meshes are drawn in their base shape");

        const int position_index = attribute(prim, "POSITION");
        if (position_index < 0) fail(where + " has no POSITION attribute");
        const AttributeRule vec3_float{TINYGLTF_TYPE_VEC3, {TINYGLTF_COMPONENT_TYPE_FLOAT}, {}};
        const Accessor pos = accessor(position_index, where + " POSITION", vec3_float, kMaxVertices);
        const size_t n = pos.count;
        count_vertices(n);
        const auto same_count = [&](const Accessor& a, const char* what) {
            if (a.count != n) fail(where + " " + what + " has " + std::to_string(a.count) + " elements, POSITION has " + std::to_string(n));
        };

        Mesh mesh;
        mesh.name = gm.name.empty() ? "mesh " + std::to_string(mesh_index) : gm.name;
        if (gm.primitives.size() > 1) mesh.name += "#" + std::to_string(prim_index);
        mesh.positions = read_floats<3>(pos);

        const int normal_index = attribute(prim, "NORMAL");
        if (normal_index >= 0) {
            const Accessor a = accessor(normal_index, where + " NORMAL", vec3_float, kMaxVertices);
            same_count(a, "NORMAL");
            mesh.normals = read_floats<3>(a);
        }
        const int uv_index = attribute(prim, "TEXCOORD_0");
        if (uv_index >= 0) {
            const AttributeRule rule{TINYGLTF_TYPE_VEC2,
                                     {TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE, TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT},
                                     {}};
            const Accessor a = accessor(uv_index, where + " TEXCOORD_0", rule, kMaxVertices);
            same_count(a, "TEXCOORD_0");
            mesh.uvs = read_floats<2>(a);
        } else {
            mesh.uvs.assign(n, glm::vec2(0.0f));
        }

        std::vector<glm::uvec4> joints;
        std::vector<glm::vec4> weights;
        if (skin_index >= 0) {
            const int j = attribute(prim, "JOINTS_0"), w = attribute(prim, "WEIGHTS_0");
            if (j < 0 || w < 0) fail(where + " is skinned by skin " + std::to_string(skin_index) + " but has no JOINTS_0/WEIGHTS_0");
            const Accessor ja = accessor(j, where + " JOINTS_0",
                                         {TINYGLTF_TYPE_VEC4, {}, {TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE, TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT}},
                                         kMaxVertices);
            const Accessor wa = accessor(w, where + " WEIGHTS_0",
                                         {TINYGLTF_TYPE_VEC4,
                                          {TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE, TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT},
                                          {}},
                                         kMaxVertices);
            same_count(ja, "JOINTS_0");
            same_count(wa, "WEIGHTS_0");
            joints = read_uvec4(ja);
            weights = read_floats<4>(wa);
            if (attribute(prim, "JOINTS_1") >= 0) warn("only the first four joint influences (JOINTS_0) are applied");
        }

        // Indices, then strips and fans unrolled into lists (glTF 2.0 section 3.7.2.1).
        std::vector<uint32_t> idx;
        if (prim.indices >= 0) {
            const Accessor a = accessor(prim.indices, where + " indices",
                                        {TINYGLTF_TYPE_SCALAR,
                                         {},
                                         {TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE, TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT,
                                          TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT}},
                                        kMaxIndices);
            if (!a.data) fail(where + " indices accessor has no bufferView");
            count_indices(a.count);
            idx.resize(a.count);
            for (size_t i = 0; i < a.count; ++i) {
                idx[i] = component_as_uint(a.data + i * a.stride, a.component);
                if (idx[i] >= n) {
                    fail(where + " index " + std::to_string(idx[i]) + " (at position " + std::to_string(i) + ") is not below the vertex count " +
                         std::to_string(n));
                }
            }
        } else {
            count_indices(n);
            idx.resize(n);
            for (size_t i = 0; i < n; ++i) idx[i] = static_cast<uint32_t>(i);
        }
        if (mode == TINYGLTF_MODE_TRIANGLES) {
            if (idx.size() % 3 != 0) fail(where + " has " + std::to_string(idx.size()) + " indices, not a multiple of 3");
            mesh.indices = std::move(idx);
        } else {
            const size_t tris = idx.size() >= 3 ? idx.size() - 2 : 0;
            count_indices(3 * tris);
            mesh.indices.reserve(3 * tris);
            for (size_t i = 0; i < tris; ++i) {
                if (mode == TINYGLTF_MODE_TRIANGLE_STRIP) {
                    const size_t odd = i % 2;
                    mesh.indices.insert(mesh.indices.end(), {idx[i], idx[i + 1 + odd], idx[i + 2 - odd]});
                } else {
                    mesh.indices.insert(mesh.indices.end(), {idx[i + 1], idx[i + 2], idx[0]});
                }
            }
        }
        if (mesh.indices.empty()) {
            ++skipped_primitives_;
            return -1;
        }

        // glTF: without NORMAL the primitive is flat shaded, so corners are unwelded.
        if (mesh.normals.empty()) {
            const size_t corners = mesh.indices.size();
            count_vertices(corners);
            std::vector<glm::vec3> positions(corners), normals(corners);
            std::vector<glm::vec2> uvs(corners);
            std::vector<glm::uvec4> j2(joints.empty() ? 0 : corners);
            std::vector<glm::vec4> w2(weights.empty() ? 0 : corners);
            for (size_t c = 0; c < corners; ++c) {
                const uint32_t v = mesh.indices[c];
                positions[c] = mesh.positions[v];
                uvs[c] = mesh.uvs[v];
                if (!j2.empty()) j2[c] = joints[v];
                if (!w2.empty()) w2[c] = weights[v];
            }
            for (size_t t = 0; t + 2 < corners; t += 3) {
                const glm::vec3 fn = face_normal(positions[t], positions[t + 1], positions[t + 2]);
                normals[t] = normals[t + 1] = normals[t + 2] = fn;
            }
            for (size_t c = 0; c < corners; ++c) mesh.indices[c] = static_cast<uint32_t>(c);
            mesh.positions = std::move(positions);
            mesh.normals = std::move(normals);
            mesh.uvs = std::move(uvs);
            joints = std::move(j2);
            weights = std::move(w2);
            mesh.normals_computed = true;
        } else {
            normalize_all(mesh.normals);
        }

        if (skin_index >= 0) pose(mesh, skin_index, joints, weights, where);

        if (prim.material >= 0) {
            if (static_cast<size_t>(prim.material) >= model_.materials.size()) {
                fail(where + " refers to material " + std::to_string(prim.material) + ", which does not exist");
            }
            mesh.material = prim.material;
        } else {
            mesh.material = default_material();
        }
        scene_.meshes.push_back(std::move(mesh));
        return static_cast<int>(scene_.meshes.size()) - 1;
    }

    void pose(Mesh& mesh, int skin_index, const std::vector<glm::uvec4>& joints, const std::vector<glm::vec4>& weights,
              const std::string& where) {
        const std::vector<glm::mat4>& jm = joint_matrices(skin_index);
        const size_t n = mesh.positions.size();
        mesh.posed_positions.resize(n);
        mesh.posed_normals.resize(n);
        for (size_t v = 0; v < n; ++v) {
            const glm::vec4 w = weights[v];
            const float sum = w.x + w.y + w.z + w.w;
            glm::mat4 m(0.0f);
            if (sum > 0.0f && std::isfinite(sum)) {
                for (int k = 0; k < 4; ++k) {
                    if (w[k] == 0.0f) continue;
                    if (joints[v][k] >= jm.size()) {
                        fail(where + " JOINTS_0 value " + std::to_string(joints[v][k]) + " is not below the joint count " + std::to_string(jm.size()));
                    }
                    m += (w[k] / sum) * jm[joints[v][k]];
                }
            } else {
                m = glm::mat4(1.0f);  // no influence: the vertex stays at its bind position
            }
            mesh.posed_positions[v] = glm::vec3(m * glm::vec4(mesh.positions[v], 1.0f));
            mesh.posed_normals[v] = glm::inverseTranspose(glm::mat3(m)) * mesh.normals[v];
        }
        if (mesh.normals_computed) {
            for (size_t t = 0; t + 2 < n; t += 3) {
                const glm::vec3 fn = face_normal(mesh.posed_positions[t], mesh.posed_positions[t + 1], mesh.posed_positions[t + 2]);
                mesh.posed_normals[t] = mesh.posed_normals[t + 1] = mesh.posed_normals[t + 2] = fn;
            }
        } else {
            normalize_all(mesh.posed_normals);
        }
    }

    // ---- scene traversal -------------------------------------------------------------------

    std::vector<int> scene_roots() {
        std::vector<int> roots;
        if (model_.scenes.empty()) {
            for (size_t i = 0; i < model_.nodes.size(); ++i)
                if (parent_[i] < 0) roots.push_back(static_cast<int>(i));
            return roots;
        }
        scene_index_ = model_.defaultScene >= 0 ? model_.defaultScene : 0;
        if (static_cast<size_t>(scene_index_) >= model_.scenes.size()) fail("scene " + std::to_string(scene_index_) + " does not exist");
        std::set<int> unique;
        for (int r : model_.scenes[static_cast<size_t>(scene_index_)].nodes) {
            if (r < 0 || static_cast<size_t>(r) >= model_.nodes.size()) fail("scene " + std::to_string(scene_index_) + " lists node " + std::to_string(r) + ", which does not exist");
            if (parent_[static_cast<size_t>(r)] >= 0) fail("scene " + std::to_string(scene_index_) + " lists node " + std::to_string(r) + ", which is not a root");
            if (!unique.insert(r).second) fail("scene " + std::to_string(scene_index_) + " lists node " + std::to_string(r) + " twice");
            roots.push_back(r);
        }
        return roots;
    }

    void traverse() {
        std::vector<int> stack;
        const std::vector<int> roots = scene_roots();
        for (auto it = roots.rbegin(); it != roots.rend(); ++it) stack.push_back(*it);
        while (!stack.empty()) {
            const int index = stack.back();
            stack.pop_back();
            visit(index);
            const std::vector<int>& children = model_.nodes[static_cast<size_t>(index)].children;
            for (auto it = children.rbegin(); it != children.rend(); ++it) stack.push_back(*it);
        }
    }

    void visit(int index) {
        const tinygltf::Node& node = model_.nodes[static_cast<size_t>(index)];
        const glm::mat4 world(world_[static_cast<size_t>(index)]);
        const std::string name = node.name.empty() ? "node " + std::to_string(index) : node.name;
        if (node.mesh >= 0) {
            const tinygltf::Mesh& mesh = model_.meshes[static_cast<size_t>(node.mesh)];
            for (size_t p = 0; p < mesh.primitives.size(); ++p) {
                const int built = build_primitive(node.mesh, static_cast<int>(p), node.skin);
                if (built < 0) continue;
                Instance instance;
                instance.mesh = built;
                instance.world = node.skin >= 0 ? glm::mat4(1.0f) : world;  // glTF: a skinned node's transform is ignored
                instance.node_name = name;
                scene_.instances.push_back(std::move(instance));
            }
        }
        if (node.camera >= 0 && !scene_.camera.present) read_camera(node.camera, world);
        read_probe_node(index, name, world);
        auto light = node.extensions.find("KHR_lights_punctual");
        if (light != node.extensions.end()) read_light(index, light->second, world);
    }

    // extras.reflection_probe = {"extent": [x, y, z]}: a probe at the node's world position whose
    // parallax box is the axis-aligned box of that full size (world units) centred there.
    void read_probe_node(int index, const std::string& name, const glm::mat4& world) {
        const json* nodes = member(doc_, "nodes");
        if (!nodes || !nodes->is_array() || static_cast<size_t>(index) >= nodes->size()) return;
        const json* extras = member((*nodes)[static_cast<size_t>(index)], "extras");
        const json* probe = extras ? member(*extras, "reflection_probe") : nullptr;
        if (!probe) return;
        const std::string where = name + ": extras.reflection_probe";
        if (!probe->is_object()) fail(where + " must be an object {\"extent\": [x, y, z]}, got " + quoted(probe->dump()));
        const json* extent = member(*probe, "extent");
        if (!extent) fail(where + " has no \"extent\" (expected [x, y, z], each > 0)");
        bool ok = extent->is_array() && extent->size() == 3;
        glm::vec3 e(0.0f);
        for (size_t k = 0; ok && k < 3; ++k) {
            const json& c = (*extent)[k];
            ok = c.is_number() && std::isfinite(c.get<double>()) && c.get<double>() > 0.0 &&
                 c.get<double>() <= std::numeric_limits<float>::max();
            if (ok) e[static_cast<int>(k)] = c.get<float>();
        }
        if (!ok || !(e.x > 0.0f && e.y > 0.0f && e.z > 0.0f))
            fail(where + ".extent must be 3 finite numbers > 0, got " + quoted(extent->dump()));
        const glm::vec3 position(world[3]);
        if (!(std::isfinite(position.x) && std::isfinite(position.y) && std::isfinite(position.z)))
            fail(where + ": the node's world position is not finite");
        ProbeNode node;
        node.name = name;
        node.position = position;
        node.extent = e;
        scene_.probes.push_back(node);
    }

    void read_camera(int index, const glm::mat4& world) {
        const tinygltf::Camera& c = model_.cameras[static_cast<size_t>(index)];
        const std::string name = "camera " + std::to_string(index);
        if (c.type != "perspective") {
            saw_orthographic_ = true;
            return;
        }
        const tinygltf::PerspectiveCamera& p = c.perspective;
        if (!(std::isfinite(p.yfov) && p.yfov > 0.0 && p.yfov < 3.14159)) fail(name + " yfov must be in (0, pi)");
        if (!(std::isfinite(p.znear) && p.znear > 0.0)) fail(name + " znear must be > 0");
        if (!(std::isfinite(p.zfar) && (p.zfar == 0.0 || p.zfar > p.znear))) fail(name + " zfar must be 0 (infinite) or above znear");
        if (!(std::isfinite(p.aspectRatio) && p.aspectRatio >= 0.0)) fail(name + " aspectRatio must be >= 0");
        scene_.camera.present = true;
        scene_.camera.world = world;
        scene_.camera.yfov = static_cast<float>(p.yfov);
        scene_.camera.znear = static_cast<float>(p.znear);
        scene_.camera.zfar = static_cast<float>(p.zfar);
        scene_.camera.aspect = static_cast<float>(p.aspectRatio);
    }

    void read_light(int node_index, const tinygltf::Value& ext, const glm::mat4& world) {
        const std::string name = "node " + std::to_string(node_index);
        if (!ext.IsObject() || !ext.Has("light") || !ext.Get("light").IsInt()) fail(name + ": KHR_lights_punctual.light is not an index");
        const int index = ext.Get("light").GetNumberAsInt();
        if (index < 0 || static_cast<size_t>(index) >= model_.lights.size()) fail(name + " refers to light " + std::to_string(index) + ", which does not exist");
        const tinygltf::Light& light = model_.lights[static_cast<size_t>(index)];
        if (light.type != "directional") {
            warn("point and spot lights are not drawn; only directional lights are");
            return;
        }
        glm::dvec3 color(1.0);
        if (!light.color.empty()) {
            if (light.color.size() != 3 || !finite_all(light.color) || std::any_of(light.color.begin(), light.color.end(), [](double x) { return x < 0.0; })) {
                fail("light " + std::to_string(index) + " color must be 3 numbers >= 0");
            }
            color = glm::dvec3(light.color[0], light.color[1], light.color[2]);
        }
        if (!(std::isfinite(light.intensity) && light.intensity >= 0.0)) fail("light " + std::to_string(index) + " intensity must be a finite number >= 0");
        const glm::vec3 travel = glm::mat3(world) * glm::vec3(0.0f, 0.0f, -1.0f);
        const float len = glm::length(travel);
        if (!(len > 0.0f) || !std::isfinite(len)) fail(name + ": the light direction is degenerate");
        DirectionalLight out;
        out.to_light = -travel / len;
        out.irradiance = glm::vec3(color * light.intensity);
        scene_.lights.push_back(out);
    }

    void read_extras(const json* extras, const std::string& where) {
        if (!extras || !extras->is_object()) return;
        if (const json* ambient = member(*extras, "ambient_radiance"); ambient) {
            bool ok = ambient->is_array() && ambient->size() == 3;
            for (size_t k = 0; ok && k < 3; ++k) {
                const json& c = (*ambient)[k];
                ok = c.is_number() && std::isfinite(c.get<double>()) && c.get<double>() >= 0.0 &&
                     c.get<double>() <= std::numeric_limits<float>::max();
                if (ok) scene_.ambient_radiance[static_cast<int>(k)] = c.get<float>();
            }
            if (!ok) fail(where + "ambient_radiance must be 3 finite numbers >= 0, got " + quoted(ambient->dump()));
        }
        if (const json* exposure = member(*extras, "exposure"); exposure) {
            const double x = exposure->is_number() ? exposure->get<double>() : -1.0;
            if (!(std::isfinite(x) && x > 0.0 && x <= std::numeric_limits<float>::max())) {
                fail(where + "exposure must be a finite number > 0, got " + quoted(exposure->dump()));
            }
            scene_.exposure = static_cast<float>(x);
        }
    }

    void read_scene_extras() {
        read_extras(member(doc_, "extras"), "extras.");
        if (scene_index_ >= 0) {
            read_extras(member(doc_.at("scenes").at(static_cast<size_t>(scene_index_)), "extras"),
                        "scene " + std::to_string(scene_index_) + " extras.");
        }
    }

    void finish() {
        if (skipped_primitives_ > 0) {
            warn("skipped " + std::to_string(skipped_primitives_) + " primitive(s) of mode POINTS or LINES (or with no triangle); only triangles are drawn");
        }
        if (!scene_.camera.present && saw_orthographic_) warn("orthographic cameras are not supported; the view frames the scene instead");
        if (scene_.instances.empty()) {
            fail("nothing to draw: no triangle primitive is reachable from the scene's nodes" +
                 (skipped_primitives_ ? " (" + std::to_string(skipped_primitives_) + " point/line primitive(s) skipped)" : std::string()));
        }
    }

    std::string path_;
    std::vector<unsigned char> file_;
    bool binary_ = false;
    size_t json_begin_ = 0, json_size_ = 0;
    std::unique_ptr<FsGuard> guard_;
    FsState fs_state_;
    ImageBytes images_;
    std::vector<fs::path> image_paths_;
    json doc_;  // the file's JSON, for values tinygltf's Value would not keep exactly
    tinygltf::Model model_;

    std::vector<int> parent_;
    std::vector<glm::dmat4> world_;
    int scene_index_ = -1;
    std::map<std::tuple<int, int, int>, int> built_;
    std::map<int, std::vector<glm::mat4>> joint_matrices_;
    std::map<int, int> image_texture_;
    int default_material_ = -1;
    uint64_t total_vertices_ = 0, total_indices_ = 0;
    int skipped_primitives_ = 0;
    bool saw_orthographic_ = false;
    std::set<std::string> warned_;
    Scene scene_;
};

}  // namespace

Scene load_gltf(const std::string& path) { return Loader(path).run(); }

}  // namespace wc
