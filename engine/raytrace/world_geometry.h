// The scene in world space for Embree, built one way for its two ray casters: the probe baker
// (engine/probe, in float, as the rasterizer shades) and the reference (engine/reference, in
// double, its hits redone in double). Static meshes go through their instance's world matrix
// and scene.h's normal_matrix, skinned meshes are already posed in world space (identity), as
// the rasterizer's vertex stage takes them; triangles with an unusable vertex are left out.
// The Embree scene holds the positions in float; its geometry id is the instance index.
#pragma once

#include "engine/raytrace/embree_device.h"
#include "engine/scene/scene.h"

#include <embree3/rtcore.h>
#include <glm/vec3.hpp>

#include <cstdint>
#include <vector>

namespace wc {

// What makes a vertex unusable, so that its triangles are left out. Position: a world position
// that is non-finite or past float's range (Embree cannot hold it). Shading: that, or a
// non-finite world normal, object-space position or uv, as the rasterizer's vertex stage drops
// them (engine/pipeline/front_end.cpp) and the reference must see what the rasterizer draws.
enum class VertexRule { Position, Shading };

// One instance in world space, in Real (float or double).
template <typename Real>
struct WorldInstance {
    using Vec3 = glm::vec<3, Real, glm::defaultp>;
    const Mesh* mesh = nullptr;  // null: the instance names no mesh
    const Material* material = nullptr;
    std::vector<Vec3> position;      // world space
    std::vector<Vec3> normal;        // normal matrix applied, not normalized
    std::vector<uint32_t> triangle;  // Embree primitive id -> mesh triangle

    // The mesh's three vertex indices of Embree primitive `prim`.
    const uint32_t* corners(unsigned prim) const { return &mesh->indices[3 * size_t(triangle[prim])]; }
};

template <typename Real>
using WorldGeometry = std::vector<WorldInstance<Real>>;  // by Scene::instances index

// Every instance of `scene` in world space. Throws wc::Error for a mesh whose material index is
// out of range.
template <typename Real>
WorldGeometry<Real> build_world_geometry(const Scene& scene, VertexRule rule);

// An Embree scene of world geometry (robust, high build quality): one triangle geometry per
// instance with triangles, its id the instance index, its user data the WorldInstance (which
// must outlive the scene). Rays see the back faces of single-sided materials not at all
// (an intersect filter, the rasterizer's culling); occlusion rays see every face. Embree errors
// become wc::Error through `device`.
class EmbreeScene {
public:
    EmbreeScene() = default;
    template <typename Real>
    EmbreeScene(EmbreeDevice& device, const WorldGeometry<Real>& world);
    ~EmbreeScene();
    EmbreeScene(EmbreeScene&& other) noexcept : scene_(other.scene_) { other.scene_ = nullptr; }
    EmbreeScene& operator=(EmbreeScene&& other) noexcept;
    EmbreeScene(const EmbreeScene&) = delete;
    EmbreeScene& operator=(const EmbreeScene&) = delete;

    RTCScene get() const { return scene_; }

private:
    RTCScene scene_ = nullptr;
};

}  // namespace wc
