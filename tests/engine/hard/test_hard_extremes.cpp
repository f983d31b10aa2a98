// Coordinate extremes of the whole frame, found by the hard-case tests and fixed since (both
// cases pass): quads 1e10 to 1e30 times the screen are covered exactly once while the clipped
// vertices can still be placed to 1/256 px (up to 2^42 times w) and refused and counted beyond
// it (triangles_out_of_range); instances scaled by 1e-20 and 1e20 keep finite normals and shade
// like scale 1. The comment above each test gives its input and the failure it once showed.
#include "engine/pipeline/pipeline.h"
#include "engine/scene/scene.h"
#include "tests/support.h"

#include <catch2/catch.hpp>

#include <glm/geometric.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

namespace {

const float kNaN = std::numeric_limits<float>::quiet_NaN();

// The camera at the origin looking down -Z; one double-sided wet material.
wc::Scene scene_with(std::vector<glm::vec3> positions, std::vector<uint32_t> indices, std::vector<glm::vec3> normals,
                     std::vector<glm::vec2> uvs) {
    wc::Scene scene;
    scene.source = "<pending test>";
    wc::Material m;
    m.wet = true;
    m.double_sided = true;
    scene.materials = {m};
    scene.camera.present = true;
    scene.camera.yfov = 0.75f;
    scene.camera.znear = 0.05f;
    wc::DirectionalLight sun;
    sun.to_light = glm::normalize(glm::vec3(0.3f, 0.5f, 1.0f));
    sun.irradiance = glm::vec3(3.0f);
    scene.lights = {sun};
    scene.ambient_radiance = glm::vec3(0.2f);
    wc::Mesh mesh;
    mesh.positions = std::move(positions);
    mesh.normals = std::move(normals);
    mesh.uvs = std::move(uvs);
    mesh.indices = std::move(indices);
    scene.meshes = {mesh};
    scene.instances = {wc::Instance{}};
    return scene;
}

// One thread, the default time (tests/support.h).
wc::Frame render(const wc::Scene& scene, int width, int height) {
    return wc::test::render(scene, width, height, wc::RenderSettings{}.time, 1);
}

}  // namespace

// A quad on z = -1 of half-size 1e10 to 1e30 (two triangles), 64x48. Up to kMaxClipRatio
// (2^42 times w) the guard-band clipping places the clipped vertices exactly and every pixel is
// covered once; past it, interpolation in double between vertices ~1e20 apart cannot, and the
// triangles are refused and counted instead of being drawn wrong (half the screen missing, as
// at 8bf3ab0 for 1e10 and at 6a4583e for 1e20).
TEST_CASE("hard: quads 1e10 to 1e30 times the screen are covered exactly once or refused and counted", "[hard][clip]") {
    for (float half : {1e10f, 1e12f, 1e20f, 1e30f}) {
        const wc::Scene scene = scene_with({{-half, -half, -1}, {half, -half, -1}, {half, half, -1}, {-half, half, -1}},
                                           {0, 1, 2, 0, 2, 3}, std::vector<glm::vec3>(4, glm::vec3(0, 0, 1)),
                                           std::vector<glm::vec2>(4, glm::vec2(0.5f)));
        const wc::Frame f = render(scene, 64, 48);
        INFO("half-size " << half);
        if (half <= 1e12f) {
            CHECK(f.counters.triangles_out_of_range == 0);
            CHECK(f.counters.covered_pixels == 64u * 48u);
            CHECK(f.counters.shaded_pixels == 64u * 48u);
        } else {
            CHECK(f.counters.triangles_out_of_range == 2);
            CHECK(f.counters.covered_pixels == 0);
        }
    }
}

// Fixed in 03d2931 (normal matrix in double, rescaled).
// Input: a triangle under an instance matrix of uniform scale 1e-20 (its mesh 1e20 times larger,
// so the world triangle is the same) or 1e20 (mesh 1e-20 times smaller), t = 2. Observed:
// nothing is drawn (0 of 1920 pixels, triangles_nonfinite = 1): the normal matrix is
// glm::inverseTranspose(mat3(world)), whose determinant (1e-60 or 1e60) leaves float's range,
// so every world normal is NaN and the vertex stage drops the triangle as non-finite (before
// d572b3e it was drawn with the n = v fallback). Scales up to 1e+-12 are fine
// (test_hard_render.cpp). Expected: any finite invertible world matrix shades like scale 1,
// e.g. with the cofactor matrix (no division by the determinant) or a matrix normalized first.
TEST_CASE("hard: instance scales of 1e-20 and 1e20 shade like scale 1", "[hard][normals]") {
    const auto frame_at_scale = [](float s) {
        const float inv = 1.0f / s;
        wc::Scene scene = scene_with({{-2 * inv, -2 * inv, -inv}, {2 * inv, -2 * inv, -inv}, {0, 2 * inv, -inv}},
                                     {0, 1, 2},
                                     {glm::normalize(glm::vec3(0.3f, -0.2f, 1.0f)), glm::vec3(0, 0, 1),
                                      glm::normalize(glm::vec3(-0.2f, 0.1f, 1.0f))},
                                     {{0, 0}, {1, 0}, {0.5f, 1}});
        scene.instances[0].world = glm::mat4(glm::mat3(s));
        wc::Renderer renderer(scene);
        wc::RenderSettings settings;
        settings.width = 48, settings.height = 40, settings.threads = 1, settings.time = 2.0;
        wc::Frame frame;
        renderer.render(settings, frame);
        return frame;
    };
    const wc::Frame one = frame_at_scale(1.0f);
    for (float s : {1e-20f, 1e20f}) {
        const wc::Frame f = frame_at_scale(s);
        INFO("instance scale " << s);
        CHECK(f.counters.triangles_nonfinite == 0);
        CHECK(f.counters.shaded_pixels == one.counters.shaded_pixels);
        if (f.counters.shaded_pixels != one.counters.shaded_pixels) continue;
        double worst = 0.0;
        for (size_t i = 0; i < f.rgb.size(); ++i)
            worst = std::max(worst, std::fabs(double(f.rgb[i]) - one.rgb[i]) / (1e-3 + std::fabs(double(one.rgb[i]))));
        CHECK(worst < 1e-3);
    }
}
