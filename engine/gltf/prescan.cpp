// The glTF loader's first section, bytes and JSON: the GLB container, the JSON and everything
// tinygltf would open or trust, checked before tinygltf runs (tinygltf parses but does not
// validate ranges). Every refusal is one line naming what is wrong.
#include "engine/gltf/loader_internal.h"

#include "engine/core/text.h"

#include <cctype>
#include <limits>

namespace wc::gltf {

namespace {

constexpr uint32_t kGlbMagic = 0x46546C67;  // "glTF"
constexpr uint32_t kGlbJson = 0x4E4F534A;   // "JSON"
constexpr uint32_t kGlbBin = 0x004E4942;    // "BIN\0"

uint32_t le32(const unsigned char* p) {
    return uint32_t(p[0]) | uint32_t(p[1]) << 8 | uint32_t(p[2]) << 16 | uint32_t(p[3]) << 24;
}

// Calls check(element, "<singular> <i>") for each element of the top-level array doc[array].
template <typename Check>
void each(const json& doc, const char* array, const char* singular, const Check& check) {
    auto it = doc.find(array);
    if (it == doc.end() || !it->is_array()) return;
    for (size_t i = 0; i < it->size(); ++i) check((*it)[i], std::string(singular) + " " + std::to_string(i));
}

}  // namespace

void Loader::read_scene_file() {
    std::string problem;
    if (!read_file_bytes(path_, kMaxFileBytes, &file_, &problem)) fail("cannot read the scene file: " + problem);
    std::error_code ec;
    fs::path absolute = fs::absolute(fs::path(path_), ec);
    guard_ = std::make_unique<FsGuard>(absolute.parent_path());

    const bool glb_magic = file_.size() >= 4 && le32(file_.data()) == kGlbMagic;
    std::string ext = fs::path(path_).extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(),
                   [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    if (!glb_magic && ext == ".glb") fail("not a binary glTF file (the first 4 bytes are not 'glTF')");
    binary_ = glb_magic;
    if (binary_) {
        check_glb_layout();
    } else {
        json_begin_ = 0;
        json_size_ = file_.size();
    }
}

// tinygltf 2.7 reads up to 8 bytes past the end for some chunk lengths; the layout (glTF 2.0
// chapter 4, GLB) is checked here first, with messages that say which length is wrong.
void Loader::check_glb_layout() { check_glb_chunks(check_glb_header()); }

// The 12-byte GLB header: magic, version 2, the total length. Returns the file size.
uint64_t Loader::check_glb_header() const {
    const uint64_t size = file_.size();
    if (size < 20) fail("truncated GLB: " + std::to_string(size) + " bytes, the header alone is 20");
    const uint32_t version = le32(&file_[4]), length = le32(&file_[8]);
    if (version != 2) fail("GLB container version " + std::to_string(version) + " is not 2");
    if (length != size) {
        fail("GLB header says " + std::to_string(length) + " bytes but the file has " + std::to_string(size));
    }
    return size;
}

// The chunk table: each chunk inside the file and 4-byte aligned, JSON first, BIN second.
void Loader::check_glb_chunks(uint64_t size) {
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

const json* Loader::member(const json& object, const char* key) {
    if (!object.is_object()) return nullptr;
    auto it = object.find(key);
    return it == object.end() ? nullptr : &*it;
}

bool Loader::as_count(const json* v, uint64_t* out) {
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
void Loader::check_integers(const json& v, const std::string& where, int depth) const {
    constexpr int kMaxJsonDepth = 64;
    if (depth > kMaxJsonDepth)
        fail("the JSON nests deeper than " + std::to_string(kMaxJsonDepth) + " levels at " + where.substr(0, 200));
    if (v.is_number_unsigned()) {
        if (v.get<uint64_t>() > uint64_t(std::numeric_limits<int>::max()))
            fail("integer " + v.dump() + " at " + where + " is out of range");
    } else if (v.is_number_integer()) {
        const int64_t i = v.get<int64_t>();
        if (i < std::numeric_limits<int>::min() || i > std::numeric_limits<int>::max())
            fail("integer " + v.dump() + " at " + where + " is out of range");
    } else if (v.is_array()) {
        for (size_t i = 0; i < v.size(); ++i) check_integers(v[i], where + "/" + std::to_string(i), depth + 1);
    } else if (v.is_object()) {
        for (auto it = v.begin(); it != v.end(); ++it)
            check_integers(it.value(), where + "/" + quoted(it.key()), depth + 1);
    }
}

// object[key], when present, is an integer in 0..hi.
void Loader::check_index(const json& object, const char* key, const std::string& where, int64_t hi) const {
    const json* v = member(object, key);
    if (!v) return;
    if (!v->is_number_integer() || v->get<int64_t>() < 0 || v->get<int64_t>() > hi) {
        fail(where + " " + key + " " + v->dump().substr(0, 60) + " is not " +
             (hi == INT32_MAX ? std::string("a non-negative integer") : "an integer in 0.." + std::to_string(hi)));
    }
}

// object[key], when an array, holds integers only.
void Loader::check_index_list(const json& object, const char* key, const std::string& where) const {
    const json* v = member(object, key);
    if (!v || !v->is_array()) return;
    for (size_t k = 0; k < v->size(); ++k) {
        const json& e = (*v)[k];
        if (!e.is_number_integer())
            fail(where + " " + key + "[" + std::to_string(k) + "] " + e.dump().substr(0, 60) + " is not an integer");
    }
}

// tinygltf keeps a property's default when the JSON holds something else ("mode": "TRIANGLES"
// draws triangles, "material": -3 the default material, "mesh": -2 nothing): every index,
// count and mode tinygltf reads as an integer must be one, in its range.
void Loader::check_index_fields(const json& doc) const {
    check_index(doc, "scene", "the file's");
    each(doc, "scenes", "scene", [&](const json& o, const std::string& w) { check_index_list(o, "nodes", w); });
    each(doc, "nodes", "node", [&](const json& o, const std::string& w) {
        for (const char* k : {"mesh", "skin", "camera"}) check_index(o, k, w);
        check_index_list(o, "children", w);
    });
    each(doc, "meshes", "mesh", [&](const json& m, const std::string& w) {
        const json* primitives = member(m, "primitives");
        if (!primitives || !primitives->is_array()) return;
        for (size_t p = 0; p < primitives->size(); ++p) {
            const json& prim = (*primitives)[p];
            const std::string where = w + " primitive " + std::to_string(p);
            if (const json* mode = member(prim, "mode");
                mode && !(mode->is_number_integer() && mode->get<int64_t>() >= 0 &&
                          mode->get<int64_t>() <= TINYGLTF_MODE_TRIANGLE_FAN)) {
                fail(where + " has unknown mode " + mode->dump().substr(0, 60));
            }
            check_index(prim, "indices", where);
            check_index(prim, "material", where);
            if (const json* attributes = member(prim, "attributes"); attributes && attributes->is_object()) {
                for (auto it = attributes->begin(); it != attributes->end(); ++it)
                    check_index(*attributes, it.key().c_str(), where + " attribute");
            }
        }
    });
    each(doc, "accessors", "accessor", [&](const json& o, const std::string& w) {
        for (const char* k : {"bufferView", "byteOffset", "componentType", "count"}) check_index(o, k, w);
    });
    each(doc, "bufferViews", "bufferView", [&](const json& o, const std::string& w) {
        for (const char* k : {"buffer", "byteOffset", "byteLength", "byteStride"}) check_index(o, k, w);
    });
    each(doc, "buffers", "buffer", [&](const json& o, const std::string& w) { check_index(o, "byteLength", w); });
    each(doc, "images", "image", [&](const json& o, const std::string& w) { check_index(o, "bufferView", w); });
    each(doc, "textures", "texture", [&](const json& o, const std::string& w) {
        check_index(o, "source", w);
        check_index(o, "sampler", w);
    });
    each(doc, "samplers", "sampler", [&](const json& o, const std::string& w) {
        for (const char* k : {"magFilter", "minFilter", "wrapS", "wrapT"}) check_index(o, k, w);
    });
    each(doc, "skins", "skin", [&](const json& o, const std::string& w) {
        check_index(o, "inverseBindMatrices", w);
        check_index(o, "skeleton", w);
        check_index_list(o, "joints", w);
    });
    each(doc, "materials", "material", [&](const json& o, const std::string& w) {
        const json* pbr = member(o, "pbrMetallicRoughness");
        const json* info = pbr ? member(*pbr, "baseColorTexture") : nullptr;
        if (info) {
            check_index(*info, "index", w + " baseColorTexture");
            check_index(*info, "texCoord", w + " baseColorTexture");
        }
    });
}

// What tinygltf would open is checked before it runs: URIs (it opens any path it is given),
// buffer view ranges (it copies image bytes from them unchecked), the version and the
// required extensions.
void Loader::prescan() {
    parse_json();
    check_asset();
    check_index_fields(doc_);
    std::set<std::string> opened;  // canonical paths of files that must be read
    const std::vector<uint64_t> buffer_bytes = check_buffers(opened);
    check_buffer_views(buffer_bytes);
    check_images(opened);
}

// The JSON text (the whole file, or the GLB JSON chunk) into doc_, an object of 31-bit integers.
void Loader::parse_json() {
    try {
        doc_ = json::parse(file_.begin() + static_cast<std::ptrdiff_t>(json_begin_),
                           file_.begin() + static_cast<std::ptrdiff_t>(json_begin_ + json_size_));
    } catch (const json::exception& e) {
        fail("invalid JSON: " + one_line(e.what()));
    }
    if (!doc_.is_object()) fail("the JSON top level is not an object");
    check_integers(doc_, "");
}

// asset.version 2.x, asset.minVersion at most 2.0, and only the extensions the loader reads
// among extensionsRequired (glTF 2.0: asset, specifying extensions).
void Loader::check_asset() const {
    const json* asset = member(doc_, "asset");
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
    if (const json* required = member(doc_, "extensionsRequired"); required && required->is_array()) {
        for (const json& e : *required) {
            const std::string name = e.is_string() ? e.get<std::string>() : e.dump();
            if (name != "KHR_texture_transform" && name != "KHR_lights_punctual") {
                fail("requires extension " + quoted(name) + ", which is not supported");
            }
        }
    }
}

// Each buffer's URI passes the folder guard and names a readable file (added to `opened`).
// Returns each buffer's declared byteLength.
std::vector<uint64_t> Loader::check_buffers(std::set<std::string>& opened) const {
    std::vector<uint64_t> buffer_bytes;
    const json* buffers = member(doc_, "buffers");
    if (!buffers || !buffers->is_array()) return buffer_bytes;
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
    return buffer_bytes;
}

// Each bufferView's range lies inside its buffer's declared byteLength.
void Loader::check_buffer_views(const std::vector<uint64_t>& buffer_bytes) const {
    const json* views = member(doc_, "bufferViews");
    if (!views || !views->is_array()) return;
    for (size_t i = 0; i < views->size(); ++i) {
        const json& view = (*views)[i];
        const std::string name = "bufferView " + std::to_string(i);
        uint64_t buffer = 0, offset = 0, length = 0;
        if (!as_count(member(view, "buffer"), &buffer)) fail(name + " has no valid buffer index");
        if (member(view, "byteOffset") && !as_count(member(view, "byteOffset"), &offset)) {
            fail(name + " byteOffset is not a non-negative integer");
        }
        if (!as_count(member(view, "byteLength"), &length)) fail(name + " byteLength is not a non-negative integer");
        if (buffer >= buffer_bytes.size())
            fail(name + " refers to buffer " + std::to_string(buffer) + ", which does not exist");
        const uint64_t have = buffer_bytes[buffer];
        if (offset > have || length > have - offset) {
            fail(name + " (byteOffset " + std::to_string(offset) + ", byteLength " + std::to_string(length) +
                 ") lies outside buffer " + std::to_string(buffer) + " (" + std::to_string(have) + " bytes)");
        }
    }
}

// Images sampled as a base colour: material -> texture -> source.
void Loader::mark_wanted_images(size_t image_count) {
    images_.wanted.assign(image_count, 0);
    images_.bytes.assign(image_count, {});
    const json* textures = member(doc_, "textures");
    const json* materials = member(doc_, "materials");
    if (!materials || !materials->is_array()) return;
    for (const json& m : *materials) {
        const json* pbr = member(m, "pbrMetallicRoughness");
        const json* info = pbr ? member(*pbr, "baseColorTexture") : nullptr;
        uint64_t t = 0, source = 0;
        if (!info || !as_count(member(*info, "index"), &t)) continue;
        if (!textures || !textures->is_array() || t >= textures->size()) continue;
        if (as_count(member((*textures)[t], "source"), &source) && source < image_count) images_.wanted[source] = 1;
    }
}

// Each image's bufferView exists and its URI passes the folder guard. Files of images no
// material samples, and no buffer or sampled image shares, go to fs_state_.skip: never opened.
void Loader::check_images(std::set<std::string>& opened) {
    const json* images = member(doc_, "images");
    const json* views = member(doc_, "bufferViews");
    const size_t image_count = images && images->is_array() ? images->size() : 0;
    mark_wanted_images(image_count);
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
        if (!problem.empty())
            fail("image " + std::to_string(i) + " uri " + quoted(uri->get<std::string>()) + " " + problem);
        check_data_uri(uri->get<std::string>(),
                       "image " + std::to_string(i) + " uri " + quoted(uri->get<std::string>()));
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
void Loader::check_data_uri(const std::string& uri, const std::string& name) const {
    if (uri.size() < 5 || !std::equal(uri.begin(), uri.begin() + 5, "data:", [](char a, char b) {
            return std::tolower(static_cast<unsigned char>(a)) == b;
        }))
        return;
    if (!tinygltf::IsDataURI(uri)) {
        fail(name + " is a data: URI that tinygltf cannot decode (only base64 ones of type application/octet-stream, "
                    "application/gltf-buffer, image/png or image/jpeg)");
    }
}

// Why a file named by a URI cannot be read, or empty when it can.
std::string Loader::file_problem(const fs::path& path) {
    std::error_code ec;
    const fs::file_status status = fs::status(path, ec);
    if (ec || !fs::exists(status)) return "no such file";
    if (fs::is_directory(status)) return "is a directory";
    if (!fs::is_regular_file(status)) return "is not a regular file";
    return {};
}

}  // namespace wc::gltf
