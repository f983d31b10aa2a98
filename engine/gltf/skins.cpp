// The glTF loader's skins section: the node hierarchy kept for posing (each node's rest
// transform) and each skin's joints and inverse bind matrices, checked (glTF 2.0, skins).
#include "engine/gltf/loader_internal.h"

#include <glm/gtc/type_ptr.hpp>

namespace wc::gltf {

// Scene::nodes: parent, name and rest transform of every node (check_nodes has checked them).
void Loader::load_nodes() {
    scene_.nodes.resize(model_.nodes.size());
    for (size_t i = 0; i < model_.nodes.size(); ++i) {
        const tinygltf::Node& n = model_.nodes[i];
        SceneNode& out = scene_.nodes[i];
        out.name = n.name.empty() ? "node " + std::to_string(i) : n.name;
        out.parent = parent_[i];
        out.has_matrix = n.matrix.size() == 16;
        if (out.has_matrix) out.matrix = glm::make_mat4(n.matrix.data());
        if (n.translation.size() == 3)
            out.translation = glm::dvec3(n.translation[0], n.translation[1], n.translation[2]);
        if (n.rotation.size() == 4)  // file order x, y, z, w
            out.rotation = glm::normalize(glm::dquat(n.rotation[3], n.rotation[0], n.rotation[1], n.rotation[2]));
        if (n.scale.size() == 3) out.scale = glm::dvec3(n.scale[0], n.scale[1], n.scale[2]);
    }
}

void Loader::load_skins() {
    for (size_t i = 0; i < model_.skins.size(); ++i) load_skin(i);
}

// One skin: 1..kMaxJoints distinct joint nodes, and as many finite inverse bind matrices
// (identity when the skin has none).
void Loader::load_skin(size_t index) {
    const tinygltf::Skin& skin = model_.skins[index];
    const std::string name = "skin " + std::to_string(index);
    if (skin.joints.empty()) fail(name + " has no joints");
    if (skin.joints.size() > kMaxJoints) {
        fail(name + " has " + std::to_string(skin.joints.size()) + " joints, over the limit of " +
             std::to_string(kMaxJoints));
    }
    Skin out;
    out.name = skin.name.empty() ? name : skin.name;
    std::set<int> seen;
    for (size_t j = 0; j < skin.joints.size(); ++j) {
        const int node = skin.joints[j];
        if (node < 0 || static_cast<size_t>(node) >= model_.nodes.size())
            fail(name + " joint " + std::to_string(j) + " is not a node (" + std::to_string(node) + ")");
        if (!seen.insert(node).second) fail(name + " lists node " + std::to_string(node) + " twice as a joint");
        out.joints.push_back(node);
    }
    out.inverse_bind.assign(skin.joints.size(), glm::mat4(1.0f));
    if (skin.inverseBindMatrices >= 0) {
        const Accessor a = accessor(skin.inverseBindMatrices, name + " inverseBindMatrices",
                                    {TINYGLTF_TYPE_MAT4, {TINYGLTF_COMPONENT_TYPE_FLOAT}, {}}, kMaxJoints);
        if (a.count < skin.joints.size()) fail(name + " has fewer inverse bind matrices than joints");
        for (size_t j = 0; a.data && j < skin.joints.size(); ++j) {
            const unsigned char* p = a.data + j * a.stride;
            glm::mat4& m = out.inverse_bind[j];
            for (int k = 0; k < 16; ++k) m[k / 4][k % 4] = component_as_float(p + 4 * k, a.component, false);
            for (int k = 0; k < 16; ++k)
                if (!std::isfinite(m[k / 4][k % 4]))
                    fail(name + " inverse bind matrix " + std::to_string(j) + " is not finite");
        }
    }
    scene_.skins.push_back(std::move(out));
}

}  // namespace wc::gltf
