// Hard cases of the whole frame, with scenes built in code: degenerate, sliver,
// sub-pixel and huge triangles, triangles crossing the near plane, behind the camera and with
// vertices at w ~ 0, zero and non-unit normals, NaN and infinite positions, extreme cameras,
// every wet parameter at its edges, times up to 1e9, and output sizes from 1x1 to the
// 8192x8192 limit. Every frame must be finite, non-negative and under the bound the model's
// clamps give, with counters that add up.
#include "apps/wet_options.h"
#include "engine/core/error.h"
#include "engine/pipeline/pipeline.h"
#include "engine/raster/raster.h"
#include "engine/scene/scene.h"
#include "wetcloth/material/brdf.h"
#include "tests/support.h"

#include <catch2/catch.hpp>

#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <string>
#include <vector>

namespace {

constexpr double kPiD = 3.14159265358979323846;
const float kNaN = std::numeric_limits<float>::quiet_NaN();
const float kInf = std::numeric_limits<float>::infinity();

// A scene made in code: the camera at the origin looking down -Z (yfov 0.75, near 0.05,
// infinite far), one light from behind the camera's right shoulder, ambient 0.2. Material 0 is
// wet cloth (default parameters), material 1 dry; both double sided unless told otherwise.
struct Builder {
    wc::Scene scene;

    Builder() {
        scene.source = "<hard test>";
        wc::Material wet;
        wet.name = "wet";
        wet.wet = true;
        wet.double_sided = true;
        wet.base_color_factor = glm::vec4(0.55f, 0.12f, 0.1f, 1.0f);
        wc::Material dry;
        dry.name = "dry";
        dry.double_sided = true;
        dry.roughness = 0.5f;
        scene.materials = {wet, dry};
        scene.camera.present = true;
        scene.camera.world = glm::mat4(1.0f);
        scene.camera.yfov = 0.75f;
        scene.camera.znear = 0.05f;
        scene.camera.zfar = 0.0f;
        wc::DirectionalLight sun;
        sun.to_light = glm::normalize(glm::vec3(0.3f, 0.5f, 1.0f));
        sun.irradiance = glm::vec3(3.0f, 2.91f, 2.76f);
        scene.lights = {sun};
        scene.ambient_radiance = glm::vec3(0.2f);
    }

    // Adds a mesh and one instance of it. Normals default to +Z, uvs to the xy position.
    int add(std::vector<glm::vec3> positions, std::vector<uint32_t> indices, std::vector<glm::vec3> normals = {},
            std::vector<glm::vec2> uvs = {}, int material = 0, glm::mat4 world = glm::mat4(1.0f)) {
        wc::Mesh mesh;
        mesh.name = "mesh " + std::to_string(scene.meshes.size());
        if (normals.empty()) normals.assign(positions.size(), glm::vec3(0, 0, 1));
        if (uvs.empty())
            for (const glm::vec3& p : positions) uvs.emplace_back(p.x, p.y);
        mesh.positions = std::move(positions);
        mesh.normals = std::move(normals);
        mesh.uvs = std::move(uvs);
        mesh.indices = std::move(indices);
        mesh.material = material;
        scene.meshes.push_back(std::move(mesh));
        wc::Instance instance;
        instance.mesh = int(scene.meshes.size()) - 1;
        instance.world = world;
        scene.instances.push_back(instance);
        return instance.mesh;
    }

    // One triangle, indices 0 1 2.
    int triangle(glm::vec3 a, glm::vec3 b, glm::vec3 c, int material = 0) {
        return add({a, b, c}, {0, 1, 2}, {}, {}, material);
    }
};

uint64_t triangle_count(const wc::Scene& s) {
    uint64_t n = 0;
    for (const wc::Instance& i : s.instances) n += s.meshes[size_t(i.mesh)].indices.size() / 3;
    return n;
}

using wc::test::render;  // tests/support.h

// The largest radiance the analytic model can return for colours in [0, 1]: per light
// E (k_d / pi + k_s D_max V_max) with D_max = 1.07 / (pi a^2), V n.l <= 0.5 / a at the alpha floor,
// plus the ambient (README "Clamps of the model").
double radiance_bound(const wc::Scene& scene) {
    double k_d = 1.0, k_s = 1.0;
    for (const wc::Material& m : scene.materials)
        if (m.wet) k_d = std::max(k_d, double(m.wet_params.k_d)), k_s = std::max(k_s, double(m.wet_params.k_s));
    const double a = wc::kMinGgxAlpha;
    const double lobe = 1.07 / (kPiD * a * a) * (0.5 / a);  // 1.07: float rounding of d near n.h = 1
    double bound = 0.0;
    for (const wc::DirectionalLight& l : scene.lights)
        bound += std::max({l.irradiance.x, l.irradiance.y, l.irradiance.z}) * (k_d / kPiD + k_s * lobe);
    if (scene.lights.empty()) bound += 3.0 * (k_d / kPiD + k_s * lobe);  // the default sun
    const glm::vec3 la = scene.ambient_radiance;
    return bound + std::max({la.x, la.y, la.z, 0.24f});
}

// Every pixel finite, non-negative and bounded; counters consistent with each other.
void require_sane(const wc::Frame& frame, const wc::Scene& scene, const std::string& what) {
    INFO(what);
    REQUIRE(frame.rgb.size() == size_t(frame.width) * size_t(frame.height) * 3);
    const double bound = radiance_bound(scene);
    for (size_t i = 0; i < frame.rgb.size(); ++i) {
        const float x = frame.rgb[i];
        if (!(std::isfinite(x) && x >= 0.0f && x <= bound))
            FAIL(what << ": pixel " << i / 3 << " channel " << i % 3 << " is " << x << " (bound " << bound << ")");
    }
    const wc::FrameCounters& c = frame.counters;
    REQUIRE(c.triangles_in == triangle_count(scene));
    REQUIRE(c.triangles_nonfinite <= c.triangles_in);
    REQUIRE(c.shaded_pixels <= uint64_t(frame.width) * uint64_t(frame.height));
    REQUIRE(c.covered_pixels >= c.shaded_pixels);
    REQUIRE(c.wet_pixels <= c.wet_material_pixels);
    REQUIRE(c.wet_material_pixels <= c.shaded_pixels);
    REQUIRE(c.triangles_setup + c.triangles_culled + c.triangles_nonfinite + c.triangles_out_of_range >=
            c.triangles_in);
}

// Whether pixel p differs from the background (the flat ambient colour).
bool drawn(const wc::Frame& frame, const wc::Scene& scene, size_t p) {
    return frame.rgb[3 * p] != scene.ambient_radiance.x || frame.rgb[3 * p + 1] != scene.ambient_radiance.y ||
           frame.rgb[3 * p + 2] != scene.ambient_radiance.z;
}

uint64_t drawn_pixels(const wc::Frame& frame, const wc::Scene& scene) {
    uint64_t n = 0;
    for (size_t p = 0; p < frame.rgb.size() / 3; ++p) n += drawn(frame, scene, p);
    return n;
}

// The point on the z = -depth plane seen at pixel centre (px, py) of a width x height image.
glm::vec3 at_pixel(double px, double py, int width, int height, float depth = 1.0f, float yfov = 0.75f) {
    const double t = std::tan(0.5 * yfov), aspect = double(width) / height;
    const double nx = 2.0 * px / width - 1.0, ny = 1.0 - 2.0 * py / height;
    return {float(nx * t * aspect * depth), float(ny * t * depth), -depth};
}

// A quad on z = -1 spanning `half` units each way from the view axis (two triangles).
void quad(Builder& b, float half, int material = 0, float depth = 1.0f) {
    b.add({{-half, -half, -depth}, {half, -half, -depth}, {half, half, -depth}, {-half, half, -depth}},
          {0, 1, 2, 0, 2, 3}, {}, {}, material);
}

}  // namespace

TEST_CASE("hard: degenerate and repeated-vertex triangles draw nothing and break nothing", "[hard][render][geometry]") {
    Builder b;
    const glm::vec3 p0(-0.2f, -0.1f, -1.0f), p1(0.2f, -0.1f, -1.0f), p2(0.0f, 0.2f, -1.0f);
    b.add({p0, p1, p2, {0.4f, -0.1f, -1.0f}, {-0.1f, 0.05f, -1.0f}}, {0, 0, 1,  // repeated vertex
                                                                      2, 2, 2,  // one point three times
                                                                      0, 1, 3,  // collinear: zero area
                                                                      0, 3, 1,  // collinear, other order
                                                                      4, 4, 0});
    // Distinct but closer than the 1/256 px snapping: zero area after setup.
    const glm::vec3 q = at_pixel(20.5, 20.5, 64, 64);
    b.add({q, q + glm::vec3(1e-7f, 0, 0), q + glm::vec3(0, 1e-7f, 0)}, {0, 1, 2});
    const wc::Frame f = render(b.scene, 64, 64);
    require_sane(f, b.scene, "degenerate");
    CHECK(f.counters.triangles_in == 6);
    CHECK(f.counters.shaded_pixels == 0);
    CHECK(f.counters.covered_pixels == 0);
    CHECK(f.counters.triangles_culled == 6);
    CHECK(drawn_pixels(f, b.scene) == 0);
}

TEST_CASE("hard: slivers and sub-pixel triangles stay finite and cover at most their pixel centres",
          "[hard][render][geometry]") {
    const int w = 96, h = 80;
    Builder b;
    // Slivers from 1e-4 px to 0.6 px wide across the whole image, at every angle.
    std::mt19937 rng(3);
    std::uniform_real_distribution<double> px(0.0, w), py(0.0, h), angle(0.0, 2.0 * kPiD), width(1e-4, 0.6);
    std::vector<glm::vec3> pos;
    std::vector<uint32_t> idx;
    for (int k = 0; k < 200; ++k) {
        const double a = angle(rng), cx = px(rng), cy = py(rng), hw = width(rng);
        const double dx = std::cos(a) * 200.0, dy = std::sin(a) * 200.0, nx = -std::sin(a) * hw, ny = std::cos(a) * hw;
        const uint32_t base = uint32_t(pos.size());
        pos.push_back(at_pixel(cx - dx, cy - dy, w, h));
        pos.push_back(at_pixel(cx + dx + nx, cy + dy + ny, w, h));
        pos.push_back(at_pixel(cx + dx - nx, cy + dy - ny, w, h));
        idx.insert(idx.end(), {base, base + 1, base + 2});
    }
    b.add(pos, idx);
    // 5000 sub-pixel triangles (bounds below 0.9 px a side: at most one pixel centre each).
    pos.clear(), idx.clear();
    std::uniform_real_distribution<double> tiny(-0.45, 0.45);
    for (int k = 0; k < 5000; ++k) {
        const double cx = px(rng), cy = py(rng);
        const uint32_t base = uint32_t(pos.size());
        for (int v = 0; v < 3; ++v) pos.push_back(at_pixel(cx + tiny(rng), cy + tiny(rng), w, h, 1.5f));
        idx.insert(idx.end(), {base, base + 1, base + 2});
    }
    const int tiny_mesh = b.add(pos, idx, {}, {}, 1);
    const wc::Frame f = render(b.scene, w, h);
    require_sane(f, b.scene, "slivers and sub-pixel triangles");
    CHECK(f.counters.shaded_pixels > 0);

    // The sub-pixel ones alone: each covers at most one pixel centre, and some cover one.
    Builder only;
    only.add(b.scene.meshes[size_t(tiny_mesh)].positions, b.scene.meshes[size_t(tiny_mesh)].indices, {}, {}, 1);
    const wc::Frame g = render(only.scene, w, h);
    require_sane(g, only.scene, "sub-pixel triangles");
    CHECK(g.counters.covered_pixels <= 5000);
    CHECK(g.counters.covered_pixels > 100);
}

TEST_CASE("hard: triangles thousands of times larger than the screen cover every pixel exactly once",
          "[hard][render][geometry][clip]") {
    // Half-size 0.4 units at depth 1 is about the screen; 1e3 and 1e9 are 2500 and 2.5e9
    // screens, far past the guard band (larger ones: tests/engine/test_hard_pending.cpp).
    for (float half : {2.0f, 1e3f, 1e6f, 1e9f}) {
        for (auto [w, h] : {std::pair{64, 64}, std::pair{131, 77}}) {
            Builder b;
            quad(b, half);
            const wc::Frame f = render(b.scene, w, h);
            const std::string what =
                "quad of half-size " + std::to_string(half) + " at " + std::to_string(w) + "x" + std::to_string(h);
            require_sane(f, b.scene, what);
            INFO(what);
            CHECK(f.counters.triangles_nonfinite == 0);
            CHECK(f.counters.shaded_pixels == uint64_t(w) * h);
            CHECK(f.counters.covered_pixels == uint64_t(w) * h);  // the clipped fan overlaps nowhere
            if (half >= 1e3f) CHECK(f.counters.triangles_clipped == 2);
        }
    }
    // A single triangle reaching 1e30 in one corner only: past kMaxClipRatio, refused and counted.
    Builder b;
    b.triangle({-0.1f, -0.1f, -1.0f}, {1e30f, -0.1f, -1.0f}, {-0.1f, 1e30f, -1.0f});
    const wc::Frame f = render(b.scene, 64, 64);
    require_sane(f, b.scene, "one vertex pair at 1e30");
    CHECK(f.counters.triangles_out_of_range == 1);
    CHECK(f.counters.shaded_pixels == 0);
}

TEST_CASE("hard: triangles crossing the near plane or behind the camera and vertices at w = 0",
          "[hard][render][clip]") {
    const int w = 80, h = 60;
    SECTION("one vertex behind the camera: clipped and drawn") {
        Builder b;
        b.triangle({-0.3f, -0.2f, -1.0f}, {0.3f, -0.2f, -1.0f}, {0.0f, 0.1f, 2.0f});
        const wc::Frame f = render(b.scene, w, h);
        require_sane(f, b.scene, "crossing near");
        CHECK(f.counters.triangles_clipped == 1);
        CHECK(f.counters.shaded_pixels > 0);
    }
    SECTION("two vertices behind the camera") {
        Builder b;
        b.triangle({-0.3f, -0.2f, -1.0f}, {0.3f, -0.2f, 3.0f}, {0.0f, 0.1f, 2.0f});
        const wc::Frame f = render(b.scene, w, h);
        require_sane(f, b.scene, "two behind");
        CHECK(f.counters.shaded_pixels > 0);
    }
    SECTION("entirely behind the camera: nothing") {
        Builder b;
        b.triangle({-0.3f, -0.2f, 1.0f}, {0.3f, -0.2f, 1.0f}, {0.0f, 0.1f, 1.0f});
        b.triangle({-3.0f, -2.0f, 0.01f}, {3.0f, -2.0f, 0.01f}, {0.0f, 1.0f, 0.5f});
        const wc::Frame f = render(b.scene, w, h);
        require_sane(f, b.scene, "behind");
        CHECK(f.counters.shaded_pixels == 0);
        CHECK(f.counters.triangles_culled == 2);
    }
    SECTION("between the camera and the near plane: nothing") {
        Builder b;
        b.triangle({-0.3f, -0.2f, -0.01f}, {0.3f, -0.2f, -0.01f}, {0.0f, 0.1f, -0.04f});
        const wc::Frame f = render(b.scene, w, h);
        require_sane(f, b.scene, "inside near");
        CHECK(f.counters.shaded_pixels == 0);
    }
    SECTION("vertices at w = 0 and around it") {
        for (float z : {0.0f, -0.0f, 1e-38f, -1e-38f, 1e-7f, -1e-7f, -0.05f, std::nextafter(-0.05f, 0.0f)}) {
            Builder b;
            b.triangle({-0.3f, -0.2f, -1.0f}, {0.3f, -0.2f, -1.0f}, {0.2f, 0.3f, z});   // one vertex at w ~ 0
            b.triangle({-0.3f, 0.2f, z}, {0.3f, 0.2f, z}, {0.0f, -0.3f, -1.0f});        // two
            b.triangle({-0.3f, 0.2f, z}, {0.3f, 0.2f, z}, {0.0f, -0.3f, z});            // three
            b.triangle({0.0f, 0.0f, 0.0f}, {0.3f, -0.2f, -1.0f}, {0.3f, 0.2f, -1.0f});  // a vertex at the eye
            const wc::Frame f = render(b.scene, w, h);
            require_sane(f, b.scene, "w ~ 0 at z = " + std::to_string(z));
            CHECK(f.counters.shaded_pixels > 0);
        }
    }
    SECTION("a near plane at 1e-30 and vertices just in front of it") {
        Builder b;
        b.scene.camera.znear = 1e-30f;
        b.triangle({-0.3f, -0.2f, -1.0f}, {0.3f, -0.2f, -1.0f}, {0.0f, 0.3f, -2e-30f});
        b.triangle({-1e-30f, -1e-30f, -2e-30f}, {1e-30f, -1e-30f, -2e-30f}, {0.0f, 1e-30f, -2e-30f});
        const wc::Frame f = render(b.scene, w, h);
        require_sane(f, b.scene, "near 1e-30");
        CHECK(f.counters.shaded_pixels > 0);
    }
}

TEST_CASE("hard: zero and non-unit normals shade finite and as their direction", "[hard][render][normals]") {
    const int w = 48, h = 40;
    const auto frame_with = [&](glm::vec3 n) {
        Builder b;
        b.add({{-2, -2, -1}, {2, -2, -1}, {0, 2, -1}}, {0, 1, 2}, {n, n, n});
        const wc::Frame f = render(b.scene, w, h);
        require_sane(f, b.scene,
                     "normal (" + std::to_string(n.x) + ", " + std::to_string(n.y) + ", " + std::to_string(n.z) + ")");
        return f;
    };
    const glm::vec3 dir = glm::normalize(glm::vec3(0.3f, -0.2f, 1.0f));
    const wc::Frame unit = frame_with(dir);
    const auto same_as_unit = [&](const wc::Frame& f) {
        double worst = 0.0;
        for (size_t i = 0; i < f.rgb.size(); ++i)
            worst =
                std::max(worst, std::fabs(double(f.rgb[i]) - unit.rgb[i]) / (1e-3 + std::fabs(double(unit.rgb[i]))));
        return worst;
    };
    for (float scale : {1e-14f, 1e-3f, 0.5f, 5.0f, 1e6f, 1e18f}) {
        INFO("normal length " << scale);
        CHECK(same_as_unit(frame_with(scale * dir)) < 1e-4);
    }
    // No direction at all: the documented fallback (n faces the viewer), finite.
    frame_with(glm::vec3(0.0f));
    frame_with(glm::vec3(-0.0f, 0.0f, -0.0f));
    frame_with(glm::vec3(1e-30f, 0.0f, 0.0f));
    // Opposite normals on one triangle: the interpolated normal passes through zero.
    Builder b;
    b.add({{-2, -2, -1}, {2, -2, -1}, {0, 2, -1}}, {0, 1, 2}, {{0, 0, 1}, {0, 0, -1}, {1, 0, 0}});
    require_sane(render(b.scene, w, h), b.scene, "normals through zero");
}

TEST_CASE("hard: tiny and huge instance scales shade like scale 1", "[hard][render][normals]") {
    // The normal matrix of a uniform scale s scales normals by 1/s; they still name a direction.
    // (Scales past 1e+-12.6, where det(world) leaves float's range: tests/engine/test_hard_pending.cpp.)
    const int w = 48, h = 40;
    const auto frame_at_scale = [&](float s) {
        Builder b;
        const float inv = 1.0f / s;
        b.add({{-2 * inv, -2 * inv, -inv}, {2 * inv, -2 * inv, -inv}, {0, 2 * inv, -inv}}, {0, 1, 2},
              {glm::normalize(glm::vec3(0.3f, -0.2f, 1.0f)), glm::vec3(0, 0, 1),
               glm::normalize(glm::vec3(-0.2f, 0.1f, 1.0f))},
              {{0, 0}, {1, 0}, {0.5f, 1}}, 0, glm::scale(glm::mat4(1.0f), glm::vec3(s)));
        const wc::Frame f = render(b.scene, w, h, 2.0);  // t = 2: M = 1 - D, independent of p's scale
        require_sane(f, b.scene, "instance scale " + std::to_string(s));
        return f;
    };
    const wc::Frame one = frame_at_scale(1.0f);
    for (float s : {1e-12f, 1e-6f, 1e6f, 1e12f}) {
        const wc::Frame f = frame_at_scale(s);
        INFO("instance scale " << s);
        REQUIRE(f.counters.shaded_pixels == one.counters.shaded_pixels);
        double worst = 0.0;
        for (size_t i = 0; i < f.rgb.size(); ++i)
            worst = std::max(worst, std::fabs(double(f.rgb[i]) - one.rgb[i]) / (1e-3 + std::fabs(double(one.rgb[i]))));
        CHECK(worst < 1e-3);
    }
}

TEST_CASE("hard: NaN and infinite positions drop only their triangles and are counted", "[hard][render][nonfinite]") {
    const int w = 64, h = 48;
    const glm::vec3 a(-0.3f, -0.2f, -1.0f), b0(0.3f, -0.2f, -1.0f), c(0.0f, 0.25f, -1.0f);
    struct Case {
        const char* what;
        glm::vec3 bad;
    };
    const Case cases[] = {{"NaN x", {kNaN, 0.1f, -1.0f}},  {"NaN z", {0.1f, 0.1f, kNaN}},
                          {"+inf", {kInf, 0.0f, -1.0f}},   {"-inf z", {0.0f, 0.0f, -kInf}},
                          {"all NaN", {kNaN, kNaN, kNaN}}, {"overflows in clip space", {3e38f, 3e38f, -3e38f}}};
    Builder reference;
    reference.add({a, b0, c}, {0, 1, 2});
    const wc::Frame good = render(reference.scene, w, h);
    for (const Case& k : cases) {
        Builder b;
        // Triangle 0 is fine; triangles 1 and 2 share the bad vertex 3.
        b.add({a, b0, c, k.bad}, {0, 1, 2, 0, 3, 1, 3, 2, 0});
        const wc::Frame f = render(b.scene, w, h);
        require_sane(f, b.scene, k.what);
        INFO(k.what);
        CHECK(f.counters.triangles_nonfinite == 2);
        CHECK(f.counters.shaded_pixels == good.counters.shaded_pixels);
        CHECK(f.rgb == good.rgb);
    }
    // A NaN in the instance matrix: every triangle of it is dropped, the frame still renders.
    Builder b;
    quad(b, 0.2f);
    b.add({a, b0, c}, {0, 1, 2}, {}, {}, 1, glm::mat4(kNaN));
    const wc::Frame f = render(b.scene, w, h);
    require_sane(f, b.scene, "NaN instance matrix");
    CHECK(f.counters.triangles_nonfinite == 1);
    CHECK(f.counters.shaded_pixels > 0);
}

TEST_CASE("hard: a NaN or infinite normal or uv drops its triangle and counts it as non-finite",
          "[hard][render][nonfinite]") {
    // Two triangles side by side; one vertex of the second gets the bad attribute.
    const std::vector<glm::vec3> pos = {{-0.3f, -0.2f, -1},
                                        {0.0f, -0.2f, -1},
                                        {-0.15f, 0.2f, -1},
                                        {0.3f, -0.2f, -1},
                                        {0.15f, 0.2f, -1}};
    const std::vector<uint32_t> idx = {0, 1, 2, 1, 3, 4};
    const std::vector<glm::vec3> normals(5, glm::vec3(0, 0, 1));
    const std::vector<glm::vec2> uvs = {{0, 0}, {1, 0}, {0.5f, 1}, {0, 0}, {1, 1}};
    Builder first_only;
    first_only.add(pos, {0, 1, 2}, normals, uvs);
    const wc::Frame first = render(first_only.scene, 64, 48);
    REQUIRE(first.counters.shaded_pixels > 0);
    const char* what[] = {"NaN normal", "infinite normal", "NaN uv", "infinite uv"};
    for (int which = 0; which < 4; ++which) {
        std::vector<glm::vec3> n = normals;
        std::vector<glm::vec2> t = uvs;
        if (which == 0) n[3].x = kNaN;
        if (which == 1) n[3].z = kInf;
        if (which == 2) t[4].y = kNaN;
        if (which == 3) t[4].x = -kInf;
        Builder b;
        b.add(pos, idx, n, t);
        const wc::Frame f = render(b.scene, 64, 48);
        require_sane(f, b.scene, what[which]);
        INFO(what[which]);
        CHECK(f.counters.triangles_nonfinite == 1);
        CHECK(f.counters.shaded_pixels == first.counters.shaded_pixels);
        size_t differ = 0;
        for (size_t i = 0; i < f.rgb.size(); ++i) differ += f.rgb[i] != first.rgb[i];
        CHECK(differ == 0);
    }
}

TEST_CASE("hard: NaN and huge uvs and a NaN camera or light keep the frame finite", "[hard][render][nonfinite]") {
    const int w = 40, h = 30;
    for (glm::vec2 uv :
         {glm::vec2(kNaN, 0.0f), glm::vec2(0.0f, kInf), glm::vec2(1e30f, -1e30f), glm::vec2(4e4f, 4e4f)}) {
        Builder b;
        b.add({{-2, -2, -1}, {2, -2, -1}, {0, 2, -1}}, {0, 1, 2}, {}, {uv, {0.5f, 0.5f}, {0.25f, 0.75f}});
        require_sane(render(b.scene, w, h), b.scene, "uv (" + std::to_string(uv.x) + ", " + std::to_string(uv.y) + ")");
    }
    // A singular camera matrix (scale 0): the view is undefined, every triangle is dropped.
    Builder singular;
    quad(singular, 0.2f);
    singular.scene.camera.world = glm::scale(glm::mat4(1.0f), glm::vec3(0.0f));
    singular.scene.lights.clear();  // and the default sun from the camera's axes
    const wc::Frame f = render(singular.scene, w, h);
    require_sane(f, singular.scene, "singular camera");
    CHECK(f.counters.shaded_pixels == 0);
}

TEST_CASE("hard: cameras at the ends of what a glTF file may declare", "[hard][render][camera]") {
    struct Case {
        const char* what;
        float yfov, znear, zfar;
    };
    const Case cases[] = {{"yfov 1e-6", 1e-6f, 0.05f, 0.0f},
                          {"yfov just below pi", 3.1415f, 0.05f, 0.0f},
                          {"near 1e-30", 0.75f, 1e-30f, 0.0f},
                          {"near 1e-30 far 1e30", 0.75f, 1e-30f, 1e30f},
                          {"far just past near", 0.75f, 0.5f, 0.5000001f},
                          {"near 0.9 far 1.1", 0.75f, 0.9f, 1.1f},
                          {"near 1e10", 0.75f, 1e10f, 0.0f}};
    for (const Case& k : cases) {
        Builder b;
        quad(b, 0.4f);
        quad(b, 3.0f, 1, 5.0f);
        b.scene.camera.yfov = k.yfov;
        b.scene.camera.znear = k.znear;
        b.scene.camera.zfar = k.zfar;
        require_sane(render(b.scene, 50, 30), b.scene, k.what);
    }
}

TEST_CASE("hard: output sizes 1x1 odd and off the tile grid are covered exactly", "[hard][render][sizes]") {
    const std::pair<int, int> sizes[] = {{1, 1},   {1, 7},   {7, 1},     {3, 5},   {2, 2},  {63, 65},
                                         {64, 64}, {65, 65}, {127, 129}, {200, 1}, {1, 200}};
    for (auto [w, h] : sizes) {
        Builder b;
        quad(b, 1e3f);
        const wc::Frame f = render(b.scene, w, h, 0.3, 3);
        const std::string what = std::to_string(w) + "x" + std::to_string(h);
        require_sane(f, b.scene, what);
        INFO(what);
        CHECK(f.width == w);
        CHECK(f.height == h);
        CHECK(f.counters.shaded_pixels == uint64_t(w) * h);
        CHECK(f.counters.covered_pixels == uint64_t(w) * h);
        CHECK(f.counters.tiles_touched ==
              uint64_t((w + wc::kTileSize - 1) / wc::kTileSize) * ((h + wc::kTileSize - 1) / wc::kTileSize));
        // The same frame from 1 thread.
        CHECK(render(b.scene, w, h, 0.3, 1).rgb == f.rgb);
    }
}

TEST_CASE("hard: the largest image 8192x8192 and one row or column of it", "[hard][render][sizes]") {
    const int n = wc::kMaxImageSide;
    REQUIRE(n == 8192);
    {
        // A strip of 8192 pixels, fully covered.
        for (auto [w, h] : {std::pair{n, 1}, std::pair{1, n}}) {
            Builder b;
            quad(b, 1e4f);
            const wc::Frame f = render(b.scene, w, h);
            require_sane(f, b.scene, std::to_string(w) + "x" + std::to_string(h));
            CHECK(f.counters.shaded_pixels == uint64_t(n));
        }
    }
    // The full square: small triangles in the four corners land on the corner pixels.
    Builder b;
    const double corners[4][2] = {{0.5, 0.5}, {n - 0.5, 0.5}, {0.5, n - 0.5}, {n - 0.5, n - 0.5}};
    for (const auto& c : corners)
        b.triangle(at_pixel(c[0] - 1.5, c[1] + 1.5, n, n), at_pixel(c[0] + 1.5, c[1] + 1.5, n, n),
                   at_pixel(c[0], c[1] - 1.5, n, n));
    const wc::Frame f = render(b.scene, n, n);
    REQUIRE(f.width == n);
    REQUIRE(f.height == n);
    require_sane(f, b.scene, "8192x8192");
    CHECK(f.counters.shaded_pixels >= 4);
    CHECK(f.counters.shaded_pixels <= 4 * 9);
    for (const auto& c : corners) {
        const size_t p = size_t(c[1]) * n + size_t(c[0]);
        INFO("corner pixel " << c[0] << ", " << c[1]);
        CHECK(f.rgb[3 * p] != b.scene.ambient_radiance.x);
    }
}

TEST_CASE("hard: sizes over the limit zero or negative and bad settings are clear errors", "[hard][render][sizes]") {
    Builder b;
    quad(b, 0.3f);
    wc::Renderer renderer(b.scene);
    const auto error_of = [&](wc::RenderSettings s) -> std::string {
        wc::Frame frame;
        try {
            renderer.render(s, frame);
        } catch (const wc::Error& e) {
            return e.what();
        }
        return "no error";
    };
    struct Case {
        int w, h;
        double t;
        int threads;
        std::vector<std::string> fragments;
    };
    const int big = std::numeric_limits<int>::max();
    const Case cases[] = {
        {8193, 100, 0.3, 0, {"8193x100", "8192x8192"}},
        {100, 8193, 0.3, 0, {"100x8193", "8192x8192"}},
        {8193, 8193, 0.3, 0, {"8193x8193"}},
        {big, big, 0.3, 0, {std::to_string(big)}},
        {0, 10, 0.3, 0, {"0x10", "1x1"}},
        {10, -1, 0.3, 0, {"10x-1"}},
        {10, 10, std::nan(""), 0, {"time"}},
        {10, 10, -1e-9, 0, {"time"}},
        {10, 10, HUGE_VAL, 0, {"time"}},
        {10, 10, 0.3, -1, {"threads"}},
    };
    for (const Case& k : cases) {
        wc::RenderSettings s;
        s.width = k.w, s.height = k.h, s.time = k.t, s.threads = k.threads;
        const std::string message = error_of(s);
        INFO(k.w << "x" << k.h << " t " << k.t << " threads " << k.threads << ": " << message);
        CHECK(message != "no error");
        CHECK(message.find('\n') == std::string::npos);
        for (const std::string& f : k.fragments) CHECK(message.find(f) != std::string::npos);
        CHECK_THROWS_AS(wc::validate_settings(s), wc::Error);
    }
    // The renderer is still usable after refusing.
    wc::RenderSettings ok;
    ok.width = 8, ok.height = 8;
    wc::Frame frame;
    renderer.render(ok, frame);
    require_sane(frame, b.scene, "after errors");
}

TEST_CASE("hard: times from 0 to 1e9 render the built-in scene finite with the wet share expected",
          "[hard][render][time]") {
    const wc::Scene scene = wc::make_default_scene();
    wc::Renderer renderer(scene);
    const auto frame_at = [&](double t) {
        wc::RenderSettings s;
        s.width = 96, s.height = 54, s.time = t, s.threads = 2;
        wc::Frame f;
        renderer.render(s, f);
        require_sane(f, scene, "built-in scene at t = " + std::to_string(t));
        return f;
    };
    const wc::Frame f0 = frame_at(0.0), f_tiny = frame_at(1e-7);
    const auto share = [](const wc::Frame& f) {
        return double(f.counters.wet_pixels) / double(f.counters.wet_material_pixels);
    };
    REQUIRE(f0.counters.wet_material_pixels > 1000);
    CHECK(share(f0) < 0.15);
    // 1e-7 later almost nothing changes.
    CHECK(std::fabs(double(f_tiny.counters.wet_pixels) - double(f0.counters.wet_pixels)) <= 3);
    for (double t : {1e3, 1e6, 1e9}) {
        const wc::Frame f = frame_at(t);
        INFO("t = " << t);
        CHECK(share(f) > 0.99);
    }
    // The wet mask view at a large time is finite too.
    wc::RenderSettings s;
    s.width = 32, s.height = 18, s.time = 1e9, s.mode = wc::ShadingMode::WetMask;
    wc::Frame m;
    renderer.render(s, m);
    require_sane(m, scene, "wetmask at t = 1e9");
}

TEST_CASE("hard: every wet parameter at its edges renders finite and bounded", "[hard][render][params]") {
    struct Setting {
        const char* name;
        const char* low;
        const char* high;
    };
    const Setting settings[] = {{"mask_frequency", "1e-6", "10000"},
                                {"mask_octaves", "1", "8"},
                                {"mask_gain", "0", "1"},
                                {"anim_frequency", "1e-6", "10000"},
                                {"drift", "0,0,0", "10000,-10000,10000"},
                                {"f", "0", "64"},
                                {"dark_color", "0,0,0", "1,1,1"},
                                {"beta", "0", "1"},
                                {"roughness_dry", "0", "1"},
                                {"roughness_wet", "0", "1"},
                                {"specular_dry", "0", "1"},
                                {"specular_wet", "0", "1"},
                                {"k_d", "0", "10"},
                                {"k_s", "0", "10"}};
    Builder b;
    // A bumpy sheet: normals in every direction, grazing ones included.
    std::vector<glm::vec3> pos, nrm;
    std::vector<uint32_t> idx;
    const int g = 24;
    for (int j = 0; j <= g; ++j)
        for (int i = 0; i <= g; ++i) {
            const float x = -0.5f + float(i) / g, y = -0.4f + 0.8f * float(j) / g;
            pos.emplace_back(x, y, -1.0f + 0.2f * std::sin(9.0f * x) * std::cos(7.0f * y));
            nrm.push_back(
                glm::normalize(glm::vec3(std::cos(11.0f * x), std::sin(13.0f * y), 0.3f * std::sin(5.0f * x * y))));
        }
    for (int j = 0; j < g; ++j)
        for (int i = 0; i < g; ++i) {
            const uint32_t v = uint32_t(j * (g + 1) + i);
            idx.insert(idx.end(), {v, v + 1, v + uint32_t(g) + 2, v, v + uint32_t(g) + 2, v + uint32_t(g) + 1});
        }
    b.add(pos, idx, nrm);
    for (int end = 0; end < 3; ++end)
        for (const Setting& s : settings) {
            wc::Scene scene = b.scene;
            std::vector<std::string> set;
            if (end < 2) {
                set.push_back(std::string(s.name) + "=" + (end ? s.high : s.low));
            } else {  // all at their high end
                for (const Setting& all : settings) set.push_back(std::string(all.name) + "=" + all.high);
            }
            wc::apply_wet_overrides(scene, set);
            for (double t : {0.0, 0.3, 1.0, 1e6})
                require_sane(render(scene, 40, 30, t), scene, set.back() + " at t = " + std::to_string(t));
            if (end == 2) break;
        }
}

TEST_CASE("hard: an empty scene and a scene of dry materials render the background", "[hard][render]") {
    wc::Scene empty;
    empty.source = "<empty>";
    empty.materials.push_back(wc::Material{});
    const wc::Frame f = render(empty, 17, 9);
    REQUIRE(f.counters.shaded_pixels == 0);
    for (float x : f.rgb) REQUIRE(std::isfinite(x));
    // Without a camera, framing an empty scene still gives a finite view.
    wc::Scene no_camera;
    no_camera.materials.push_back(wc::Material{});
    wc::Renderer r(no_camera);
    wc::RenderSettings s;
    s.width = 5, s.height = 3;
    wc::Frame g;
    r.render(s, g);
    for (float x : g.rgb) REQUIRE(std::isfinite(x));
}

TEST_CASE("materials that share tiles each keep their own base colour, across frames too", "[render][materials]") {
    // Vertical strips of four dry materials side by side (three flat colours and a textured
    // one), 2-5 px wide, so every tile holds batches of several materials in turn and of
    // varying sizes. Each strip must shade as it does when drawn alone.
    Builder b;
    const unsigned char rgba[16] = {250, 20, 20, 255, 20, 250, 20, 255, 20, 20, 250, 255, 250, 250, 20, 255};
    b.scene.textures.push_back(wc::texture_from_rgba8("checker", 2, 2, rgba, true));
    const glm::vec4 colours[3] = {{0.9f, 0.1f, 0.1f, 1.0f}, {0.1f, 0.8f, 0.2f, 1.0f}, {0.2f, 0.3f, 0.9f, 1.0f}};
    b.scene.materials.resize(2);
    for (int m = 0; m < 4; ++m) {
        wc::Material mat;
        mat.name = "strip " + std::to_string(m);
        mat.double_sided = true;
        mat.roughness = 0.6f;
        if (m < 3)
            mat.base_color_factor = colours[m];
        else
            mat.base_color.texture = 0;
        b.scene.materials.push_back(mat);
    }
    std::mt19937 rng(7);
    // At z = -1 the view (yfov 0.75) spans +-0.39, 200 px: a pixel is ~0.004 wide.
    std::uniform_real_distribution<float> width(0.008f, 0.02f);
    std::vector<int> strip_material;
    for (float x = -0.38f; x < 0.38f;) {
        const float x1 = x + width(rng);
        const int m = 2 + int(rng() % 4);
        b.add({{x, -0.3f, -1.0f}, {x1, -0.3f, -1.0f}, {x1, 0.3f, -1.0f}, {x, 0.3f, -1.0f}}, {0, 1, 2, 0, 2, 3}, {}, {},
              m);
        strip_material.push_back(m);
        x = x1;
    }
    // The scene with only material m's strips.
    auto strips_of = [&](int m) {
        wc::Scene only = b.scene;
        only.instances.clear();
        for (size_t i = 0; i < b.scene.instances.size(); ++i)
            if (strip_material[i] == m) only.instances.push_back(b.scene.instances[i]);
        return only;
    };
    const int w = 200, h = 200;
    const wc::Frame all = render(b.scene, w, h, 0.3, 1);
    require_sane(all, b.scene, "strips");
    uint64_t checked = 0;
    for (int m = 2; m < 6; ++m) {
        const wc::Frame one = render(strips_of(m), w, h, 0.3, 1);
        for (size_t p = 0; p < one.rgb.size() / 3; ++p) {
            if (!drawn(one, b.scene, p)) continue;
            ++checked;
            for (int c = 0; c < 3; ++c)
                if (all.rgb[3 * p + c] != one.rgb[3 * p + c])
                    FAIL("material " << m << " pixel " << p << " channel " << c << ": " << all.rgb[3 * p + c]
                                     << " drawn with the others, " << one.rgb[3 * p + c] << " alone");
        }
    }
    CHECK(checked == drawn_pixels(all, b.scene));
    CHECK(checked > 10000);

    // One renderer, its scene's colour changed between two frames: the second frame has it
    // (strips of one flat material, so every batch could reuse the first frame's colour).
    wc::Scene one_colour = strips_of(2);
    wc::Renderer renderer(one_colour);  // reads the scene by reference
    wc::RenderSettings settings;
    settings.width = w, settings.height = h, settings.time = 0.3, settings.threads = 1;
    wc::Frame first, second;
    renderer.render(settings, first);
    one_colour.materials[2].base_color_factor = glm::vec4(0.3f, 0.6f, 0.1f, 1.0f);
    renderer.render(settings, second);
    CHECK(second.rgb == render(one_colour, w, h, 0.3, 1).rgb);
    CHECK(second.rgb != first.rgb);
}
