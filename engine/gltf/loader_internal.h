// The glTF loader's private parts: the Loader class, whose members are defined one section per
// file (gltf_loader.cpp has the order they run in and the decisions they follow), the limits on
// hostile input, and the helpers more than one section uses. Included by engine/gltf/*.cpp only.
#pragma once

#include "engine/core/fs_guard.h"
#include "engine/scene/scene.h"

#include <tiny_gltf.h>
#include <nlohmann/json.hpp>

#include <glm/ext/vector_float1.hpp>
#include <glm/mat3x3.hpp>
#include <glm/mat4x4.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <map>
#include <memory>
#include <set>
#include <string>
#include <tuple>
#include <vector>

namespace wc::gltf {

namespace fs = std::filesystem;
using json = nlohmann::json;

// Limits on hostile input, checked before anything of that size is allocated.
constexpr size_t kMaxFileBytes = size_t{1} << 30;     // each file: the scene, a buffer, an image
constexpr uint64_t kMaxVertices = uint64_t{1} << 27;  // all meshes together, after unwelding
constexpr uint64_t kMaxIndices = uint64_t{1} << 27;   // all meshes together
constexpr int kMaxNodeDepth = 256;
constexpr uint32_t kMaxImageSide = 16384;
constexpr uint64_t kMaxImagePixels = uint64_t{1} << 24;    // 16 Mpx: 256 MiB as float RGBA plus mips
constexpr size_t kMaxJoints = size_t{1} << 16;             // per skin: JOINTS_n are at most 16-bit
constexpr uint64_t kMaxAnimationKeys = uint64_t{1} << 24;  // key values of all samplers together

// A string from the file, fit to appear in a one-line message.
inline std::string quoted(const std::string& text) {
    std::string s = text.size() > 120 ? text.substr(0, 117) + "..." : text;
    for (char& c : s)
        if (static_cast<unsigned char>(c) < 0x20) c = '?';
    return "'" + s + "'";
}

inline bool finite_all(const std::vector<double>& v) {
    return std::all_of(v.begin(), v.end(), [](double x) { return std::isfinite(x); });
}

// One component of an accessor element; normalized integers as glTF 2.0 maps them (accessors).
inline float component_as_float(const unsigned char* p, int type, bool normalized) {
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

inline uint32_t component_as_uint(const unsigned char* p, int type) {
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

// What the tinygltf file callbacks see (tinygltf_io.cpp).
struct FsState {
    const FsGuard* guard = nullptr;
    std::set<std::string> skip;  // canonical paths of images nothing samples: never opened
};

struct ImageBytes {
    std::vector<char> wanted;                       // per glTF image: used as a base colour
    std::vector<std::vector<unsigned char>> bytes;  // encoded bytes of the wanted ones
};

// A checked accessor: every element lies inside its buffer.
struct Accessor {
    const unsigned char* data = nullptr;  // null: all zeros (accessor without bufferView)
    size_t stride = 0;
    size_t count = 0;
    int component = 0;
    int components = 0;
    bool normalized = false;
};

struct AttributeRule {
    int type;                       // TINYGLTF_TYPE_*
    std::vector<int> float_like;    // component types read as float (ints must be normalized)
    std::vector<int> integer_like;  // component types read as unsigned integers
};

// JOINTS_n and WEIGHTS_n of a skinned primitive, per vertex: sets[s][v] is set s (0 or 1) of
// vertex v (empty when not skinned).
struct SkinInfluences {
    std::vector<std::vector<glm::uvec4>> joints;
    std::vector<std::vector<glm::vec4>> weights;
};

class Loader {
public:
    explicit Loader(std::string path) : path_(std::move(path)) {}

    Scene run();

private:
    [[noreturn]] void fail(const std::string& problem) const;
    void warn(const std::string& problem);

    // ---- bytes and JSON (prescan.cpp) ----------------------------------------------------------
    void read_scene_file();
    void check_glb_layout();
    uint64_t check_glb_header() const;
    void check_glb_chunks(uint64_t size);
    static const json* member(const json& object, const char* key);
    static bool as_count(const json* v, uint64_t* out);
    void check_integers(const json& v, const std::string& where, int depth = 0) const;
    void check_index(const json& object, const char* key, const std::string& where, int64_t hi = INT32_MAX) const;
    void check_index_list(const json& object, const char* key, const std::string& where) const;
    void check_index_fields(const json& doc) const;
    void prescan();
    void parse_json();
    void check_asset() const;
    std::vector<uint64_t> check_buffers(std::set<std::string>& opened) const;
    void check_buffer_views(const std::vector<uint64_t>& buffer_bytes) const;
    void mark_wanted_images(size_t image_count);
    void check_images(std::set<std::string>& opened);
    void check_data_uri(const std::string& uri, const std::string& name) const;
    static std::string file_problem(const fs::path& path);

    // ---- tinygltf (tinygltf_io.cpp) ------------------------------------------------------------
    void load_with_tinygltf();

    // ---- nodes (nodes.cpp) ---------------------------------------------------------------------
    glm::dmat4 local_matrix(int index) const;
    void check_nodes();
    void check_node(size_t i);
    void compute_world_matrices();

    // ---- accessors (accessors.cpp) -------------------------------------------------------------
    Accessor accessor(int index, const std::string& what, const AttributeRule& rule, uint64_t limit) const;
    template <int N>
    static std::vector<glm::vec<N, float>> read_floats(const Accessor& a);
    static std::vector<glm::uvec4> read_uvec4(const Accessor& a);
    void count_vertices(uint64_t n);
    void count_indices(uint64_t n);

    // ---- materials and textures (materials.cpp) ------------------------------------------------
    static bool json_as_text(const json& v, std::string* out);
    void read_wet_params(const json& wet, Material& m, const std::string& label);
    int texture_for_image(int image_index, const std::string& label);
    static Texture texture_from_rgba16_srgb(std::string name, int width, int height,
                                            const std::vector<unsigned char>& data);
    static bool number_array(const tinygltf::Value& v, size_t n, double* out);
    void read_sampler(int texture_index, int sampler_index, TextureRef& ref) const;
    glm::mat3 texture_transform(const tinygltf::Value& tt, const std::string& label, int* tex_coord) const;
    TextureRef texture_ref(const tinygltf::TextureInfo& info, const std::string& label);
    void load_materials();
    int default_material();

    // ---- skins and animations (skins.cpp, animations.cpp) --------------------------------------
    void load_nodes();
    void load_skins();
    void load_skin(size_t index);
    void load_animations();
    void load_animation(size_t index);
    bool load_channel(const tinygltf::Animation& a, size_t c, Animation& out, const std::string& where);
    AnimationSampler load_sampler(const tinygltf::AnimationSampler& s, AnimatedPath path, const std::string& where);
    void check_sampler_values(const AnimationSampler& out, AnimatedPath path, const std::string& where) const;

    // ---- meshes (meshes.cpp) -------------------------------------------------------------------
    static glm::vec3 face_normal(const glm::vec3& a, const glm::vec3& b, const glm::vec3& c);
    static void normalize_all(std::vector<glm::vec3>& normals);
    int attribute(const tinygltf::Primitive& p, const char* name) const;
    int build_primitive(int mesh_index, int prim_index, int skin_index);
    int build_primitive_uncached(int mesh_index, int prim_index, int skin_index);
    int triangle_mode(const tinygltf::Primitive& prim, const std::string& where);
    size_t read_attributes(const tinygltf::Primitive& prim, const std::string& where, Mesh& mesh);
    void read_skin_influences(const tinygltf::Primitive& prim, int skin_index, size_t n, const std::string& where,
                              SkinInfluences& skin);
    void store_influences(const SkinInfluences& skin, int skin_index, const tinygltf::Primitive& prim,
                          const std::string& where, Mesh& mesh) const;
    void check_same_count(const Accessor& a, const char* what, size_t n, const std::string& where) const;
    std::vector<uint32_t> read_indices(const tinygltf::Primitive& prim, size_t n, const std::string& where);
    void triangle_list(int mode, std::vector<uint32_t> idx, const std::string& where, Mesh& mesh);
    void unweld_flat_shaded(Mesh& mesh, SkinInfluences& skin);
    int primitive_material(const tinygltf::Primitive& prim, const std::string& where);

    // ---- scene traversal (traversal.cpp) -------------------------------------------------------
    std::vector<int> scene_roots();
    void traverse();
    void visit(int index);
    void read_probe_node(int index, const std::string& name, const glm::mat4& world);
    void read_camera(int index, const glm::mat4& world);
    void read_light(int node_index, const tinygltf::Value& ext, const glm::mat4& world);
    void read_extras(const json* extras, const std::string& where);
    void read_scene_extras();
    void read_rain(const json& rain);
    void finish();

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
    uint64_t total_keys_ = 0;
    std::map<int, int> image_texture_;
    int default_material_ = -1;
    uint64_t total_vertices_ = 0, total_indices_ = 0;
    int skipped_primitives_ = 0;
    bool saw_orthographic_ = false;
    std::set<std::string> warned_;
    Scene scene_;
};

}  // namespace wc::gltf
