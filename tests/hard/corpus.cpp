#include "tests/hard/corpus.h"

#include <nlohmann/json.hpp>

#include <sys/stat.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <functional>
#include <stdexcept>

namespace wc::hard {

namespace {

using json = nlohmann::json;
namespace fs = std::filesystem;

constexpr int kByte = 5120, kU8 = 5121, kU16 = 5123, kU32 = 5125, kFloat = 5126;

std::vector<unsigned char> bytes_of(const std::string& text) { return {text.begin(), text.end()}; }

// ---- PNG --------------------------------------------------------------------------------------

uint32_t crc32(const unsigned char* p, size_t n, uint32_t crc = 0) {
    static const std::array<uint32_t, 256> table = [] {
        std::array<uint32_t, 256> t{};
        for (uint32_t i = 0; i < 256; ++i) {
            uint32_t c = i;
            for (int k = 0; k < 8; ++k) c = c & 1 ? 0xEDB88320u ^ (c >> 1) : c >> 1;
            t[i] = c;
        }
        return t;
    }();
    crc = ~crc;
    for (size_t i = 0; i < n; ++i) crc = table[(crc ^ p[i]) & 255] ^ (crc >> 8);
    return ~crc;
}

void put_be32(std::vector<unsigned char>& out, uint32_t v) {
    for (int k = 3; k >= 0; --k) out.push_back(uint8_t(v >> (8 * k)));
}
void put_le32(std::vector<unsigned char>& out, uint32_t v) {
    for (int k = 0; k < 4; ++k) out.push_back(uint8_t(v >> (8 * k)));
}

void png_chunk(std::vector<unsigned char>& out, const char* type, const std::vector<unsigned char>& data) {
    put_be32(out, uint32_t(data.size()));
    std::vector<unsigned char> body(type, type + 4);
    body.insert(body.end(), data.begin(), data.end());
    out.insert(out.end(), body.begin(), body.end());
    put_be32(out, crc32(body.data(), body.size()));
}

// ---- a glTF document with one binary buffer -------------------------------------------------

// The base scene: one triangle in the XY plane facing +Z, with normals, uvs, 16-bit indices,
// material 0 'cotton' and node 0, as in tests/engine/test_scene.cpp.
struct Doc {
    json doc;
    std::vector<unsigned char> bin;

    Doc() {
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
        const size_t view = add_view(values.data(), values.size() * sizeof(T));
        json a = {{"bufferView", view},
                  {"componentType", component},
                  {"count", values.size() / size_t(components(type))},
                  {"type", type}};
        if (normalized) a["normalized"] = true;
        doc["accessors"].push_back(a);
        return int(doc["accessors"].size()) - 1;
    }

    size_t add_view(const void* data, size_t size) {
        while (bin.size() % 4) bin.push_back(0);
        const size_t offset = bin.size();
        bin.resize(offset + size);
        if (size) std::memcpy(bin.data() + offset, data, size);
        doc["bufferViews"].push_back({{"buffer", 0}, {"byteOffset", offset}, {"byteLength", size}});
        return doc["bufferViews"].size() - 1;
    }

    json& primitive() { return doc["meshes"][0]["primitives"][0]; }
    json& accessor(int i) { return doc["accessors"][size_t(i)]; }

    // A base colour texture on material 0 from image `uri`.
    void texture(const std::string& uri, json sampler = json::object()) {
        doc["images"] = {{{"uri", uri}}};
        doc["samplers"] = {sampler};
        doc["textures"] = {{{"source", 0}, {"sampler", 0}}};
        doc["materials"][0]["pbrMetallicRoughness"]["baseColorTexture"] = {{"index", 0}};
    }

    // .gltf + .bin side by side, in `folder` (relative to the case folder).
    std::vector<File> files(const std::string& stem, const std::string& folder = "") const {
        json d = doc;
        if (!d.contains("buffers")) d["buffers"] = {{{"uri", stem + ".bin"}, {"byteLength", bin.size()}}};
        const std::string prefix = folder.empty() ? "" : folder + "/";
        return {{prefix + stem + ".gltf", bytes_of(d.dump(1))}, {prefix + stem + ".bin", bin}};
    }

    // One self-contained .gltf, the buffer in a data: URI.
    std::string inline_text() const {
        json d = doc;
        if (!d.contains("buffers"))
            d["buffers"] = {
                {{"uri", "data:application/octet-stream;base64," + base64(bin)}, {"byteLength", bin.size()}}};
        return d.dump();
    }

    // A .glb: header, JSON chunk, BIN chunk (each padded to 4 bytes).
    std::vector<unsigned char> glb() const {
        json d = doc;
        if (!d.contains("buffers")) d["buffers"] = {{{"byteLength", bin.size()}}};
        return glb_of(d.dump(), bin);
    }

    static std::vector<unsigned char> glb_of(std::string text, std::vector<unsigned char> body, bool with_bin = true) {
        while (text.size() % 4) text += ' ';
        while (body.size() % 4) body.push_back(0);
        std::vector<unsigned char> out;
        put_le32(out, 0x46546C67);
        put_le32(out, 2);
        put_le32(out, uint32_t(12 + 8 + text.size() + (with_bin ? 8 + body.size() : 0)));
        put_le32(out, uint32_t(text.size()));
        put_le32(out, 0x4E4F534A);
        out.insert(out.end(), text.begin(), text.end());
        if (with_bin) {
            put_le32(out, uint32_t(body.size()));
            put_le32(out, 0x004E4942);
            out.insert(out.end(), body.begin(), body.end());
        }
        return out;
    }
};

void patch_le32(std::vector<unsigned char>& b, size_t offset, uint32_t v) {
    for (int k = 0; k < 4; ++k) b[offset + size_t(k)] = uint8_t(v >> (8 * k));
}
uint32_t read_le32(const std::vector<unsigned char>& b, size_t offset) {
    return uint32_t(b[offset]) | uint32_t(b[offset + 1]) << 8 | uint32_t(b[offset + 2]) << 16 |
           uint32_t(b[offset + 3]) << 24;
}

std::vector<unsigned char> small_png() {
    return png_rgba(2, 2, {200, 10, 10, 255, 10, 200, 10, 255, 10, 10, 200, 255, 250, 250, 250, 128});
}

// ---- skins and animations ----------------------------------------------------------------------

// The base triangle skinned to node 1 (one joint, every vertex fully weighted).
void make_skinned(Doc& d) {
    d.primitive()["attributes"]["JOINTS_0"] = d.add<uint8_t>({0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0}, kU8, "VEC4");
    d.primitive()["attributes"]["WEIGHTS_0"] = d.add<float>({1, 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0}, kFloat, "VEC4");
    d.doc["skins"] = {{{"joints", {1}}}};
    d.doc["nodes"] = {{{"mesh", 0}, {"skin", 0}}, {{"name", "joint"}}};
    d.doc["scenes"] = {{{"nodes", {0, 1}}}};
}

// Animation 0 of one channel on node 1 (`path`), its sampler from `times` and `values`.
void add_animation(Doc& d, const std::string& path, const std::vector<float>& times, const std::vector<float>& values,
                   const std::string& interpolation = "LINEAR") {
    const int in = d.add<float>(times, kFloat, "SCALAR");
    const int out = d.add<float>(values, kFloat, path == "rotation" ? "VEC4" : "VEC3");
    d.doc["animations"] = {{{"channels", {{{"sampler", 0}, {"target", {{"node", 1}, {"path", path}}}}}},
                            {"samplers", {{{"input", in}, {"output", out}, {"interpolation", interpolation}}}}}};
}

// ---- the table --------------------------------------------------------------------------------

struct Table {
    std::vector<Case> cases;

    // A case from a modified base document written as scene.gltf + scene.bin.
    void doc(const std::string& name, const std::string& what, const std::function<void(Doc&)>& edit,
             std::vector<std::string> fragments, std::vector<File> extra = {}) {
        Doc d;
        edit(d);
        Case c{name, what, "scene.gltf", d.files("scene"), std::move(fragments)};
        for (File& f : extra) c.files.push_back(std::move(f));
        cases.push_back(std::move(c));
    }
    // A case from raw files.
    void raw(const std::string& name, const std::string& what, const std::string& scene, std::vector<File> files,
             std::vector<std::string> fragments) {
        cases.push_back(Case{name, what, scene, std::move(files), std::move(fragments)});
    }
    // A case whose scene is `text` as one .gltf file.
    void text(const std::string& name, const std::string& what, const std::string& text,
              std::vector<std::string> fragments) {
        raw(name, what, "scene.gltf", {{"scene.gltf", bytes_of(text)}}, std::move(fragments));
    }
    // A case from a modified base document written as one .glb.
    void glb(const std::string& name, const std::string& what,
             const std::function<void(std::vector<unsigned char>&)>& edit, std::vector<std::string> fragments) {
        std::vector<unsigned char> b = Doc().glb();
        edit(b);
        raw(name, what, "scene.glb", {{"scene.glb", b}}, std::move(fragments));
    }
    // A buffer URI case: the base document with buffer 0's uri replaced.
    void buffer_uri(const std::string& name, const std::string& uri, std::vector<std::string> fragments,
                    std::vector<File> extra = {}) {
        doc(
            name, "buffer uri '" + uri + "'",
            [&](Doc& d) {
                d.doc["buffers"] = {{{"uri", uri}, {"byteLength", d.bin.size()}}};
            },
            std::move(fragments), std::move(extra));
    }
    // An image URI case: material 0 samples image 0 at `uri`.
    void image_uri(const std::string& name, const std::string& uri, std::vector<std::string> fragments,
                   std::vector<File> extra = {}) {
        doc(
            name, "image uri '" + uri + "'", [&](Doc& d) { d.texture(uri); }, std::move(fragments), std::move(extra));
    }
    // A wet_cloth value case.
    void wet(const std::string& name, const json& wet_cloth, std::vector<std::string> fragments) {
        doc(
            name, "extras.wet_cloth " + wet_cloth.dump(),
            [&](Doc& d) {
                d.doc["materials"][0]["extras"] = {{"wet_cloth", wet_cloth}};
            },
            std::move(fragments));
    }
};

}  // namespace

std::vector<unsigned char> png_rgba(int width, int height, const std::vector<unsigned char>& rgba) {
    // Each row: filter byte 0 (none), then the row's RGBA. Sized once and copied into (not
    // push_back + insert, which GCC 12 misreads as an overflow: -Wstringop-overflow).
    const size_t row_bytes = size_t(width) * 4;
    std::vector<unsigned char> raw(size_t(height) * (row_bytes + 1), 0);
    for (size_t y = 0; y < size_t(height); ++y)
        std::copy_n(rgba.begin() + std::ptrdiff_t(y * row_bytes), row_bytes,
                    raw.begin() + std::ptrdiff_t(y * (row_bytes + 1) + 1));
    // zlib stream of stored deflate blocks.
    std::vector<unsigned char> z = {0x78, 0x01};
    for (size_t at = 0; at < raw.size() || at == 0;) {
        const size_t n = std::min<size_t>(65535, raw.size() - at);
        const bool last = at + n >= raw.size();
        z.push_back(last ? 1 : 0);
        z.push_back(uint8_t(n)), z.push_back(uint8_t(n >> 8));
        z.push_back(uint8_t(~n)), z.push_back(uint8_t(~n >> 8));
        z.insert(z.end(), raw.begin() + std::ptrdiff_t(at), raw.begin() + std::ptrdiff_t(at + n));
        at += n;
        if (last) break;
    }
    uint32_t a = 1, b = 0;
    for (unsigned char c : raw) a = (a + c) % 65521, b = (b + a) % 65521;
    put_be32(z, b << 16 | a);
    std::vector<unsigned char> out = {0x89, 'P', 'N', 'G', 0x0D, 0x0A, 0x1A, 0x0A};
    std::vector<unsigned char> ihdr;
    put_be32(ihdr, uint32_t(width));
    put_be32(ihdr, uint32_t(height));
    ihdr.insert(ihdr.end(), {8, 6, 0, 0, 0});  // 8-bit RGBA, deflate, no filter variants, no interlace
    png_chunk(out, "IHDR", ihdr);
    png_chunk(out, "IDAT", z);
    png_chunk(out, "IEND", {});
    return out;
}

std::string base64(const std::vector<unsigned char>& bytes) {
    static const char* alphabet = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    std::string text;
    for (size_t i = 0; i < bytes.size(); i += 3) {
        const uint32_t v = uint32_t(bytes[i]) << 16 | (i + 1 < bytes.size() ? uint32_t(bytes[i + 1]) << 8 : 0) |
                           (i + 2 < bytes.size() ? bytes[i + 2] : 0);
        text += alphabet[(v >> 18) & 63];
        text += alphabet[(v >> 12) & 63];
        text += i + 1 < bytes.size() ? alphabet[(v >> 6) & 63] : '=';
        text += i + 2 < bytes.size() ? alphabet[v & 63] : '=';
    }
    return text;
}

std::vector<Case> hostile_cases() {
    Table t;
    const Doc base;
    const size_t bin_size = base.bin.size();

    // ---- buffers and .bin files ------------------------------------------------------------
    for (size_t keep : {size_t(0), size_t(1), bin_size - 1}) {
        Doc d;
        std::vector<File> files = d.files("scene");
        files[1].bytes.resize(keep);
        t.raw("bin_truncated_to_" + std::to_string(keep), "scene.bin cut to " + std::to_string(keep) + " bytes",
              "scene.gltf", files, {"scene.bin"});
    }
    {
        Doc d;
        std::vector<File> files = d.files("scene");
        files.pop_back();
        t.raw("bin_missing", "scene.bin does not exist", "scene.gltf", files, {"scene.bin"});
    }
    t.doc("buffer_byte_length_huge", "buffer byteLength 2^31 - 1 with a 84-byte file",
          [](Doc& d) {
              d.doc["buffers"] = {{{"uri", "scene.bin"}, {"byteLength", 2147483647}}};
          },
          {"buffer"});
    t.doc("buffer_byte_length_negative", "buffer byteLength -1",
          [](Doc& d) {
              d.doc["buffers"] = {{{"uri", "scene.bin"}, {"byteLength", -1}}};
          },
          {"byteLength"});
    t.doc("buffer_without_uri", "a .gltf buffer without uri (only a GLB may have one)",
          [](Doc& d) {
              d.doc["buffers"] = {{{"byteLength", d.bin.size()}}};
          },
          {"buffer"});
    t.buffer_uri("data_uri_bad_base64", "data:application/octet-stream;base64,@@@@!!!!", {"decode"});
    t.buffer_uri("data_uri_short", "data:application/octet-stream;base64," + base64(std::vector<unsigned char>(12, 0)),
                 {"decode"});
    t.buffer_uri("data_uri_not_base64", "data:,hello", {"buffer 0", "base64"});
    t.buffer_uri("data_uri_unknown_type", "data:model/x;base64,AAAA", {"buffer 0", "base64"});
    t.image_uri("image_data_uri_not_base64", "data:image/png,abc", {"image 0", "base64"});
    t.doc("buffer_view_offset_huge", "bufferView byteOffset 2^31 - 1",
          [](Doc& d) { d.doc["bufferViews"][0]["byteOffset"] = 2147483647; }, {"bufferView 0", "outside buffer 0"});
    t.doc("buffer_view_buffer_missing", "bufferView refers to buffer 3",
          [](Doc& d) { d.doc["bufferViews"][0]["buffer"] = 3; }, {"bufferView 0", "buffer 3"});
    t.doc("buffer_view_length_string", "bufferView byteLength \"36\"",
          [](Doc& d) { d.doc["bufferViews"][0]["byteLength"] = "36"; }, {"bufferView 0", "byteLength"});
    for (int stride : {5, 13, 256}) {
        t.doc("buffer_view_stride_" + std::to_string(stride),
              "POSITION bufferView byteStride " + std::to_string(stride),
              [stride](Doc& d) { d.doc["bufferViews"][0]["byteStride"] = stride; }, {"byteStride"});
    }

    // ---- accessors -----------------------------------------------------------------------
    t.doc("accessor_count_int_max", "POSITION count 2^31 - 1", [](Doc& d) { d.accessor(0)["count"] = 2147483647; },
          {"accessor 0", "limit"});
    t.doc("accessor_count_negative", "POSITION count -1", [](Doc& d) { d.accessor(0)["count"] = -1; }, {"count"});
    t.doc("accessor_count_fraction", "POSITION count 2.5", [](Doc& d) { d.accessor(0)["count"] = 2.5; }, {"count"});
    t.doc("accessor_count_zero", "POSITION count 0", [](Doc& d) { d.accessor(0)["count"] = 0; },
          {"accessor 0", "count 0"});
    t.doc("accessor_offset_past_view", "POSITION byteOffset 1000", [](Doc& d) { d.accessor(0)["byteOffset"] = 1000; },
          {"accessor 0", "past the end"});
    t.doc("accessor_view_missing", "POSITION bufferView 9", [](Doc& d) { d.accessor(0)["bufferView"] = 9; },
          {"bufferView 9"});
    t.doc("accessor_component_unknown", "POSITION componentType 9999",
          [](Doc& d) { d.accessor(0)["componentType"] = 9999; }, {"componentType", "9999"});
    t.doc("accessor_type_unknown", "POSITION type VEC7", [](Doc& d) { d.accessor(0)["type"] = "VEC7"; },
          {"type", "VEC7"});
    t.doc("accessor_sparse", "sparse POSITION",
          [](Doc& d) {
              d.accessor(0)["sparse"] = {{"count", 1},
                                         {"indices", {{"bufferView", 3}, {"componentType", kU16}}},
                                         {"values", {{"bufferView", 0}}}};
          },
          {"sparse"});
    t.doc("attribute_missing_accessor", "NORMAL refers to accessor 42",
          [](Doc& d) { d.primitive()["attributes"]["NORMAL"] = 42; }, {"accessor 42"});
    t.doc("normal_unsigned_byte", "NORMAL as normalized UNSIGNED_BYTE",
          [](Doc& d) {
              d.primitive()["attributes"]["NORMAL"] =
                  d.add<uint8_t>({0, 0, 255, 0, 0, 255, 0, 0, 255}, kU8, "VEC3", true);
          },
          {"NORMAL", "component type"});
    t.doc("texcoord_not_normalized", "TEXCOORD_0 as UNSIGNED_BYTE without normalized",
          [](Doc& d) {
              d.primitive()["attributes"]["TEXCOORD_0"] = d.add<uint8_t>({0, 0, 1, 0, 0, 1}, kU8, "VEC2");
          },
          {"TEXCOORD_0", "not normalized"});
    t.doc("indices_float", "indices of component type FLOAT",
          [](Doc& d) {
              d.primitive()["indices"] = d.add<float>({0, 1, 2}, kFloat, "SCALAR");
          },
          {"indices", "FLOAT"});
    t.doc("indices_signed_byte", "indices of component type BYTE",
          [](Doc& d) {
              d.primitive()["indices"] = d.add<int8_t>({0, 1, 2}, kByte, "SCALAR");
          },
          {"indices", "BYTE"});
    t.doc("indices_vec3", "indices of type VEC3",
          [](Doc& d) {
              d.primitive()["indices"] = d.add<uint16_t>({0, 1, 2}, kU16, "VEC3");
          },
          {"indices", "VEC3"});
    t.doc("indices_without_view", "indices accessor without bufferView",
          [](Doc& d) { d.accessor(3).erase("bufferView"); }, {"indices", "bufferView"});

    // ---- index values --------------------------------------------------------------------
    t.doc("index_u16_max", "index 65535 with 3 vertices",
          [](Doc& d) {
              d.primitive()["indices"] = d.add<uint16_t>({0, 1, 65535}, kU16, "SCALAR");
          },
          {"index 65535", "vertex count 3"});
    t.doc("index_u32_max", "index 2^32 - 1 (a restart value) with 3 vertices",
          [](Doc& d) {
              d.primitive()["indices"] = d.add<uint32_t>({4294967295u, 1, 2}, kU32, "SCALAR");
          },
          {"index 4294967295", "vertex count 3"});
    t.doc("index_u8_past", "u8 index 3 with 3 vertices",
          [](Doc& d) {
              d.primitive()["indices"] = d.add<uint8_t>({0, 3, 2}, kU8, "SCALAR");
          },
          {"index 3"});
    t.doc("strip_index_past", "triangle strip with index 9",
          [](Doc& d) {
              d.primitive()["mode"] = 5;
              d.primitive()["indices"] = d.add<uint16_t>({0, 1, 2, 9}, kU16, "SCALAR");
          },
          {"index 9"});

    // ---- primitive modes -----------------------------------------------------------------
    for (int mode : {1, 2, 3}) {
        t.doc("mode_" + std::to_string(mode) + "_only",
              "the only primitive has mode " + std::to_string(mode) + " (lines)",
              [mode](Doc& d) { d.primitive()["mode"] = mode; }, {"nothing to draw"});
    }
    t.doc("mode_negative", "primitive mode -5", [](Doc& d) { d.primitive()["mode"] = -5; }, {"mode -5"});
    t.doc("mode_string", "primitive mode \"TRIANGLES\"", [](Doc& d) { d.primitive()["mode"] = "TRIANGLES"; },
          {"mode \"TRIANGLES\""});
    t.doc("indices_string", "primitive indices \"3\"", [](Doc& d) { d.primitive()["indices"] = "3"; },
          {"indices \"3\""});
    t.doc("attribute_negative", "POSITION accessor -1", [](Doc& d) { d.primitive()["attributes"]["POSITION"] = -1; },
          {"POSITION -1"});
    t.doc("strip_too_short", "a triangle strip of 2 indices, nothing else",
          [](Doc& d) {
              d.primitive()["mode"] = 5;
              d.primitive()["indices"] = d.add<uint16_t>({0, 1}, kU16, "SCALAR");
          },
          {"nothing to draw"});
    t.doc("mesh_no_primitives", "mesh 0 has no primitives",
          [](Doc& d) { d.doc["meshes"][0]["primitives"] = json::array(); }, {"mesh"});

    // ---- textures ------------------------------------------------------------------------
    {
        std::vector<unsigned char> png = small_png();
        std::vector<unsigned char> cut(png.begin(), png.begin() + 40);
        t.image_uri("png_truncated", "cut.png", {"image 0", "cut.png"}, {{"cut.png", cut}});
        std::vector<unsigned char> bad_crc = png;
        bad_crc[40] ^= 0xFF;
        t.image_uri("png_corrupt_data", "bad.png", {"image 0", "bad.png"}, {{"bad.png", bad_crc}});
        std::vector<unsigned char> zero = png;
        std::fill(zero.begin() + 16, zero.begin() + 20, 0);  // IHDR width 0
        t.image_uri("png_zero_width", "zero.png", {"image 0", "zero.png", "0x2"}, {{"zero.png", zero}});
        std::vector<unsigned char> tall = png_rgba(1, 1, {1, 2, 3, 4});
        tall[20] = 0x7F;  // IHDR height 0x7F000001
        t.image_uri("png_huge_height", "tall.png", {"image 0", "tall.png", "outside the limits"}, {{"tall.png", tall}});
        t.image_uri("jpeg_header_only", "head.jpg", {"image 0", "head.jpg"},
                    {{"head.jpg", {0xFF, 0xD8, 0xFF, 0xE0, 0, 16, 'J', 'F', 'I', 'F', 0}}});
        t.image_uri("gif_image", "anim.gif", {"image 0", "neither a PNG nor a JPEG"},
                    {{"anim.gif", bytes_of("GIF89a\x01\x00\x01\x00\x00\x00\x00;")}});
        t.image_uri("image_empty_file", "empty.png", {"image 0", "empty.png"}, {{"empty.png", {}}});
        t.image_uri("image_is_directory", "folder", {"image 0", "is a directory"}, {{"folder/x", {1}}});
        t.image_uri("image_fifo", "pipe.png", {"image 0", "pipe.png", "not a regular file"},
                    {{"pipe.png", {}, File::Kind::Fifo}});
        t.image_uri("image_dev_zero_link", "zero.png", {"image 0", "outside the scene folder"},
                    {{"zero.png", {}, File::Kind::Symlink, "/dev/zero"}});
        t.image_uri("image_link_loop", "a.png", {"image 0"},
                    {{"a.png", {}, File::Kind::Symlink, "b.png"}, {"b.png", {}, File::Kind::Symlink, "a.png"}});
        t.doc("image_view_past_buffer", "image 0 from a bufferView past the buffer's end",
              [](Doc& d) {
                  d.doc["bufferViews"].push_back({{"buffer", 0}, {"byteOffset", 80}, {"byteLength", 5000}});
                  d.doc["images"] = {{{"bufferView", d.doc["bufferViews"].size() - 1}, {"mimeType", "image/png"}}};
                  d.doc["textures"] = {{{"source", 0}}};
                  d.doc["materials"][0]["pbrMetallicRoughness"]["baseColorTexture"] = {{"index", 0}};
              },
              {"bufferView"});
        t.doc("image_view_missing", "image 0 from bufferView 99",
              [](Doc& d) {
                  d.doc["images"] = {{{"bufferView", 99}, {"mimeType", "image/png"}}};
                  d.doc["textures"] = {{{"source", 0}}};
                  d.doc["materials"][0]["pbrMetallicRoughness"]["baseColorTexture"] = {{"index", 0}};
              },
              {"image 0", "bufferView"});
        t.doc("image_view_not_an_image", "image 0 from a bufferView holding vertex data",
              [](Doc& d) {
                  d.doc["images"] = {{{"bufferView", 0}, {"mimeType", "image/png"}}};
                  d.doc["textures"] = {{{"source", 0}}};
                  d.doc["materials"][0]["pbrMetallicRoughness"]["baseColorTexture"] = {{"index", 0}};
              },
              {"image 0"});
        t.doc("texture_source_missing", "texture 0 refers to image 5",
              [](Doc& d) {
                  d.texture("ok.png");
                  d.doc["textures"][0]["source"] = 5;
              },
              {"image 5"}, {{"ok.png", small_png()}});
        t.doc("texture_index_missing", "baseColorTexture index 7",
              [](Doc& d) {
                  d.doc["materials"][0]["pbrMetallicRoughness"]["baseColorTexture"] = {{"index", 7}};
              },
              {"texture 7"});
        t.doc("texture_sampler_missing", "texture 0 refers to sampler 4",
              [](Doc& d) {
                  d.texture("ok.png");
                  d.doc["textures"][0]["sampler"] = 4;
              },
              {"sampler 4"}, {{"ok.png", small_png()}});
        t.doc("texture_transform_bad", "KHR_texture_transform scale of one number",
              [](Doc& d) {
                  d.texture("ok.png");
                  d.doc["materials"][0]["pbrMetallicRoughness"]["baseColorTexture"]["extensions"] = {
                      {"KHR_texture_transform", {{"scale", {2}}}}};
              },
              {"KHR_texture_transform"}, {{"ok.png", small_png()}});
    }

    // ---- node graphs ---------------------------------------------------------------------
    {
        // 100000 nodes in one chain: refused by depth without recursing.
        Doc d;
        json nodes = json::array();
        for (int i = 0; i < 100000; ++i)
            nodes.push_back(i + 1 < 100000 ? json{{"children", {i + 1}}} : json{{"mesh", 0}});
        d.doc["nodes"] = nodes;
        t.raw("node_chain_100000", "a chain of 100000 nodes", "scene.gltf", d.files("scene"), {"deeper than 256"});
    }
    {
        // A ring of 50000 nodes that nothing references.
        Doc d;
        json nodes = json::array();
        nodes.push_back({{"mesh", 0}});
        for (int i = 1; i <= 50000; ++i) nodes.push_back({{"children", {i == 50000 ? 1 : i + 1}}});
        d.doc["nodes"] = nodes;
        t.raw("node_ring_50000", "a detached cycle of 50000 nodes", "scene.gltf", d.files("scene"), {"cycle"});
    }
    {
        // One node listing another 200000 times.
        Doc d;
        d.doc["nodes"] = {{{"children", json(std::vector<int>(200000, 1))}}, {{"mesh", 0}}};
        t.raw("node_children_repeated", "node 0 lists node 1 200000 times", "scene.gltf", d.files("scene"),
              {"two parents"});
    }
    t.doc("node_mesh_negative", "node 0 mesh -2", [](Doc& d) { d.doc["nodes"][0]["mesh"] = -2; }, {"mesh -2"});
    t.doc("node_mesh_missing", "node 0 mesh 3", [](Doc& d) { d.doc["nodes"][0]["mesh"] = 3; }, {"mesh 3"});
    t.doc("node_child_negative", "node 0 child -1", [](Doc& d) { d.doc["nodes"][0]["children"] = {-1}; }, {"child -1"});
    t.doc("scene_lists_node_twice", "scene 0 lists node 0 twice",
          [](Doc& d) {
              d.doc["scenes"][0]["nodes"] = {0, 0};
          },
          {"twice"});
    t.doc("scene_lists_child", "scene 0 lists a node that has a parent",
          [](Doc& d) {
              d.doc["nodes"] = {{{"children", {1}}}, {{"mesh", 0}}};
              d.doc["scenes"][0]["nodes"] = {0, 1};
          },
          {"not a root"});
    t.doc("scene_node_missing", "scene 0 lists node 12", [](Doc& d) { d.doc["scenes"][0]["nodes"] = {12}; },
          {"node 12"});
    t.doc("node_matrix_short", "node 0 matrix of 15 numbers",
          [](Doc& d) { d.doc["nodes"][0]["matrix"] = json(std::vector<double>(15, 1.0)); }, {"node 0"});
    t.doc("node_rotation_zero", "node 0 rotation (0, 0, 0, 0)",
          [](Doc& d) {
              d.doc["nodes"][0]["rotation"] = {0, 0, 0, 0};
          },
          {"node 0", "rotation"});
    t.text("number_out_of_range", "translation 1e400 (beyond double)",
           R"({"asset":{"version":"2.0"},"nodes":[{"translation":[1e400,0,0]}]})", {"invalid JSON"});
    t.doc(
        "skin_joint_missing", "skin 0 joint 7",
        [](Doc& d) {
            d.primitive()["attributes"]["JOINTS_0"] = d.add<uint8_t>({0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0}, kU8, "VEC4");
            d.primitive()["attributes"]["WEIGHTS_0"] =
                d.add<float>({1, 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0}, kFloat, "VEC4");
            d.doc["skins"] = {{{"joints", {7}}}};
            d.doc["nodes"][0]["skin"] = 0;
        },
        {"skin 0", "joint"});
    t.doc(
        "skin_joint_value_past", "JOINTS_0 value 9 with one joint",
        [](Doc& d) {
            d.primitive()["attributes"]["JOINTS_0"] = d.add<uint8_t>({9, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0}, kU8, "VEC4");
            d.primitive()["attributes"]["WEIGHTS_0"] =
                d.add<float>({1, 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0}, kFloat, "VEC4");
            d.doc["skins"] = {{{"joints", {0}}}};
            d.doc["nodes"][0]["skin"] = 0;
        },
        {"JOINTS_0 value 9"});
    t.doc("skin_without_weights", "skinned mesh without WEIGHTS_0",
          [](Doc& d) {
              d.doc["skins"] = {{{"joints", {0}}}};
              d.doc["nodes"][0]["skin"] = 0;
          },
          {"JOINTS_0"});
    t.doc("camera_yfov_zero", "perspective camera yfov 0",
          [](Doc& d) {
              d.doc["cameras"] = {{{"type", "perspective"}, {"perspective", {{"yfov", 0}, {"znear", 0.1}}}}};
              d.doc["nodes"][0]["camera"] = 0;
          },
          {"camera 0", "yfov"});
    t.doc("camera_zfar_below_znear", "perspective camera zfar 0.01 < znear 0.1",
          [](Doc& d) {
              d.doc["cameras"] = {
                  {{"type", "perspective"}, {"perspective", {{"yfov", 0.7}, {"znear", 0.1}, {"zfar", 0.01}}}}};
              d.doc["nodes"][0]["camera"] = 0;
          },
          {"camera 0", "zfar"});
    t.doc("camera_missing", "node 0 camera 2", [](Doc& d) { d.doc["nodes"][0]["camera"] = 2; }, {"camera 2"});
    t.doc("light_missing", "node 0 light 3",
          [](Doc& d) {
              d.doc["extensions"] = {{"KHR_lights_punctual", {{"lights", {{{"type", "directional"}}}}}}};
              d.doc["nodes"][0]["extensions"] = {{"KHR_lights_punctual", {{"light", 3}}}};
          },
          {"light 3"});
    t.doc("light_intensity_negative", "directional light intensity -1",
          [](Doc& d) {
              d.doc["extensions"] = {
                  {"KHR_lights_punctual", {{"lights", {{{"type", "directional"}, {"intensity", -1}}}}}}};
              d.doc["nodes"][0]["extensions"] = {{"KHR_lights_punctual", {{"light", 0}}}};
          },
          {"light 0", "intensity"});
    t.doc("material_roughness_range", "roughnessFactor 2",
          [](Doc& d) { d.doc["materials"][0]["pbrMetallicRoughness"]["roughnessFactor"] = 2; }, {"roughnessFactor"});
    t.doc("primitive_material_negative", "primitive material -3", [](Doc& d) { d.primitive()["material"] = -3; },
          {"material -3"});

    // ---- huge declared counts ------------------------------------------------------------
    t.doc("accessor_count_2_31", "POSITION count 2147483648 (past int)",
          [](Doc& d) { d.accessor(0)["count"] = 2147483648u; }, {"out of range"});
    t.doc("accessor_count_2_64", "POSITION count 2^64 - 1",
          [](Doc& d) { d.accessor(0)["count"] = 18446744073709551615ull; }, {"out of range"});
    t.doc("accessor_count_float_huge", "POSITION count 1e300", [](Doc& d) { d.accessor(0)["count"] = 1e300; },
          {"count"});
    t.doc("buffer_view_length_2_40", "bufferView byteLength 2^40",
          [](Doc& d) { d.doc["bufferViews"][0]["byteLength"] = 1099511627776ull; }, {"out of range"});
    t.doc("strip_over_index_limit", "a triangle strip whose list would pass 2^27 indices",
          [](Doc& d) {
              // 2^26 + 3 u8 indices of 0..2, unrolled to 3 (2^26 + 1) > 2^27 list indices.
              std::vector<uint8_t> strip(size_t(1 << 26) + 3);
              for (size_t i = 0; i < strip.size(); ++i) strip[i] = uint8_t(i % 3);
              d.primitive()["mode"] = 5;
              d.primitive()["indices"] = d.add<uint8_t>(strip, kU8, "SCALAR");
          },
          {"indices in total"});

    // ---- glTF versions -------------------------------------------------------------------
    for (const char* v : {"3.0", "2", "2.0.1", "", "two", "1.0"}) {
        std::string name = std::string("version_") + v;
        for (char& c : name)
            if (c == '.') c = '_';
        t.doc(name, std::string("asset.version '") + v + "'", [v](Doc& d) { d.doc["asset"]["version"] = v; },
              {"asset.version"});
    }
    t.doc("version_number", "asset.version 2.0 as a number", [](Doc& d) { d.doc["asset"]["version"] = 2.0; },
          {"asset.version"});
    t.doc("min_version_3", "asset.minVersion 3.0", [](Doc& d) { d.doc["asset"]["minVersion"] = "3.0"; },
          {"minVersion"});

    // ---- .glb containers -----------------------------------------------------------------
    const std::vector<unsigned char> good_glb = base.glb();
    const uint32_t json_length = read_le32(good_glb, 12);
    t.glb("glb_json_length_unpadded", "JSON chunk length not a multiple of 4",
          [&](std::vector<unsigned char>& b) {
              // Move one byte of padding from the JSON chunk into a fake third chunk's place.
              patch_le32(b, 12, json_length - 1);
          },
          {"chunk"});
    t.glb("glb_json_length_zero", "JSON chunk length 0", [](std::vector<unsigned char>& b) { patch_le32(b, 12, 0); },
          {"chunk"});
    t.glb("glb_first_chunk_bin", "the first chunk is typed BIN",
          [](std::vector<unsigned char>& b) { patch_le32(b, 16, 0x004E4942); }, {"JSON"});
    t.glb("glb_second_chunk_json", "the second chunk is typed JSON",
          [&](std::vector<unsigned char>& b) { patch_le32(b, 20 + json_length + 4, 0x4E4F534A); }, {"BIN"});
    t.glb("glb_length_zero", "GLB header length 0", [](std::vector<unsigned char>& b) { patch_le32(b, 8, 0); },
          {"GLB header"});
    t.glb("glb_bin_length_max", "BIN chunk length 2^32 - 4",
          [&](std::vector<unsigned char>& b) { patch_le32(b, 20 + json_length, 0xFFFFFFFCu); }, {"chunk 1 length"});
    t.glb("glb_json_garbage", "JSON chunk full of binary bytes",
          [&](std::vector<unsigned char>& b) {
              for (size_t i = 20; i < 20 + json_length; ++i) b[i] = uint8_t(i * 37);
          },
          {"JSON"});
    {
        Doc d;
        json doc = d.doc;
        doc["buffers"] = {{{"byteLength", d.bin.size() + 400}}};
        t.raw("glb_bin_shorter_than_buffer", "buffer 0 declares 400 bytes more than the BIN chunk has", "scene.glb",
              {{"scene.glb", Doc::glb_of(doc.dump(), d.bin)}}, {"buffer"});
        doc["buffers"] = {{{"byteLength", d.bin.size()}}};
        t.raw("glb_without_bin_chunk", "buffer 0 has no uri and the GLB has no BIN chunk", "scene.glb",
              {{"scene.glb", Doc::glb_of(doc.dump(), {}, false)}}, {"BIN chunk"});
    }
    {
        std::vector<unsigned char> header = {'g', 'l', 'T', 'F', 2, 0, 0, 0, 12, 0, 0, 0};
        t.raw("glb_header_only", "a 12-byte GLB header and nothing else", "scene.glb", {{"scene.glb", header}},
              {"truncated"});
        t.raw("glb_empty", "an empty .glb", "scene.glb", {{"scene.glb", {}}}, {"not a binary glTF"});
    }

    // ---- the scene file itself ------------------------------------------------------------
    t.raw("gltf_empty", "an empty .gltf", "scene.gltf", {{"scene.gltf", {}}}, {"invalid JSON"});
    t.text("gltf_trailing_garbage", "valid JSON followed by garbage", Doc().inline_text() + " }}}{{{",
           {"invalid JSON"});
    t.text("gltf_bad_utf8", "a name with invalid UTF-8",
           R"({"asset":{"version":"2.0"},"nodes":[{"name":")" + std::string("\xC3\x28") + "\"}]}", {"invalid JSON"});
    t.raw("scene_is_fifo", "the scene file is a FIFO", "scene.gltf", {{"scene.gltf", {}, File::Kind::Fifo}},
          {"not a regular file"});
    t.raw("scene_is_directory", "the scene path is a folder", "scene.gltf", {{"scene.gltf/x", {1}}}, {"directory"});

    // ---- wet parameters ------------------------------------------------------------------
    t.wet("wet_frequency_string", {{"mask_frequency", "24"}}, {"'cotton'", "mask_frequency"});
    t.wet("wet_frequency_bool", {{"mask_frequency", true}}, {"'cotton'", "mask_frequency"});
    t.wet("wet_frequency_object", {{"mask_frequency", json::object()}}, {"'cotton'", "mask_frequency"});
    t.wet("wet_frequency_zero", {{"mask_frequency", 0}}, {"'cotton'", "mask_frequency"});
    t.wet("wet_frequency_above", {{"mask_frequency", 10000.5}}, {"'cotton'", "mask_frequency"});
    t.wet("wet_anim_frequency_negative", {{"anim_frequency", -3}}, {"'cotton'", "anim_frequency"});
    t.wet("wet_octaves_fraction", {{"mask_octaves", 2.5}}, {"'cotton'", "mask_octaves"});
    t.wet("wet_octaves_zero", {{"mask_octaves", 0}}, {"'cotton'", "mask_octaves"});
    t.wet("wet_gain_negative", {{"mask_gain", -0.1}}, {"'cotton'", "mask_gain"});
    t.wet("wet_f_above", {{"f", 64.5}}, {"'cotton'", "f"});
    t.wet("wet_f_huge", {{"f", 1e300}}, {"'cotton'", "f"});
    t.wet("wet_drift_two", {{"drift", {0.1, 0.2}}}, {"'cotton'", "drift"});
    t.wet("wet_drift_nested", {{"drift", {{0.1}, 0.2, 0.3}}}, {"'cotton'", "drift"});
    t.wet("wet_drift_huge", {{"drift", {1e5, 0, 0}}}, {"'cotton'", "drift"});
    t.wet("wet_dark_color_negative", {{"dark_color", {0.1, -0.2, 0.1}}}, {"'cotton'", "dark_color"});
    t.wet("wet_beta_above", {{"beta", 1.5}}, {"'cotton'", "beta"});
    t.wet("wet_k_d_above", {{"k_d", 10.5}}, {"'cotton'", "k_d"});
    t.wet("wet_roughness_string", {{"roughness_wet", "smooth"}}, {"'cotton'", "roughness_wet"});
    t.wet("wet_time_string", {{"time", "0.3"}}, {"'cotton'", "time"});
    t.wet("wet_time_huge", {{"time", 1e39}}, {"'cotton'", "time"});
    t.wet("wet_not_object", "wet", {"'cotton'", "wet_cloth"});
    t.doc("ambient_negative", "extras.ambient_radiance with a negative entry",
          [](Doc& d) {
              d.doc["extras"] = {{"ambient_radiance", {0.1, -0.1, 0.1}}};
          },
          {"ambient_radiance"});
    t.doc("exposure_string", "extras.exposure \"1\"",
          [](Doc& d) {
              d.doc["extras"] = {{"exposure", "1"}};
          },
          {"exposure"});

    // ---- The root's extras.rain (README "Rain") --------------------------------------------
    const auto rain = [&t](const std::string& name, const json& value, const std::string& key) {
        t.doc(name, "extras.rain " + value.dump(),
              [&](Doc& d) {
                  d.doc["extras"] = {{"rain", value}};
              },
              {"extras.rain" + key});
    };
    rain("rain_not_object", "heavy", "");
    rain("rain_array", json::array({100, 8}), "");
    rain("rain_density_negative", {{"density", -1}}, ".density");
    rain("rain_density_null", {{"density", nullptr}}, ".density");
    rain("rain_density_huge", {{"density", 1e300}}, ".density");
    rain("rain_density_string", {{"density", "100"}}, ".density");
    rain("rain_speed_above", {{"speed", 100.5}}, ".speed");
    rain("rain_width_zero", {{"width", 0}}, ".width");
    rain("rain_width_above", {{"width", 0.5}}, ".width");
    rain("rain_brightness_huge", {{"brightness", 1e39}}, ".brightness");
    rain("rain_exposure_zero", {{"exposure", 0}}, ".exposure");
    rain("rain_extent_huge", {{"extent", 1e6}}, ".extent");
    rain("rain_wind_short", {{"wind", {1, 0}}}, ".wind");
    rain("rain_wind_nested", {{"wind", {{1}, 0, 0}}}, ".wind");
    rain("rain_wind_huge", {{"wind", {1e5, 0, 0}}}, ".wind");
    rain("rain_seed_fraction", {{"seed", 2.5}}, ".seed");
    rain("rain_seed_negative", {{"seed", -3}}, ".seed");
    rain("rain_seed_past_int", {{"seed", 4294967296.0}}, ".seed");
    rain("rain_unknown_key", {{"density", 10}, {"dencity", 10}}, ".dencity");

    // ---- URIs ----------------------------------------------------------------------------
    const std::vector<File> outside = {{"outside.bin", base.bin}};
    const auto files_in_sub = [&](const std::string& name, const std::string& uri, std::vector<std::string> fragments) {
        Doc d;
        d.doc["buffers"] = {{{"uri", uri}, {"byteLength", d.bin.size()}}};
        std::vector<File> files = d.files("scene", "sub");
        files.push_back({"outside.bin", d.bin});
        t.raw(name, "buffer uri '" + uri + "' from sub/", "sub/scene.gltf", files, std::move(fragments));
    };
    files_in_sub("uri_dotdot", "../outside.bin", {"outside the scene folder"});
    files_in_sub("uri_dot_dotdot", "./../outside.bin", {"outside the scene folder"});
    files_in_sub("uri_percent_slash", "%2e%2e%2foutside.bin", {"outside the scene folder"});
    files_in_sub("uri_backslash", "..\\outside.bin", {"scene"});
    t.buffer_uri("uri_absolute", "/etc/passwd", {"outside the scene folder"});
    t.buffer_uri("uri_percent_absolute", "%2Fetc%2Fpasswd", {"outside the scene folder"});
    t.buffer_uri("uri_network_path", "//example.com/scene.bin", {"outside the scene folder"});
    t.buffer_uri("uri_unc", "\\\\server\\share\\scene.bin", {"outside the scene folder"});
    t.buffer_uri("uri_windows_drive", "C:\\Windows\\win.ini", {"'C:' scheme"});
    t.buffer_uri("uri_file_upper", "FILE:///etc/passwd", {"'FILE:' scheme"});
    t.buffer_uri("uri_https", "https://example.com/x.bin", {"'https:' scheme"});
    t.buffer_uri("uri_javascript", "javascript:alert(1)", {"'javascript:' scheme"});
    t.buffer_uri("uri_nul", "scene.bin%00.png", {"NUL"});
    t.buffer_uri("uri_empty", "", {"empty"});
    t.buffer_uri("uri_tilde", "~/scene.bin", {"buffer 0", "'~/scene.bin'", "no such file"});
    t.buffer_uri("uri_very_long", std::string(5000, 'a') + ".bin", {"buffer 0"});
    t.buffer_uri("uri_dev_zero_link", "zero.bin", {"outside the scene folder"},
                 {{"zero.bin", {}, File::Kind::Symlink, "/dev/zero"}});
    t.buffer_uri("uri_fifo", "pipe.bin", {"buffer 0", "not a regular file"}, {{"pipe.bin", {}, File::Kind::Fifo}});
    t.buffer_uri("uri_directory", "sub", {"buffer 0", "is a directory"}, {{"sub/x", {1}}});
    t.image_uri("image_uri_dotdot_deep", "../../../../../../../../etc/passwd", {"outside the scene folder"});
    t.image_uri("image_uri_http", "http://example.com/t.png", {"'http:' scheme"});
    t.doc("anim_times_not_increasing", "sampler times 0, 1, 1",
          [](Doc& d) {
              make_skinned(d);
              add_animation(d, "translation", {0, 1, 1}, {0, 0, 0, 1, 0, 0, 2, 0, 0});
          },
          {"animation 0 sampler 0", "not strictly increasing"});
    t.doc("anim_output_count", "3 times, 2 translation keys",
          [](Doc& d) {
              make_skinned(d);
              add_animation(d, "translation", {0, 1, 2}, {0, 0, 0, 1, 0, 0});
          },
          {"animation 0 sampler 0", "output has 2 keys for 3 times"});
    t.doc("anim_cubic_output_count", "CUBICSPLINE with one key per time",
          [](Doc& d) {
              make_skinned(d);
              add_animation(d, "translation", {0, 1}, {0, 0, 0, 1, 0, 0}, "CUBICSPLINE");
          },
          {"CUBICSPLINE needs 3"});
    t.doc("anim_nan_key", "a NaN translation key",
          [](Doc& d) {
              make_skinned(d);
              add_animation(d, "translation", {0, 1}, {0, 0, 0, std::nanf(""), 0, 0});
          },
          {"output key 1", "not finite"});
    t.doc("anim_nan_time", "a NaN key time",
          [](Doc& d) {
              make_skinned(d);
              add_animation(d, "translation", {0, std::nanf("")}, {0, 0, 0, 1, 0, 0});
          },
          {"input time 1", "not finite"});
    t.doc("anim_zero_quaternion", "a rotation key (0, 0, 0, 0)",
          [](Doc& d) {
              make_skinned(d);
              add_animation(d, "rotation", {0, 1}, {0, 0, 0, 1, 0, 0, 0, 0});
          },
          {"rotation key 1", "not a unit quaternion"});
    t.doc("anim_long_quaternion", "a rotation key of length 2",
          [](Doc& d) {
              make_skinned(d);
              add_animation(d, "rotation", {0}, {0, 0, 0, 2});
          },
          {"rotation key 0", "length 2"});
    t.doc("anim_bad_path", "channel path 'colour'",
          [](Doc& d) {
              make_skinned(d);
              add_animation(d, "translation", {0}, {0, 0, 0});
              d.doc["animations"][0]["channels"][0]["target"]["path"] = "colour";
          },
          {"animation 0 channel 0", "'colour'"});
    t.doc("anim_node_missing", "channel targets node 9",
          [](Doc& d) {
              make_skinned(d);
              add_animation(d, "translation", {0}, {0, 0, 0});
              d.doc["animations"][0]["channels"][0]["target"]["node"] = 9;
          },
          {"animation 0 channel 0", "node 9"});
    t.doc("anim_sampler_missing", "channel uses sampler 4",
          [](Doc& d) {
              make_skinned(d);
              add_animation(d, "translation", {0}, {0, 0, 0});
              d.doc["animations"][0]["channels"][0]["sampler"] = 4;
          },
          {"animation 0 channel 0", "sampler 4"});
    t.doc("anim_matrix_node", "a channel on a node with a matrix",
          [](Doc& d) {
              make_skinned(d);
              d.doc["nodes"][1]["matrix"] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};
              add_animation(d, "translation", {0}, {0, 0, 0});
          },
          {"node 1", "matrix"});
    t.doc("anim_interpolation", "interpolation 'BEZIER'",
          [](Doc& d) {
              make_skinned(d);
              add_animation(d, "translation", {0}, {0, 0, 0}, "BEZIER");
          },
          {"'BEZIER'"});
    t.doc("skin_weights_zero", "a vertex whose four weights are 0",
          [](Doc& d) {
              make_skinned(d);
              d.primitive()["attributes"]["WEIGHTS_0"] =
                  d.add<float>({1, 0, 0, 0, 0, 0, 0, 0, 1, 0, 0, 0}, kFloat, "VEC4");
          },
          {"WEIGHTS_0 (accessor", "vertex 1", "all weights are zero"});
    t.doc("skin_weights_nan", "a NaN weight",
          [](Doc& d) {
              make_skinned(d);
              d.primitive()["attributes"]["WEIGHTS_0"] =
                  d.add<float>({1, 0, 0, 0, std::nanf(""), 0, 0, 0, 1, 0, 0, 0}, kFloat, "VEC4");
          },
          {"WEIGHTS_0 (accessor", "vertex 1"});
    t.doc("skin_weights_negative", "a weight of -1",
          [](Doc& d) {
              make_skinned(d);
              d.primitive()["attributes"]["WEIGHTS_0"] =
                  d.add<float>({1, 0, 0, 0, 2, -1, 0, 0, 1, 0, 0, 0}, kFloat, "VEC4");
          },
          {"WEIGHTS_0 (accessor", "vertex 1", ">= 0"});
    t.doc("skin_joints1_alone", "JOINTS_1 without WEIGHTS_1",
          [](Doc& d) {
              make_skinned(d);
              d.primitive()["attributes"]["JOINTS_1"] = d.primitive()["attributes"]["JOINTS_0"];
          },
          {"JOINTS_1 without WEIGHTS_1"});
    t.doc(
        "skin_joint_value_past_set1", "JOINTS_1 value 3 with one joint",
        [](Doc& d) {
            make_skinned(d);
            d.primitive()["attributes"]["JOINTS_1"] = d.add<uint8_t>({3, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0}, kU8, "VEC4");
            d.primitive()["attributes"]["WEIGHTS_1"] =
                d.add<float>({1, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0}, kFloat, "VEC4");
        },
        {"JOINTS_1 value 3"});
    t.doc("skin_joint_twice", "skin 0 lists node 1 twice",
          [](Doc& d) {
              make_skinned(d);
              d.doc["skins"][0]["joints"] = {1, 1};
          },
          {"skin 0", "node 1 twice"});
    t.doc("skin_joint_cycle", "joints 1 and 2 each other's child",
          [](Doc& d) {
              make_skinned(d);
              d.doc["skins"][0]["joints"] = {1, 2};
              d.doc["nodes"][1]["children"] = {2};
              d.doc["nodes"].push_back({{"children", {1}}});
              d.doc["scenes"][0]["nodes"] = {0};
          },
          {"cycle"});
    t.doc("skin_huge_joint_count", "skin of 70000 joints",
          [](Doc& d) {
              make_skinned(d);
              d.doc["skins"][0]["joints"] = json(std::vector<int>(70000, 1));
          },
          {"skin 0", "70000 joints", "limit"});
    t.doc("skin_ibm_nan", "a NaN inverse bind matrix",
          [](Doc& d) {
              make_skinned(d);
              std::vector<float> m = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};
              m[12] = std::nanf("");
              d.doc["skins"][0]["inverseBindMatrices"] = d.add<float>(m, kFloat, "MAT4");
          },
          {"skin 0 inverse bind matrix 0", "not finite"});
    return std::move(t.cases);
}

std::vector<Case> valid_cases(const std::string& shared_dir) {
    std::vector<Case> out;
    const auto add_text = [&](const std::string& name, const std::string& what, const std::string& text) {
        out.push_back(Case{name, what, "scene.gltf", {{"scene.gltf", bytes_of(text)}}, {}, true});
    };
    const auto add_glb = [&](const std::string& name, const std::string& what,
                             const std::vector<unsigned char>& bytes) {
        out.push_back(Case{name, what, "scene.glb", {{"scene.glb", bytes}}, {}, true});
    };
    {
        Doc d;
        add_text("seed_triangle", "the base triangle, buffer inline", d.inline_text());
        add_glb("seed_triangle_glb", "the base triangle as .glb", d.glb());
    }
    {
        Doc d;
        d.texture("data:image/png;base64," + base64(png_rgba(4, 4, std::vector<unsigned char>(64, 180))),
                  {{"magFilter", 9728}, {"wrapS", 33071}, {"wrapT", 33648}});
        d.doc["materials"][0]["pbrMetallicRoughness"]["baseColorTexture"]["extensions"] = {
            {"KHR_texture_transform", {{"offset", {0, 1}}, {"rotation", 1.5}, {"scale", {0.5, 2}}}}};
        d.doc["extensionsUsed"] = {"KHR_texture_transform"};
        add_text("seed_textured", "a PNG base colour texture with sampler and transform", d.inline_text());
    }
    {
        Doc d;
        d.primitive()["attributes"]["JOINTS_0"] = d.add<uint8_t>({0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0}, kU8, "VEC4");
        d.primitive()["attributes"]["WEIGHTS_0"] =
            d.add<float>({1, 0, 0, 0, 1, 0, 0, 0, 0.5f, 0.5f, 0, 0}, kFloat, "VEC4");
        const int ibm = d.add<float>(
            {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, -1, 1}, kFloat,
            "MAT4");
        d.doc["skins"] = {{{"joints", {1, 2}}, {"inverseBindMatrices", ibm}}};
        d.doc["nodes"] = {{{"mesh", 0}, {"skin", 0}},
                          {{"translation", {0, 1, 0}}, {"children", {2}}},
                          {{"translation", {0, 0, 1}}, {"rotation", {0, 0, 0.7071068, 0.7071068}}}};
        d.doc["scenes"] = {{{"nodes", {0, 1}}}};
        add_text("seed_skinned", "a skinned triangle with two joints", d.inline_text());
    }
    {
        Doc d;
        const int quad = d.add<float>({0, 0, 0, 1, 0, 0, 0, 1, 0, 1, 1, 0}, kFloat, "VEC3");
        d.doc["meshes"][0]["primitives"].push_back({{"attributes", {{"POSITION", quad}}}, {"mode", 5}});
        d.doc["meshes"][0]["primitives"].push_back(
            {{"attributes", {{"POSITION", quad}}}, {"mode", 6}, {"material", 1}});
        d.doc["meshes"][0]["primitives"].push_back({{"attributes", {{"POSITION", quad}}}, {"mode", 1}});
        d.doc["materials"].push_back(
            {{"name", "silk"}, {"doubleSided", true}, {"extras", {{"wet_cloth", {{"beta", 0.3}, {"time", 0.5}}}}}});
        d.doc["nodes"] = {{{"mesh", 0}, {"children", {1}}},
                          {{"mesh", 0}, {"matrix", {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 2, 0, 0, 1}}}};
        add_text("seed_modes", "strip, fan, lines, two materials, two nodes", d.inline_text());
    }
    {
        // Rain over the base triangle: the defaults at a moderate density, and every key at the
        // edge of its range over a short extent and exposure (1 s at 170 m/s would sweep 21011
        // cells: over the per-frame cap, refused at render).
        Doc d;
        d.doc["extras"] = {{"rain", {{"density", 50}, {"seed", 7}}}};
        add_text("seed_rain", "extras.rain at density 50", d.inline_text());
        Doc e;
        e.doc["extras"] = {{"rain",
                            {{"density", 2000},
                             {"speed", 100},
                             {"wind", {-100, 100, 100}},
                             {"width", 0.1},
                             {"brightness", 1000},
                             {"seed", 2147483647},
                             {"exposure", 0.01},
                             {"extent", 1.5}}}};
        add_text("seed_rain_extreme", "extras.rain at its ranges' edges, extent 1.5 m, exposure 0.01 s",
                 e.inline_text());
    }
    {
        // Two joints, eight influences (JOINTS_1/WEIGHTS_1 with normalized unsigned short
        // weights), a LINEAR rotation, a STEP translation, a CUBICSPLINE scale, a rigid node.
        Doc d;
        make_skinned(d);
        d.primitive()["attributes"]["WEIGHTS_0"] = d.add<float>({2, 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0}, kFloat, "VEC4");
        d.primitive()["attributes"]["JOINTS_1"] = d.add<uint16_t>({1, 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0}, kU16, "VEC4");
        d.primitive()["attributes"]["WEIGHTS_1"] =
            d.add<uint16_t>({65535, 0, 0, 0, 0, 0, 0, 0, 30000, 0, 0, 0}, kU16, "VEC4", true);
        d.doc["skins"][0]["joints"] = {1, 2};
        d.doc["nodes"][1]["children"] = {2};
        d.doc["nodes"].push_back({{"translation", {0, 1, 0}}});
        d.doc["nodes"].push_back({{"mesh", 0}, {"translation", {2, 0, 0}}});
        d.doc["scenes"][0]["nodes"] = {0, 1, 3};
        const int t2 = d.add<float>({0, 1}, kFloat, "SCALAR");
        const int rot = d.add<float>({0, 0, 0, 1, 0, 0, 0.7071068f, 0.7071068f}, kFloat, "VEC4");
        const int step = d.add<float>({0, 0, 0, 0, 0.5f, 0}, kFloat, "VEC3");
        const int cubic = d.add<float>({0, 0, 0, 1, 1, 1, 1, 0, 0, 0, 0, 0, 2, 2, 2, 0, 0, 0}, kFloat, "VEC3");
        d.doc["animations"] = {{{"name", "wave"},
                                {"channels",
                                 {{{"sampler", 0}, {"target", {{"node", 2}, {"path", "rotation"}}}},
                                  {{"sampler", 1}, {"target", {{"node", 1}, {"path", "translation"}}}},
                                  {{"sampler", 2}, {"target", {{"node", 3}, {"path", "scale"}}}}}},
                                {"samplers",
                                 {{{"input", t2}, {"output", rot}},
                                  {{"input", t2}, {"output", step}, {"interpolation", "STEP"}},
                                  {{"input", t2}, {"output", cubic}, {"interpolation", "CUBICSPLINE"}}}}}};
        add_text("seed_animated", "a skinned, animated triangle (LINEAR, STEP, CUBICSPLINE; 8 influences)",
                 d.inline_text());
    }
    if (shared_dir.empty()) return out;

    // The bench scene's JSON with its 73728-triangle cloth replaced by a 4x4 grid: its
    // materials, wet parameters, camera, light and extras stay as they are.
    const auto read = [](const fs::path& p) {
        std::ifstream in(p, std::ios::binary);
        if (!in) throw std::runtime_error("cannot read " + p.string());
        return std::vector<unsigned char>(std::istreambuf_iterator<char>(in), {});
    };
    {
        const std::vector<unsigned char> text = read(fs::path(shared_dir) / "bench/drape.gltf");
        json bench = json::parse(text.begin(), text.end());
        Doc grid;
        std::vector<float> pos, nrm, uv;
        std::vector<uint16_t> idx;
        for (int j = 0; j <= 4; ++j)
            for (int i = 0; i <= 4; ++i) {
                pos.insert(pos.end(), {-1.0f + 0.5f * i, 0.2f * float((i + j) % 2), -1.0f + 0.5f * j});
                nrm.insert(nrm.end(), {0.0f, 1.0f, 0.0f});
                uv.insert(uv.end(), {0.25f * i, 0.25f * j});
            }
        for (int j = 0; j < 4; ++j)
            for (int i = 0; i < 4; ++i) {
                const uint16_t v = uint16_t(j * 5 + i);
                idx.insert(idx.end(),
                           {v, uint16_t(v + 5), uint16_t(v + 1), uint16_t(v + 1), uint16_t(v + 5), uint16_t(v + 6)});
            }
        grid.doc["accessors"] = json::array();
        grid.doc["bufferViews"] = json::array();
        grid.bin.clear();
        const int p = grid.add<float>(pos, kFloat, "VEC3"), n = grid.add<float>(nrm, kFloat, "VEC3"),
                  u = grid.add<float>(uv, kFloat, "VEC2");
        const int ix = grid.add<uint16_t>(idx, kU16, "SCALAR");
        grid.doc["accessors"][size_t(p)]["min"] = {-1, 0, -1};
        grid.doc["accessors"][size_t(p)]["max"] = {1, 0.2, 1};
        bench["accessors"] = grid.doc["accessors"];
        bench["bufferViews"] = grid.doc["bufferViews"];
        bench["buffers"] = {
            {{"uri", "data:application/octet-stream;base64," + base64(grid.bin)}, {"byteLength", grid.bin.size()}}};
        json prim = {{"attributes", {{"POSITION", p}, {"NORMAL", n}, {"TEXCOORD_0", u}}}, {"indices", ix}};
        for (size_t m = 0; m < bench["meshes"].size(); ++m) {
            json& primitives = bench["meshes"][m]["primitives"];
            for (json& q : primitives) {
                const json material = q.contains("material") ? q["material"] : json();
                q = prim;
                if (!material.is_null()) q["material"] = material;
            }
        }
        add_text("seed_bench", "the bench scene's materials, camera, light and extras on a 4x4 grid", bench.dump());
    }
    {
        // Fox with its buffer inline (its texture stays an outside file, so it is dropped).
        const fs::path fox = fs::path(shared_dir) / "assets/Fox";
        const std::vector<unsigned char> text = read(fox / "Fox.gltf");
        json doc = json::parse(text.begin(), text.end());
        const std::vector<unsigned char> bin = read(fox / "Fox.bin");
        doc["buffers"] = {{{"uri", "data:application/octet-stream;base64," + base64(bin)}, {"byteLength", bin.size()}}};
        for (json& m : doc["materials"]) m["pbrMetallicRoughness"].erase("baseColorTexture");
        doc.erase("images");
        doc.erase("textures");
        doc.erase("samplers");
        add_text("seed_fox", "the Fox asset, buffer inline, untextured", doc.dump());
    }
    return out;
}

std::vector<Case> stress_cases() {
    std::vector<Case> out;
    {
        // 50000 root nodes sharing one mesh: 50000 instances.
        Doc d;
        json nodes = json::array(), roots = json::array();
        for (int i = 0; i < 50000; ++i) {
            nodes.push_back({{"mesh", 0}, {"translation", {0.001 * i, 0, 0}}});
            roots.push_back(i);
        }
        d.doc["nodes"] = nodes;
        d.doc["scenes"][0]["nodes"] = roots;
        out.push_back(
            Case{"stress_50000_instances", "50000 nodes sharing one mesh", "scene.gltf", d.files("scene"), {}, true});
    }
    {
        // 20000 images no material samples (never opened), plus one that is.
        Doc d;
        d.texture("ok.png");
        for (int i = 0; i < 20000; ++i) d.doc["images"].push_back({{"uri", "unused_" + std::to_string(i) + ".png"}});
        std::vector<File> files = d.files("scene");
        files.push_back({"ok.png", small_png()});
        out.push_back(
            Case{"stress_20000_unused_images", "20000 images nothing samples", "scene.gltf", files, {}, true});
    }
    return out;
}

std::vector<File> fuzz_folder_files() { return {{"scene.bin", Doc().bin}, {"ok.png", small_png()}}; }

bool fuzz_input(const Case& c, std::vector<unsigned char>* bytes) {
    const std::vector<File> folder = fuzz_folder_files();
    bool found = false;
    for (const File& f : c.files) {
        if (f.kind != File::Kind::Plain) return false;
        if (f.path == c.scene) {
            *bytes = f.bytes;
            found = true;
            continue;
        }
        bool provided = false;
        for (const File& g : folder) provided |= g.path == f.path && g.bytes == f.bytes;
        if (!provided) return false;
    }
    return found && c.scene.find('/') == std::string::npos;
}

fs::path write_case(const Case& c, const fs::path& root) {
    fs::create_directories(root);
    for (const File& f : c.files) {
        const fs::path p = root / f.path;
        fs::create_directories(p.parent_path());
        switch (f.kind) {
            case File::Kind::Plain: {
                std::ofstream out(p, std::ios::binary);
                out.write(reinterpret_cast<const char*>(f.bytes.data()), std::streamsize(f.bytes.size()));
                if (!out) throw std::runtime_error("cannot write " + p.string());
                break;
            }
            case File::Kind::Fifo:
                if (::mkfifo(p.c_str(), 0600) != 0) throw std::runtime_error("cannot make FIFO " + p.string());
                break;
            case File::Kind::Symlink: fs::create_symlink(f.link_target, p); break;
        }
    }
    return root / c.scene;
}

}  // namespace wc::hard
