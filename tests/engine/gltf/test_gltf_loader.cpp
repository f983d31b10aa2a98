// Scene loading: the real assets, the bench scene, synthetic glTF files written at test time
// (valid ones for each feature, hostile ones for each refusal), the built-in scene and the
// automatic framing.
#include "engine/core/error.h"
#include "engine/gltf/gltf_loader.h"
#include "engine/scene/scene.h"
#include "tests/support.h"

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>
#include <OpenImageIO/imageio.h>

#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/quaternion.hpp>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <string>
#include <vector>

namespace {

using json = nlohmann::json;
namespace fs = std::filesystem;

constexpr int kFloat = 5126, kU8 = 5121, kU16 = 5123, kU32 = 5125;

size_t drawn_triangles(const wc::Scene& s) {
    size_t n = 0;
    for (const wc::Instance& i : s.instances) n += s.meshes[size_t(i.mesh)].indices.size() / 3;
    return n;
}

void write_bytes(const fs::path& path, const void* data, size_t size) {
    std::ofstream out(path, std::ios::binary);
    out.write(static_cast<const char*>(data), std::streamsize(size));
    REQUIRE(out.good());
}
void write_text(const fs::path& path, const std::string& text) { write_bytes(path, text.data(), text.size()); }

void write_png(const fs::path& path, int w, int h, const std::vector<unsigned char>& rgba) {
    auto out = OIIO::ImageOutput::create(path.string());
    REQUIRE(out);
    OIIO::ImageSpec spec(w, h, 4, OIIO::TypeDesc::UINT8);
    REQUIRE(out->open(path.string(), spec));
    REQUIRE(out->write_image(OIIO::TypeDesc::UINT8, rgba.data()));
    REQUIRE(out->close());
}

// A small glTF scene assembled in memory: binary data goes into one buffer, written next to
// the .gltf (or into a .glb). The default content is one triangle in the XY plane facing +Z,
// with normals, uvs, 16-bit indices, material 0 'cotton' and node 0.
struct Synth {
    json doc;
    std::vector<unsigned char> bin;

    Synth() {
        doc = {{"asset", {{"version", "2.0"}}},
               {"scene", 0},
               {"scenes", {{{"nodes", {0}}}}},
               {"nodes", {{{"mesh", 0}, {"name", "tri"}}}},
               {"materials",
                {{{"name", "cotton"}, {"pbrMetallicRoughness", {{"baseColorFactor", {0.5, 0.5, 0.5, 1.0}}}}}}},
               {"accessors", json::array()},
               {"bufferViews", json::array()}};
        const int pos = add<float>({0, 0, 0, 1, 0, 0, 0, 1, 0}, kFloat, "VEC3");
        const int nrm = add<float>({0, 0, 1, 0, 0, 1, 0, 0, 1}, kFloat, "VEC3");
        const int uv = add<float>({0, 0, 1, 0, 0, 1}, kFloat, "VEC2");
        const int idx = add<uint16_t>({0, 1, 2}, kU16, "SCALAR");
        doc["meshes"] = {{{"name", "tri"},
                          {"primitives",
                           {{{"attributes", {{"POSITION", pos}, {"NORMAL", nrm}, {"TEXCOORD_0", uv}}},
                             {"indices", idx},
                             {"material", 0}}}}}};
    }

    static int components(const std::string& type) {
        return type == "SCALAR" ? 1 : type == "VEC2" ? 2 : type == "VEC3" ? 3 : type == "VEC4" ? 4 : 16;
    }

    // Appends `values` as a new bufferView + accessor; returns the accessor index.
    template <typename T>
    int add(const std::vector<T>& values, int component, const std::string& type, bool normalized = false) {
        while (bin.size() % 4) bin.push_back(0);
        const size_t offset = bin.size(), bytes = values.size() * sizeof(T);
        bin.resize(offset + bytes);
        std::memcpy(bin.data() + offset, values.data(), bytes);
        doc["bufferViews"].push_back({{"buffer", 0}, {"byteOffset", offset}, {"byteLength", bytes}});
        json a = {{"bufferView", doc["bufferViews"].size() - 1},
                  {"componentType", component},
                  {"count", values.size() / size_t(components(type))},
                  {"type", type}};
        if (normalized) a["normalized"] = true;
        doc["accessors"].push_back(a);
        return int(doc["accessors"].size()) - 1;
    }

    json& primitive() { return doc["meshes"][0]["primitives"][0]; }

    // A base colour texture on material 0 from image file `uri`.
    void add_texture(const std::string& uri, json sampler = json::object()) {
        doc["images"] = {{{"uri", uri}}};
        doc["samplers"] = {sampler};
        doc["textures"] = {{{"source", 0}, {"sampler", 0}}};
        doc["materials"][0]["pbrMetallicRoughness"]["baseColorTexture"] = {{"index", 0}};
    }

    std::string write(const fs::path& dir, const std::string& name = "scene") {
        json d = doc;
        if (!d.contains("buffers")) d["buffers"] = {{{"uri", name + ".bin"}, {"byteLength", bin.size()}}};
        write_bytes(dir / (name + ".bin"), bin.data(), bin.size());
        write_text(dir / (name + ".gltf"), d.dump(1));
        return (dir / (name + ".gltf")).string();
    }

    std::vector<unsigned char> glb() const {
        json d = doc;
        d["buffers"] = {{{"byteLength", bin.size()}}};
        std::string text = d.dump();
        while (text.size() % 4) text += ' ';
        std::vector<unsigned char> body = bin;
        while (body.size() % 4) body.push_back(0);
        std::vector<unsigned char> out;
        const auto put = [&](uint32_t v) {
            for (int k = 0; k < 4; ++k) out.push_back(uint8_t(v >> (8 * k)));
        };
        put(0x46546C67);
        put(2);
        put(uint32_t(12 + 8 + text.size() + 8 + body.size()));
        put(uint32_t(text.size()));
        put(0x4E4F534A);
        out.insert(out.end(), text.begin(), text.end());
        put(uint32_t(body.size()));
        put(0x004E4942);
        out.insert(out.end(), body.begin(), body.end());
        return out;
    }

    std::string write_glb(const fs::path& dir, const std::string& name = "scene") const {
        const std::vector<unsigned char> bytes = glb();
        write_bytes(dir / (name + ".glb"), bytes.data(), bytes.size());
        return (dir / (name + ".glb")).string();
    }
};

fs::path temp(const std::string& tag) { return fs::path(wc::test::temp_dir(tag)); }

std::string load_error(const std::string& path) {
    try {
        wc::load_gltf(path);
    } catch (const wc::Error& e) {
        return e.what();
    }
    FAIL("loading " << path << " did not throw wc::Error");
    return {};
}

// The load fails with a one-line wc::Error naming the file and saying each fragment.
void require_error(const std::string& path, std::initializer_list<const char*> fragments) {
    const std::string message = load_error(path);
    INFO("message: " << message);
    REQUIRE(message.find(fs::path(path).filename().string()) != std::string::npos);
    REQUIRE(message.find('\n') == std::string::npos);
    for (const char* f : fragments) REQUIRE(message.find(f) != std::string::npos);
}

void require_vec3(const glm::vec3& a, const glm::vec3& b, float eps = 1e-4f) {
    INFO("got (" << a.x << ", " << a.y << ", " << a.z << "), want (" << b.x << ", " << b.y << ", " << b.z << ")");
    REQUIRE(glm::length(a - b) <= eps);
}

bool all_indices_valid(const wc::Scene& s) {
    for (const wc::Mesh& m : s.meshes) {
        if (m.normals.size() != m.positions.size() || m.uvs.size() != m.positions.size() || m.indices.size() % 3)
            return false;
        if (m.material < 0 || size_t(m.material) >= s.materials.size()) return false;
        for (uint32_t i : m.indices)
            if (i >= m.positions.size()) return false;
    }
    for (const wc::Instance& i : s.instances)
        if (i.mesh < 0 || size_t(i.mesh) >= s.meshes.size()) return false;
    return true;
}

bool unit_normals(const std::vector<glm::vec3>& normals) {
    for (const glm::vec3& n : normals)
        if (std::fabs(glm::length(n) - 1.0f) > 1e-4f) return false;
    return true;
}

}  // namespace

// ---- real assets -------------------------------------------------------------------------------

TEST_CASE("CesiumMan .gltf and .glb load the same skinned, posed body", "[scene][assets]") {
    const wc::Scene a = wc::load_gltf(wc::test::shared_path("assets/CesiumMan/CesiumMan.gltf"));
    const wc::Scene b = wc::load_gltf(wc::test::shared_path("assets/CesiumMan/CesiumMan.glb"));
    for (const wc::Scene* s : {&a, &b}) {
        REQUIRE(drawn_triangles(*s) == 4672);
        REQUIRE(s->materials.size() == 1);
        REQUIRE(s->meshes.size() == 1);
        REQUIRE(all_indices_valid(*s));
        const wc::Mesh& m = s->meshes[0];
        REQUIRE(!m.normals_computed);
        REQUIRE(m.posed_positions.size() == m.positions.size());
        REQUIRE(m.posed_normals.size() == m.positions.size());
        REQUIRE(unit_normals(m.normals));
        REQUIRE(unit_normals(m.posed_normals));
        // Posed in world space: about 1.5 m tall along +Y after the root's Z-up rotation.
        const wc::Bounds bounds = s->world_bounds();
        const glm::vec3 size = bounds.max - bounds.min;
        REQUIRE(size.y == Approx(1.5).margin(0.1));
        REQUIRE(size.y > size.z);  // arms spread along Z (1.14 m)
        REQUIRE(size.y > 3.0f * size.x);
        REQUIRE(bounds.min.y == Approx(0.0).margin(0.1));
        // The bind pose stays Z-up (the noise domain).
        float zmin = 1e9f, zmax = -1e9f;
        for (const glm::vec3& p : m.positions) {
            zmin = std::min(zmin, p.z);
            zmax = std::max(zmax, p.z);
        }
        REQUIRE(zmax - zmin == Approx(1.5).margin(0.1));
        // Base colour texture: the 1024x1024 JPEG with its full mip chain.
        REQUIRE(s->textures.size() == 1);
        REQUIRE(s->materials[0].base_color.texture == 0);
        REQUIRE(s->textures[0].levels[0].width == 1024);
        REQUIRE(s->textures[0].levels.size() == 11);
        REQUIRE(!s->camera.present);
    }
    REQUIRE(a.meshes[0].positions.size() == b.meshes[0].positions.size());
    require_vec3(a.meshes[0].posed_positions[100], b.meshes[0].posed_positions[100], 1e-6f);
    REQUIRE(a.textures[0].levels[0].texels[5000] == b.textures[0].levels[0].texels[5000]);
}

TEST_CASE("Fox: flat normals computed for a primitive without NORMAL", "[scene][assets]") {
    const wc::Scene s = wc::load_gltf(wc::test::shared_path("assets/Fox/Fox.gltf"));
    REQUIRE(drawn_triangles(s) == 576);
    REQUIRE(s.meshes.size() == 1);
    const wc::Mesh& m = s.meshes[0];
    REQUIRE(m.normals_computed);
    REQUIRE(m.positions.size() == 1728);
    REQUIRE(all_indices_valid(s));
    REQUIRE(unit_normals(m.normals));
    REQUIRE(!m.posed_positions.empty());
    // Flat: the three corners of a face share its normal, which is the face's own.
    for (size_t t = 0; t < m.indices.size(); t += 3 * 37) {
        const glm::vec3 a = m.positions[m.indices[t]], b = m.positions[m.indices[t + 1]],
                        c = m.positions[m.indices[t + 2]];
        const glm::vec3 face = glm::cross(b - a, c - a);
        if (glm::length(face) < 1e-6f) continue;
        require_vec3(m.normals[m.indices[t]], glm::normalize(face), 1e-3f);
        REQUIRE(m.normals[m.indices[t]] == m.normals[m.indices[t + 2]]);
    }
    const glm::vec3 size = s.world_bounds().max - s.world_bounds().min;
    REQUIRE(size.y > 50.0f);  // about 79 units tall: not metres
}

TEST_CASE("SheenCloth: heavy mesh, double sided, texture transform scale 30, -30", "[scene][assets]") {
    const wc::Scene s = wc::load_gltf(wc::test::shared_path("assets/SheenCloth/SheenCloth.gltf"));
    REQUIRE(drawn_triangles(s) == 115200);
    REQUIRE(s.materials.size() == 1);
    const wc::Material& m = s.materials[0];
    REQUIRE(m.double_sided);
    REQUIRE(m.base_color.texture == 0);
    REQUIRE(s.textures.size() == 1);  // only the base colour image of the four is loaded
    REQUIRE(s.textures[0].levels[0].width == 256);
    REQUIRE(m.base_color.transform[0][0] == 30.0f);
    REQUIRE(m.base_color.transform[1][1] == -30.0f);
    REQUIRE(m.base_color.transform[0][1] == 0.0f);
    REQUIRE(m.base_color.transform[2][0] == 0.0f);
    REQUIRE(m.base_color.transform[2][1] == 0.0f);
    REQUIRE(all_indices_valid(s));
    REQUIRE(unit_normals(s.meshes[0].normals));
}

TEST_CASE("WickerChair: three primitives over two materials", "[scene][assets]") {
    const wc::Scene s = wc::load_gltf(wc::test::shared_path("assets/WickerChair/WickerChair.gltf"));
    REQUIRE(drawn_triangles(s) == 18320);
    REQUIRE(s.meshes.size() == 3);
    REQUIRE(s.materials.size() == 2);  // every primitive has one: no default appended
    REQUIRE(s.materials[0].name == "WickerChair");
    REQUIRE(s.textures.size() == 1);  // both materials share the base colour image
    REQUIRE(s.materials[0].base_color.texture == s.materials[1].base_color.texture);
    REQUIRE(all_indices_valid(s));
    REQUIRE(s.camera.present);
    REQUIRE(s.camera.yfov == Approx(0.8));
}

TEST_CASE("bench drape.gltf: meshes, wet parameters, camera, light, extras", "[scene][bench]") {
    const std::string path = wc::test::shared_path("bench/drape.gltf");
    const wc::Scene s = wc::load_gltf(path);
    REQUIRE(s.source == path);
    REQUIRE(s.meshes.size() == 2);
    REQUIRE(s.meshes[0].indices.size() / 3 == 73728);
    REQUIRE(s.meshes[1].indices.size() / 3 == 2);
    REQUIRE(s.materials.size() == 2);
    REQUIRE(all_indices_valid(s));

    const wc::Material& cloth = s.materials[0];
    REQUIRE(cloth.name == "wet_cotton");
    REQUIRE(cloth.wet);
    REQUIRE(!s.materials[1].wet);
    REQUIRE(cloth.base_color_factor == glm::vec4(0.55f, 0.12f, 0.1f, 1.0f));
    REQUIRE(cloth.roughness == 0.9f);
    const wc::WetParams& w = cloth.wet_params;
    REQUIRE(w.mask_frequency == 24.0f);
    REQUIRE(w.mask_octaves == 2);
    REQUIRE(w.mask_gain == 0.5f);
    REQUIRE(w.anim_frequency == 3.0f);
    REQUIRE(w.drift == glm::vec3(0.3f, 0.2f, 0.1f));
    REQUIRE(w.f == 2.0f);
    REQUIRE(w.dark_color == glm::vec3(0.02f, 0.02f, 0.025f));
    REQUIRE(w.beta == 0.6f);
    REQUIRE(w.roughness_dry == 0.9f);
    REQUIRE(w.roughness_wet == 0.15f);
    REQUIRE(w.specular_dry == 0.3f);
    REQUIRE(w.specular_wet == 1.0f);
    REQUIRE(w.k_d == 1.0f);
    REQUIRE(w.k_s == 1.0f);
    REQUIRE(s.time.has_value());
    REQUIRE(*s.time == Approx(0.3));

    REQUIRE(s.camera.present);
    REQUIRE(s.camera.yfov == 0.75f);
    REQUIRE(s.camera.znear == 0.05f);
    REQUIRE(s.camera.zfar == 50.0f);
    REQUIRE(s.camera.aspect == Approx(16.0 / 9.0));
    require_vec3(glm::vec3(s.camera.world[3]), {0.0f, 1.55f, 2.3f}, 1e-5f);
    // Looking 30 degrees down the -Z axis.
    require_vec3(-glm::vec3(s.camera.world[2]), {0.0f, -0.5f, -0.8660254f}, 1e-5f);

    REQUIRE(s.lights.size() == 1);
    require_vec3(s.lights[0].to_light, {0.302f, 0.797f, 0.524f}, 2e-3f);
    REQUIRE(glm::length(s.lights[0].to_light) == Approx(1.0f));
    require_vec3(s.lights[0].irradiance, {3.0f, 2.91f, 2.76f}, 1e-5f);
    require_vec3(s.ambient_radiance, {0.18f, 0.2f, 0.24f}, 1e-7f);
    REQUIRE(s.exposure == 1.0f);

    // The ground node's translation reaches its instance.
    REQUIRE(s.instances.size() == 2);
    REQUIRE(s.instances[1].world[3][1] == Approx(-0.02f));
}

// ---- synthetic files: features ---------------------------------------------------------------

TEST_CASE("synthetic: the base triangle loads as written", "[scene][synthetic]") {
    const fs::path dir = temp("base");
    Synth synth;
    const wc::Scene s = wc::load_gltf(synth.write(dir));
    REQUIRE(s.meshes.size() == 1);
    REQUIRE(s.instances.size() == 1);
    REQUIRE(s.instances[0].node_name == "tri");
    REQUIRE(s.meshes[0].indices == std::vector<uint32_t>{0, 1, 2});
    REQUIRE(s.meshes[0].uvs[1] == glm::vec2(1, 0));
    REQUIRE(s.materials.size() == 1);
    REQUIRE(s.materials[0].base_color_factor == glm::vec4(0.5f, 0.5f, 0.5f, 1.0f));
    REQUIRE(!s.materials[0].wet);
    REQUIRE(!s.time.has_value());
    REQUIRE(!s.camera.present);
    REQUIRE(s.lights.empty());
    REQUIRE(s.ambient_radiance == glm::vec3(0.0f));

    // The same content as a .glb, and as a .gltf with the buffer in a data: URI.
    const wc::Scene g = wc::load_gltf(synth.write_glb(dir));
    REQUIRE(g.meshes[0].positions == s.meshes[0].positions);
    Synth inline_data;
    static const char* b64 = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    std::string text;
    const std::vector<unsigned char>& bytes = inline_data.bin;
    for (size_t i = 0; i < bytes.size(); i += 3) {
        const uint32_t v = uint32_t(bytes[i]) << 16 | (i + 1 < bytes.size() ? uint32_t(bytes[i + 1]) << 8 : 0) |
                           (i + 2 < bytes.size() ? bytes[i + 2] : 0);
        text += b64[(v >> 18) & 63];
        text += b64[(v >> 12) & 63];
        text += i + 1 < bytes.size() ? b64[(v >> 6) & 63] : '=';
        text += i + 2 < bytes.size() ? b64[v & 63] : '=';
    }
    inline_data.doc["buffers"] = {
        {{"uri", "data:application/octet-stream;base64," + text}, {"byteLength", bytes.size()}}};
    const wc::Scene d = wc::load_gltf(inline_data.write(dir, "inline"));
    REQUIRE(d.meshes[0].positions == s.meshes[0].positions);
}

TEST_CASE("synthetic: strips and fans become lists, points and lines are skipped", "[scene][synthetic]") {
    const fs::path dir = temp("modes");
    Synth synth;
    const int quad = synth.add<float>({0, 0, 0, 1, 0, 0, 0, 1, 0, 1, 1, 0}, kFloat, "VEC3");
    synth.doc["meshes"][0]["primitives"].push_back({{"attributes", {{"POSITION", quad}}}, {"mode", 5}});  // strip
    const int ring = synth.add<float>({0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0}, kFloat, "VEC3");
    synth.doc["meshes"][0]["primitives"].push_back({{"attributes", {{"POSITION", ring}}}, {"mode", 6}});  // fan
    synth.doc["meshes"][0]["primitives"].push_back({{"attributes", {{"POSITION", quad}}}, {"mode", 0}});  // points
    synth.doc["meshes"][0]["primitives"].push_back({{"attributes", {{"POSITION", quad}}}, {"mode", 1}});  // lines
    const wc::Scene s = wc::load_gltf(synth.write(dir));
    REQUIRE(s.meshes.size() == 3);
    REQUIRE(s.instances.size() == 3);
    REQUIRE(all_indices_valid(s));
    // Both lose their NORMAL-less welding (flat shading), so compare corner positions.
    const auto corners = [](const wc::Mesh& m) {
        std::vector<glm::vec3> out;
        for (uint32_t i : m.indices) out.push_back(m.positions[i]);
        return out;
    };
    const std::vector<glm::vec3> strip = corners(s.meshes[1]), fan = corners(s.meshes[2]);
    const glm::vec3 v0(0, 0, 0), v1(1, 0, 0), v2(0, 1, 0), v3(1, 1, 0);
    REQUIRE(strip == std::vector<glm::vec3>{v0, v1, v2, v1, v3, v2});
    REQUIRE(fan == std::vector<glm::vec3>{v1, v3, v0, v3, v2, v0});
    // Every triangle keeps the counter-clockwise winding: flat normals all face +Z.
    for (const glm::vec3& n : s.meshes[1].normals) require_vec3(n, {0, 0, 1});
    for (const glm::vec3& n : s.meshes[2].normals) require_vec3(n, {0, 0, 1});
}

TEST_CASE("synthetic: default material, missing attributes, normalisation", "[scene][synthetic]") {
    const fs::path dir = temp("defaults");
    Synth synth;
    synth.primitive().erase("material");
    synth.primitive().erase("indices");
    synth.primitive()["attributes"].erase("TEXCOORD_0");
    const int big = synth.add<float>({0, 0, 2, 0, 0, 3, 3, 4, 0}, kFloat, "VEC3");
    synth.primitive()["attributes"]["NORMAL"] = big;
    const wc::Scene s = wc::load_gltf(synth.write(dir));
    REQUIRE(s.materials.size() == 2);
    REQUIRE(s.meshes[0].material == 1);
    const wc::Material& d = s.materials[1];
    REQUIRE(d.base_color_factor == glm::vec4(1.0f));
    REQUIRE(d.roughness == 1.0f);
    REQUIRE(d.metallic == 1.0f);
    REQUIRE(!d.wet);
    REQUIRE(s.meshes[0].indices == std::vector<uint32_t>{0, 1, 2});
    REQUIRE(s.meshes[0].uvs == std::vector<glm::vec2>(3, glm::vec2(0.0f)));
    require_vec3(s.meshes[0].normals[0], {0, 0, 1});
    require_vec3(s.meshes[0].normals[2], {0.6f, 0.8f, 0});

    // Normalized unsigned byte and short texcoords; u8 and u32 indices.
    Synth packed;
    packed.primitive()["attributes"]["TEXCOORD_0"] = packed.add<uint8_t>({0, 0, 255, 0, 0, 51}, kU8, "VEC2", true);
    packed.primitive()["indices"] = packed.add<uint8_t>({2, 1, 0}, kU8, "SCALAR");
    wc::Scene p = wc::load_gltf(packed.write(dir, "packed"));
    REQUIRE(p.meshes[0].uvs[1] == glm::vec2(1.0f, 0.0f));
    REQUIRE(p.meshes[0].uvs[2].y == Approx(0.2f));
    REQUIRE(p.meshes[0].indices == std::vector<uint32_t>{2, 1, 0});
    packed.primitive()["attributes"]["TEXCOORD_0"] =
        packed.add<uint16_t>({0, 0, 65535, 0, 0, 65535}, kU16, "VEC2", true);
    packed.primitive()["indices"] = packed.add<uint32_t>({0, 2, 1}, kU32, "SCALAR");
    p = wc::load_gltf(packed.write(dir, "packed16"));
    REQUIRE(p.meshes[0].uvs[2] == glm::vec2(0.0f, 1.0f));
    REQUIRE(p.meshes[0].indices == std::vector<uint32_t>{0, 2, 1});
}

TEST_CASE("synthetic: NaN attribute data is kept", "[scene][synthetic]") {
    const fs::path dir = temp("nan");
    Synth synth;
    const float nan = std::numeric_limits<float>::quiet_NaN();
    synth.primitive()["attributes"]["POSITION"] = synth.add<float>({0, 0, 0, nan, 0, 0, 0, 1, 0}, kFloat, "VEC3");
    synth.primitive()["attributes"]["TEXCOORD_0"] = synth.add<float>({nan, 0, 1, 0, 0, 1}, kFloat, "VEC2");
    const wc::Scene s = wc::load_gltf(synth.write(dir));
    REQUIRE(std::isnan(s.meshes[0].positions[1].x));
    REQUIRE(std::isnan(s.meshes[0].uvs[0].x));
    const wc::Bounds b = s.world_bounds();  // NaN vertices do not poison the bounds
    REQUIRE(b.max.y == 1.0f);
    REQUIRE(b.min.x == 0.0f);
}

TEST_CASE("synthetic: node hierarchy, TRS and matrix, shared meshes", "[scene][synthetic]") {
    const fs::path dir = temp("nodes");
    Synth synth;
    const glm::quat q = glm::angleAxis(glm::radians(90.0f), glm::vec3(0, 1, 0));
    synth.doc["nodes"] = {{{"children", {1, 2}}, {"translation", {1, 2, 3}}},
                          {{"mesh", 0}, {"rotation", {q.x, q.y, q.z, q.w}}, {"scale", {2, 2, 2}}, {"name", "a"}},
                          {{"mesh", 0}, {"matrix", {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 5, 0, 0, 1}}, {"name", "b"}}};
    const wc::Scene s = wc::load_gltf(synth.write(dir));
    REQUIRE(s.meshes.size() == 1);  // one Mesh per primitive, one Instance per node
    REQUIRE(s.instances.size() == 2);
    REQUIRE(s.instances[0].node_name == "a");
    REQUIRE(s.instances[1].node_name == "b");
    // Node a: (1,0,0) scaled by 2, turned 90 degrees about Y to (0,0,-2), moved by (1,2,3).
    require_vec3(glm::vec3(s.instances[0].world * glm::vec4(1, 0, 0, 1)), {1, 2, 1}, 1e-5f);
    require_vec3(glm::vec3(s.instances[1].world * glm::vec4(1, 0, 0, 1)), {7, 2, 3}, 1e-5f);
    const wc::Bounds b = s.world_bounds();
    require_vec3(b.max, {7, 4, 3}, 1e-5f);
}

TEST_CASE("synthetic: skinning poses the rest pose and ignores the mesh node transform", "[scene][synthetic]") {
    const fs::path dir = temp("skin");
    Synth synth;
    synth.primitive()["attributes"]["JOINTS_0"] = synth.add<uint8_t>({0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0}, kU8, "VEC4");
    synth.primitive()["attributes"]["WEIGHTS_0"] =
        synth.add<float>({1, 0, 0, 0, 1, 0, 0, 0, 0.5f, 0.5f, 0, 0}, kFloat, "VEC4");
    // Joint 1's inverse bind matrix undoes its bind position (0, 0, 1).
    const int ibm = synth.add<float>({1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0,  1,  //
                                      1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, -1, 1},
                                     kFloat, "MAT4");
    synth.doc["skins"] = {{{"joints", {1, 2}}, {"inverseBindMatrices", ibm}}};
    const glm::quat q = glm::angleAxis(glm::radians(90.0f), glm::vec3(0, 0, 1));
    synth.doc["nodes"] = {{{"mesh", 0}, {"skin", 0}, {"translation", {100, 0, 0}}},
                          {{"translation", {0, 10, 0}}, {"children", {2}}},
                          {{"translation", {0, 0, 1}}, {"rotation", {q.x, q.y, q.z, q.w}}}};
    synth.doc["scenes"] = {{{"nodes", {0, 1}}}};
    const wc::Scene s = wc::load_gltf(synth.write(dir));
    const wc::Mesh& m = s.meshes[0];
    REQUIRE(m.posed_positions.size() == 3);
    REQUIRE(s.instances[0].world == glm::mat4(1.0f));
    // Vertex 0: joint 0 only (a plain translation by 10 in Y).
    require_vec3(m.posed_positions[0], {0, 10, 0}, 1e-5f);
    // Vertex 1 (1,0,0): joint 1 takes it to (1,0,-1) relative to its bind position, turns it 90
    // degrees about Z to (0,1,-1) and puts it at (0, 10, 1): (0, 11, 0).
    require_vec3(m.posed_positions[1], {0, 11, 0}, 1e-5f);
    // Vertex 2 (0,1,0): half each of (0, 11, 0) and (-1, 10, 0).
    require_vec3(m.posed_positions[2], {-0.5f, 10.5f, 0.0f}, 1e-5f);
    require_vec3(m.posed_normals[0], {0, 0, 1});
    REQUIRE(unit_normals(m.posed_normals));
    require_vec3(m.positions[1], {1, 0, 0});  // bind pose kept as the noise domain
    const wc::Bounds b = s.world_bounds();
    REQUIRE(b.max.y == Approx(11.0f));
    REQUIRE(b.max.x < 1.0f);  // the mesh node's translation by 100 is ignored
}

TEST_CASE("synthetic: cameras and lights come from the scene's nodes", "[scene][synthetic]") {
    const fs::path dir = temp("camlight");
    Synth synth;
    synth.doc["cameras"] = {
        {{"type", "orthographic"}, {"orthographic", {{"xmag", 1}, {"ymag", 1}, {"znear", 0.1}, {"zfar", 10}}}},
        {{"type", "perspective"}, {"perspective", {{"yfov", 0.6}, {"znear", 0.1}}}}};
    synth.doc["extensionsUsed"] = {"KHR_lights_punctual"};
    synth.doc["extensions"] = {{"KHR_lights_punctual",
                                {{"lights",
                                  {{{"type", "point"}, {"intensity", 5}},
                                   {{"type", "directional"}, {"intensity", 2}, {"color", {1, 0.5, 0.25}}}}}}}};
    const glm::quat down = glm::angleAxis(glm::radians(-90.0f), glm::vec3(1, 0, 0));  // -Z turned to -Y
    synth.doc["nodes"] = {
        {{"mesh", 0}, {"children", {1, 2, 3, 4}}},
        {{"camera", 0}},
        {{"camera", 1}, {"translation", {0, 0, 5}}},
        {{"extensions", {{"KHR_lights_punctual", {{"light", 0}}}}}},
        {{"extensions", {{"KHR_lights_punctual", {{"light", 1}}}}}, {"rotation", {down.x, down.y, down.z, down.w}}}};
    synth.doc["extras"] = {{"ambient_radiance", {0.1, 0.2, 0.3}}, {"exposure", 2.5}};
    const wc::Scene s = wc::load_gltf(synth.write(dir));
    REQUIRE(s.camera.present);  // the perspective one, after the orthographic one
    REQUIRE(s.camera.yfov == Approx(0.6f));
    REQUIRE(s.camera.zfar == 0.0f);    // absent: infinite
    REQUIRE(s.camera.aspect == 0.0f);  // absent: image aspect
    require_vec3(glm::vec3(s.camera.world[3]), {0, 0, 5});
    REQUIRE(s.lights.size() == 1);  // the point light is skipped
    require_vec3(s.lights[0].to_light, {0, 1, 0}, 1e-5f);
    require_vec3(s.lights[0].irradiance, {2, 1, 0.5f});
    require_vec3(s.ambient_radiance, {0.1f, 0.2f, 0.3f}, 1e-7f);
    REQUIRE(s.exposure == 2.5f);

    synth.doc["nodes"][0]["children"] = {1};  // only the orthographic camera
    REQUIRE(!wc::load_gltf(synth.write(dir, "ortho")).camera.present);
}

TEST_CASE("synthetic: wet_cloth extras and the scene time", "[scene][synthetic]") {
    const fs::path dir = temp("wet");
    Synth synth;
    synth.doc["materials"].push_back({{"name", "second"}, {"extras", {{"wet_cloth", {{"time", 0.9}}}}}});
    synth.doc["materials"][0]["extras"] = {
        {"wet_cloth", {{"beta", 0.25}, {"drift", {1, 2, 3}}, {"mask_octaves", 3}, {"time", 0.7}}}};
    const wc::Scene s = wc::load_gltf(synth.write(dir));
    REQUIRE(s.materials[0].wet);
    REQUIRE(s.materials[0].wet_params.beta == 0.25f);
    REQUIRE(s.materials[0].wet_params.drift == glm::vec3(1, 2, 3));
    REQUIRE(s.materials[0].wet_params.mask_octaves == 3);
    REQUIRE(s.materials[0].wet_params.k_s == 1.0f);  // absent fields keep their defaults
    REQUIRE(s.materials[1].wet);
    REQUIRE(*s.time == Approx(0.7));  // from the first wet material
}

TEST_CASE("synthetic: base colour texture, sampler and KHR_texture_transform", "[scene][synthetic][texture]") {
    const fs::path dir = temp("tex");
    write_png(dir / "tex.png", 2, 2, {128, 0, 255, 255, 10, 10, 10, 128, 0, 0, 0, 255, 255, 255, 255, 255});
    Synth synth;
    synth.add_texture("tex.png", {{"magFilter", 9728}, {"minFilter", 9984}, {"wrapS", 33071}, {"wrapT", 33648}});
    synth.doc["materials"][0]["pbrMetallicRoughness"]["baseColorTexture"]["extensions"] = {
        {"KHR_texture_transform", {{"offset", {0, 1}}, {"rotation", 1.57079632679}, {"scale", {0.5, 0.5}}}}};
    synth.doc["images"].push_back({{"uri", "never_written.png"}});  // not sampled: never opened
    const wc::Scene s = wc::load_gltf(synth.write(dir));
    REQUIRE(s.textures.size() == 1);
    const wc::Texture& t = s.textures[0];
    REQUIRE(t.levels.size() == 2);
    REQUIRE(t.levels[0].texels[0].r == Approx(0.2158605f).epsilon(1e-5));
    REQUIRE(t.levels[0].texels[0].b == 1.0f);
    REQUIRE(t.levels[0].texels[1].a == Approx(128 / 255.0f));
    const wc::TextureRef& ref = s.materials[0].base_color;
    REQUIRE(ref.texture == 0);
    REQUIRE(ref.nearest);
    REQUIRE(ref.wrap_s == wc::WrapMode::ClampToEdge);
    REQUIRE(ref.wrap_t == wc::WrapMode::MirroredRepeat);
    // The extension's own example: offset [0, 1], rotation pi/2, scale 0.5 maps the unit square
    // onto the lower left quadrant of the image.
    const auto map = [&](float u, float v) { return glm::vec2(ref.transform * glm::vec3(u, v, 1)); };
    const auto near = [](glm::vec2 a, glm::vec2 b) { return glm::length(a - b) < 1e-6f; };
    REQUIRE(near(map(0, 0), {0, 1}));
    REQUIRE(near(map(1, 0), {0, 0.5f}));
    REQUIRE(near(map(0, 1), {0.5f, 1}));
    REQUIRE(near(map(1, 1), {0.5f, 0.5f}));

    // Linear filters, default wrap.
    synth.add_texture("tex.png", {{"magFilter", 9729}});
    const wc::Scene l = wc::load_gltf(synth.write(dir, "linear"));
    REQUIRE(!l.materials[0].base_color.nearest);
    REQUIRE(l.materials[0].base_color.wrap_s == wc::WrapMode::Repeat);
    REQUIRE(l.materials[0].base_color.transform == glm::mat3(1.0f));
}

// ---- synthetic files: refusals -----------------------------------------------------------------

TEST_CASE("hostile: missing file", "[scene][hostile]") {
    const fs::path dir = temp("missing");
    require_error((dir / "absent.gltf").string(), {"no such file"});
    require_error((dir / "absent.glb").string(), {"no such file"});
    require_error(dir.string() + "/", {"directory"});
}

TEST_CASE("hostile: truncated .bin", "[scene][hostile]") {
    const fs::path dir = temp("truncated");
    Synth synth;
    const std::string path = synth.write(dir);
    fs::resize_file(dir / "scene.bin", synth.bin.size() / 2);
    require_error(path, {"scene.bin"});
}

TEST_CASE("hostile: accessor or bufferView past the end", "[scene][hostile]") {
    const fs::path dir = temp("pastend");
    Synth a;
    a.doc["accessors"][0]["count"] = 1000;
    a.doc["accessors"][1]["count"] = 1000;
    a.doc["accessors"][2]["count"] = 1000;
    require_error(a.write(dir, "count"), {"reads past the end"});
    Synth b;
    b.doc["accessors"][0]["byteOffset"] = 4;
    require_error(b.write(dir, "offset"), {"accessor 0", "reads past the end"});
    Synth c;
    c.doc["bufferViews"][0]["byteLength"] = 100000;
    require_error(c.write(dir, "view"), {"bufferView 0", "outside buffer 0"});
    Synth d;
    d.doc["accessors"][0]["count"] = 1 << 28;  // refused before anything that size exists
    require_error(d.write(dir, "huge"), {"over the limit"});
    Synth e;
    e.doc["accessors"][0]["componentType"] = kU16;
    require_error(e.write(dir, "ctype"), {"component type", "POSITION"});
    Synth f;
    f.doc["accessors"][0]["type"] = "VEC2";
    require_error(f.write(dir, "type"), {"VEC2", "expected VEC3"});
    Synth g;
    g.doc["accessors"][1]["count"] = 2;
    require_error(g.write(dir, "mismatch"), {"NORMAL has 2 elements"});
}

TEST_CASE("hostile: index past the vertex count", "[scene][hostile]") {
    const fs::path dir = temp("index");
    Synth synth;
    synth.primitive()["indices"] = synth.add<uint16_t>({0, 1, 3}, kU16, "SCALAR");
    require_error(synth.write(dir), {"index 3", "vertex count 3"});
    Synth odd;
    odd.primitive()["indices"] = odd.add<uint16_t>({0, 1}, kU16, "SCALAR");
    require_error(odd.write(dir, "odd"), {"not a multiple of 3"});
}

TEST_CASE("hostile: URIs outside the scene folder or with other schemes", "[scene][hostile]") {
    const fs::path dir = temp("uri");
    fs::create_directories(dir / "sub");
    Synth synth;
    write_bytes(dir / "outside.bin", synth.bin.data(), synth.bin.size());  // exists, but must not be read
    write_png(dir / "outside.png", 1, 1, {1, 2, 3, 4});
    const auto with_buffer_uri = [&](const std::string& uri, const std::string& name) {
        Synth s;
        s.doc["buffers"] = {{{"uri", uri}, {"byteLength", s.bin.size()}}};
        return s.write(dir / "sub", name);
    };
    require_error(with_buffer_uri("../outside.bin", "dotdot"),
                  {"buffer 0 uri '../outside.bin' is outside the scene folder"});
    require_error(with_buffer_uri("a/../../outside.bin", "nested"), {"is outside the scene folder"});
    require_error(with_buffer_uri("%2e%2e/outside.bin", "percent"), {"is outside the scene folder"});
    require_error(with_buffer_uri((dir / "outside.bin").string(), "absolute"), {"is outside the scene folder"});
    require_error(with_buffer_uri("http://example.com/scene.bin", "http"), {"'http:' scheme"});
    require_error(with_buffer_uri("file:///etc/passwd", "file"), {"'file:' scheme"});

    Synth image;
    image.add_texture("/etc/passwd");
    require_error(image.write(dir / "sub", "image_abs"), {"image 0 uri '/etc/passwd' is outside the scene folder"});
    image.add_texture("../outside.png");
    require_error(image.write(dir / "sub", "image_up"), {"image 0 uri '../outside.png' is outside the scene folder"});
    // Even an image no material samples may not point outside.
    Synth unused;
    unused.doc["images"] = {{{"uri", "../../../../../../etc/passwd"}}};
    require_error(unused.write(dir / "sub", "image_unused"), {"is outside the scene folder"});

    // A symbolic link inside the folder that leads outside it.
    fs::create_symlink(dir / "outside.bin", dir / "sub" / "link.bin");
    require_error(with_buffer_uri("link.bin", "symlink"), {"is outside the scene folder"});
}

TEST_CASE("hostile: node graphs with cycles, two parents or too much depth", "[scene][hostile]") {
    const fs::path dir = temp("nodes");
    Synth cycle;
    cycle.doc["nodes"] = {{{"mesh", 0}, {"children", {1}}}, {{"children", {0}}}};
    require_error(cycle.write(dir, "cycle"), {"cycle"});
    Synth self;
    self.doc["nodes"] = {{{"mesh", 0}, {"children", {0}}}};
    require_error(self.write(dir, "self"), {"cycle"});
    Synth detached;  // a cycle nobody references still makes the file invalid
    detached.doc["nodes"] = {{{"mesh", 0}}, {{"children", {2}}}, {{"children", {3}}}, {{"children", {1}}}};
    require_error(detached.write(dir, "detached"), {"cycle"});
    Synth two;
    two.doc["nodes"] = {{{"children", {2}}}, {{"children", {2}}}, {{"mesh", 0}}};
    two.doc["scenes"] = {{{"nodes", {0, 1}}}};
    require_error(two.write(dir, "two"), {"two parents"});
    Synth deep;
    json nodes = json::array();
    for (int i = 0; i < 300; ++i) nodes.push_back(i + 1 < 300 ? json{{"children", {i + 1}}} : json{{"mesh", 0}});
    deep.doc["nodes"] = nodes;
    require_error(deep.write(dir, "deep"), {"deeper than 256"});
    Synth missing;
    missing.doc["nodes"][0]["children"] = {7};
    require_error(missing.write(dir, "child"), {"child 7"});
    Synth wrap;  // truncated to int by tinygltf this would be node 0's valid mesh 0
    wrap.doc["nodes"][0]["mesh"] = 4294967296;
    require_error(wrap.write(dir, "wrap"), {"out of range"});
    Synth bad_scene;
    bad_scene.doc["scene"] = 4;
    require_error(bad_scene.write(dir, "scene"), {"scene 4"});
}

TEST_CASE("hostile: bad wet_cloth values and unknown fields", "[scene][hostile]") {
    const fs::path dir = temp("wetbad");
    const auto with_wet = [&](json wet, const std::string& name) {
        Synth s;
        s.doc["materials"][0]["extras"] = {{"wet_cloth", wet}};
        return s.write(dir, name);
    };
    require_error(with_wet({{"beta", 5}}, "range"), {"material 0 'cotton'", "beta"});
    require_error(with_wet({{"mask_octaves", 100}}, "octaves"), {"'cotton'", "mask_octaves"});
    require_error(with_wet({{"sparkle", 1}}, "unknown"), {"'cotton'", "sparkle"});
    require_error(with_wet({{"beta", "high"}}, "string"), {"'cotton'", "beta"});
    require_error(with_wet({{"drift", {1, 2}}}, "short"), {"'cotton'", "drift"});
    require_error(with_wet({{"time", -1}}, "time"), {"'cotton'", "time"});
    require_error(with_wet(json::array({1}), "array"), {"'cotton'", "wet_cloth"});
    require_error(with_wet({{"beta", nullptr}}, "null"), {"'cotton'", "beta"});
    require_error(with_wet({{"drift", json::array()}}, "empty"), {"'cotton'", "drift"});
    // tinygltf would truncate this to 2.
    require_error(with_wet({{"mask_octaves", 4294967298}}, "wrap"), {"4294967298", "out of range"});
    Synth exposure;
    exposure.doc["extras"] = {{"exposure", 0}};
    require_error(exposure.write(dir, "exposure"), {"exposure"});
    Synth colour;
    colour.doc["materials"][0]["pbrMetallicRoughness"]["baseColorFactor"] = {2, 0, 0, 1};
    require_error(colour.write(dir, "colour"), {"'cotton'", "baseColorFactor"});
}

TEST_CASE("synthetic: extras.rain loads every key, and defaults the rest", "[scene][synthetic][rain]") {
    const fs::path dir = temp("rain");
    Synth none;
    REQUIRE(!wc::load_gltf(none.write(dir, "none")).rain.enabled);
    Synth s;
    s.doc["extras"] = {{"rain",
                        {{"density", 120},
                         {"speed", 6.5},
                         {"wind", {1.0, 0.0, -0.5}},
                         {"width", 0.003},
                         {"brightness", 1.5},
                         {"seed", 2147483647},
                         {"exposure", 0.02},
                         {"extent", 12}}}};
    const wc::RainParams r = wc::load_gltf(s.write(dir, "all")).rain;
    REQUIRE(r.enabled);
    REQUIRE(r.density == 120.0);
    REQUIRE(r.speed == 6.5);
    REQUIRE(r.wind == glm::dvec3(1.0, 0.0, -0.5));
    REQUIRE(r.width == 0.003);
    REQUIRE(r.brightness == 1.5);
    REQUIRE(r.seed == 2147483647ull);
    REQUIRE(r.exposure == 0.02);
    REQUIRE(r.extent == 12.0);
    Synth few;
    few.doc["extras"] = {{"rain", {{"density", 3}}}};
    const wc::RainParams d = wc::load_gltf(few.write(dir, "few")).rain;
    const wc::RainParams defaults;
    REQUIRE(d.enabled);
    REQUIRE(d.density == 3.0);
    REQUIRE(d.speed == defaults.speed);
    REQUIRE(d.width == defaults.width);
    REQUIRE(d.seed == 0);
}

TEST_CASE("hostile: bad extras.rain values", "[scene][hostile][rain]") {
    const fs::path dir = temp("rainbad");
    const auto with_rain = [&](json rain, const std::string& name) {
        Synth s;
        s.doc["extras"] = {{"rain", rain}};
        return s.write(dir, name);
    };
    require_error(with_rain({{"density", -1}}, "negative"), {"extras.rain.density", "-1"});
    require_error(with_rain({{"density", 1e9}}, "absurd"), {"extras.rain.density", "2000"});
    require_error(with_rain({{"density", nullptr}}, "null"), {"extras.rain.density", "number"});
    require_error(with_rain({{"density", "heavy"}}, "string"), {"extras.rain.density", "number"});
    require_error(with_rain({{"width", 0}}, "width0"), {"extras.rain.width"});
    require_error(with_rain({{"width", -0.001}}, "widthneg"), {"extras.rain.width"});
    require_error(with_rain({{"seed", 1.5}}, "seedfrac"), {"extras.rain.seed", "integer"});
    require_error(with_rain({{"seed", -3}}, "seedneg"), {"extras.rain.seed", "integer"});
    require_error(with_rain({{"seed", "7"}}, "seedstr"), {"extras.rain.seed", "integer"});
    require_error(with_rain({{"seed", 1e300}}, "seedhuge"), {"extras.rain.seed", "integer"});
    require_error(with_rain({{"seed", 2147483648.0}}, "seedbig"), {"extras.rain.seed", "integer"});
    require_error(with_rain({{"seed", 4294967301}}, "seedint"), {"'rain'/'seed'", "out of range"});
    require_error(with_rain({{"wind", {1, 2}}}, "wind2"), {"extras.rain.wind", "3 numbers"});
    require_error(with_rain({{"wind", {1, 2, 1e6}}}, "windbig"), {"extras.rain.wind"});
    require_error(with_rain({{"speed", -2}}, "speed"), {"extras.rain.speed"});
    require_error(with_rain({{"exposure", 0}}, "exposure"), {"extras.rain.exposure"});
    require_error(with_rain({{"extent", 1e4}}, "extent"), {"extras.rain.extent"});
    require_error(with_rain({{"brightness", -1}}, "bright"), {"extras.rain.brightness"});
    require_error(with_rain({{"densty", 5}}, "typo"), {"extras.rain.densty", "unknown key"});
    require_error(with_rain(json::array({1}), "array"), {"extras.rain", "object"});
}

TEST_CASE("hostile: GLB containers with bad lengths", "[scene][hostile]") {
    const fs::path dir = temp("glb");
    const Synth synth;
    const std::vector<unsigned char> good = synth.glb();
    const auto patched = [&](size_t offset, uint32_t value, const std::string& name) {
        std::vector<unsigned char> b = good;
        for (int k = 0; k < 4; ++k) b[offset + size_t(k)] = uint8_t(value >> (8 * k));
        write_bytes(dir / name, b.data(), b.size());
        return (dir / name).string();
    };
    const uint32_t json_length = uint32_t(good[12]) | uint32_t(good[13]) << 8 | uint32_t(good[14]) << 16 |
                                 uint32_t(good[15]) << 24;
    require_error(patched(12, 0x7ffffff0u, "json_chunk.glb"), {"chunk 0 length"});
    require_error(patched(20 + json_length, 0x7ffffff0u, "bin_chunk.glb"), {"chunk 1 length"});
    require_error(patched(20 + json_length, 4 + 8 * 1000, "bin_chunk2.glb"), {"chunk 1 length"});
    require_error(patched(8, uint32_t(good.size() + 100), "total.glb"), {"GLB header"});
    require_error(patched(4, 1, "version.glb"), {"version 1"});
    write_bytes(dir / "short.glb", good.data(), 10);
    require_error((dir / "short.glb").string(), {"truncated"});
    write_text(dir / "text.glb", "{}");
    require_error((dir / "text.glb").string(), {"not a binary glTF"});
    std::vector<unsigned char> cut(good.begin(), good.end() - 8);
    write_bytes(dir / "cut.glb", cut.data(), cut.size());
    require_error((dir / "cut.glb").string(), {"GLB header"});
}

TEST_CASE("hostile: version, extensions, JSON", "[scene][hostile]") {
    const fs::path dir = temp("version");
    Synth old;
    old.doc["asset"]["version"] = "1.0";
    require_error(old.write(dir, "old"), {"asset.version '1.0'"});
    Synth min;
    min.doc["asset"]["minVersion"] = "2.1";
    require_error(min.write(dir, "min"), {"minVersion '2.1'"});
    Synth none;
    none.doc.erase("asset");
    require_error(none.write(dir, "none"), {"asset.version"});
    Synth draco;
    draco.doc["extensionsRequired"] = {"KHR_draco_mesh_compression"};
    require_error(draco.write(dir, "draco"), {"KHR_draco_mesh_compression"});
    write_text(dir / "broken.gltf", "{\"asset\": {\"version\": \"2.0\"}, ");
    require_error((dir / "broken.gltf").string(), {"invalid JSON"});
    Synth deep;
    json nested = 1;
    for (int i = 0; i < 100; ++i) nested = json::array({nested});
    deep.doc["extras"] = {{"deep", nested}};
    require_error(deep.write(dir, "nested"), {"nests deeper than 64"});
    // Far deeper than any stack allows recursion for, written as text.
    write_text(dir / "abyss.gltf", "{\"asset\": {\"version\": \"2.0\"}, \"extras\": " + std::string(200000, '[') +
                                       std::string(200000, ']') + "}");
    require_error((dir / "abyss.gltf").string(), {"nests deeper"});
    write_text(dir / "array.gltf", "[1, 2]");
    require_error((dir / "array.gltf").string(), {"not an object"});
}

TEST_CASE("hostile: nothing drawable", "[scene][hostile]") {
    const fs::path dir = temp("empty");
    Synth points;
    points.primitive()["mode"] = 0;
    require_error(points.write(dir, "points"), {"nothing to draw", "1 point/line"});
    Synth no_mesh;
    no_mesh.doc["nodes"] = {{{"name", "empty"}}};
    require_error(no_mesh.write(dir, "nomesh"), {"nothing to draw"});
    Synth no_position;
    no_position.primitive()["attributes"].erase("POSITION");
    require_error(no_position.write(dir, "noposition"), {"POSITION"});
    Synth bad_mode;
    bad_mode.primitive()["mode"] = 9;
    require_error(bad_mode.write(dir, "mode"), {"mode 9"});
    Synth bad_material;
    bad_material.primitive()["material"] = 3;
    require_error(bad_material.write(dir, "material"), {"material 3"});
}

TEST_CASE("hostile: missing or corrupt texture images", "[scene][hostile]") {
    const fs::path dir = temp("badtex");
    Synth missing;
    missing.add_texture("nothere.png");
    require_error(missing.write(dir, "missing"), {"image 0 'nothere.png'", "no such file"});

    const unsigned char junk[] = {0x89, 'P', 'N', 'G', 0x0D, 0x0A, 0x1A, 0x0A, 0, 0, 0, 13, 'I', 'H', 'D', 'R', 0, 0,
                                  0,    4,   0,   0,   0,    4,    8,    6,    0, 0, 0, 1,  2,   3,   4,   5,   6, 7};
    write_bytes(dir / "corrupt.png", junk, sizeof junk);
    Synth corrupt;
    corrupt.add_texture("corrupt.png");
    require_error(corrupt.write(dir, "corrupt"), {"image 0 'corrupt.png'", "cannot be decoded"});

    unsigned char huge[sizeof junk];
    std::memcpy(huge, junk, sizeof junk);
    huge[16] = 0x00, huge[17] = 0x01, huge[18] = 0x86, huge[19] = 0xA0;  // 100000 wide
    write_bytes(dir / "huge.png", huge, sizeof huge);
    Synth big;
    big.add_texture("huge.png");
    require_error(big.write(dir, "huge"), {"'huge.png'", "100000x4"});

    write_text(dir / "text.png", "not an image at all");
    Synth text;
    text.add_texture("text.png");
    require_error(text.write(dir, "text"), {"'text.png'", "neither a PNG nor a JPEG"});

    Synth bad_sampler;
    write_png(dir / "ok.png", 1, 1, {1, 2, 3, 4});
    bad_sampler.add_texture("ok.png", {{"wrapS", 1234}});
    require_error(bad_sampler.write(dir, "sampler"), {"wrapS 1234"});
}

// ---- built-in scene and framing ----------------------------------------------------------------

TEST_CASE("the built-in scene: cloth on a form on a ground, lit and framed", "[scene][default]") {
    const wc::Scene s = wc::make_default_scene();
    REQUIRE(s.source == "<built-in>");
    REQUIRE(all_indices_valid(s));
    REQUIRE(s.meshes.size() == 3);
    REQUIRE(s.instances.size() == 3);
    REQUIRE(s.meshes[0].indices.size() / 3 == 160 * 160 * 2);
    const wc::Material& cloth = s.materials[size_t(s.meshes[0].material)];
    REQUIRE(cloth.name == "wet_cotton");
    REQUIRE(cloth.wet);
    REQUIRE(cloth.wet_params.mask_frequency == wc::WetParams{}.mask_frequency);
    REQUIRE(cloth.wet_params.roughness_wet == wc::WetParams{}.roughness_wet);
    REQUIRE(!s.materials[size_t(s.meshes[1].material)].wet);
    REQUIRE(!s.materials[size_t(s.meshes[2].material)].wet);
    REQUIRE(s.materials[size_t(s.meshes[2].material)].roughness == 1.0f);
    REQUIRE(s.camera.present);
    require_vec3(glm::vec3(s.camera.world[3]), {0, 1.55f, 2.3f});
    require_vec3(-glm::vec3(s.camera.world[2]), {0, -0.5f, -0.8660254f}, 1e-5f);
    REQUIRE(s.camera.yfov == 0.75f);
    REQUIRE(s.lights.size() == 1);
    require_vec3(s.lights[0].to_light, glm::normalize(glm::vec3(0.3f, 0.8f, 0.5f)));
    require_vec3(s.ambient_radiance, {0.18f, 0.2f, 0.24f});
    REQUIRE(s.exposure == 1.0f);
    REQUIRE(*s.time == Approx(0.3));

    for (const wc::Mesh& m : s.meshes) {
        INFO(m.name);
        REQUIRE(unit_normals(m.normals));
        for (const glm::vec2& uv : m.uvs) REQUIRE((uv.x >= 0 && uv.x <= 1 && uv.y >= 0 && uv.y <= 1));
        // Counter-clockwise front faces: each face agrees with its vertex normals.
        size_t disagree = 0;
        for (size_t t = 0; t < m.indices.size(); t += 3) {
            const glm::vec3 a = m.positions[m.indices[t]], b = m.positions[m.indices[t + 1]],
                            c = m.positions[m.indices[t + 2]];
            const glm::vec3 n = m.normals[m.indices[t]] + m.normals[m.indices[t + 1]] + m.normals[m.indices[t + 2]];
            if (glm::dot(glm::cross(b - a, c - a), n) <= 0.0f) ++disagree;
        }
        REQUIRE(disagree == 0);
    }
    // The cloth never enters the form nor the ground, reaches the ground, and drapes over the form.
    const wc::Mesh& c = s.meshes[0];
    const wc::Mesh& form = s.meshes[1];
    glm::vec3 centre(0.0f);
    for (const glm::vec3& p : form.positions) centre += p;
    centre /= float(form.positions.size());
    const float radius = glm::length(form.positions[0] - centre);
    float top = 0, low = 1;
    for (const glm::vec3& p : c.positions) {
        REQUIRE(glm::length(p - centre) >= radius);
        REQUIRE(p.y > 0.0f);
        top = std::max(top, p.y);
        low = std::min(low, p.y);
    }
    REQUIRE(top > centre.y + radius);
    REQUIRE(low < 0.01f);
    const wc::Bounds b = s.world_bounds();
    REQUIRE(b.min.x == -10.0f);
    REQUIRE(b.max.z == 10.0f);
}

TEST_CASE("frame_scene_bounds fits the bounding box in view", "[scene][frame]") {
    Synth synth;
    const fs::path dir = temp("frame");
    synth.doc["nodes"][0]["translation"] = {3, -2, 7};
    synth.doc["nodes"][0]["scale"] = {4, 4, 4};
    const wc::Scene small = wc::load_gltf(synth.write(dir));
    const wc::Scene cloth = wc::load_gltf(wc::test::shared_path("assets/SheenCloth/SheenCloth.gltf"));
    for (const wc::Scene* s : {&small, &cloth}) {
        for (float aspect : {16.0f / 9.0f, 1.0f, 0.5f}) {
            const wc::Camera cam = wc::frame_scene_bounds(*s, aspect);
            REQUIRE(cam.present);
            REQUIRE(cam.znear > 0.0f);
            REQUIRE(cam.zfar > cam.znear);
            const wc::Bounds b = s->world_bounds();
            const glm::vec3 centre = 0.5f * (b.min + b.max);
            const glm::mat4 view = glm::inverse(cam.world);
            // The camera looks at the centre from above and in front.
            const glm::vec3 eye(cam.world[3]);
            require_vec3(-glm::vec3(cam.world[2]), glm::normalize(centre - eye), 1e-4f);
            REQUIRE(eye.y > centre.y);
            REQUIRE(eye.z > centre.z);
            const float tan_y = std::tan(0.5f * cam.yfov), tan_x = tan_y * aspect;
            for (int k = 0; k < 8; ++k) {
                const glm::vec3 corner(k & 1 ? b.max.x : b.min.x, k & 2 ? b.max.y : b.min.y, k & 4 ? b.max.z : b.min.z);
                const glm::vec3 p(view * glm::vec4(corner, 1.0f));
                const float depth = -p.z;
                REQUIRE(depth > cam.znear);
                REQUIRE(depth < cam.zfar);
                REQUIRE(std::fabs(p.x) <= tan_x * depth);
                REQUIRE(std::fabs(p.y) <= tan_y * depth);
            }
        }
    }
    // An empty scene still gives a usable camera.
    const wc::Camera empty = wc::frame_scene_bounds(wc::Scene{}, 0.0f);
    REQUIRE(empty.present);
    REQUIRE(std::isfinite(empty.world[3][0]));
}
