#include "engine/scene/scene.h"

#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/matrix_inverse.hpp>
#include <glm/mat4x4.hpp>

#include <algorithm>
#include <cmath>

namespace wc {

glm::dmat3 normal_matrix(const glm::mat4& world) {
    const glm::dmat3 inverse_transpose = glm::inverseTranspose(glm::dmat3(glm::mat3(world)));
    double largest = 0.0;
    for (int c = 0; c < 3; ++c)
        for (int r = 0; r < 3; ++r) largest = std::max(largest, std::fabs(inverse_transpose[c][r]));
    return largest > 0.0 ? inverse_transpose / largest : inverse_transpose;
}

namespace {

bool finite(const glm::vec3& p) { return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z); }

void grow(Bounds& b, const glm::vec3& p) {
    // Vertices with NaN or infinity are dropped by the rasterizer, so they do not count here.
    if (!finite(p)) return;
    b.min = glm::min(b.min, p);
    b.max = glm::max(b.max, p);
}

}  // namespace

Bounds Scene::world_bounds() const {
    Bounds b;
    for (const Instance& instance : instances) {
        if (instance.mesh < 0 || static_cast<size_t>(instance.mesh) >= meshes.size()) continue;
        const Mesh& mesh = meshes[static_cast<size_t>(instance.mesh)];
        if (!mesh.posed_positions.empty()) {
            for (const glm::vec3& p : mesh.posed_positions) grow(b, p);
        } else {
            for (const glm::vec3& p : mesh.positions) grow(b, glm::vec3(instance.world * glm::vec4(p, 1.0f)));
        }
    }
    return b;
}

Camera frame_scene_bounds(const Scene& scene, float aspect) {
    const Bounds b = scene.world_bounds();
    glm::vec3 centre(0.0f);
    float radius = 1.0f;
    if (!b.empty()) {
        centre = 0.5f * (b.min + b.max);
        radius = std::max(0.5f * glm::length(b.max - b.min), 1e-3f);
    }
    if (!(aspect > 0.0f) || !std::isfinite(aspect)) aspect = 1.0f;

    Camera camera;
    camera.present = true;
    camera.yfov = 0.75f;
    camera.aspect = aspect;
    // The bounding sphere fits the narrower of the two half-angles with a 10% margin.
    const float half_y = 0.5f * camera.yfov;
    const float half_x = std::atan(std::tan(half_y) * aspect);
    const float half = std::min(half_y, half_x);
    const float distance = 1.1f * radius / std::sin(half);
    // A 3/4 view from the front right, above the subject.
    const glm::vec3 direction = glm::normalize(glm::vec3(0.6f, 0.45f, 1.0f));
    const glm::vec3 eye = centre + direction * distance;
    camera.world = glm::inverse(glm::lookAt(eye, centre, glm::vec3(0.0f, 1.0f, 0.0f)));
    camera.znear = std::max(0.5f * (distance - radius), 1e-4f * distance);
    camera.zfar = distance + 2.0f * radius;
    return camera;
}

}  // namespace wc
