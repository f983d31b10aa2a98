// Reflection probes, the sampling half (material/probe.h): cube addressing, solid angles, the
// prefiltered chain, SH9 irradiance, the split-sum environment BRDF, parallax correction and
// the probe pass (scalar reference and, where built, the SIMD kernel on every target).
#include <catch2/catch.hpp>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <functional>
#include <limits>
#include <random>
#include <vector>

#include "wetcloth/material/brdf.h"
#include "wetcloth/material/noise_simd.h"
#include "wetcloth/material/probe.h"
#include "wetcloth/material/probe_simd.h"

namespace {

constexpr double kPiD = 3.14159265358979323846;

// A level whose texel (face, x, y) holds fn(direction through its centre).
wc::CubeLevel level_from(int size, const std::function<glm::vec3(glm::vec3)>& fn) {
    wc::CubeLevel level;
    level.size = size;
    for (int f = 0; f < wc::kCubeFaces; ++f) {
        level.face[f].resize(size_t(size) * size * 3);
        for (int y = 0; y < size; ++y)
            for (int x = 0; x < size; ++x) {
                const glm::vec3 c = fn(wc::cube_texel_direction(f, size, x, y));
                float* t = level.face[f].data() + (size_t(y) * size + x) * 3;
                t[0] = c.x, t[1] = c.y, t[2] = c.z;
            }
    }
    return level;
}

wc::CubeLevel constant_level(int size, glm::vec3 c) {
    return level_from(size, [c](glm::vec3) { return c; });
}

float length(glm::vec3 a) { return std::sqrt(a.x * a.x + a.y * a.y + a.z * a.z); }
glm::vec3 unit(glm::vec3 a) { return a / length(a); }
bool finite3(glm::vec3 a) { return std::isfinite(a.x) && std::isfinite(a.y) && std::isfinite(a.z); }

}  // namespace

TEST_CASE("probe cube face addressing follows the OpenGL table", "[probe]") {
    int face;
    float s, t;
    const struct {
        glm::vec3 dir;
        int face;
    } axes[] = {{{1, 0, 0}, 0}, {{-1, 0, 0}, 1}, {{0, 1, 0}, 2}, {{0, -1, 0}, 3}, {{0, 0, 1}, 4}, {{0, 0, -1}, 5}};
    for (const auto& a : axes) {
        wc::cube_face_st(a.dir, face, s, t);
        CHECK(face == a.face);
        CHECK(s == 0.5f);
        CHECK(t == 0.5f);
    }
    // ARB_texture_cube_map: +X face, sc = -z, tc = -y: direction (1, 0.5, 0.5) -> s = 0.25, t = 0.25.
    wc::cube_face_st({1.0f, 0.5f, 0.5f}, face, s, t);
    CHECK(face == 0);
    CHECK(s == Approx(0.25f));
    CHECK(t == Approx(0.25f));
    // +Y face, sc = +x, tc = +z.
    wc::cube_face_st({0.5f, 1.0f, 0.5f}, face, s, t);
    CHECK(face == 2);
    CHECK(s == Approx(0.75f));
    CHECK(t == Approx(0.75f));
    // -Z face, sc = -x, tc = -y.
    wc::cube_face_st({0.5f, 0.5f, -1.0f}, face, s, t);
    CHECK(face == 5);
    CHECK(s == Approx(0.25f));
    CHECK(t == Approx(0.25f));
    // Ties go to X, then Y.
    wc::cube_face_st({1, 1, 1}, face, s, t);
    CHECK(face == 0);
    wc::cube_face_st({0, -1, 1}, face, s, t);
    CHECK(face == 3);
    // Degenerate directions: a face and a centre, never NaN.
    const float nan = std::numeric_limits<float>::quiet_NaN(), inf = std::numeric_limits<float>::infinity();
    for (glm::vec3 d : {glm::vec3(0.0f), glm::vec3(nan, 0, 0), glm::vec3(inf, inf, 0), glm::vec3(nan)}) {
        wc::cube_face_st(d, face, s, t);
        CHECK(face >= 0);
        CHECK(face < 6);
        CHECK(s >= 0.0f);
        CHECK(s <= 1.0f);
        CHECK(t >= 0.0f);
        CHECK(t <= 1.0f);
    }
}

TEST_CASE("probe cube face st and direction round trip", "[probe]") {
    for (int f = 0; f < wc::kCubeFaces; ++f)
        for (int i = 0; i <= 16; ++i)
            for (int j = 0; j <= 16; ++j) {
                // Stay off the edges, where the face is a tie.
                const float s = 0.01f + 0.98f * float(i) / 16.0f, t = 0.01f + 0.98f * float(j) / 16.0f;
                const glm::vec3 d = wc::cube_face_direction(f, s, t);
                CHECK(length(d) == Approx(1.0f).epsilon(1e-6));
                int face;
                float s2, t2;
                wc::cube_face_st(d * 3.7f, face, s2, t2);
                CHECK(face == f);
                CHECK(std::fabs(s2 - s) < 1e-6f);
                CHECK(std::fabs(t2 - t) < 1e-6f);
            }
    // Texel centres map back to their own texel.
    const int size = 8;
    for (int f = 0; f < wc::kCubeFaces; ++f)
        for (int y = 0; y < size; ++y)
            for (int x = 0; x < size; ++x) {
                int face;
                float s, t;
                wc::cube_face_st(wc::cube_texel_direction(f, size, x, y), face, s, t);
                CHECK(face == f);
                CHECK(int(s * size) == x);
                CHECK(int(t * size) == y);
            }
}

TEST_CASE("probe texel solid angles sum to 4 pi", "[probe]") {
    for (int size : {1, 2, 5, 16, 128}) {
        double sum = 0;
        for (int y = 0; y < size; ++y)
            for (int x = 0; x < size; ++x) sum += wc::cube_texel_solid_angle(size, x, y);
        INFO("size " << size);
        CHECK(6.0 * sum == Approx(4.0 * kPiD).epsilon(1e-6));
    }
    // Symmetric, and the centre texels subtend more than the corners.
    CHECK(wc::cube_texel_solid_angle(16, 0, 0) == wc::cube_texel_solid_angle(16, 15, 15));
    CHECK(wc::cube_texel_solid_angle(16, 7, 7) > 2.0f * wc::cube_texel_solid_angle(16, 0, 0));
    CHECK(wc::cube_texel_solid_angle(1, 0, 0) == Approx(4.0 * kPiD / 6.0));
}

TEST_CASE("probe bilinear and trilinear sampling", "[probe]") {
    // A linear ramp in s on the +Z face: bilinear reproduces it between texel centres.
    wc::CubeLevel level = constant_level(8, glm::vec3(0.0f));
    for (int y = 0; y < 8; ++y)
        for (int x = 0; x < 8; ++x) level.face[4][(y * 8 + x) * 3] = float(x);
    const glm::vec3 d = wc::cube_face_direction(4, (2.5f + 0.25f) / 8.0f, 0.5f);
    CHECK(wc::sample_cube_level(level, d).x == Approx(2.25f).epsilon(1e-5));
    // Past the last centre it clamps to the edge texel.
    CHECK(wc::sample_cube_level(level, wc::cube_face_direction(4, 0.999f, 0.5f)).x == 7.0f);
    // Zero-size and malformed levels sample black.
    CHECK(wc::sample_cube_level(wc::CubeLevel{}, d) == glm::vec3(0.0f));
    wc::CubeLevel broken;
    broken.size = 4;
    CHECK(wc::sample_cube_level(broken, d) == glm::vec3(0.0f));
    // Trilinear: two constant levels blend linearly; lod clamps; NaN lod reads level 0.
    wc::CubeMap map;
    map.levels = {constant_level(4, glm::vec3(1.0f)), constant_level(2, glm::vec3(3.0f))};
    CHECK(wc::sample_cube_lod(map, d, 0.25f).x == Approx(1.5f));
    CHECK(wc::sample_cube_lod(map, d, -2.0f).x == 1.0f);
    CHECK(wc::sample_cube_lod(map, d, 9.0f).x == 3.0f);
    CHECK(wc::sample_cube_lod(map, d, std::numeric_limits<float>::quiet_NaN()).x == 1.0f);
    CHECK(wc::sample_cube_lod(wc::CubeMap{}, d, 0.0f) == glm::vec3(0.0f));
}

TEST_CASE("probe mip chain and roughness lod mapping", "[probe]") {
    const wc::CubeLevel base = level_from(16, [](glm::vec3 d) { return glm::vec3(d.x, d.y, d.z); });
    const wc::CubeMap chain = wc::build_mip_chain(base, 10);
    REQUIRE(chain.levels.size() == 5);  // 16, 8, 4, 2, 1
    CHECK(chain.levels[4].size == 1);
    CHECK(wc::build_mip_chain(base, 2).levels.size() == 2);
    CHECK(wc::build_mip_chain(wc::CubeLevel{}, 4).levels.size() == 1);
    // The mean of a level is the mean of the base (2x2 averages).
    for (int f = 0; f < 6; ++f) {
        double a = 0, b = 0;
        for (float x : base.face[f]) a += x;
        for (float x : chain.levels[2].face[f]) b += x;
        CHECK(a / 16.0 / 16.0 == Approx(b / 4.0 / 4.0).margin(1e-5));
    }
    CHECK(wc::prefilter_levels_for_size(128) == 6);
    CHECK(wc::prefilter_levels_for_size(4) == 1);
    CHECK(wc::prefilter_levels_for_size(8) == 2);
    CHECK(wc::prefilter_levels_for_size(1) == 1);
    CHECK(wc::prefilter_levels_for_size(0) == 1);
    for (int levels : {1, 2, 6}) {
        CHECK(wc::roughness_for_level(0, levels) == 0.0f);
        CHECK(wc::lod_for_roughness(0.0f, levels) == 0.0f);
        CHECK(wc::lod_for_roughness(1.0f, levels) == float(levels - 1));
        CHECK(wc::lod_for_roughness(7.0f, levels) == float(levels - 1));
        CHECK(wc::lod_for_roughness(-1.0f, levels) == 0.0f);
        CHECK(wc::lod_for_roughness(std::numeric_limits<float>::quiet_NaN(), levels) == 0.0f);
        for (int i = 0; i < levels; ++i)
            CHECK(wc::lod_for_roughness(wc::roughness_for_level(i, levels), levels) == Approx(float(i)));
    }
    CHECK(wc::roughness_for_level(5, 6) == 1.0f);
}

TEST_CASE("probe prefiltered levels of a constant environment stay constant", "[probe]") {
    const glm::vec3 c(0.25f, 1.5f, 7.0f);
    const wc::CubeMap pre = wc::prefilter_ggx(constant_level(32, c), 4, 32);
    REQUIRE(pre.levels.size() == 4);
    for (size_t i = 0; i < pre.levels.size(); ++i) {
        const wc::CubeLevel& level = pre.levels[i];
        CHECK(level.size == (32 >> i));
        float worst = 0.0f;
        for (int f = 0; f < 6; ++f)
            for (size_t k = 0; k < level.face[f].size(); ++k)
                worst = std::max(worst, std::fabs(level.face[f][k] - c[int(k % 3)]) / c[int(k % 3)]);
        INFO("level " << i);
        CHECK(worst <= 1e-6f);
    }
    // Degenerate input: an empty base gives empty levels, not a crash.
    const wc::CubeMap empty = wc::prefilter_ggx(wc::CubeLevel{}, 3, 16);
    CHECK(empty.levels.size() == 3);
}

TEST_CASE("probe prefilter level 0 is the base and R 0 samples it exactly", "[probe]") {
    std::mt19937 rng(5);
    std::uniform_real_distribution<float> u(0.0f, 4.0f);
    const wc::CubeLevel base = level_from(16, [&](glm::vec3) { return glm::vec3(u(rng), u(rng), u(rng)); });
    const wc::CubeMap pre = wc::prefilter_ggx(base, wc::prefilter_levels_for_size(16), 16);
    REQUIRE(pre.levels.size() == 3);
    for (int f = 0; f < 6; ++f) CHECK(pre.levels[0].face[f] == base.face[f]);
    const float lod = wc::lod_for_roughness(0.0f, int(pre.levels.size()));
    std::uniform_real_distribution<float> s(-1.0f, 1.0f);
    for (int k = 0; k < 200; ++k) {
        const glm::vec3 d(s(rng), s(rng), s(rng));
        CHECK(wc::sample_cube_lod(pre, d, lod) == wc::sample_cube_level(base, d));
    }
    // Rougher levels are smoother: their spread about the mean shrinks.
    const auto spread = [](const wc::CubeLevel& l) {
        double sum = 0, sum2 = 0;
        size_t n = 0;
        for (const auto& f : l.face)
            for (float x : f) sum += x, sum2 += double(x) * x, ++n;
        return sum2 / n - (sum / n) * (sum / n);
    };
    CHECK(spread(pre.levels[1]) < spread(pre.levels[0]));
    CHECK(spread(pre.levels[2]) < spread(pre.levels[1]));
}

TEST_CASE("probe prefilter of a 128 base with 6 levels and 64 samples gives 6 finite levels", "[probe]") {
    const wc::CubeLevel base = level_from(128, [](glm::vec3 d) { return glm::vec3(d.x + 1.0f, d.y * d.y, 0.5f); });
    // The time is reported, not asserted: speed goals are benchmarks' business, and the suite
    // also runs under sanitizers and emulation. About 125 ms CPU (Release, EPYC, AVX-512 host).
    const std::clock_t c0 = std::clock();
    const wc::CubeMap pre = wc::prefilter_ggx(base, wc::prefilter_levels_for_size(128), 64);
    const double seconds = double(std::clock() - c0) / CLOCKS_PER_SEC;
    WARN("prefilter_ggx 128 px, 6 levels, 64 samples: " << seconds * 1e3 << " ms CPU");
    CHECK(pre.levels.size() == 6);
    CHECK(pre.levels[5].size == 4);
    for (const wc::CubeLevel& l : pre.levels)
        for (const auto& f : l.face)
            for (float x : f) REQUIRE(std::isfinite(x));
}

TEST_CASE("probe SH9 irradiance of a constant environment is pi L", "[probe]") {
    const glm::vec3 c(0.3f, 1.0f, 2.5f);
    const wc::SH9 sh = wc::project_sh9(constant_level(16, c));
    std::mt19937 rng(2);
    std::uniform_real_distribution<float> s(-1.0f, 1.0f);
    for (int k = 0; k < 100; ++k) {
        const glm::vec3 n = unit(glm::vec3(s(rng), s(rng), s(rng)));
        const glm::vec3 e = wc::sh9_irradiance(sh, n);
        for (int i = 0; i < 3; ++i) CHECK(e[i] == Approx(kPiD * c[i]).epsilon(1e-5));
    }
    CHECK(wc::project_sh9(wc::CubeLevel{}).c[0] == glm::vec3(0.0f));
}

// Analytic integrals: a linear environment L(l) = a + b.l has band 0 and 1 only, so SH9 is
// exact: E(n) = pi a + (2 pi / 3) b.n (tolerance: the cube quadrature, 1e-4 relative). The
// clamped cosine L(l) = max(l.z, 0) is not band-limited: E(+z) = 2 pi / 3, E(-z) = 0,
// E(+x) = 2 / 3; the order-2 truncation gives 5 pi / 64 + pi / 4 + pi / 3, 0 (clamped from
// -0.016) and pi / 4 - 5 pi / 128, so the stated tolerance is 0.02 (about 1% of its peak).
TEST_CASE("probe SH9 irradiance of linear and cosine environments matches the analytic integral", "[probe]") {
    const glm::vec3 b(0.3f, -0.2f, 0.5f);
    const wc::SH9 linear = wc::project_sh9(level_from(
        32, [&](glm::vec3 l) { return glm::vec3(1.0f + (b.x * l.x + b.y * l.y + b.z * l.z), 2.0f, 1.0f - l.y); }));
    std::mt19937 rng(3);
    std::uniform_real_distribution<float> s(-1.0f, 1.0f);
    for (int k = 0; k < 100; ++k) {
        const glm::vec3 n = unit(glm::vec3(s(rng), s(rng), s(rng)));
        const glm::vec3 e = wc::sh9_irradiance(linear, n);
        const double bn = double(b.x) * n.x + double(b.y) * n.y + double(b.z) * n.z;
        CHECK(e.x == Approx(kPiD + 2.0 * kPiD / 3.0 * bn).epsilon(1e-4));
        CHECK(e.y == Approx(2.0 * kPiD).epsilon(1e-4));
        CHECK(e.z == Approx(kPiD - 2.0 * kPiD / 3.0 * n.y).epsilon(1e-4));
    }
    const wc::SH9 cosine = wc::project_sh9(level_from(64, [](glm::vec3 l) { return glm::vec3(std::max(l.z, 0.0f)); }));
    CHECK(wc::sh9_irradiance(cosine, {0, 0, 1}).x == Approx(2.0 * kPiD / 3.0).margin(0.02));
    CHECK(wc::sh9_irradiance(cosine, {0, 0, -1}).x == Approx(0.0).margin(0.02));
    CHECK(wc::sh9_irradiance(cosine, {1, 0, 0}).x == Approx(2.0 / 3.0).margin(0.02));
    CHECK(wc::sh9_irradiance(cosine, {0, 0, -1}).x >= 0.0f);  // clamped, never negative
}

TEST_CASE("probe env BRDF LUT passes the white furnace", "[probe]") {
    const wc::EnvBrdfLut& lut = wc::env_brdf_lut();
    REQUIRE(lut.size == 32);
    REQUIRE(lut.scale_bias.size() == 32u * 32u);
    CHECK(&lut == &wc::env_brdf_lut());  // computed once
    for (const glm::vec2 e : lut.scale_bias) {
        CHECK(e.x >= 0.0f);
        CHECK(e.x <= 1.0f);
        CHECK(e.y >= 0.0f);
        CHECK(e.y <= 1.0f);
        CHECK(e.x + e.y <= 1.0f + 1e-6f);
    }
    for (int j = 0; j <= 20; ++j)
        for (int i = 1; i <= 20; ++i) {
            const float roughness = float(j) / 20.0f, n_dot_v = float(i) / 20.0f;
            const glm::vec2 e = wc::env_brdf_split_sum(lut, n_dot_v, roughness);
            CHECK(e.x + e.y <= 1.0f + 1e-5f);
            CHECK(e.x >= 0.0f);
            CHECK(e.y >= 0.0f);
        }
    // A smooth surface seen head-on reflects nearly everything with F0 = 1 and about F0 with F0 small.
    const glm::vec2 mirror = wc::env_brdf_split_sum(lut, 1.0f, 0.0f);
    CHECK(mirror.x + mirror.y > 0.97f);
    CHECK(mirror.y < 0.01f);
    // Lookups clamp, NaN included.
    for (float x : {-1.0f, 2.0f, std::numeric_limits<float>::quiet_NaN()}) {
        const glm::vec2 e = wc::env_brdf_split_sum(lut, x, x);
        CHECK(std::isfinite(e.x));
        CHECK(std::isfinite(e.y));
    }
}

// Karis's mobile fit (2014) was fitted to UE4's table (separable Schlick-Smith G); this
// table integrates the spec's height-correlated Smith V, whose albedo is higher, most of all
// at R near 1 and grazing n.v (V = 0.5 / (n.l + n.v) at a = 1: the white furnace tends to 1
// as n.v -> 0, where the fit gives 0.45), and the fit's scale falls about linearly with R at
// n.v = 1 where single-scattering GGX loses little (R 0.3: fit 0.83, table 0.99, brute-force
// integral of brdf.h 0.99). Measured over R in [0, 1] x n.v in [0.1, 1]: max |diff| 0.285,
// mean 0.10; stated tolerance: max 0.30, mean 0.12; below n.v 0.1: max 0.45. Near R = 0 they
// agree within 0.05.
TEST_CASE("probe Karis analytic env BRDF is close to the LUT", "[probe]") {
    const wc::EnvBrdfLut& lut = wc::env_brdf_lut();
    float worst = 0.0f, worst_grazing = 0.0f, worst_smooth = 0.0f;
    double sum = 0.0;
    int count = 0;
    for (int j = 0; j <= 32; ++j)
        for (int i = 1; i <= 50; ++i) {
            const float roughness = float(j) / 32.0f, n_dot_v = float(i) / 50.0f;
            const glm::vec2 a = wc::env_brdf_analytic(n_dot_v, roughness);
            const glm::vec2 t = wc::env_brdf_split_sum(lut, n_dot_v, roughness);
            const float d = std::max(std::fabs(a.x - t.x), std::fabs(a.y - t.y));
            if (n_dot_v >= 0.1f) {
                worst = std::max(worst, d);
                sum += d, ++count;
            } else {
                worst_grazing = std::max(worst_grazing, d);
            }
            if (j == 0) worst_smooth = std::max(worst_smooth, d);
            CHECK(a.x >= 0.0f);
            CHECK(a.y >= 0.0f);
            CHECK(a.x + a.y <= 1.0f);
        }
    const double mean = sum / count;
    WARN("Karis fit vs LUT: max |diff| " << worst << " mean " << mean << " for n.v >= 0.1; max " << worst_grazing
                                         << " below; max " << worst_smooth << " at R = 0");
    CHECK(worst <= 0.30f);
    CHECK(mean <= 0.12);
    CHECK(worst_grazing <= 0.45f);
    CHECK(worst_smooth <= 0.05f);
    const glm::vec2 nan =
        wc::env_brdf_analytic(std::numeric_limits<float>::quiet_NaN(), std::numeric_limits<float>::quiet_NaN());
    CHECK(std::isfinite(nan.x));
    CHECK(std::isfinite(nan.y));
}

TEST_CASE("probe box parallax correction", "[probe]") {
    wc::ProbeBox box;
    box.position = {1.0f, 2.0f, 3.0f};
    box.box_min = {-1.0f, 0.0f, 1.0f};
    box.box_max = {3.0f, 4.0f, 5.0f};
    const glm::vec3 r = unit(glm::vec3(0.3f, -0.5f, 0.8f));
    // At the probe's position: the direction is r.
    const glm::vec3 same = wc::box_corrected_direction(box, box.position, r);
    CHECK(same.x == Approx(r.x).epsilon(1e-5));
    CHECK(same.y == Approx(r.y).epsilon(1e-5));
    CHECK(same.z == Approx(r.z).epsilon(1e-5));
    // p = (2, 2, 3) looking along +x leaves at (3, 2, 3): seen from the probe, +x.
    const glm::vec3 px = wc::box_corrected_direction(box, {2.0f, 2.0f, 3.0f}, {1.0f, 0.0f, 0.0f});
    CHECK(px.x == Approx(1.0f));
    CHECK(px.y == Approx(0.0f).margin(1e-6));
    // p = (2, 2, 3) looking along +y leaves at (2, 4, 3): seen from (1, 2, 3), (1, 2, 0) / sqrt 5.
    const glm::vec3 py = wc::box_corrected_direction(box, {2.0f, 2.0f, 3.0f}, {0.0f, 1.0f, 0.0f});
    CHECK(py.x == Approx(1.0 / std::sqrt(5.0)));
    CHECK(py.y == Approx(2.0 / std::sqrt(5.0)));
    CHECK(py.z == Approx(0.0f).margin(1e-6));
    // p = (0, 1, 2) along (1, 1, 1)/sqrt 3: planes x = 3 (t = 3), y = 4 (3), z = 5 (3): the corner
    // (3, 4, 5), seen from the probe (2, 2, 2) / sqrt 12.
    const glm::vec3 pc = wc::box_corrected_direction(box, {0.0f, 1.0f, 2.0f}, unit(glm::vec3(1.0f)));
    CHECK(pc.x == Approx(1.0 / std::sqrt(3.0)));
    CHECK(pc.y == Approx(1.0 / std::sqrt(3.0)));
    CHECK(pc.z == Approx(1.0 / std::sqrt(3.0)));
    // Outside the box, parallax off, no volume, NaN position or zero r: r as given.
    CHECK(wc::box_corrected_direction(box, {9.0f, 2.0f, 3.0f}, r) == r);
    const float nan = std::numeric_limits<float>::quiet_NaN();
    CHECK(wc::box_corrected_direction(box, {nan, 2.0f, 3.0f}, r) == r);
    CHECK(wc::box_corrected_direction(box, {2.0f, 2.0f, 3.0f}, glm::vec3(0.0f)) == glm::vec3(0.0f));
    wc::ProbeBox off = box;
    off.parallax = false;
    CHECK(wc::box_corrected_direction(off, {2.0f, 2.0f, 3.0f}, r) == r);
    CHECK(wc::box_corrected_direction(wc::ProbeBox{}, glm::vec3(0.0f), r) == r);
}

namespace {

// Probe-pass inputs with a few floats of slack in front, so a batch can start misaligned.
struct ProbeBatch {
    std::vector<float> wx, wy, wz, nx, ny, nz, vx, vy, vz, cr, cg, cb, rough, spec;
    size_t n;
    ProbeBatch(size_t count, unsigned seed, bool degenerate = true) : n(count) {
        std::mt19937 rng(seed);
        std::uniform_real_distribution<float> unit01(0.0f, 1.0f), s(-1.0f, 1.0f);
        for (auto* a : {&wx, &wy, &wz, &nx, &ny, &nz, &vx, &vy, &vz, &cr, &cg, &cb, &rough, &spec})
            a->resize(count + 3);
        const float nan = std::numeric_limits<float>::quiet_NaN(), inf = std::numeric_limits<float>::infinity();
        for (size_t k = 0; k < count + 3; ++k) {
            wx[k] = 3.0f * s(rng), wy[k] = 1.0f + 2.0f * s(rng), wz[k] = 3.0f * s(rng);
            nx[k] = s(rng), ny[k] = s(rng) + 0.3f, nz[k] = s(rng);
            vx[k] = 3.0f * s(rng), vy[k] = 2.0f + 3.0f * unit01(rng), vz[k] = 3.0f * s(rng);
            cr[k] = unit01(rng), cg[k] = unit01(rng), cb[k] = unit01(rng);
            rough[k] = 1.2f * unit01(rng) - 0.1f, spec[k] = unit01(rng);
            if (k % 11 == 3) rough[k] = 0.0f;
            if (k % 11 == 7) rough[k] = 1.0f;
            if (!degenerate) continue;
            switch (k % 29) {
                case 2: nx[k] = ny[k] = nz[k] = 0.0f; break;
                case 5: vx[k] = vy[k] = vz[k] = 0.0f; break;
                case 8: nx[k] = ny[k] = nz[k] = 0.0f, vx[k] = vy[k] = vz[k] = 0.0f; break;
                case 11: ny[k] = nan; break;
                case 14: vz[k] = inf; break;
                case 17: nx[k] = 3e19f, ny[k] = 3e19f; break;
                case 20: vx[k] = 1e-16f, vy[k] = vz[k] = 0.0f; break;
                case 23: nx[k] = -vx[k], ny[k] = -vy[k], nz[k] = -vz[k]; break;
                case 26: wx[k] = nan, rough[k] = nan; break;
                case 27: wy[k] = 1e30f, rough[k] = 50.0f; break;
                default: break;
            }
        }
    }
    // A coherent batch, as neighbouring pixels of a surface give: normals turning slowly (the
    // reflections cross cube faces now and then), the roughness at one of two values in runs
    // (a wet print and the dry cloth: two levels) and now and then between them.
    static ProbeBatch coherent(size_t count) {
        ProbeBatch b(count, 1, false);
        for (size_t k = 0; k < count + 3; ++k) {
            const float a = 0.013f * float(k);
            b.nx[k] = std::sin(a), b.ny[k] = 0.6f, b.nz[k] = std::cos(a);
            b.vx[k] = 0.3f, b.vy[k] = 2.0f, b.vz[k] = 1.0f;
            b.wx[k] = 0.001f * float(k), b.wy[k] = 1.0f, b.wz[k] = 0.0f;
            b.rough[k] = (k / 7) % 3 == 0 ? 0.15f : 0.65f;
            if (k % 37 == 5) b.rough[k] = 0.4f;
        }
        return b;
    }
    wc::ProbeInputs inputs(size_t shift, size_t count, float k_d = 1.0f, float k_s = 1.0f) const {
        wc::ProbeInputs in;
        in.count = count;
        in.wx = wx.data() + shift, in.wy = wy.data() + shift, in.wz = wz.data() + shift;
        in.nx = nx.data() + shift, in.ny = ny.data() + shift, in.nz = nz.data() + shift;
        in.vx = vx.data() + shift, in.vy = vy.data() + shift, in.vz = vz.data() + shift;
        in.cr = cr.data() + shift, in.cg = cg.data() + shift, in.cb = cb.data() + shift;
        in.roughness = rough.data() + shift, in.specular = spec.data() + shift;
        in.k_d = k_d, in.k_s = k_s;
        return in;
    }
};

// A probe from a base level: prefiltered chain, SH9, a box around the batch's points.
struct TestProbe {
    wc::CubeMap chain;
    wc::SH9 sh;
    wc::ProbeView view;
    TestProbe(const wc::CubeLevel& base, int samples, wc::EnvBrdfMode mode, bool parallax) {
        chain = wc::prefilter_ggx(base, wc::prefilter_levels_for_size(base.size), samples);
        sh = wc::project_sh9(base);
        view.specular = &chain;
        view.irradiance = &sh;
        view.box.position = {0.2f, 1.0f, -0.3f};
        view.box.box_min = {-4.0f, -1.5f, -3.5f};
        view.box.box_max = {3.5f, 4.0f, 4.0f};
        view.box.parallax = parallax;
        view.env_brdf = mode;
        view.lut = mode == wc::EnvBrdfMode::SplitSum ? &wc::env_brdf_lut() : nullptr;
    }
};

}  // namespace

TEST_CASE("probe lighting of a constant environment", "[probe]") {
    const glm::vec3 L(0.8f, 1.2f, 2.0f);
    const ProbeBatch batch(300, 7);
    for (wc::EnvBrdfMode mode : {wc::EnvBrdfMode::SplitSum, wc::EnvBrdfMode::Analytic}) {
        TestProbe probe(constant_level(16, L), 16, mode, true);
        // Diffuse alone: k_d C E / pi = k_d C L.
        wc::ProbeView diffuse_only = probe.view;
        diffuse_only.specular = nullptr;
        const float k_d = 0.7f;
        std::vector<float> r(batch.n, 0.0f), g(batch.n, 0.0f), b(batch.n, 0.0f);
        wc::probe_lighting_batch_reference(diffuse_only, batch.inputs(0, batch.n, k_d, 1.0f), r.data(), g.data(),
                                           b.data());
        for (size_t k = 0; k < batch.n; ++k) {
            CHECK(r[k] == Approx(k_d * batch.cr[k] * L.x).epsilon(1e-5));
            CHECK(g[k] == Approx(k_d * batch.cg[k] * L.y).epsilon(1e-5));
            CHECK(b[k] == Approx(k_d * batch.cb[k] * L.z).epsilon(1e-5));
        }
        // Both terms, added to what was there: + k_d C L + k_s L (F0 scale + bias).
        std::fill(r.begin(), r.end(), 1.0f), std::fill(g.begin(), g.end(), 2.0f), std::fill(b.begin(), b.end(), 3.0f);
        const float k_s = 1.5f;
        const wc::ProbeInputs in = batch.inputs(0, batch.n, k_d, k_s);
        wc::probe_lighting_batch_reference(probe.view, in, r.data(), g.data(), b.data());
        for (size_t k = 0; k < batch.n; ++k) {
            INFO("point " << k);
            REQUIRE(std::isfinite(r[k]));
            REQUIRE(std::isfinite(g[k]));
            REQUIRE(std::isfinite(b[k]));
            // The scale and bias of this point, from the n.v the pass would use.
            glm::vec3 n(batch.nx[k], batch.ny[k], batch.nz[k]), v(batch.vx[k], batch.vy[k], batch.vz[k]);
            if (!(finite3(n) && finite3(v) && length(n) > 0 && length(v) > 0 && length(n) < 1e18f)) continue;
            n = unit(n), v = unit(v);
            const float nv = std::max(n.x * v.x + n.y * v.y + n.z * v.z, wc::kMinNdotV);
            const float rough = std::isnan(batch.rough[k]) ? 0.0f : std::clamp(batch.rough[k], 0.0f, 1.0f);
            const glm::vec2 sb = mode == wc::EnvBrdfMode::SplitSum
                                     ? wc::env_brdf_split_sum(wc::env_brdf_lut(), nv, rough)
                                     : wc::env_brdf_analytic(nv, rough);
            const float env = k_s * (0.08f * batch.spec[k] * sb.x + sb.y);
            CHECK(r[k] == Approx(1.0f + k_d * batch.cr[k] * L.x + L.x * env).epsilon(1e-5));
            CHECK(g[k] == Approx(2.0f + k_d * batch.cg[k] * L.y + L.y * env).epsilon(1e-5));
            CHECK(b[k] == Approx(3.0f + k_d * batch.cb[k] * L.z + L.z * env).epsilon(1e-5));
        }
    }
}

TEST_CASE("probe lighting stays finite for degenerate inputs and empty probes", "[probe]") {
    const ProbeBatch batch(290, 8);
    const wc::CubeLevel sky = level_from(16, [](glm::vec3 d) { return glm::vec3(1.0f + d.y, 0.5f, 2.0f * d.x * d.x); });
    TestProbe probe(sky, 8, wc::EnvBrdfMode::SplitSum, true);
    wc::ProbeView no_lut = probe.view;
    no_lut.lut = nullptr;  // falls back to the process's table
    wc::CubeMap zero_levels;
    zero_levels.levels = {wc::CubeLevel{}, wc::CubeLevel{}};
    wc::ProbeView zero_size = probe.view;
    zero_size.specular = &zero_levels;
    wc::ProbeView nothing;
    for (const wc::ProbeView* view : {&probe.view, &no_lut, &zero_size, &nothing}) {
        std::vector<float> r(batch.n, 0.0f), g(batch.n, 0.0f), b(batch.n, 0.0f);
        wc::probe_lighting_batch_reference(*view, batch.inputs(0, batch.n), r.data(), g.data(), b.data());
        bool finite = true;
        for (size_t k = 0; k < batch.n; ++k)
            finite &= std::isfinite(r[k]) && std::isfinite(g[k]) && std::isfinite(b[k]);
        CHECK(finite);
    }
    // A zero normal takes the view vector, as the shading kernel does: same result as n = v.
    const float pos[3] = {0, 1, 0}, zero[3] = {0, 0, 0}, vdir[3] = {0.0f, 0.0f, 2.0f};
    const float c = 0.5f, rough = 0.3f, spec = 0.5f;
    const auto one = [&](const float* n) {
        wc::ProbeInputs in;
        in.count = 1;
        in.wx = pos, in.wy = pos + 1, in.wz = pos + 2;
        in.nx = n, in.ny = n + 1, in.nz = n + 2;
        in.vx = vdir, in.vy = vdir + 1, in.vz = vdir + 2;
        in.cr = in.cg = in.cb = &c;
        in.roughness = &rough, in.specular = &spec;
        float r = 0, g = 0, b = 0;
        wc::probe_lighting_batch_reference(probe.view, in, &r, &g, &b);
        return glm::vec3(r, g, b);
    };
    CHECK(one(zero) == one(vdir));
}

TEST_CASE("probe lighting SIMD matches the scalar reference on every target", "[probe]") {
    // Random points (a vector's lanes read many cube faces and levels) and a coherent batch (one
    // or two faces and levels a vector, as the pixels of a surface read).
    for (const ProbeBatch& batch : {ProbeBatch(1100, 9), ProbeBatch::coherent(1100)}) {
        const wc::CubeLevel sky = level_from(32, [](glm::vec3 d) {
            return glm::vec3(1.0f + d.y + 3.0f * std::max(d.x, 0.0f), 0.5f + 0.4f * d.z, 2.0f * d.x * d.x);
        });
        // Degenerate probes too: zero-size levels, no SH, no chain, an empty table (the fit).
        wc::CubeMap zero_levels;
        zero_levels.levels = {wc::CubeLevel{}, constant_level(2, glm::vec3(1.0f)), wc::CubeLevel{}};
        const wc::EnvBrdfLut empty_lut;
        const auto compare = [&](const wc::ProbeView& view, const char* what) {
            for (const wc::SimdTarget& t : wc::supported_simd_targets()) {
                const wc::ScopedSimdTarget scope(t);
                for (size_t n = 0; n <= 68; ++n)
                    for (size_t shift : {size_t(0), size_t(1)}) {
                        const size_t m = n == 68 ? 1000 : n;  // 0..67, and one long batch
                        INFO("target " << t.name << " probe " << what << " n " << m << " shift " << shift);
                        std::vector<float> rs(m + 2, 0.25f), gs(m + 2, 0.5f), bs(m + 2, 0.75f);
                        std::vector<float> rr = rs, gr = gs, br = bs;
                        const wc::ProbeInputs in = batch.inputs(shift, m, 0.9f, 1.1f);
                        wc::probe_lighting_batch_simd(view, in, rs.data() + 1, gs.data() + 1, bs.data() + 1);
                        wc::probe_lighting_batch_reference(view, in, rr.data() + 1, gr.data() + 1, br.data() + 1);
                        bool same = true;
                        for (size_t k = 0; k < m + 2; ++k) same &= rs[k] == rr[k] && gs[k] == gr[k] && bs[k] == br[k];
                        CHECK(same);
                    }
            }
        };
        for (wc::EnvBrdfMode mode : {wc::EnvBrdfMode::SplitSum, wc::EnvBrdfMode::Analytic})
            for (bool parallax : {true, false}) {
                TestProbe probe(sky, 8, mode, parallax);
                compare(probe.view, parallax ? "sky parallax" : "sky");
            }
        TestProbe probe(sky, 8, wc::EnvBrdfMode::SplitSum, true);
        wc::ProbeView view = probe.view;
        view.specular = &zero_levels;
        compare(view, "zero-size levels");
        view = probe.view;
        view.irradiance = nullptr;
        view.lut = &empty_lut;
        compare(view, "no SH and an empty table");
        view = probe.view;
        view.specular = nullptr;
        compare(view, "no chain");
        compare(wc::ProbeView{}, "nothing");
    }
}

TEST_CASE("probe lighting timing scalar vs SIMD", "[.probe_bench]") {
    const ProbeBatch batch(4096, 10, false);
    const wc::CubeLevel sky = level_from(64, [](glm::vec3 d) { return glm::vec3(1.0f + d.y, 0.5f, 2.0f * d.x * d.x); });
    TestProbe probe(sky, 16, wc::EnvBrdfMode::SplitSum, true);
    std::vector<float> r(batch.n), g(batch.n), b(batch.n);
    const wc::ProbeInputs in = batch.inputs(0, batch.n);
    const auto time = [&](auto&& fn) {
        double best = 1e30;
        for (int rep = 0; rep < 30; ++rep) {
            const auto t0 = std::chrono::steady_clock::now();
            fn();
            best = std::min(best, std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
        }
        return best / double(batch.n) * 1e9;
    };
    const double scalar =
        time([&] { wc::probe_lighting_batch_reference(probe.view, in, r.data(), g.data(), b.data()); });
    std::printf("probe_lighting_batch_reference scalar: %.1f ns/point\n", scalar);
    for (const wc::SimdTarget& t : wc::supported_simd_targets()) {
        const wc::ScopedSimdTarget scope(t);
        const double simd = time([&] { wc::probe_lighting_batch_simd(probe.view, in, r.data(), g.data(), b.data()); });
        std::printf("probe_lighting_batch_simd %s: %.1f ns/point\n", t.name, simd);
    }
}
