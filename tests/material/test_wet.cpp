// The mask D and M (paper 2.1, spec 2.1) and the animated threshold w_P(t) (paper 2.2,
// spec 2.2): values, the M rules, large times and the wet share of the default material.
#include <catch2/catch.hpp>
#include <cmath>
#include <limits>
#include <random>

#include "wetcloth/material/noise.h"
#include "wetcloth/material/wet_mask.h"

namespace {

// Spec 2.1 in double, from noise3_double, at the coordinates the float path forms
// (float(F_m 2^o) * u rounded to float), so only the noise evaluation differs.
double expected_D(const wc::WetParams& params, float u, float v) {
    double sum = 0.0, amplitude = 1.0;
    for (int o = 0; o < params.mask_octaves; ++o) {
        const float frequency = params.mask_frequency * float(1 << o);
        sum += amplitude * wc::noise3_double(frequency * u, frequency * v, 0.0);
        amplitude *= params.mask_gain;
    }
    return std::clamp(0.5 + 0.5 * sum, 0.0, 1.0);
}

}  // namespace

TEST_CASE("mask_D at hand-computed points", "[wet]") {
    wc::WetParams params;
    // Every octave samples a lattice point, where the noise is 0: D = 0.5.
    CHECK(wc::mask_D(params, {0.0f, 0.0f}) == 0.5f);
    CHECK(wc::mask_D(params, {0.5f, 0.25f}) == 0.5f);  // 24 u, 24 v, 48 u, 48 v all integers
    CHECK(wc::mask_D_double(params, 0.0, 0.0) == 0.5);

    // F_m = 1/4, uv = (1, 0): octave 0 samples noise3(1/4, 0, 0), octave 1 noise3(1/2, 0, 0).
    // In cell (0, 0, 0) with y = z = 0 only corners (0,0,0) and (1,0,0) count:
    //   hash(0,0,0) = P[P[P[0]] + 0] = P[P[151]] = P[17] = 36, 36 & 15 = 4: grad = x + z
    //   hash(1,0,0) = P[P[P[1]] + 0] = P[P[160]] = P[119] = 86, 86 & 15 = 6: grad = x - z
    // noise3(x, 0, 0) = lerp(fade(x), x, x - 1) = x - fade(x).
    //   x = 1/2: 1/2 - 1/2 = 0;  x = 1/4: 1/4 - 53/512 = 75/512 = 0.146484375.
    // D = 0.5 + 0.5 (75/512 + 0.5 * 0) = 0.5732421875 (all exact in float).
    params.mask_frequency = 0.25f;
    CHECK(wc::noise3(0.25f, 0.0f, 0.0f) == 0.146484375f);
    CHECK(wc::noise3(0.5f, 0.0f, 0.0f) == 0.0f);
    CHECK(wc::mask_D(params, {1.0f, 0.0f}) == 0.5732421875f);
    CHECK(wc::mask_D_double(params, 1.0, 0.0) == 0.5732421875);
}

TEST_CASE("mask_D follows the spec formula at random points", "[wet]") {
    std::mt19937 rng(21);
    std::uniform_real_distribution<float> unit(0.0f, 1.0f);
    for (int octaves : {1, 2, 3, 8}) {
        wc::WetParams params;
        params.mask_octaves = octaves;
        params.mask_gain = octaves == 3 ? 0.7f : 0.5f;
        double worst = 0.0;
        for (int k = 0; k < 5000; ++k) {
            const float u = unit(rng) * 3.0f - 1.0f, v = unit(rng) * 3.0f - 1.0f;
            const double expected = expected_D(params, u, v);
            worst = std::max(worst, std::fabs(wc::mask_D(params, {u, v}) - expected));
            // The double twin in pure double: same formula, its own products.
            double sum = 0.0, amplitude = 1.0;
            for (int o = 0; o < octaves; ++o) {
                const double frequency = double(params.mask_frequency) * double(1 << o);
                sum += amplitude * wc::noise3_double(frequency * u, frequency * v, 0.0);
                amplitude *= double(params.mask_gain);
            }
            REQUIRE(wc::mask_D_double(params, u, v) == std::clamp(0.5 + 0.5 * sum, 0.0, 1.0));
        }
        INFO("octaves " << octaves << ": max |mask_D - formula| = " << worst);
        CHECK(worst < 2e-6);
    }
}

TEST_CASE("mask_M follows the rule of paper 2.1", "[wet]") {
    CHECK(wc::mask_M(0.1f, 0.72f) == 0.9f);        // the paper's example
    CHECK(wc::mask_M(0.3f, 0.3f) == 1.0f - 0.3f);  // D = w is inside
    CHECK(wc::mask_M(std::nextafter(0.3f, 1.0f), 0.3f) == 0.0f);
    CHECK(wc::mask_M(0.0f, 0.0f) == 1.0f);
    CHECK(wc::mask_M(0.0f, -1e-7f) == 0.0f);  // w < 0: nothing is wet
    CHECK(wc::mask_M(0.5f, -0.5f) == 0.0f);
    CHECK(wc::mask_M(-0.01f, 0.5f) == 0.0f);  // D outside [0, 1] never counts
    CHECK(wc::mask_M(1.0f, 5.0f) == 0.0f);    // wet but D = 1: M = 1 - D = 0
    CHECK(wc::mask_M(0.25f, std::numeric_limits<float>::quiet_NaN()) == 0.0f);
    CHECK(wc::mask_M_double(0.3, 0.3) == 0.7);
    CHECK(wc::mask_M_double(std::nextafter(0.3, 1.0), 0.3) == 0.0);
    CHECK(wc::mask_threshold(0.5f, 0.25f, 0.125f) == 0.625f);
    CHECK(wc::mask_threshold(1.0e6f, 0.5f, 0.25f) == (1.0e6f + 0.5f) - 0.25f);
}

TEST_CASE("w_P(t) is n01 - n01^f at t = 0 and everything is wet past t = 2", "[wet]") {
    const wc::WetParams params;  // f = 2
    std::mt19937 rng(8);
    std::uniform_real_distribution<float> coord(-2.0f, 2.0f);
    const wc::WetFrame t0 = wc::make_wet_frame(params, 0.0);
    const wc::WetFrame t2 = wc::make_wet_frame(params, 2.01);
    float lowest = 1.0f, highest = -1.0f;
    for (int k = 0; k < 20000; ++k) {
        const glm::vec3 p(coord(rng), coord(rng), coord(rng));
        const float stat = wc::static_term(params, p);
        // At t = 0 the moving and static terms read the same noise, x = n01(F_a p).
        const float x =
            wc::n01(wc::noise3(params.anim_frequency * p.x, params.anim_frequency * p.y, params.anim_frequency * p.z));
        REQUIRE(wc::moving_term(params, t0, p) == x);
        REQUIRE(std::fabs(stat - x * x) <= 1e-7f);  // powf need not round x^2 exactly
        const float w = wc::mask_threshold(t0.time, wc::moving_term(params, t0, p), stat);
        REQUIRE(w >= -1.0f);
        REQUIRE(w <= 1.0f);
        REQUIRE(w >= 0.0f);           // x - x^2 >= 0 on [0, 1]
        REQUIRE(w <= 0.25f + 1e-7f);  // max of x - x^2
        lowest = std::min(lowest, w);
        highest = std::max(highest, w);
        const float w2 = wc::mask_threshold(t2.time, wc::moving_term(params, t2, p), stat);
        REQUIRE(w2 > 1.0f);
        REQUIRE(wc::mask_M(0.99f, w2) == 1.0f - 0.99f);
    }
    INFO("w at t = 0 in [" << lowest << ", " << highest << "]");
    CHECK(highest > 0.2f);  // the bound is reached, not just respected
}

TEST_CASE("static_term is n01 to the power f and 1 when f = 0", "[wet]") {
    wc::WetParams params;
    const glm::vec3 p(0.123f, -0.456f, 0.789f);
    const float x = wc::n01(wc::noise3(3.0f * p.x, 3.0f * p.y, 3.0f * p.z));
    CHECK(std::fabs(wc::static_term(params, p) - double(x) * x) < 1e-7);
    params.f = 0.0f;
    CHECK(wc::static_term(params, p) == 1.0f);
    CHECK(wc::static_term_double(params, p.x, p.y, p.z) == 1.0);
    params.f = 5.5f;
    CHECK(std::fabs(wc::static_term(params, p) - wc::static_term_double(params, p.x, p.y, p.z)) < 2e-6);
    // F_a p on the lattice: n01 = 0.5.
    params.f = 2.0f;
    CHECK(wc::static_term(params, {0.0f, 0.0f, 0.0f}) == 0.25f);
    CHECK(wc::static_term(params, {1.0f, 2.0f, -1.0f}) == 0.25f);
}

TEST_CASE("make_wet_frame splits F_a s t in double", "[wet]") {
    const wc::WetParams params;
    for (double t : {0.0, 0.3, 17.25, 1e3, 12345.678, 1e6, 3.7e7}) {
        const wc::WetFrame frame = wc::make_wet_frame(params, t);
        INFO("t = " << t);
        CHECK(frame.time == float(t));
        const double drift[3] = {params.drift.x, params.drift.y, params.drift.z};
        for (int i = 0; i < 3; ++i) {
            const wc::LatticeSplit expected = wc::split_lattice(double(params.anim_frequency) * drift[i] * t);
            CHECK(frame.offset_i[i] == expected.i);
            CHECK(frame.offset_f[i] == expected.frac);
        }
    }
}

TEST_CASE("the moving term stays accurate and smooth at t = 1e6", "[wet]") {
    const wc::WetParams params;
    std::mt19937 rng(31);
    std::uniform_real_distribution<float> coord(-1.5f, 1.5f);
    for (double t : {0.3, 1e3, 1e6, 1e7}) {
        const wc::WetFrame frame = wc::make_wet_frame(params, t);
        double worst = 0.0;
        for (int k = 0; k < 2000; ++k) {
            const glm::vec3 p(coord(rng), coord(rng), coord(rng));
            worst = std::max(
                worst, std::fabs(wc::moving_term(params, frame, p) - wc::moving_term_double(params, t, p.x, p.y, p.z)));
        }
        INFO("t = " << t << ": max |float - double| = " << worst);
        CHECK(worst < 2e-6);
    }

    // Steps of dt = 1e-3 at t = 1e6 (float t itself cannot hold them: ulp(1e6) = 1/16) move
    // the float term as much as the double one: no freezing, no blocks.
    const double t = 1e6, dt = 1e-3;
    double sum_float = 0.0, sum_double = 0.0, worst_step = 0.0;
    int moved = 0;
    const int points = 500;
    for (int k = 0; k < points; ++k) {
        const glm::vec3 p(coord(rng), coord(rng), coord(rng));
        float previous = wc::moving_term(params, wc::make_wet_frame(params, t), p);
        double previous_d = wc::moving_term_double(params, t, p.x, p.y, p.z);
        for (int step = 1; step <= 4; ++step) {
            const double ts = t + step * dt;
            const float now = wc::moving_term(params, wc::make_wet_frame(params, ts), p);
            const double now_d = wc::moving_term_double(params, ts, p.x, p.y, p.z);
            const double change = double(now) - previous, change_d = now_d - previous_d;
            sum_float += std::fabs(change);
            sum_double += std::fabs(change_d);
            worst_step = std::max(worst_step, std::fabs(change - change_d));
            if (change != 0.0) ++moved;
            previous = now;
            previous_d = now_d;
        }
    }
    INFO("mean |step|: float " << sum_float / (4 * points) << ", double " << sum_double / (4 * points)
                               << "; worst step difference " << worst_step << "; steps that moved " << moved << " of "
                               << 4 * points);
    CHECK(sum_double / (4 * points) > 1e-4);  // the steps are large enough to measure
    CHECK(std::fabs(sum_float - sum_double) < 0.02 * sum_double);
    CHECK(worst_step < 2e-6);
    CHECK(moved > 4 * points * 95 / 100);
}

TEST_CASE("the wet share of a plane grows with t as spec 2.2 says (about 3% 58% 93%)", "[wet]") {
    const wc::WetParams params;
    const int n = 400;
    double previous = -1.0;
    const double times[] = {0.0, 0.3, 0.6};
    const double lower[] = {0.005, 0.40, 0.80};
    const double upper[] = {0.10, 0.75, 0.99};
    for (int ti = 0; ti < 3; ++ti) {
        const wc::WetFrame frame = wc::make_wet_frame(params, times[ti]);
        long wet = 0;
        long wet_double = 0;
        for (int i = 0; i < n; ++i)
            for (int j = 0; j < n; ++j) {
                const float u = (i + 0.5f) / n, v = (j + 0.5f) / n;
                const glm::vec3 p(2.0f * u - 1.0f, 0.3f, 2.0f * v - 1.0f);
                const float D = wc::mask_D(params, {u, v});
                const float w =
                    wc::mask_threshold(frame.time, wc::moving_term(params, frame, p), wc::static_term(params, p));
                if (wc::mask_M(D, w) > 0.0f) ++wet;
                const double Dd = wc::mask_D_double(params, u, v);
                const double wd = (times[ti] + wc::moving_term_double(params, times[ti], p.x, p.y, p.z)) -
                                  wc::static_term_double(params, p.x, p.y, p.z);
                if (wc::mask_M_double(Dd, wd) > 0.0) ++wet_double;
            }
        const double share = double(wet) / (double(n) * n);
        const double share_double = double(wet_double) / (double(n) * n);
        WARN("wet share at t = " << times[ti] << ": " << 100.0 * share << "% (double path " << 100.0 * share_double
                                 << "%)");
        CHECK(share >= lower[ti]);
        CHECK(share <= upper[ti]);
        CHECK(share > previous);
        CHECK(std::fabs(share - share_double) < 1e-3);
        previous = share;
    }
}
