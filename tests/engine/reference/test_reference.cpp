// The reference renderer (engine/reference/reference.h): finite and deterministic, the same frame as the
// rasterizer where both sample the same points, a high PSNR against the rasterizer on the
// built-in scene, and the mask it computes equal to the spec's double M at known points.
#include "engine/image/image_compare.h"
#include "engine/pipeline/pipeline.h"
#include "engine/raytrace/world_geometry.h"
#include "engine/reference/reference.h"
#include "engine/scene/scene.h"
#include "wetcloth/material/wet_mask.h"

#include <catch2/catch.hpp>

#include <glm/gtc/matrix_transform.hpp>

#include <cmath>
#include <cstring>
#include <limits>

namespace {

wc::Frame raster(const wc::Scene& scene, int width, int height, double t,
                 wc::ShadingMode mode = wc::ShadingMode::Analytic) {
    wc::Renderer renderer(scene);
    wc::RenderSettings s;
    s.width = width;
    s.height = height;
    s.time = t;
    s.threads = 2;
    s.mode = mode;
    wc::Frame frame;
    renderer.render(s, frame);
    return frame;
}

wc::Frame reference(const wc::Scene& scene, int width, int height, double t, int n, bool jitter = true, int threads = 2,
                    wc::ShadingMode mode = wc::ShadingMode::Analytic, wc::ReferenceStats* stats = nullptr) {
    wc::ReferenceSettings s;
    s.width = width;
    s.height = height;
    s.time = t;
    s.samples_per_side = n;
    s.jitter = jitter;
    s.threads = threads;
    s.mode = mode;
    wc::Frame frame;
    wc::ReferenceStats st = wc::render_reference(scene, s, frame);
    if (stats) *stats = st;
    return frame;
}

// A 2 x 2 m quad in the z = 0 plane, facing +z, uv = ((x + 1) / 2, (1 - y) / 2), seen from
// (0, 0, 3) looking down -z, with one light and ambient.
wc::Scene flat_quad(bool wet, bool facing_camera = true, bool double_sided = false) {
    wc::Scene scene;
    scene.source = "<flat quad>";
    wc::Mesh mesh;
    mesh.name = "quad";
    mesh.positions = {{-1, -1, 0}, {1, -1, 0}, {1, 1, 0}, {-1, 1, 0}};
    const float nz = facing_camera ? 1.0f : -1.0f;
    mesh.normals.assign(4, glm::vec3(0, 0, nz));
    for (const glm::vec3& p : mesh.positions) mesh.uvs.emplace_back((p.x + 1) / 2, (1 - p.y) / 2);
    mesh.indices = facing_camera ? std::vector<uint32_t>{0, 1, 2, 0, 2, 3} : std::vector<uint32_t>{0, 2, 1, 0, 3, 2};
    scene.meshes.push_back(mesh);
    wc::Material m;
    m.name = "cloth";
    m.base_color_factor = glm::vec4(0.6f, 0.4f, 0.3f, 1.0f);
    m.roughness = 0.7f;
    m.wet = wet;
    m.double_sided = double_sided;
    scene.materials.push_back(m);
    scene.instances.push_back(wc::Instance{0, glm::mat4(1.0f), "quad"});
    scene.camera.present = true;
    scene.camera.world = glm::translate(glm::mat4(1.0f), glm::vec3(0, 0, 3));
    scene.camera.yfov = 0.9f;
    scene.camera.znear = 0.1f;
    wc::DirectionalLight light;
    light.to_light = glm::normalize(glm::vec3(0.3f, 0.5f, 1.0f));
    light.irradiance = glm::vec3(3.0f, 2.9f, 2.7f);
    scene.lights.push_back(light);
    scene.ambient_radiance = glm::vec3(0.1f, 0.12f, 0.15f);
    return scene;
}

bool all_finite(const wc::Frame& f) {
    for (float x : f.rgb)
        if (!std::isfinite(x)) return false;
    return true;
}

}  // namespace

TEST_CASE("reference of the built-in scene is finite and identical for 1 and 2 and 5 threads", "[reference]") {
    const wc::Scene scene = wc::make_default_scene();
    wc::ReferenceStats stats;
    const wc::Frame one = reference(scene, 64, 36, 0.3, 4, true, 1, wc::ShadingMode::Analytic, &stats);
    REQUIRE(one.width == 64);
    REQUIRE(one.height == 36);
    REQUIRE(one.rgb.size() == size_t(64) * 36 * 3);
    REQUIRE(all_finite(one));
    CHECK(stats.samples == uint64_t(64) * 36 * 16);
    CHECK(stats.hits > stats.samples / 4);
    CHECK(stats.hits <= stats.samples);
    CHECK(stats.wet_material_hits > 0);
    CHECK(stats.wet_samples > 0);
    for (int threads : {2, 5}) {
        INFO(threads << " threads");
        const wc::Frame other = reference(scene, 64, 36, 0.3, 4, true, threads);
        REQUIRE(std::memcmp(other.rgb.data(), one.rgb.data(), one.rgb.size() * sizeof(float)) == 0);
    }
}

TEST_CASE("reference at one sample per pixel centre equals the rasterizer on a flat lit quad", "[reference]") {
    // Same sample points (pixel centres), so the only differences are float against double and
    // pixels on the quad's edges (fill rule against the ray test), which are left out.
    for (bool wet : {false, true}) {
        INFO((wet ? "wet" : "dry") << " quad");
        const wc::Scene scene = flat_quad(wet);
        const wc::Frame r = raster(scene, 96, 64, 0.3);
        const wc::Frame ref = reference(scene, 96, 64, 0.3, 1, false);
        REQUIRE(all_finite(ref));
        const glm::vec3 bg = scene.ambient_radiance;
        auto is_bg = [&](const wc::Frame& f, int x, int y) {
            const float* p = &f.rgb[(size_t(y) * f.width + x) * 3];
            return p[0] == bg.x && p[1] == bg.y && p[2] == bg.z;
        };
        int interior = 0, near_edge_only = 0;
        double worst = 0;
        for (int y = 1; y + 1 < 64; ++y)
            for (int x = 1; x + 1 < 96; ++x) {
                bool edge = false;
                for (int dy = -1; dy <= 1; ++dy)
                    for (int dx = -1; dx <= 1; ++dx) edge |= is_bg(r, x + dx, y + dy);
                if (edge) {
                    ++near_edge_only;
                    continue;
                }
                ++interior;
                for (int c = 0; c < 3; ++c) {
                    const double a = r.rgb[(size_t(y) * 96 + x) * 3 + c], b = ref.rgb[(size_t(y) * 96 + x) * 3 + c];
                    worst = std::max(worst, std::fabs(a - b) / std::max(1e-3, std::fabs(b)));
                }
            }
        WARN((wet ? "wet" : "dry") << ": largest relative difference on " << interior << " interior pixels " << worst);
        REQUIRE(interior > 1500);
        REQUIRE(near_edge_only > 50);
        // Dry: a few float ulps (measured 7.9e-7). Wet: the float path's M is within about
        // 1e-6 of the double one, and near the wet lobe's highlight the radiance changes by
        // hundreds per unit of M (R = 0.15: D_GGX peaks at 1 / (pi a^2) ~ 630), so the
        // tolerance is wider (measured 7.6e-4). No interior pixel has D within rounding of w
        // here (a flip of M would break the bound).
        REQUIRE(worst < (wet ? 2e-3 : 1e-5));
    }
}

TEST_CASE("reference of a wet flat quad gives the spec's double M at each pixel centre", "[reference]") {
    const wc::Scene scene = flat_quad(true);
    const int w = 80, h = 60;
    const double t = 0.3;
    const wc::Frame mask = reference(scene, w, h, t, 1, false, 2, wc::ShadingMode::WetMask);
    const wc::FrameSetup setup = wc::make_frame_setup(scene, w, h);
    const double p00 = setup.proj[0][0], p11 = setup.proj[1][1];
    const wc::WetParams& params = scene.materials[0].wet_params;
    int checked = 0, wet = 0, ambiguous = 0;
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            // The pixel centre's ray from (0, 0, 3) meets z = 0 at depth 3 (camera axes = world).
            const double ndc_x = 2.0 * (x + 0.5) / w - 1.0, ndc_y = 1.0 - 2.0 * (y + 0.5) / h;
            const double px = 3.0 * ndc_x / p00, py = 3.0 * ndc_y / p11;
            if (std::fabs(px) >= 0.999 || std::fabs(py) >= 0.999) continue;  // off or on the quad's edge
            const double u = (px + 1) / 2, v = (1 - py) / 2;
            const double D = wc::mask_D_double(params, u, v);
            const double wp =
                (t + wc::moving_term_double(params, t, px, py, 0.0)) - wc::static_term_double(params, px, py, 0.0);
            const double M = wc::mask_M_double(D, wp);
            const float* p = &mask.rgb[(size_t(y) * w + x) * 3];
            if (std::fabs(D - wp) < 1e-9) {
                ++ambiguous;
                continue;
            }
            ++checked;
            wet += M > 0;
            INFO("pixel " << x << "," << y << " D " << D << " w " << wp);
            REQUIRE(p[0] == (M > 0 ? 1.0f : 0.0f));
            REQUIRE(std::fabs(p[1] - M) < 1e-6);
        }
    CHECK(ambiguous < 3);
    REQUIRE(checked > 1500);
    REQUIRE(wet > checked / 5);
    REQUIRE(wet < checked);
}

TEST_CASE("reference culls back faces of single-sided materials and shades double-sided ones with -n", "[reference]") {
    for (bool double_sided : {false, true}) {
        INFO((double_sided ? "double-sided" : "single-sided"));
        const wc::Scene scene = flat_quad(false, false, double_sided);
        const wc::Frame r = raster(scene, 48, 32, 0.3);
        const wc::Frame ref = reference(scene, 48, 32, 0.3, 1, false);
        const float* centre_r = &r.rgb[(size_t(16) * 48 + 24) * 3];
        const float* centre = &ref.rgb[(size_t(16) * 48 + 24) * 3];
        const bool background = centre[0] == scene.ambient_radiance.x && centre[1] == scene.ambient_radiance.y;
        REQUIRE(background == !double_sided);
        for (int c = 0; c < 3; ++c) REQUIRE(std::fabs(centre[c] - centre_r[c]) <= 1e-4f * std::fabs(centre[c]));
    }
}

TEST_CASE("rasterizer against the supersampled reference on the built-in scene: PSNR and SSIM", "[reference]") {
    // Measured at 160x90 against a 4x4 jittered reference (2026-12-13): PSNR 35.95, 36.41,
    // 38.84 dB and SSIM 0.974, 0.980, 0.991 at t = 0, 0.3, 0.6. The floors sit a few dB under:
    // the rasterizer's one sample per pixel aliases the print edges and silhouettes, which
    // the reference filters.
    const wc::Scene scene = wc::make_default_scene();
    for (double t : {0.0, 0.3, 0.6}) {
        const wc::Frame r = raster(scene, 160, 90, t);
        const wc::Frame ref = reference(scene, 160, 90, t, 4);
        const wc::ImageMetrics m = wc::compare_images(wc::compare_image_from_frame(ref, "reference"),
                                                      wc::compare_image_from_frame(r, "raster"));
        WARN("t = " << t << ": raster vs reference " << wc::format_metrics(m));
        REQUIRE(m.psnr > 33.0);
        REQUIRE(m.ssim > 0.96);
        REQUIRE(m.ssim < 1.0);
    }
}

TEST_CASE("reference refuses probe mode and bad settings", "[reference]") {
    const wc::Scene scene = flat_quad(false);
    wc::Frame frame;
    wc::ReferenceSettings s;
    s.width = 8;
    s.height = 8;
    s.mode = wc::ShadingMode::Probe;
    REQUIRE_THROWS_WITH(wc::render_reference(scene, s, frame), Catch::Contains("probe mode"));
    s.mode = wc::ShadingMode::Analytic;
    s.samples_per_side = 0;
    REQUIRE_THROWS_WITH(wc::render_reference(scene, s, frame), Catch::Contains("samples per side"));
    s.samples_per_side = 2;
    s.time = -1;
    REQUIRE_THROWS_WITH(wc::render_reference(scene, s, frame), Catch::Contains("time"));
}

TEST_CASE("world geometry: instances in world space, posed meshes as posed, unusable vertices' triangles left out, "
          "geometry id = instance index",
          "[reference][raytrace]") {
    wc::Scene scene = flat_quad(false);
    // Vertex 3 (only in triangle 1) gets a NaN normal: the shading rule drops triangle 1, the
    // position rule keeps it.
    scene.meshes[0].normals[3].x = std::numeric_limits<float>::quiet_NaN();
    wc::Mesh posed = scene.meshes[0];
    posed.posed_positions = {{10, 0, -1}, {12, 0, -1}, {12, 2, -1}, {10, 2, -1}};
    posed.posed_normals.assign(4, glm::vec3(0, 0, 1));
    scene.meshes.push_back(posed);
    wc::Mesh unusable = scene.meshes[0];
    unusable.positions.assign(4, glm::vec3(std::numeric_limits<float>::infinity()));
    scene.meshes.push_back(unusable);
    scene.instances = {wc::Instance{2, glm::mat4(1.0f), "unusable"},
                       wc::Instance{0, glm::translate(glm::mat4(1.0f), glm::vec3(1, 2, -3)), "moved"},
                       wc::Instance{1, glm::translate(glm::mat4(1.0f), glm::vec3(50, 0, 0)), "posed"},
                       wc::Instance{7, glm::mat4(1.0f), "no such mesh"}};

    const wc::WorldGeometry<double> shading = wc::build_world_geometry<double>(scene, wc::VertexRule::Shading);
    const wc::WorldGeometry<float> position = wc::build_world_geometry<float>(scene, wc::VertexRule::Position);
    REQUIRE(shading.size() == 4);
    REQUIRE(position.size() == 4);
    CHECK(shading[0].triangle.empty());
    CHECK(shading[1].triangle == std::vector<uint32_t>{0});
    CHECK(position[1].triangle == std::vector<uint32_t>{0, 1});
    CHECK(shading[1].position[2] == glm::dvec3(2, 3, -3));
    CHECK(position[1].normal[0] == glm::vec3(0, 0, 1));
    // A posed mesh is already in world space: its instance matrix is not applied.
    CHECK(shading[2].position[1] == glm::dvec3(12, 0, -1));
    CHECK(shading[2].triangle == std::vector<uint32_t>{0, 1});  // the NaN normal is the rest pose's, unread
    CHECK(shading[3].mesh == nullptr);
    CHECK(shading[3].triangle.empty());

    // Instance 0 has no triangle and is not in the Embree scene; the hit names instance 1.
    wc::EmbreeDevice device;
    const wc::EmbreeScene rtc(device, shading);
    RTCRayHit rh{};
    rh.ray.org_x = 1.5f, rh.ray.org_y = 1.5f, rh.ray.org_z = 0.0f;
    rh.ray.dir_z = -1.0f;
    rh.ray.tfar = std::numeric_limits<float>::infinity();
    rh.ray.mask = 0xffffffffu;
    rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
    RTCIntersectContext context;
    rtcInitIntersectContext(&context);
    rtcIntersect1(rtc.get(), &context, &rh);
    device.check("tracing the test ray");
    REQUIRE(rh.hit.geomID == 1);
    CHECK(rh.hit.primID == 0);
    CHECK(std::fabs(rh.ray.tfar - 3.0f) < 1e-5f);
}
