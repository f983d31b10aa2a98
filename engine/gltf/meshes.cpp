// The glTF loader's meshes section: one wc::Mesh per (glTF primitive, skin), its attributes
// read through checked accessors, strips and fans as lists, flat-shaded corners unwelded, and a
// skinned mesh's joint influences checked and normalized (pose_scene poses it).
#include "engine/gltf/loader_internal.h"

namespace wc::gltf {

glm::vec3 Loader::face_normal(const glm::vec3& a, const glm::vec3& b, const glm::vec3& c) {
    const glm::vec3 n = glm::cross(b - a, c - a);
    const float len = glm::length(n);
    // Degenerate faces draw nothing; any unit vector keeps the data free of zero normals.
    return len > 0.0f ? n / len : (len == 0.0f ? glm::vec3(0, 0, 1) : n);
}

void Loader::normalize_all(std::vector<glm::vec3>& normals) {
    for (glm::vec3& n : normals) {
        const float len = glm::length(n);
        if (len > 0.0f && std::isfinite(len)) {
            n /= len;
        } else if (len == 0.0f) {
            n = glm::vec3(0, 0, 1);
        }
    }
}

int Loader::attribute(const tinygltf::Primitive& p, const char* name) const {
    auto it = p.attributes.find(name);
    return it == p.attributes.end() ? -1 : it->second;
}

// Returns the scene mesh index, or -1 when the primitive draws no triangles.
int Loader::build_primitive(int mesh_index, int prim_index, int skin_index) {
    const auto key = std::make_tuple(mesh_index, prim_index, skin_index);
    auto found = built_.find(key);
    if (found != built_.end()) return found->second;
    const int result = build_primitive_uncached(mesh_index, prim_index, skin_index);
    built_[key] = result;
    return result;
}

int Loader::build_primitive_uncached(int mesh_index, int prim_index, int skin_index) {
    const tinygltf::Mesh& gm = model_.meshes[static_cast<size_t>(mesh_index)];
    const tinygltf::Primitive& prim = gm.primitives[static_cast<size_t>(prim_index)];
    const std::string where = "mesh " + std::to_string(mesh_index) + " primitive " + std::to_string(prim_index);
    const int mode = triangle_mode(prim, where);
    if (mode < 0) {
        ++skipped_primitives_;
        return -1;
    }
    Mesh mesh;
    mesh.name = gm.name.empty() ? "mesh " + std::to_string(mesh_index) : gm.name;
    // append, not += "#" + ...: GCC 12 sees a false overlap there (-Wrestrict) once inlined
    if (gm.primitives.size() > 1) mesh.name.append("#").append(std::to_string(prim_index));
    const size_t n = read_attributes(prim, where, mesh);
    SkinInfluences skin;
    if (skin_index >= 0) read_skin_influences(prim, skin_index, n, where, skin);
    triangle_list(mode, read_indices(prim, n, where), where, mesh);
    if (mesh.indices.empty()) {
        ++skipped_primitives_;
        return -1;
    }
    if (mesh.normals.empty()) {
        unweld_flat_shaded(mesh, skin);
    } else {
        normalize_all(mesh.normals);
    }
    if (skin_index >= 0) store_influences(skin, skin_index, prim, where, mesh);
    mesh.material = primitive_material(prim, where);
    scene_.meshes.push_back(std::move(mesh));
    return static_cast<int>(scene_.meshes.size()) - 1;
}

// The primitive's mode when it draws triangles, or -1 for POINTS and LINE* (skipped).
int Loader::triangle_mode(const tinygltf::Primitive& prim, const std::string& where) {
    const int mode = prim.mode < 0 ? TINYGLTF_MODE_TRIANGLES : prim.mode;
    if (mode >= TINYGLTF_MODE_POINTS && mode <= TINYGLTF_MODE_LINE_STRIP) return -1;
    if (mode > TINYGLTF_MODE_TRIANGLE_FAN) fail(where + " has unknown mode " + std::to_string(mode));
    if (!prim.targets.empty()) warn("morph targets are ignored; meshes are drawn in their base shape");
    return mode;
}

// POSITION, NORMAL and TEXCOORD_0 into the mesh (zero UVs when absent). Returns the vertex count.
size_t Loader::read_attributes(const tinygltf::Primitive& prim, const std::string& where, Mesh& mesh) {
    const int position_index = attribute(prim, "POSITION");
    if (position_index < 0) fail(where + " has no POSITION attribute");
    const AttributeRule vec3_float{TINYGLTF_TYPE_VEC3, {TINYGLTF_COMPONENT_TYPE_FLOAT}, {}};
    const Accessor pos = accessor(position_index, where + " POSITION", vec3_float, kMaxVertices);
    const size_t n = pos.count;
    count_vertices(n);
    mesh.positions = read_floats<3>(pos);

    const int normal_index = attribute(prim, "NORMAL");
    if (normal_index >= 0) {
        const Accessor a = accessor(normal_index, where + " NORMAL", vec3_float, kMaxVertices);
        check_same_count(a, "NORMAL", n, where);
        mesh.normals = read_floats<3>(a);
    }
    const int uv_index = attribute(prim, "TEXCOORD_0");
    if (uv_index >= 0) {
        const AttributeRule rule{TINYGLTF_TYPE_VEC2,
                                 {TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE,
                                  TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT},
                                 {}};
        const Accessor a = accessor(uv_index, where + " TEXCOORD_0", rule, kMaxVertices);
        check_same_count(a, "TEXCOORD_0", n, where);
        mesh.uvs = read_floats<2>(a);
    } else {
        mesh.uvs.assign(n, glm::vec2(0.0f));
    }
    return n;
}

// JOINTS_0/WEIGHTS_0, and JOINTS_1/WEIGHTS_1 where present (8 influences), of a primitive
// skinned by skin_index, n of each: joints unsigned byte or short, weights float or normalized
// unsigned byte or short (glTF 2.0, meshes: skinned mesh attributes).
void Loader::read_skin_influences(const tinygltf::Primitive& prim, int skin_index, size_t n, const std::string& where,
                                  SkinInfluences& skin) {
    const AttributeRule joint_rule{TINYGLTF_TYPE_VEC4,
                                   {},
                                   {TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE, TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT}};
    const AttributeRule weight_rule{
        TINYGLTF_TYPE_VEC4,
        {TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE, TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT},
        {}};
    for (int set = 0; set < 2; ++set) {
        const std::string jn = "JOINTS_" + std::to_string(set), wn = "WEIGHTS_" + std::to_string(set);
        const int j = attribute(prim, jn.c_str()), w = attribute(prim, wn.c_str());
        if (set == 1 && j < 0 && w < 0) break;
        if (j < 0 || w < 0) {
            fail(where + " is skinned by skin " + std::to_string(skin_index) + " but has " + (j < 0 ? wn : jn) +
                 " without " + (j < 0 ? jn : wn));
        }
        const Accessor ja = accessor(j, where + " " + jn, joint_rule, kMaxVertices);
        const Accessor wa = accessor(w, where + " " + wn, weight_rule, kMaxVertices);
        check_same_count(ja, jn.c_str(), n, where);
        check_same_count(wa, wn.c_str(), n, where);
        skin.joints.push_back(read_uvec4(ja));
        skin.weights.push_back(read_floats<4>(wa));
    }
}

// The mesh's influences, influence-major, weights divided by their sum (glTF: they should sum
// to 1); a vertex whose weights are all zero, negative or not finite, or a weighted joint index
// past the skin's joints, is refused naming the accessor.
void Loader::store_influences(const SkinInfluences& skin, int skin_index, const tinygltf::Primitive& prim,
                              const std::string& where, Mesh& mesh) const {
    const size_t n = mesh.positions.size(), sets = skin.joints.size();
    const size_t joint_count = scene_.skins[static_cast<size_t>(skin_index)].joints.size();
    mesh.skin = skin_index;
    mesh.influences = static_cast<int>(4 * sets);
    mesh.skin_joints.assign(4 * sets * n, 0);
    mesh.skin_weights.assign(4 * sets * n, 0.0f);
    for (size_t v = 0; v < n; ++v) {
        float sum = 0.0f;
        for (size_t s = 0; s < sets; ++s) {
            for (int k = 0; k < 4; ++k) {
                const float w = skin.weights[s][v][k];
                const std::string name = "WEIGHTS_" + std::to_string(s);
                if (!(std::isfinite(w) && w >= 0.0f)) {
                    fail(where + " " + name + " (accessor " + std::to_string(attribute(prim, name.c_str())) +
                         ") has weight " + std::to_string(w) + " at vertex " + std::to_string(v) +
                         " (weights must be finite and >= 0)");
                }
                const uint32_t j = skin.joints[s][v][k];
                if (w > 0.0f && j >= joint_count) {
                    fail(where + " JOINTS_" + std::to_string(s) + " value " + std::to_string(j) +
                         " is not below the joint count " + std::to_string(joint_count));
                }
                const size_t slot = (4 * s + static_cast<size_t>(k)) * n + v;
                mesh.skin_joints[slot] = w > 0.0f ? static_cast<int32_t>(j) : 0;  // unweighted: any valid joint
                mesh.skin_weights[slot] = w;
                sum += w;
            }
        }
        if (!(sum > 0.0f) || !std::isfinite(sum)) {
            fail(where + " WEIGHTS_0 (accessor " + std::to_string(attribute(prim, "WEIGHTS_0")) + ") vertex " +
                 std::to_string(v) + ": all weights are zero (or their sum is not finite)");
        }
        for (size_t k = 0; k < 4 * sets; ++k) mesh.skin_weights[k * n + v] /= sum;
    }
}

void Loader::check_same_count(const Accessor& a, const char* what, size_t n, const std::string& where) const {
    if (a.count != n)
        fail(where + " " + what + " has " + std::to_string(a.count) + " elements, POSITION has " + std::to_string(n));
}

// The index accessor's values, each below the vertex count n, or 0..n-1 without one.
std::vector<uint32_t> Loader::read_indices(const tinygltf::Primitive& prim, size_t n, const std::string& where) {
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
                fail(where + " index " + std::to_string(idx[i]) + " (at position " + std::to_string(i) +
                     ") is not below the vertex count " + std::to_string(n));
            }
        }
    } else {
        count_indices(n);
        idx.resize(n);
        for (size_t i = 0; i < n; ++i) idx[i] = static_cast<uint32_t>(i);
    }
    return idx;
}

// mesh.indices as a triangle list: strips and fans unrolled (glTF 2.0 section 3.7.2.1).
void Loader::triangle_list(int mode, std::vector<uint32_t> idx, const std::string& where, Mesh& mesh) {
    if (mode == TINYGLTF_MODE_TRIANGLES) {
        if (idx.size() % 3 != 0) fail(where + " has " + std::to_string(idx.size()) + " indices, not a multiple of 3");
        mesh.indices = std::move(idx);
        return;
    }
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

// glTF: without NORMAL the primitive is flat shaded, so corners are unwelded and each takes its
// face's normal.
void Loader::unweld_flat_shaded(Mesh& mesh, SkinInfluences& skin) {
    const size_t corners = mesh.indices.size();
    count_vertices(corners);
    std::vector<glm::vec3> positions(corners), normals(corners);
    std::vector<glm::vec2> uvs(corners);
    SkinInfluences s2;
    for (size_t s = 0; s < skin.joints.size(); ++s) {
        s2.joints.emplace_back(corners);
        s2.weights.emplace_back(corners);
    }
    for (size_t c = 0; c < corners; ++c) {
        const uint32_t v = mesh.indices[c];
        positions[c] = mesh.positions[v];
        uvs[c] = mesh.uvs[v];
        for (size_t s = 0; s < skin.joints.size(); ++s) {
            s2.joints[s][c] = skin.joints[s][v];
            s2.weights[s][c] = skin.weights[s][v];
        }
    }
    for (size_t t = 0; t + 2 < corners; t += 3) {
        const glm::vec3 fn = face_normal(positions[t], positions[t + 1], positions[t + 2]);
        normals[t] = normals[t + 1] = normals[t + 2] = fn;
    }
    for (size_t c = 0; c < corners; ++c) mesh.indices[c] = static_cast<uint32_t>(c);
    mesh.positions = std::move(positions);
    mesh.normals = std::move(normals);
    mesh.uvs = std::move(uvs);
    skin = std::move(s2);
    mesh.normals_computed = true;
}

// The primitive's material, or the glTF default material when it names none.
int Loader::primitive_material(const tinygltf::Primitive& prim, const std::string& where) {
    if (prim.material < 0) return default_material();
    if (static_cast<size_t>(prim.material) >= model_.materials.size()) {
        fail(where + " refers to material " + std::to_string(prim.material) + ", which does not exist");
    }
    return prim.material;
}

}  // namespace wc::gltf
