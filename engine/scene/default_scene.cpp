// The built-in scene: a 2 m square of wet cotton draped over a sphere on a ground plane, seen
// from the bench camera under a sun and a cool ambient. Everything is made in code.
#include "engine/core/error.h"
#include "engine/scene/scene.h"

#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/quaternion.hpp>

#include <algorithm>
#include <cmath>
#include <string>

namespace wc {

namespace {

constexpr float kPi = 3.14159265358979f;

// The form under the cloth, and how the cloth hangs from it (metres).
constexpr glm::vec3 kFormCentre{0.0f, 0.08f, 0.0f};
constexpr float kFormRadius = 0.55f;
constexpr float kClearance = 0.015f;   // cloth thickness above the form
constexpr float kContact = 0.30f;      // radius where the cloth leaves the form
constexpr float kSettle = 0.98f;       // radius where it reaches the ground
constexpr float kGroundRest = 0.004f;  // height of cloth lying on the ground

float smoothstep(float e0, float e1, float x) {
    const float t = std::clamp((x - e0) / (e1 - e0), 0.0f, 1.0f);
    return t * t * (3.0f - 2.0f * t);
}

// Cloth height over the ground at (x, z): on the form near the centre, then a monotone cubic
// fall to the ground that leaves the form tangentially, never inside it, plus folds that
// grow with the distance from the centre and only ever lift the cloth.
float cloth_height(float x, float z) {
    const float r = std::sqrt(x * x + z * z);
    const float hang = kFormRadius + kClearance;
    const float top = kFormCentre.y;
    float h;
    if (r <= kContact) {
        h = top + std::sqrt(hang * hang - r * r);
    } else if (r < kSettle) {
        const float h0 = top + std::sqrt(hang * hang - kContact * kContact);
        const float s0 = -kContact / std::sqrt(hang * hang - kContact * kContact);
        const float span = kSettle - kContact;
        const float t = (r - kContact) / span;
        const float t2 = t * t, t3 = t2 * t;
        h = (2 * t3 - 3 * t2 + 1) * h0 + (t3 - 2 * t2 + t) * span * s0 + (-2 * t3 + 3 * t2) * kGroundRest;
    } else {
        h = kGroundRest;
    }
    if (r < kFormRadius) h = std::max(h, top + std::sqrt(kFormRadius * kFormRadius - r * r) + kClearance);
    h = std::max(h, kGroundRest);

    const float theta = std::atan2(z, x);  // whole-number frequencies keep the folds continuous
    const float a = 0.5f + 0.5f * std::sin(7.0f * theta + 2.5f * r);
    const float b = 0.5f + 0.5f * std::sin(12.0f * theta - 4.0f * r + 1.3f);
    const float amplitude = 0.08f * smoothstep(kContact, 0.8f, r) * (1.0f - 0.6f * smoothstep(0.9f, 1.4f, r));
    return h + amplitude * (0.7f * a * a + 0.3f * b * b);
}

Mesh make_cloth(int quads) {
    const int n = quads, row = n + 1;
    const float step = 2.0f / n;
    Mesh mesh;
    mesh.name = "cloth";
    mesh.positions.resize(static_cast<size_t>(row) * row);
    mesh.uvs.resize(mesh.positions.size());
    mesh.normals.resize(mesh.positions.size());
    std::vector<float> height(mesh.positions.size());
    for (int j = 0; j <= n; ++j) {
        for (int i = 0; i <= n; ++i) {
            const size_t k = static_cast<size_t>(j) * row + i;
            const float x = -1.0f + step * i, z = -1.0f + step * j;
            height[k] = cloth_height(x, z);
            mesh.positions[k] = {x, height[k], z};
            mesh.uvs[k] = {static_cast<float>(i) / n, static_cast<float>(j) / n};
        }
    }
    // Normals of the height field by central differences (one-sided at the border).
    for (int j = 0; j <= n; ++j) {
        for (int i = 0; i <= n; ++i) {
            const int i0 = std::max(i - 1, 0), i1 = std::min(i + 1, n), j0 = std::max(j - 1, 0),
                      j1 = std::min(j + 1, n);
            const float dhdx = (height[static_cast<size_t>(j) * row + i1] - height[static_cast<size_t>(j) * row + i0]) /
                               (step * (i1 - i0));
            const float dhdz = (height[static_cast<size_t>(j1) * row + i] - height[static_cast<size_t>(j0) * row + i]) /
                               (step * (j1 - j0));
            mesh.normals[static_cast<size_t>(j) * row + i] = glm::normalize(glm::vec3(-dhdx, 1.0f, -dhdz));
        }
    }
    // Counter-clockwise seen from above (+Y), the glTF front face.
    mesh.indices.reserve(static_cast<size_t>(n) * n * 6);
    for (int j = 0; j < n; ++j) {
        for (int i = 0; i < n; ++i) {
            const uint32_t a = static_cast<uint32_t>(j * row + i), b = a + 1, c = a + static_cast<uint32_t>(row),
                           d = c + 1;
            mesh.indices.insert(mesh.indices.end(), {a, c, b, b, c, d});
        }
    }
    return mesh;
}

Mesh make_form() {
    const int segments = 64, rings = 32;
    Mesh mesh;
    mesh.name = "form";
    for (int j = 0; j <= rings; ++j) {
        const float phi = kPi * j / rings;
        for (int i = 0; i <= segments; ++i) {
            const float theta = 2.0f * kPi * i / segments;
            const glm::vec3 n(std::sin(phi) * std::cos(theta), std::cos(phi), std::sin(phi) * std::sin(theta));
            mesh.positions.push_back(kFormCentre + kFormRadius * n);
            mesh.normals.push_back(n);
            mesh.uvs.push_back({static_cast<float>(i) / segments, static_cast<float>(j) / rings});
        }
    }
    const uint32_t row = segments + 1;
    for (int j = 0; j < rings; ++j) {
        for (int i = 0; i < segments; ++i) {
            const uint32_t a = static_cast<uint32_t>(j) * row + static_cast<uint32_t>(i), b = a + 1, c = a + row,
                           d = c + 1;
            // Outward-facing counter-clockwise order with this parametrisation; the pole rows
            // lose their zero-area half.
            if (j != 0) mesh.indices.insert(mesh.indices.end(), {a, b, c});
            if (j != rings - 1) mesh.indices.insert(mesh.indices.end(), {b, d, c});
        }
    }
    return mesh;
}

Mesh make_ground() {
    Mesh mesh;
    mesh.name = "ground";
    const float h = 10.0f;
    mesh.positions = {{-h, 0, -h}, {h, 0, -h}, {-h, 0, h}, {h, 0, h}};
    mesh.normals.assign(4, glm::vec3(0, 1, 0));
    mesh.uvs = {{0, 0}, {1, 0}, {0, 1}, {1, 1}};
    mesh.indices = {0, 2, 1, 1, 2, 3};
    return mesh;
}

}  // namespace

Scene make_default_scene(int cloth_quads) {
    if (cloth_quads < 1 || cloth_quads > kMaxClothQuads)
        fail("--grid " + std::to_string(cloth_quads) + ": the cloth grid must have 1.." +
             std::to_string(kMaxClothQuads) + " quads a side");
    Scene scene;
    scene.source = "<built-in>";

    Material cloth;
    cloth.name = "wet_cotton";
    cloth.base_color_factor = {0.10f, 0.22f, 0.62f, 1.0f};  // a saturated blue reads well darkened
    cloth.roughness = 0.9f;
    cloth.metallic = 0.0f;
    cloth.double_sided = true;  // the underside shows where the hem lifts
    cloth.wet = true;
    Material form;
    form.name = "form";
    form.base_color_factor = {0.8f, 0.78f, 0.74f, 1.0f};
    form.roughness = 0.6f;
    Material ground;
    ground.name = "ground";
    ground.base_color_factor = {0.09f, 0.08f, 0.07f, 1.0f};  // dark stone: reads apart from the sky-coloured background
    ground.roughness = 1.0f;
    scene.materials = {cloth, form, ground};

    scene.meshes = {make_cloth(cloth_quads), make_form(), make_ground()};
    for (int i = 0; i < 3; ++i) {
        scene.meshes[static_cast<size_t>(i)].material = i;
        scene.instances.push_back({i, glm::mat4(1.0f), scene.meshes[static_cast<size_t>(i)].name});
    }

    // The bench camera: at (0, 1.55, 2.3), pitched 30 degrees down.
    scene.camera.present = true;
    scene.camera.world = glm::translate(glm::mat4(1.0f), glm::vec3(0.0f, 1.55f, 2.3f)) *
                         glm::mat4_cast(glm::angleAxis(glm::radians(-30.0f), glm::vec3(1.0f, 0.0f, 0.0f)));
    scene.camera.yfov = 0.75f;
    scene.camera.znear = 0.05f;
    scene.camera.zfar = 50.0f;
    scene.camera.aspect = 0.0f;

    DirectionalLight sun;
    sun.to_light = glm::normalize(glm::vec3(0.3f, 0.8f, 0.5f));
    sun.irradiance = 3.0f * glm::vec3(1.0f, 0.97f, 0.92f);
    scene.lights.push_back(sun);
    scene.ambient_radiance = {0.18f, 0.2f, 0.24f};
    scene.exposure = 1.0f;
    scene.time = 0.3;
    return scene;
}

}  // namespace wc
