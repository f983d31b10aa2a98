// Fused SIMD mask kernels (noise_simd.h) against the scalar references of wet_mask.h on every
// target: D, the moving term, the threshold arithmetic and M bit-exact; the static term with
// f = 2 within its stated 1-ulp budget (x * x against glibc's powf(x, 2)), other f bit-exact.
#include <catch2/catch.hpp>
#include "tests/material/simd_support.h"

#include <cmath>
#include <cstdint>
#include <cstring>
#include <random>
#include <vector>

#include "wetcloth/material/noise_simd.h"
#include "wetcloth/material/wet_mask.h"
#include "wetcloth/material/wet_params.h"

namespace {

struct Batch {
    std::vector<float> u, v, px, py, pz;
    size_t size() const { return u.size(); }
};

// uv beyond [0, 1] (tiling) and object-space points of a metre-sized cloth.
Batch random_batch(uint32_t seed, size_t n) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> uv(-2.0f, 3.0f), p(-1.5f, 1.5f);
    Batch b;
    for (size_t k = 0; k < n; ++k) {
        b.u.push_back(uv(rng));
        b.v.push_back(uv(rng));
        b.px.push_back(p(rng));
        b.py.push_back(p(rng));
        b.pz.push_back(p(rng));
    }
    return b;
}

using wc::test::for_each_target;

// Distance in units in the last place between two finite floats of the same sign.
int64_t ulp_distance(float a, float b) {
    int32_t ia, ib;
    std::memcpy(&ia, &a, 4);
    std::memcpy(&ib, &b, 4);
    if ((ia < 0) != (ib < 0)) return (a == b) ? 0 : INT64_MAX;
    return std::llabs(int64_t(ia) - int64_t(ib));
}

std::vector<wc::WetParams> parameter_sets() {
    std::vector<wc::WetParams> sets(5);
    sets[1].mask_octaves = 0;
    sets[2].mask_octaves = 5;
    sets[2].mask_gain = 0.8f;
    sets[2].mask_frequency = 3.0f;
    sets[3].mask_octaves = 8;
    sets[3].mask_frequency = 1.0e4f;
    sets[3].anim_frequency = 40.0f;
    sets[4].mask_octaves = 1;
    sets[4].anim_frequency = 0.25f;
    sets[4].drift = glm::vec3(-1.0f, 0.0f, 7.5f);
    return sets;
}

}  // namespace

TEST_CASE("mask_D_batch_simd is bit-exact to mask_D on every target", "[wet_simd]") {
    const Batch b = random_batch(1, 2051);
    for (const wc::WetParams& params : parameter_sets()) {
        INFO("F_m " << params.mask_frequency << " O " << params.mask_octaves << " g " << params.mask_gain);
        std::vector<float> ref(b.size());
        for (size_t k = 0; k < b.size(); ++k) ref[k] = wc::mask_D(params, glm::vec2(b.u[k], b.v[k]));
        for_each_target([&] {
            for (size_t n : {size_t(0), size_t(1), size_t(7), size_t(33), size_t(300), b.size()}) {
                std::vector<float> out(n + 1, -5.0f);
                wc::mask_D_batch_simd(params, b.u.data(), b.v.data(), out.data(), n);
                bool same = out[n] == -5.0f;
                for (size_t k = 0; k < n; ++k) same &= out[k] == ref[k];
                INFO("n " << n);
                CHECK(same);
            }
        });
    }
}

TEST_CASE("moving_term_batch_simd is bit-exact to moving_term at small and huge t", "[wet_simd]") {
    const Batch b = random_batch(2, 1500);
    for (const wc::WetParams& params : parameter_sets())
        for (double t : {0.0, 0.3, 17.25, 12345.678, 1e6, 3.7e7}) {
            const wc::WetFrame frame = wc::make_wet_frame(params, t);
            INFO("t " << t << " F_a " << params.anim_frequency);
            std::vector<float> ref(b.size());
            for (size_t k = 0; k < b.size(); ++k)
                ref[k] = wc::moving_term(params, frame, glm::vec3(b.px[k], b.py[k], b.pz[k]));
            for_each_target([&] {
                std::vector<float> out(b.size());
                wc::moving_term_batch_simd(params, frame, b.px.data(), b.py.data(), b.pz.data(), out.data(), b.size());
                bool same = true;
                for (size_t k = 0; k < b.size(); ++k) same &= out[k] == ref[k];
                CHECK(same);
            });
        }
}

TEST_CASE("moving_term_batch_simd stays within 1e-5 of the double path at t = 1e6", "[wet_simd]") {
    // No drift or blockiness as t grows (spec "Large coordinates"): the lattice offset is
    // split in double by make_wet_frame, the kernel adds it in integers.
    const wc::WetParams params;
    const Batch b = random_batch(3, 4000);
    for (double t : {1e3, 1e6, 1e7}) {
        const wc::WetFrame frame = wc::make_wet_frame(params, t);
        for_each_target([&] {
            std::vector<float> out(b.size());
            wc::moving_term_batch_simd(params, frame, b.px.data(), b.py.data(), b.pz.data(), out.data(), b.size());
            double worst = 0.0;
            for (size_t k = 0; k < b.size(); ++k)
                worst =
                    std::max(worst, std::fabs(out[k] - wc::moving_term_double(params, t, b.px[k], b.py[k], b.pz[k])));
            INFO("t " << t << " max |simd - double| " << worst);
            CHECK(worst < 1e-5);
        });
    }
}

TEST_CASE("static_term_batch_simd is within 1 ulp of static_term for f = 2 and bit-exact for other f", "[wet_simd]") {
    const Batch b = random_batch(4, 20000);
    for (float f : {2.0f, 0.0f, 1.0f, 1.5f, 3.7f, 0.5f}) {
        wc::WetParams params;
        params.f = f;
        std::vector<float> ref(b.size());
        for (size_t k = 0; k < b.size(); ++k) ref[k] = wc::static_term(params, glm::vec3(b.px[k], b.py[k], b.pz[k]));
        for_each_target([&] {
            std::vector<float> out(b.size());
            wc::static_term_batch_simd(params, b.px.data(), b.py.data(), b.pz.data(), out.data(), b.size());
            int64_t worst = 0;
            size_t differing = 0;
            for (size_t k = 0; k < b.size(); ++k) {
                worst = std::max(worst, ulp_distance(out[k], ref[k]));
                differing += out[k] != ref[k];
            }
            INFO("f " << f << ": " << differing << " of " << b.size() << " differ, by at most " << worst << " ulp");
            if (f == 2.0f) {
                // x * x is correctly rounded; glibc's powf(x, 2) is not always (0.82 ulp bound).
                CHECK(worst <= 1);
                CHECK(differing * 100 < b.size());  // measured: about 0.04% of inputs
            } else {
                CHECK(differing == 0);
            }
        });
    }
}

TEST_CASE("mask_threshold_batch_simd is the reference arithmetic on the kernels' terms", "[wet_simd]") {
    const Batch b = random_batch(5, 3000);
    for (const wc::WetParams& params : parameter_sets())
        for (double t : {0.0, 0.3, 0.6, 1e6}) {
            const wc::WetFrame frame = wc::make_wet_frame(params, t);
            for_each_target([&] {
                std::vector<float> w(b.size()), moving(b.size()), stat(b.size());
                wc::mask_threshold_batch_simd(params, frame, b.px.data(), b.py.data(), b.pz.data(), w.data(), b.size());
                wc::moving_term_batch_simd(params, frame, b.px.data(), b.py.data(), b.pz.data(), moving.data(),
                                           b.size());
                wc::static_term_batch_simd(params, b.px.data(), b.py.data(), b.pz.data(), stat.data(), b.size());
                bool same = true;
                double worst = 0.0;
                for (size_t k = 0; k < b.size(); ++k) {
                    same &= w[k] == wc::mask_threshold(frame.time, moving[k], stat[k]);
                    const glm::vec3 p(b.px[k], b.py[k], b.pz[k]);
                    const float ref =
                        wc::mask_threshold(frame.time, wc::moving_term(params, frame, p), wc::static_term(params, p));
                    // The static term's 1-ulp budget (<= 2^-24 for values <= 1) moves w by at
                    // most that plus one rounding of w.
                    worst = std::max(worst, std::fabs(double(w[k]) - ref) /
                                                std::max(std::ldexp(1.0, -24), double(std::fabs(ref)) * 0x1p-23));
                }
                INFO("t " << t << " worst |w - w_ref| in ulps " << worst);
                CHECK(same);
                CHECK(worst <= 2.0);
            });
        }
}

TEST_CASE("mask_M_batch_simd is mask_M of the kernels' D and w and differs from the reference only on print edges",
          "[wet_simd]") {
    const Batch b = random_batch(6, 20000);
    for (const wc::WetParams& params : parameter_sets())
        for (double t : {0.0, 0.3, 0.6, 1.5}) {
            const wc::WetFrame frame = wc::make_wet_frame(params, t);
            for_each_target([&] {
                const size_t n = b.size();
                std::vector<float> M(n), D(n), w(n);
                wc::mask_M_batch_simd(params, frame, b.u.data(), b.v.data(), b.px.data(), b.py.data(), b.pz.data(),
                                      M.data(), n);
                wc::mask_D_batch_simd(params, b.u.data(), b.v.data(), D.data(), n);
                wc::mask_threshold_batch_simd(params, frame, b.px.data(), b.py.data(), b.pz.data(), w.data(), n);
                bool same = true;
                size_t edge_flips = 0;
                bool flips_on_edges = true;
                for (size_t k = 0; k < n; ++k) {
                    same &= M[k] == wc::mask_M(D[k], w[k]);
                    const glm::vec3 p(b.px[k], b.py[k], b.pz[k]);
                    const float w_ref =
                        wc::mask_threshold(frame.time, wc::moving_term(params, frame, p), wc::static_term(params, p));
                    const float M_ref = wc::mask_M(wc::mask_D(params, glm::vec2(b.u[k], b.v[k])), w_ref);
                    if (M[k] != M_ref) {
                        ++edge_flips;
                        flips_on_edges &= std::fabs(D[k] - w_ref) <= 4.0 * 0x1p-24 * std::max(1.0f, std::fabs(w_ref));
                    }
                }
                INFO("t " << t << ": " << edge_flips << " of " << n << " points switch wet/dry");
                CHECK(same);
                CHECK(flips_on_edges);
                CHECK(edge_flips * 1000 < n);
            });
        }
}
