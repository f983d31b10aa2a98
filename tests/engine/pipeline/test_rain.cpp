// Rain streaks (engine/pipeline/rain.h): generation only inside the view frustum and in
// proportion to the density, the tile kernel's depth test (occluded behind opaque pixels, drawn in
// front of them, never writing depth), and whole frames: deterministic for any thread count,
// hidden behind a wall in front of every drop, and absent without extras.rain.
#include "engine/core/error.h"
#include "engine/gltf/gltf_loader.h"
#include "engine/image/image_io.h"
#include "engine/pipeline/pipeline.h"
#include "engine/pipeline/rain.h"
#include "engine/scene/scene.h"
#include "tests/simd_targets.h"
#include "tests/support.h"

#include <catch2/catch.hpp>

#include <glm/gtc/matrix_transform.hpp>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <random>
#include <string>
#include <vector>

namespace {

constexpr float kYfov = 0.75f, kNear = 0.05f;

// A camera at `eye` looking at `target` (y up), as a glTF camera node would place it.
wc::Camera camera_at(glm::vec3 eye, glm::vec3 target) {
    wc::Camera c;
    c.present = true;
    c.world = glm::inverse(glm::lookAt(eye, target, glm::vec3(0, 1, 0)));
    c.yfov = kYfov;
    c.znear = kNear;
    c.zfar = 0.0f;
    return c;
}

// A grey opaque wall facing the camera at the origin (looking down -Z) at `distance`, wider than
// the view.
wc::Scene wall_scene(float distance) {
    wc::Scene s;
    s.source = "<rain wall>";
    wc::Material m;
    m.name = "wall";
    m.base_color_factor = glm::vec4(0.3f, 0.3f, 0.3f, 1.0f);
    m.double_sided = true;
    s.materials.push_back(m);
    wc::Mesh mesh;
    mesh.name = "wall";
    const float h = 3.0f * distance;
    mesh.positions = {{-h, -h, -distance}, {h, -h, -distance}, {h, h, -distance}, {-h, h, -distance}};
    mesh.normals.assign(4, glm::vec3(0, 0, 1));
    mesh.uvs = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
    mesh.indices = {0, 1, 2, 0, 2, 3};
    s.meshes.push_back(mesh);
    wc::Instance inst;
    inst.mesh = 0;
    s.instances.push_back(inst);
    s.camera = camera_at(glm::vec3(0.0f), glm::vec3(0, 0, -1));
    return s;
}

wc::RainParams heavy_rain(double density) {
    wc::RainParams r;
    r.enabled = true;
    r.density = density;
    r.width = 0.004;
    r.brightness = 2.0;
    r.seed = 7;
    return r;
}

struct Rendered {
    wc::Frame frame;
    wc::RainStats rain;
};
Rendered render_rain(const wc::Scene& scene, int w, int h, int threads, double seconds = 1.5,
                     wc::FrameOutput output = wc::FrameOutput::Linear) {
    wc::RenderSettings settings;
    settings.width = w;
    settings.height = h;
    settings.threads = threads;
    settings.output = output;
    settings.rain_seconds = seconds;
    wc::Renderer renderer(scene);
    Rendered r;
    renderer.render(settings, r.frame);
    r.rain = renderer.rain_stats();
    return r;
}

size_t differing_pixels(const wc::Frame& a, const wc::Frame& b) {
    REQUIRE(a.rgb.size() == b.rgb.size());
    size_t n = 0;
    for (size_t p = 0; p < a.rgb.size(); p += 3) n += std::memcmp(&a.rgb[p], &b.rgb[p], 3 * sizeof(float)) != 0;
    return n;
}

// The view of a camera at `eye` looking at `target`, as the renderer sets it up.
wc::RainView view_of(glm::vec3 eye, glm::vec3 target, int w, int h, double seconds) {
    wc::RainView v;
    const glm::mat4 proj = glm::infinitePerspective(kYfov, float(w) / float(h), kNear);
    v.view_proj = proj * glm::lookAt(eye, target, glm::vec3(0, 1, 0));
    v.camera_position = eye;
    v.proj_y = proj[1][1];
    v.width = w;
    v.height = h;
    v.seconds = seconds;
    return v;
}

// Inside the frustum cut at `extent`, as clip coordinates say.
bool in_frustum(const glm::mat4& view_proj, glm::vec3 p, double extent) {
    const glm::dvec4 c = glm::dmat4(view_proj) * glm::dvec4(glm::dvec3(p), 1.0);
    const double eps = 1e-4 * c.w;  // the streak's float copy of the double position
    return c.w > 0 && std::fabs(c.x) <= c.w + eps && std::fabs(c.y) <= c.w + eps && c.z >= -c.w - eps &&
           c.w <= extent + 1e-3;
}

}  // namespace

TEST_CASE("rain: streaks are generated only inside the view frustum, as many as density x volume", "[rain][frustum]") {
    const int w = 320, h = 180;
    const double extent = 40.0;
    // The volume of the view frustum from the near plane to the extent: its cross-section at view
    // depth z is (2 z tan(fov / 2))^2 x aspect.
    const double t = std::tan(0.5 * double(kYfov)), aspect = double(w) / double(h);
    const double volume = 4.0 / 3.0 * t * t * aspect * (extent * extent * extent - double(kNear) * kNear * kNear);
    for (const auto& [eye, target] : {std::pair{glm::vec3(0, 1, 0), glm::vec3(0, 1, -1)},
                                      std::pair{glm::vec3(3.3f, 2.1f, 5.7f), glm::vec3(-1.0f, 0.2f, -0.4f)}}) {
        INFO("camera at " << eye.x << ", " << eye.y << ", " << eye.z);
        const wc::RainView view = view_of(eye, target, w, h, 12.25);
        wc::RainParams rain = heavy_rain(20.0);
        rain.extent = extent;
        rain.speed = 0.0;  // no motion: a streak is its head, and the count is the frustum's drops
        wc::RainStreaks streaks;
        wc::RainGenCounts counts;
        wc::generate_rain(rain, view, streaks, counts);
        const double expected = rain.density * volume;
        INFO("generated " << counts.generated << " of " << expected << " expected, " << counts.cells << " cells");
        REQUIRE(std::fabs(double(counts.generated) - expected) < 0.03 * expected);
        // The cells visited are the frustum's (1 m^3 each), not its bounding box's.
        REQUIRE(double(counts.cells) < 1.5 * volume);
        REQUIRE(streaks.size() <= counts.generated);
        REQUIRE(streaks.size() > 0);
        for (size_t n = 0; n < streaks.size(); ++n) {
            INFO("streak " << n);
            REQUIRE(in_frustum(view.view_proj, {streaks.wx[n], streaks.wy[n], streaks.wz[n]}, extent));
            REQUIRE(streaks.min_x[n] >= 0);
            REQUIRE(streaks.max_x[n] < w);
            REQUIRE(streaks.min_y[n] >= 0);
            REQUIRE(streaks.max_y[n] < h);
        }

        // Twice the density: twice the drops, those of the lower density among them.
        wc::RainParams twice = rain;
        twice.density = 2.0 * rain.density;
        wc::RainStreaks more;
        wc::RainGenCounts more_counts;
        wc::generate_rain(twice, view, more, more_counts);
        const double ratio = double(more_counts.generated) / double(counts.generated);
        INFO("ratio " << ratio);
        REQUIRE(ratio > 1.95);
        REQUIRE(ratio < 2.05);
        wc::RainParams none = rain;
        none.density = 0.0;
        wc::generate_rain(none, view, more, more_counts);
        REQUIRE(more_counts.generated == 0);
        REQUIRE(more.size() == 0);
    }
}

TEST_CASE("rain: cells too far to hold a visible streak are not generated, and the same streaks are drawn",
          "[rain][frustum][cut]") {
    // Level, pitched down 30 degrees (the motion partly along the view: a shorter bound on the
    // length), looking straight down (along the motion: no cut from the length), with wind.
    struct Look {
        glm::vec3 eye, target;
        glm::dvec3 wind;
    };
    const Look looks[] = {{{0, 1.6f, 0}, {0, 1.6f, -10}, {0, 0, 0}},
                          {{0, 3, 0}, {0, 0, -5.196f}, {0, 0, 0}},
                          {{0.3f, 5, 0.2f}, {0.3f, 0, 0.21f}, {0, 0, 0}},
                          {{2, 1, 3}, {-4, 1.5f, -6}, {3, 0, -2}}};
    for (const Look& look : looks) {
        for (const float min_alpha : {1.0f / 256.0f, 1.0f / 1024.0f, 1.0f / 4096.0f}) {
            INFO("eye " << look.eye.x << " " << look.eye.y << " " << look.eye.z << ", min_alpha " << min_alpha);
            wc::RainParams rain = heavy_rain(60.0);
            rain.width = 0.002;
            rain.wind = look.wind;
            wc::RainView view = view_of(look.eye, look.target, 960, 540, 2.25);
            view.min_alpha = min_alpha;
            wc::RainStreaks cut, all;
            wc::RainGenCounts cut_counts, all_counts;
            wc::generate_rain(rain, view, cut, cut_counts);
            view.skip_invisible_cells = false;
            wc::generate_rain(rain, view, all, all_counts);
            REQUIRE(all.size() > 100);
            // Every drawn streak, bit for bit, in the same order.
            REQUIRE(cut.size() == all.size());
            for (const auto member :
                 {&wc::RainStreaks::x0, &wc::RainStreaks::y0, &wc::RainStreaks::dx, &wc::RainStreaks::dy,
                  &wc::RainStreaks::z0, &wc::RainStreaks::dz, &wc::RainStreaks::alpha, &wc::RainStreaks::half_width})
                REQUIRE(std::memcmp((cut.*member).data(), (all.*member).data(), all.size() * sizeof(float)) == 0);
            REQUIRE(cut.min_x == all.min_x);
            REQUIRE(cut.max_y == all.max_y);
            REQUIRE(cut_counts.cells == all_counts.cells);
            REQUIRE(cut_counts.generated <= all_counts.generated);
            // Where the streaks' screen motion is long (not looking along the fall), most of the
            // frustum's drops are too far to see and are not made.
            if (look.eye.y < 4.0f && min_alpha >= 1.0f / 256.0f)
                CHECK(double(cut_counts.generated) < 0.5 * double(all_counts.generated));
        }
    }
}

TEST_CASE("rain: the SIMD tile kernel gives the reference's bits on every target", "[rain][simd]") {
    // Real streaks (near and far, long and short, wide when near: width 4 mm at 60 drops/m^3),
    // binned to 64x64 tiles of a 640x360 view; each tile's depth random around the streaks' and
    // a third of its pixels empty (kNoTriangle), so every branch of the blend is taken. The
    // right and bottom tiles are partial (640 = 10 x 64, 360 = 5 x 64 + 40).
    wc::RainParams rain = heavy_rain(60.0);
    rain.wind = {2.0, 0.0, -1.0};
    wc::RainView view = view_of({0, 1.6f, 0}, {0, 1.2f, -10}, 640, 360, 0.75);
    view.min_alpha = 1.0f / 4096.0f;
    wc::RainStreaks streaks;
    wc::RainGenCounts gen;
    wc::generate_rain(rain, view, streaks, gen);
    REQUIRE(streaks.size() > 500);
    const int tiles_x = 10, tiles_y = 6;
    std::vector<uint32_t> offsets, list;
    wc::bin_rain(streaks, tiles_x, tiles_y, offsets, list);
    std::mt19937 rng(11);
    std::uniform_real_distribution<float> depth_of(0.90f, 1.0f), unit(0.0f, 1.0f);
    const float color[3] = {2.5f, 2.25f, 2.0f}, background[3] = {0.1f, 0.2f, 0.3f};
    constexpr int kPixels = wc::kTileSize * wc::kTileSize;
    uint64_t blends = 0;
    for (int tile_index = 0; tile_index < tiles_x * tiles_y; ++tile_index) {
        const uint32_t begin = offsets[size_t(tile_index)], count = offsets[size_t(tile_index) + 1] - begin;
        if (count == 0) continue;
        wc::TileRegion region{(tile_index % tiles_x) * wc::kTileSize, (tile_index / tiles_x) * wc::kTileSize, 0, 0};
        region.width = std::min(wc::kTileSize, 640 - region.x0);
        region.height = std::min(wc::kTileSize, 360 - region.y0);
        std::vector<float> depth(kPixels), r0(kPixels), g0(kPixels), b0(kPixels);
        std::vector<uint32_t> ids0(kPixels);
        for (int p = 0; p < kPixels; ++p) {
            depth[size_t(p)] = unit(rng) < 0.3f ? 1.0f : depth_of(rng);
            ids0[size_t(p)] = depth[size_t(p)] == 1.0f ? wc::kNoTriangle : uint32_t(p);
            r0[size_t(p)] = unit(rng), g0[size_t(p)] = unit(rng), b0[size_t(p)] = unit(rng);
        }
        float block_max[wc::kBlocksPerTile * wc::kBlocksPerTile];
        wc::rain_block_max_depth(region, depth.data(), block_max);
        std::vector<float> r = r0, g = g0, b = b0;
        std::vector<uint32_t> ids = ids0;
        wc::RainTileCounts ref_counts;
        wc::rain_tile_reference(streaks, list.data() + begin, count, region, color, background, depth.data(), block_max,
                                ids.data(), r.data(), g.data(), b.data(), ref_counts);
        blends += ref_counts.pixels;
        wc::test::for_each_target([&](const char* target) {
            INFO("tile " << tile_index << ", target " << target);
            std::vector<float> rs = r0, gs = g0, bs = b0;
            std::vector<uint32_t> ids_s = ids0;
            wc::RainTileCounts counts;
            wc::rain_tile_simd(streaks, list.data() + begin, count, region, color, background, depth.data(), block_max,
                               ids_s.data(), rs.data(), gs.data(), bs.data(), counts);
            REQUIRE(counts.pixels == ref_counts.pixels);
            REQUIRE(ids_s == ids);
            REQUIRE(std::memcmp(rs.data(), r.data(), sizeof(float) * kPixels) == 0);
            REQUIRE(std::memcmp(gs.data(), g.data(), sizeof(float) * kPixels) == 0);
            REQUIRE(std::memcmp(bs.data(), b.data(), sizeof(float) * kPixels) == 0);
        });
    }
    INFO(blends << " blends");
    REQUIRE(blends > 5000);
}

TEST_CASE("rain: falling streaks move with the clock and keep within the frustum", "[rain][frustum]") {
    const wc::RainView at = view_of(glm::vec3(0, 1, 0), glm::vec3(0, 1, -1), 320, 180, 3.0);
    wc::RainView later = at;
    later.seconds = 3.0 + 1.0 / 30.0;
    const wc::RainParams rain = heavy_rain(30.0);
    wc::RainStreaks a, b;
    wc::RainGenCounts ca, cb;
    wc::generate_rain(rain, at, a, ca);
    wc::generate_rain(rain, later, b, cb);
    REQUIRE(ca.generated > 1000);
    // With the default exposure, every streak also has its tail (head - motion) or head inside.
    const glm::dvec3 motion = glm::dvec3(rain.wind.x, rain.wind.y - rain.speed, rain.wind.z) * rain.exposure;
    for (size_t n = 0; n < a.size(); ++n) {
        const glm::vec3 head{a.wx[n], a.wy[n], a.wz[n]};
        REQUIRE((in_frustum(at.view_proj, head, rain.extent) ||
                 in_frustum(at.view_proj, glm::vec3(glm::dvec3(head) - motion), rain.extent)));
    }
    // Another instant: other positions, about as many (the rain is stationary in the mean).
    REQUIRE(std::fabs(double(cb.generated) - double(ca.generated)) < 0.05 * double(ca.generated));
    REQUIRE((a.size() != b.size() || std::memcmp(a.x0.data(), b.x0.data(), a.size() * sizeof(float)) != 0));
    // The same instant again: the same streaks.
    wc::RainStreaks again;
    wc::generate_rain(rain, at, again, cb);
    REQUIRE(again.size() == a.size());
    REQUIRE(std::memcmp(again.x0.data(), a.x0.data(), a.size() * sizeof(float)) == 0);
    REQUIRE(std::memcmp(again.alpha.data(), a.alpha.data(), a.size() * sizeof(float)) == 0);
    // An absurd view is refused, naming the cap.
    wc::RainParams absurd = heavy_rain(2000.0);
    absurd.extent = 200.0;
    REQUIRE_THROWS_WITH(wc::generate_rain(absurd, at, again, cb), Catch::Contains("rain:"));
}

TEST_CASE("rain: the tile kernel blends behind nothing opaque, only in front of it, and writes no depth",
          "[rain][kernel]") {
    const wc::TileRegion tile{64, 128, wc::kTileSize, wc::kTileSize};
    std::vector<float> depth(wc::kTilePixels), r(wc::kTilePixels), g(wc::kTilePixels), b(wc::kTilePixels);
    std::vector<uint32_t> ids(wc::kTilePixels);
    const float color[3] = {1.0f, 0.9f, 0.8f}, background[3] = {0.1f, 0.2f, 0.3f};
    const auto reset = [&] {
        // Left half: an opaque surface at depth 0.5 (triangle 0, colour 0.25); right half: nothing.
        for (int y = 0; y < wc::kTileSize; ++y)
            for (int x = 0; x < wc::kTileSize; ++x) {
                const int p = wc::tile_pixel_index(x, y);
                const bool opaque = x < 32;
                depth[size_t(p)] = opaque ? 0.5f : 1.0f;
                ids[size_t(p)] = opaque ? 0u : wc::kNoTriangle;
                r[size_t(p)] = g[size_t(p)] = b[size_t(p)] = opaque ? 0.25f : -7.0f;  // -7: never read
            }
    };
    for (const float z : {0.7f, 0.3f}) {
        INFO("streak depth " << z);
        reset();
        const std::vector<float> depth_before = depth;
        // One horizontal streak 3 px wide across the whole tile, along row 140 (tile row 12).
        wc::RainStreaks s;
        s.push(60.0f, 140.5f, 72.0f, 0.0f, z, 0.0f, 1.5f, 0.5f, 58, 137, 134, 144, glm::dvec3(0.0));
        const uint32_t list[1] = {0};
        wc::RainTileCounts counts;
        float block_max[wc::kBlocksPerTile * wc::kBlocksPerTile];
        wc::rain_block_max_depth(tile, depth.data(), block_max);
        REQUIRE(block_max[0] == 0.5f);
        REQUIRE(block_max[wc::kBlocksPerTile - 1] == 1.0f);
        wc::rain_tile_reference(s, list, 1, tile, color, background, depth.data(), block_max, ids.data(), r.data(),
                                g.data(), b.data(), counts);
        REQUIRE(depth == depth_before);
        uint64_t changed_opaque = 0, changed_empty = 0;
        for (int y = 0; y < wc::kTileSize; ++y)
            for (int x = 0; x < wc::kTileSize; ++x) {
                const size_t p = size_t(wc::tile_pixel_index(x, y));
                const bool on_streak = y >= 10 && y <= 14;  // rows 138..142 (coverage ends 2 px out)
                if (x < 32) {
                    const bool changed = r[p] != 0.25f;
                    REQUIRE(ids[p] == 0u);
                    if (!on_streak || z > 0.5f) REQUIRE(!changed);
                    changed_opaque += changed;
                    if (changed) REQUIRE(r[p] > 0.25f);  // towards the streak's radiance
                } else {
                    const bool changed = ids[p] != wc::kNoTriangle;
                    if (!on_streak) REQUIRE(!changed);
                    if (changed) {
                        REQUIRE(ids[p] == wc::kRainOverBackground);
                        REQUIRE(r[p] > background[0]);
                        REQUIRE(r[p] <= color[0]);
                        REQUIRE(b[p] > background[2]);
                    }
                    changed_empty += changed;
                }
            }
        // In front of the background always; in front of the opaque half only when nearer.
        REQUIRE(changed_empty >= 32 * 3);
        if (z > 0.5f)
            REQUIRE(changed_opaque == 0);
        else
            REQUIRE(changed_opaque >= 32 * 3);
        REQUIRE(counts.pixels == changed_opaque + changed_empty);
        // The row on the axis is covered fully: its colour is 0.5 of the way to the streak's.
        const size_t axis = size_t(wc::tile_pixel_index(40, 12));
        REQUIRE(r[axis] == Approx(0.55f).epsilon(1e-6));
    }
}

TEST_CASE("rain: frames are bit-identical for 1, 2 and 7 threads", "[rain][determinism]") {
    wc::Scene scene = wc::make_default_scene(48);
    scene.rain = heavy_rain(200.0);
    const Rendered one = render_rain(scene, 421, 237, 1);
    REQUIRE(one.rain.enabled);
    REQUIRE(one.rain.generated > 10000);
    REQUIRE(one.rain.drawn > 1000);
    REQUIRE(one.rain.pixels > 1000);
    wc::Scene dry = scene;
    dry.rain.enabled = false;
    const Rendered without = render_rain(dry, 421, 237, 2);
    REQUIRE(!without.rain.enabled);
    REQUIRE(differing_pixels(one.frame, without.frame) > 1000);
    for (int threads : {2, 7}) {
        INFO(threads << " threads");
        const Rendered other = render_rain(scene, 421, 237, threads);
        REQUIRE(std::memcmp(other.frame.rgb.data(), one.frame.rgb.data(), one.frame.rgb.size() * sizeof(float)) == 0);
        REQUIRE(other.rain.generated == one.rain.generated);
        REQUIRE(other.rain.drawn == one.rain.drawn);
        REQUIRE(other.rain.pixels == one.rain.pixels);
        REQUIRE(other.frame.counters == one.frame.counters);
        const Rendered srgb = render_rain(scene, 421, 237, threads, 1.5, wc::FrameOutput::Srgb8);
        REQUIRE(srgb.frame.srgb8 == wc::frame_to_srgb8(one.frame));
    }
}

TEST_CASE("rain: a wall in front of every drop hides the rain, a wall behind them does not", "[rain][occlusion]") {
    const int w = 320, h = 180;
    for (const float distance : {0.06f, 30.0f}) {
        INFO("wall at " << distance << " m");
        wc::Scene scene = wall_scene(distance);
        scene.rain = heavy_rain(100.0);
        const Rendered wet = render_rain(scene, w, h, 2);
        wc::Scene dry = scene;
        dry.rain.enabled = false;
        const Rendered plain = render_rain(dry, w, h, 2);
        // The same drops in view either way (the frustum knows no walls).
        REQUIRE(wet.rain.generated > 10000);
        REQUIRE(wet.frame.counters.shaded_pixels == uint64_t(w) * h);
        const size_t changed = differing_pixels(wet.frame, plain.frame);
        if (distance < 1.0f) {
            REQUIRE(changed == 0);
            REQUIRE(wet.rain.pixels == 0);
        } else {
            REQUIRE(changed > 1000);
            REQUIRE(wet.rain.pixels >= changed);
        }
    }
}

TEST_CASE("rain: a scene without extras.rain draws no rain", "[rain][bench]") {
    const wc::Scene bench = wc::load_gltf(wc::test::shared_path("bench/drape.gltf"));
    REQUIRE(!bench.rain.enabled);
    const Rendered r = render_rain(bench, 160, 90, 2);
    REQUIRE(!r.rain.enabled);
    REQUIRE(r.rain.generated == 0);
    REQUIRE(r.rain.pixels == 0);
}

TEST_CASE("rain: an 8-bit frame with streaks over some tiles only is the linear frame's bytes", "[rain][srgb8]") {
    // Light rain: the tiles with streaks keep the float planes and the 8-bit resolve, the others
    // take the packed path (tile_kernels.h); the frame must not show where one meets the other.
    // At this density 11 of the 28 tiles hold streaks (10 drawn, 2 tiles visibly changed).
    wc::Scene scene = wc::make_default_scene(48);
    scene.rain = heavy_rain(0.005);
    const int w = 421, h = 237;
    const Rendered linear = render_rain(scene, w, h, 1);
    wc::Scene dry = scene;
    dry.rain.enabled = false;
    const Rendered plain = render_rain(dry, w, h, 1);
    // Tiles the rain changed, and tiles it did not (no streak there, or none visible).
    int changed = 0, unchanged = 0;
    for (int ty = 0; ty * 64 < h; ++ty)
        for (int tx = 0; tx * 64 < w; ++tx) {
            bool same = true;
            for (int y = ty * 64; y < std::min(h, ty * 64 + 64); ++y) {
                const size_t row = (size_t(y) * w + size_t(tx) * 64) * 3;
                const size_t n = size_t(std::min(w - tx * 64, 64)) * 3;
                same = same && std::memcmp(&linear.frame.rgb[row], &plain.frame.rgb[row], n * sizeof(float)) == 0;
            }
            (same ? unchanged : changed) += 1;
        }
    REQUIRE(changed > 0);
    REQUIRE(unchanged > 0);
    const std::vector<unsigned char> expected = wc::frame_to_srgb8(linear.frame);
    for (int threads : {1, 2, 7}) {
        INFO(threads << " threads");
        const Rendered eight = render_rain(scene, w, h, threads, 1.5, wc::FrameOutput::Srgb8);
        REQUIRE(eight.frame.srgb8 == expected);
    }
}
