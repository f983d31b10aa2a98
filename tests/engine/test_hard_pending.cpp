// Hard cases that fail today because of the pipeline or the rasterizer (engine/pipeline.cpp,
// engine/raster.cpp), which are being rewritten by their owner: each test states the input, what
// happens and what should happen (issue 7). Move a test to test_hard_render.cpp once it passes.
#include "engine/pipeline.h"
#include "engine/scene.h"

#include <catch2/catch.hpp>

#include <glm/geometric.hpp>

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

wc::Frame render(const wc::Scene& scene, int width, int height) {
    wc::Renderer renderer(scene);
    wc::RenderSettings settings;
    settings.width = width;
    settings.height = height;
    settings.threads = 1;
    wc::Frame frame;
    renderer.render(settings, frame);
    return frame;
}

}  // namespace

// Input: a quad on z = -1 of half-size 1e10 (two triangles, 2.5e10 times the visible height),
// 64x48. Observed: 1536 of 3072 pixels covered; one triangle of the quad is lost: clipping it
// against the guard band in float puts the new vertices ~1e3 guard-band units off the plane
// (rounding of in + t (out - in) with |out - in| ~ 5e10), so setup_triangle's |sx| < 65536
// check rejects it. From half-size 1e10 on (1e9 still works). Expected: every pixel covered
// exactly once (or, past a documented coordinate limit, a clear refusal counted somewhere).
TEST_CASE("pending: quads 1e10 to 1e30 times the screen cover every pixel exactly once", "[hard][pending][clip]") {
    for (float half : {1e10f, 1e12f, 1e30f}) {
        const wc::Scene scene =
            scene_with({{-half, -half, -1}, {half, -half, -1}, {half, half, -1}, {-half, half, -1}}, {0, 1, 2, 0, 2, 3},
                       std::vector<glm::vec3>(4, glm::vec3(0, 0, 1)), std::vector<glm::vec2>(4, glm::vec2(0.5f)));
        const wc::Frame f = render(scene, 64, 48);
        INFO("half-size " << half);
        CHECK(f.counters.covered_pixels == 64u * 48u);
        CHECK(f.counters.shaded_pixels == 64u * 48u);
    }
}

// Input: two triangles side by side; one vertex of the second has a NaN normal (or a NaN uv).
// Observed: the triangle is drawn (the kernels fall back to n = v for its whole area, or to
// noise 0 for the mask) and triangles_nonfinite is 0. Expected (issue 7): a triangle with a
// NaN or infinite vertex attribute is dropped and counted in FrameCounters::triangles_nonfinite,
// like a NaN position, and the rest of the frame renders.
TEST_CASE("pending: a NaN normal or uv drops its triangle and counts it as non-finite", "[hard][pending][nonfinite]") {
    const std::vector<glm::vec3> pos = {{-0.3f, -0.2f, -1}, {0.0f, -0.2f, -1}, {-0.15f, 0.2f, -1}, {0.3f, -0.2f, -1}, {0.15f, 0.2f, -1}};
    const std::vector<uint32_t> idx = {0, 1, 2, 1, 3, 4};
    const std::vector<glm::vec3> normals(5, glm::vec3(0, 0, 1));
    const std::vector<glm::vec2> uvs = {{0, 0}, {1, 0}, {0.5f, 1}, {0, 0}, {1, 1}};
    const wc::Frame clean = render(scene_with(pos, idx, normals, uvs), 64, 48);
    // The first triangle alone: what the frame should show when the second is dropped.
    const wc::Frame first = render(scene_with(pos, {0, 1, 2}, normals, uvs), 64, 48);
    REQUIRE(first.counters.shaded_pixels > 0);
    REQUIRE(clean.counters.shaded_pixels > first.counters.shaded_pixels);
    for (int which = 0; which < 4; ++which) {
        std::vector<glm::vec3> n = normals;
        std::vector<glm::vec2> t = uvs;
        const char* what[] = {"NaN normal", "infinite normal", "NaN uv", "infinite uv"};
        if (which == 0) n[3].x = kNaN;
        if (which == 1) n[3].z = std::numeric_limits<float>::infinity();
        if (which == 2) t[4].y = kNaN;
        if (which == 3) t[4].x = -std::numeric_limits<float>::infinity();
        const wc::Frame f = render(scene_with(pos, idx, n, t), 64, 48);
        INFO(what[which]);
        for (float x : f.rgb) REQUIRE(std::isfinite(x));
        CHECK(f.counters.triangles_nonfinite == 1);
        CHECK(f.counters.shaded_pixels == first.counters.shaded_pixels);
        size_t differ = 0;
        for (size_t i = 0; i < f.rgb.size(); ++i) differ += f.rgb[i] != first.rgb[i];
        CHECK(differ == 0);
    }
}
