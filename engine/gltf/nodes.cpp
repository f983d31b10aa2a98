// The glTF loader's nodes section: the node graph checked to be a forest of bounded depth with
// valid references and finite transforms, and each node's world matrix (glTF 2.0, nodes and hierarchy).
#include "engine/gltf/loader_internal.h"

#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/quaternion.hpp>
#include <glm/gtc/type_ptr.hpp>

namespace wc::gltf {

// The node's local transform: its matrix, or T * R * S (glTF 2.0, transformations).
glm::dmat4 Loader::local_matrix(int index) const {
    const tinygltf::Node& n = model_.nodes[static_cast<size_t>(index)];
    if (n.matrix.size() == 16) return glm::make_mat4(n.matrix.data());  // column-major, as glTF
    glm::dmat4 m(1.0);
    if (n.translation.size() == 3)
        m = glm::translate(m, glm::dvec3(n.translation[0], n.translation[1], n.translation[2]));
    if (n.rotation.size() == 4) {
        glm::dquat q(n.rotation[3], n.rotation[0], n.rotation[1], n.rotation[2]);  // file order x, y, z, w
        m *= glm::mat4_cast(glm::normalize(q));
    }
    if (n.scale.size() == 3) m = glm::scale(m, glm::dvec3(n.scale[0], n.scale[1], n.scale[2]));
    return m;
}

void Loader::check_nodes() {
    parent_.assign(model_.nodes.size(), -1);
    for (size_t i = 0; i < model_.nodes.size(); ++i) check_node(i);
    compute_world_matrices();
}

// Node i's children (each with one parent), references and transform; records parent_.
void Loader::check_node(size_t i) {
    const size_t count = model_.nodes.size();
    const tinygltf::Node& n = model_.nodes[i];
    const std::string name = "node " + std::to_string(i);
    for (int c : n.children) {
        if (c < 0 || static_cast<size_t>(c) >= count)
            fail(name + " has child " + std::to_string(c) + ", which does not exist");
        if (static_cast<size_t>(c) == i) fail(name + " is its own child (the node graph has a cycle)");
        if (parent_[static_cast<size_t>(c)] >= 0) {
            fail("node " + std::to_string(c) + " has two parents (nodes " +
                 std::to_string(parent_[static_cast<size_t>(c)]) + " and " + std::to_string(i) + ")");
        }
        parent_[static_cast<size_t>(c)] = static_cast<int>(i);
    }
    if (n.mesh >= static_cast<int>(model_.meshes.size()))
        fail(name + " refers to mesh " + std::to_string(n.mesh) + ", which does not exist");
    if (n.skin >= static_cast<int>(model_.skins.size()))
        fail(name + " refers to skin " + std::to_string(n.skin) + ", which does not exist");
    if (n.camera >= static_cast<int>(model_.cameras.size()))
        fail(name + " refers to camera " + std::to_string(n.camera) + ", which does not exist");
    const bool sizes_ok = (n.matrix.empty() || n.matrix.size() == 16) &&
                          (n.translation.empty() || n.translation.size() == 3) &&
                          (n.rotation.empty() || n.rotation.size() == 4) && (n.scale.empty() || n.scale.size() == 3);
    if (!sizes_ok) fail(name + " has a transform of the wrong length");
    if (!finite_all(n.matrix) || !finite_all(n.translation) || !finite_all(n.rotation) || !finite_all(n.scale)) {
        fail(name + " has a non-finite transform");
    }
    if (n.rotation.size() == 4 && n.rotation[0] == 0 && n.rotation[1] == 0 && n.rotation[2] == 0 &&
        n.rotation[3] == 0) {
        fail(name + " has a zero rotation quaternion");
    }
}

// world_ for every node, walking down from each parentless one. With at most one parent each,
// a node that no such walk reaches lies on a cycle.
void Loader::compute_world_matrices() {
    const size_t count = model_.nodes.size();
    world_.assign(count, glm::dmat4(1.0));
    std::vector<char> seen(count, 0);
    std::vector<std::pair<int, int>> stack;  // node, depth
    for (size_t i = 0; i < count; ++i) {
        if (parent_[i] >= 0) continue;
        stack.push_back({static_cast<int>(i), 1});
        while (!stack.empty()) {
            const auto [node, depth] = stack.back();
            stack.pop_back();
            if (depth > kMaxNodeDepth)
                fail("the node hierarchy is deeper than " + std::to_string(kMaxNodeDepth) + " levels");
            seen[static_cast<size_t>(node)] = 1;
            const int p = parent_[static_cast<size_t>(node)];
            world_[static_cast<size_t>(node)] =
                (p >= 0 ? world_[static_cast<size_t>(p)] : glm::dmat4(1.0)) * local_matrix(node);
            for (int c : model_.nodes[static_cast<size_t>(node)].children) stack.push_back({c, depth + 1});
        }
    }
    for (size_t i = 0; i < count; ++i)
        if (!seen[i]) fail("node " + std::to_string(i) + " is part of a cycle in the node graph");
}

}  // namespace wc::gltf
