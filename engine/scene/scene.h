// The scene the pipeline draws: meshes in object space, materials, textures, instances,
// camera, lights. Loaded from glTF 2.0 (gltf_loader.cpp) or made in code (default_scene.cpp).
#pragma once

#include "engine/scene/animation.h"
#include "engine/scene/rain.h"
#include "engine/scene/texture.h"
#include "wetcloth/material/wet_params.h"

#include <glm/mat3x3.hpp>
#include <glm/mat4x4.hpp>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace wc {

struct Material {
    std::string name;
    glm::vec4 base_color_factor{1.0f};  // linear
    TextureRef base_color;              // texture == -1: none
    float roughness = 1.0f;             // glTF roughnessFactor (dry materials)
    float metallic = 0.0f;              // read for the record; the spec's BRDF is dielectric
    float specular = 0.5f;              // S of dry materials (spec 2.3: S = 0.5, F0 = 0.04)
    bool double_sided = false;
    bool wet = false;  // material.extras.wet_cloth present
    WetParams wet_params;
};

// One glTF TRIANGLES primitive, as an indexed triangle list in object space.
struct Mesh {
    std::string name;
    std::vector<glm::vec3> positions;  // object space: also the noise domain p (spec "Inputs")
    std::vector<glm::vec3> normals;    // same count as positions (computed when the file has none)
    std::vector<glm::vec2> uvs;        // TEXCOORD_0; zeros when the file has none
    std::vector<uint32_t> indices;     // 3 per triangle, all < positions.size()
    int material = 0;                  // index into Scene::materials (always valid)
    bool normals_computed = false;
    // Skinned meshes as pose_scene last posed them: world-space positions and normals, with the
    // bind-pose `positions` kept as the noise domain. Empty for unskinned meshes.
    std::vector<glm::vec3> posed_positions, posed_normals;
    // Skinned meshes: Scene::skins index (-1: none) and `influences` (4 or 8) joints and
    // weights per vertex, influence-major (entry k * positions.size() + v); weights sum to 1.
    int skin = -1;
    int influences = 0;
    std::vector<int32_t> skin_joints;
    std::vector<float> skin_weights;
};

struct Instance {
    int mesh = 0;
    glm::mat4 world{1.0f};  // object -> world; identity (and unused) for posed meshes
    std::string node_name;
    int node = -1;  // Scene::nodes index pose_scene takes `world` from (-1: fixed)
};

// Takes an instance's object-space normals to world space: the inverse transpose of world's
// upper 3x3, in double, rescaled to a largest element of 1. Normals are normalized after it,
// and the float inverse of an instance scaled by 1e-20 (determinant 1e-60) would overflow.
glm::dmat3 normal_matrix(const glm::mat4& world);

struct Camera {
    bool present = false;   // false: frame the scene bounds (frame_scene_bounds)
    glm::mat4 world{1.0f};  // camera -> world (the node's world matrix)
    float yfov = 0.75f;     // radians
    float znear = 0.05f;
    float zfar = 0.0f;    // 0: infinite projection
    float aspect = 0.0f;  // 0: take it from the image size
    int node = -1;        // Scene::nodes index pose_scene takes `world` from (-1: fixed)
};

struct DirectionalLight {
    glm::vec3 to_light{0.0f, 1.0f, 0.0f};  // unit vector towards the light (-travel direction)
    glm::vec3 irradiance{1.0f};            // colour x intensity (lux treated as irradiance E)
};

// A glTF node with extras.reflection_probe = {"extent": [x, y, z]}: a probe captured at the
// node's world position, its parallax box the axis-aligned box of that full size centred there.
struct ProbeNode {
    std::string name;
    glm::vec3 position{0.0f};
    glm::vec3 extent{0.0f};
};

struct Bounds {
    glm::vec3 min{1e30f}, max{-1e30f};
    bool empty() const { return min.x > max.x; }
};

struct Scene {
    std::string source;  // the file it came from, or "<built-in>"
    std::vector<Mesh> meshes;
    std::vector<Material> materials;
    std::vector<Texture> textures;
    std::vector<Instance> instances;
    Camera camera;
    std::vector<DirectionalLight> lights;
    glm::vec3 ambient_radiance{0.0f};  // scene extras.ambient_radiance
    float exposure = 1.0f;             // scene extras.exposure
    std::optional<double> time;        // extras.wet_cloth.time of the first wet material
    std::vector<ProbeNode> probes;     // reflection probe nodes (engine/probe/probe.h places defaults)
    std::vector<SceneNode> nodes;      // every glTF node (pose_scene's hierarchy); empty for built-in scenes
    std::vector<Skin> skins;
    std::vector<Animation> animations;
    RainParams rain;  // root extras.rain (README "Rain"); enabled false: no rain

    Bounds world_bounds() const;
};

// The built-in default scene (no files): cloth draped on a form, a ground, a sun and ambient.
// `cloth_quads` sets the cloth grid's quads per side (the same shape at any tessellation, for
// the triangle-count scaling benchmark); 1..kMaxClothQuads, else wc::Error.
inline constexpr int kDefaultClothQuads = 160;
inline constexpr int kMaxClothQuads = 2048;
Scene make_default_scene(int cloth_quads = kDefaultClothQuads);

// A camera that frames the world bounds of the scene for the given aspect ratio.
Camera frame_scene_bounds(const Scene& scene, float aspect);

}  // namespace wc
