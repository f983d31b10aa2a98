// glTF 2.0 loading (.gltf and .glb) through tinygltf 2.7, with every value the renderer relies
// on checked here, because tinygltf parses but does not validate ranges or graphs.
//
// Decisions:
// - Primitives of mode TRIANGLES are drawn; TRIANGLE_STRIP and TRIANGLE_FAN are converted to
//   lists; POINTS and LINE* are skipped, counted and reported once on stderr. A scene with no
//   drawable triangle is an error.
// - One wc::Mesh per (glTF primitive, skin) reached from the scene, one Instance per node.
// - Skins (JOINTS_0/WEIGHTS_0 and JOINTS_1/WEIGHTS_1: up to 8 influences, weights normalized)
//   and animations (translation, rotation and scale channels; LINEAR, STEP, CUBICSPLINE) are
//   kept in the Scene; pose_scene (engine/scene/animation.h) poses it, here in the rest pose
//   (each node at its default TRS). The bind-pose positions stay the noise domain. The skinned
//   node's own transform is ignored (glTF rule). Morph targets and their weights channels are
//   not applied (a warning says so).
// - A primitive without a material gets a glTF default material appended to Scene::materials.
// - Only images used as some material's baseColorTexture are read and decoded; the others are
//   never opened.
// - A primitive without NORMAL is flat shaded (glTF rule): its corners are unwelded and take
//   their face's normal. Normals in the file are normalized; zero-length ones become +Z.
// - NaN in attribute data is kept (the rasterizer drops those triangles).
// - alphaMode is ignored: every material is drawn opaque (a warning says so).
// - Limits: 1 GiB per file, 2^27 vertices and 2^27 indices in the whole scene, node depth 256,
//   images up to 16384 pixels a side and 16 Mpx.
// - File access is confined to the scene file's folder (engine/core/fs_guard.h).
//
// The loader runs in this order, one section per file: prescan.cpp (the bytes and the JSON,
// checked before tinygltf sees them), tinygltf_io.cpp (tinygltf behind the folder guard),
// nodes.cpp (the node graph and world matrices), materials.cpp (materials and base colour
// textures), traversal.cpp (the scene's nodes: instances, camera, lights, probes, extras), which
// builds meshes.cpp's primitives through accessors.cpp. loader_internal.h declares them.
#include "engine/gltf/gltf_loader.h"
#include "engine/gltf/loader_internal.h"

#include "engine/core/error.h"
#include "engine/scene/animation.h"

#include <cstdio>

namespace wc {

namespace gltf {

Scene Loader::run() {
    read_scene_file();
    prescan();
    load_with_tinygltf();
    scene_.source = path_;
    check_nodes();
    load_nodes();
    load_skins();
    load_materials();
    traverse();
    load_animations();
    read_scene_extras();
    finish();
    pose_scene(scene_, -1, 0.0);  // the rest pose: skinned meshes get their posed vertices
    return std::move(scene_);
}

void Loader::fail(const std::string& problem) const { wc::fail(path_ + ": " + problem); }

void Loader::warn(const std::string& problem) {
    if (warned_.insert(problem).second)
        std::fprintf(stderr, "wetcloth: warning: %s: %s\n", path_.c_str(), problem.c_str());
}

}  // namespace gltf

Scene load_gltf(const std::string& path) { return gltf::Loader(path).run(); }

}  // namespace wc
