// The scene's node hierarchy, skins and glTF animations, and posing: every node's transform at
// one animation time, the instances' world matrices and the skinned meshes' vertices from it
// (glTF 2.0, sections "Transformations", "Skins" and "Animations").
#pragma once

#include <glm/gtc/quaternion.hpp>
#include <glm/mat4x4.hpp>
#include <glm/vec3.hpp>

#include <cstdint>
#include <string>
#include <vector>

namespace wc {

struct Scene;

// A glTF node's rest transform, as the file gives it: a matrix, or translation, rotation
// (unit quaternion) and scale, which animation channels replace one property at a time.
struct SceneNode {
    std::string name;
    int parent = -1;
    bool has_matrix = false;  // a matrix node is never animated (glTF: channels target TRS nodes)
    glm::dmat4 matrix{1.0};
    glm::dvec3 translation{0.0};
    glm::dquat rotation{1.0, 0.0, 0.0, 0.0};
    glm::dvec3 scale{1.0};
};

struct Skin {
    std::string name;
    std::vector<int> joints;              // node indices
    std::vector<glm::mat4> inverse_bind;  // one per joint (identity when the file has none)
};

enum class Interpolation { Linear, Step, CubicSpline };
enum class AnimatedPath { Translation, Rotation, Scale };

// One sampler: key times (strictly increasing, finite) and key values, 3 or 4 floats a key
// (rotations are x, y, z, w); CUBICSPLINE keys are (in-tangent, value, out-tangent) triples.
struct AnimationSampler {
    Interpolation interpolation = Interpolation::Linear;
    int components = 3;
    std::vector<float> times;
    std::vector<float> values;
};

struct AnimationChannel {
    int node = 0;
    AnimatedPath path = AnimatedPath::Translation;
    int sampler = 0;
};

struct Animation {
    std::string name;
    std::vector<AnimationSampler> samplers;
    std::vector<AnimationChannel> channels;
    double start = 0.0, end = 0.0;  // the earliest and latest key time of its samplers
    double duration() const { return end - start; }
};

// The sampler's value at `seconds`, clamped to its first and last keys (glTF 2.0 "Animations",
// Appendix C: LINEAR lerps, or slerps rotations along the shorter arc; STEP holds; CUBICSPLINE
// is the cubic Hermite spline of the keys and their tangents scaled by the key interval).
// Rotations come back as unit quaternions (x, y, z, w in out[0..3]).
void sample_animation(const AnimationSampler& sampler, double seconds, float* out);

// An animation of `scene` chosen by name or by index ("0", "1", ...); wc::Error naming the
// scene's file and the animations it has when there is none such.
int find_animation(const Scene& scene, const std::string& name_or_index);

// What posing costs, for the profile: node transforms and skinning, and the vertices skinned.
struct PoseTimings {
    double nodes_ms = 0.0, skinning_ms = 0.0;
    uint64_t skinned_vertices = 0;
};

// Poses the scene: every node at `animation`'s value at `seconds` (animation -1: the rest
// pose), the instances' world matrices from them, and each skinned mesh's posed_positions and
// posed_normals by linear blend skinning of its bind-pose positions (which stay the noise
// domain). Deterministic; the skinning kernel is the SIMD one unless `reference_kernels`.
PoseTimings pose_scene(Scene& scene, int animation, double seconds, bool reference_kernels = false);

}  // namespace wc
