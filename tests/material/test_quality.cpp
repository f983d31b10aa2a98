// The material's quality options (shade.h ShadeQuality): the fast Smith-GGX V
// against the exact one (a bound proved in brdf.h, measured on a grid, and the radiance it
// gives), the mask's edge filtered over the pixel footprint (its range, its hard-step cases,
// and its error against a supersampled hard mask on a strip across prints), SIMD against the
// scalar references with each option on every target, and finite outputs for hostile input.
#include <catch2/catch.hpp>
#include "tests/material/simd_support.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "wetcloth/material/brdf.h"
#include "wetcloth/material/noise_simd.h"
#include "wetcloth/material/shade.h"
#include "wetcloth/material/shade_simd.h"
#include "wetcloth/material/wet_mask.h"

namespace {

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
constexpr float kInf = std::numeric_limits<float>::infinity();

// Inputs of a shading batch with the four uv derivatives. Derivatives are one pixel's step of
// a metre-sized cloth seen at about 1000 pixels (1/1000 to 1/100 uv), with every 23rd point's
// hostile: zero, NaN, infinite, huge (1e30, 3e38), tiny (1e-30) or mixed.
struct Batch {
    std::vector<float> u, v, px, py, pz, nx, ny, nz, vx, vy, vz, br, bg, bb, dudx, dvdx, dudy, dvdy;
    size_t n;

    Batch(size_t count, unsigned seed, bool hostile_derivatives = true) : n(count) {
        std::mt19937 rng(seed);
        std::uniform_real_distribution<float> unit(0.0f, 1.0f), signed_unit(-1.0f, 1.0f);
        for (auto* a : {&u, &v, &px, &py, &pz, &nx, &ny, &nz, &vx, &vy, &vz, &br, &bg, &bb, &dudx, &dvdx, &dudy, &dvdy})
            a->resize(count + 3);
        for (size_t k = 0; k < count + 3; ++k) {
            u[k] = 2.0f * unit(rng), v[k] = 2.0f * unit(rng) - 0.5f;
            px[k] = 2.0f * signed_unit(rng), py[k] = 0.3f * signed_unit(rng), pz[k] = 2.0f * signed_unit(rng);
            nx[k] = 0.4f * signed_unit(rng), ny[k] = 0.4f * signed_unit(rng) + 0.5f, nz[k] = 0.4f * signed_unit(rng);
            vx[k] = 3.0f * signed_unit(rng), vy[k] = 2.0f + 3.0f * unit(rng), vz[k] = 3.0f * signed_unit(rng);
            br[k] = unit(rng), bg[k] = unit(rng), bb[k] = unit(rng);
            const float scale = std::pow(10.0f, -3.0f + unit(rng));
            dudx[k] = scale * signed_unit(rng), dvdx[k] = scale * signed_unit(rng);
            dudy[k] = scale * signed_unit(rng), dvdy[k] = scale * signed_unit(rng);
            switch (k % 37) {  // degenerate normals and view vectors, as test_shade_simd.cpp
                case 5: nx[k] = ny[k] = nz[k] = 0.0f; break;
                case 13: nx[k] = ny[k] = nz[k] = 0.0f, vx[k] = vy[k] = vz[k] = 0.0f; break;
                case 17: ny[k] = kNaN; break;
                case 21: vz[k] = kInf; break;
                case 33: nx[k] = -vx[k], ny[k] = -vy[k], nz[k] = -vz[k]; break;
                default: break;
            }
            if (!hostile_derivatives) continue;
            switch (k % 23) {
                case 1: dudx[k] = dvdx[k] = dudy[k] = dvdy[k] = 0.0f; break;
                case 3: dudx[k] = kNaN; break;
                case 5: dvdy[k] = kInf; break;
                case 7: dudy[k] = -kInf, dvdx[k] = kNaN; break;
                case 9: dudx[k] = 1e30f, dvdy[k] = -1e30f; break;
                case 11: dudx[k] = dvdx[k] = dudy[k] = dvdy[k] = 3e38f; break;  // u + du overflows
                case 13: dudx[k] = 1e-30f, dvdx[k] = dudy[k] = dvdy[k] = 0.0f; break;
                case 15: dudx[k] = dvdx[k] = 0.0f; break;  // one axis degenerate
                default: break;
            }
        }
    }
    wc::ShadeInputs inputs(size_t shift, size_t count, wc::ShadeQuality quality, bool derivatives = true) const {
        wc::ShadeInputs in;
        in.count = count;
        in.u = u.data() + shift, in.v = v.data() + shift;
        in.px = px.data() + shift, in.py = py.data() + shift, in.pz = pz.data() + shift;
        in.nx = nx.data() + shift, in.ny = ny.data() + shift, in.nz = nz.data() + shift;
        in.vx = vx.data() + shift, in.vy = vy.data() + shift, in.vz = vz.data() + shift;
        in.br = br.data() + shift, in.bg = bg.data() + shift, in.bb = bb.data() + shift;
        in.quality = quality;
        if (derivatives) {
            in.dudx = dudx.data() + shift, in.dvdx = dvdx.data() + shift;
            in.dudy = dudy.data() + shift, in.dvdy = dvdy.data() + shift;
        }
        return in;
    }
};

// Every output of a batch, surface outputs included.
struct Outputs {
    std::vector<float> r, g, b, mask, cr, cg, cb, roughness, specular;
    explicit Outputs(size_t n) {
        for (auto* a : all()) a->assign(n, 1234.5f);
    }
    std::vector<std::vector<float>*> all() { return {&r, &g, &b, &mask, &cr, &cg, &cb, &roughness, &specular}; }
    wc::ShadeOutputs view() {
        return {r.data(),  g.data(),  b.data(),         mask.data(),    cr.data(),
                cg.data(), cb.data(), roughness.data(), specular.data()};
    }
    bool all_finite() {
        bool ok = true;
        for (auto* a : all())
            for (float x : *a) ok &= std::isfinite(x);
        return ok;
    }
};

using wc::test::for_each_target;

constexpr wc::ShadeQuality kFast{true, false};
constexpr wc::ShadeQuality kFilter{false, true};
constexpr wc::ShadeQuality kBoth{true, true};

}  // namespace

// --- Fast Smith-GGX -------------------------------------------------------------------------

TEST_CASE("fast Smith-GGX V is within 1 - 1/sqrt(2) below the exact V on a grid", "[quality]") {
    // brdf.h: V_fast / V in [1/sqrt(2), 1]; float rounding adds a few ulps.
    const double low = 1.0 / std::sqrt(2.0) * (1.0 - 1e-5), high = 1.0 + 1e-5;
    double worst = 1.0, worst_typical = 1.0;
    bool in_bound = true;
    for (int i = 0; i <= 200; ++i) {
        const float n_dot_v = std::max(i / 200.0f, wc::kMinNdotV);
        for (int j = 0; j <= 200; ++j) {
            const float n_dot_l = j / 200.0f;
            for (int a = 0; a <= 60; ++a) {
                const float alpha = std::max(std::pow(10.0f, -3.0f + a / 20.0f), wc::kMinGgxAlpha);
                const double exact = wc::v_smith_ggx_correlated(n_dot_v, n_dot_l, alpha);
                const double fast = wc::v_smith_ggx_correlated_fast(n_dot_v, n_dot_l, alpha);
                const double ratio = fast / exact;
                in_bound &= std::isfinite(fast) && ratio >= low && ratio <= high;
                worst = std::min(worst, ratio);
                if (n_dot_v >= 0.25f && n_dot_l >= 0.25f) worst_typical = std::min(worst_typical, ratio);
            }
        }
    }
    CAPTURE(1.0 - worst, 1.0 - worst_typical);
    CHECK(in_bound);
    CHECK(1.0 - worst > 0.28);          // the bound is reached (n.v = n.l = a, small a)
    CHECK(1.0 - worst_typical < 0.22);  // measured 20.9% for n.v, n.l >= 0.25
    // Exact where each chord meets its root: a = 1, and n.v = n.l = 1.
    CHECK(wc::v_smith_ggx_correlated_fast(0.3f, 0.7f, 1.0f) == wc::v_smith_ggx_correlated(0.3f, 0.7f, 1.0f));
    CHECK(wc::v_smith_ggx_correlated_fast(1.0f, 1.0f, 0.2f) == wc::v_smith_ggx_correlated(1.0f, 1.0f, 0.2f));
}

TEST_CASE("fast Smith-GGX radiance stays within the V bound of the exact radiance", "[quality]") {
    // L = (k_d C / pi + k_s D V F) n.l E + L_a C with every term non-negative: the fast V can
    // only lower L, by at most the factor 1/sqrt(2) of V.
    const Batch batch(4000, 11, false);
    const wc::AnalyticLighting lighting = wc::test::random_lights(3);
    for (float roughness : {0.0f, 0.15f, 0.5f, 0.9f, 1.0f}) {
        wc::DryParams params;
        params.roughness = roughness;
        params.specular = 1.0f;
        Outputs exact(batch.n), fast(batch.n);
        wc::shade_dry_batch_reference(params, lighting, batch.inputs(0, batch.n, {}), exact.view());
        wc::shade_dry_batch_reference(params, lighting, batch.inputs(0, batch.n, kFast), fast.view());
        bool in_bound = true, some_lower = false;
        for (size_t k = 0; k < batch.n; ++k)
            for (int c = 0; c < 3; ++c) {
                const double e = (c == 0 ? exact.r : c == 1 ? exact.g : exact.b)[k];
                const double f = (c == 0 ? fast.r : c == 1 ? fast.g : fast.b)[k];
                in_bound &= std::isfinite(f) && f <= e * (1.0 + 1e-5) && f >= e / std::sqrt(2.0) * (1.0 - 1e-5);
                some_lower |= f < e * (1.0 - 1e-3);
            }
        CAPTURE(roughness);
        CHECK(in_bound);
        if (roughness > 0.0f && roughness < 1.0f) CHECK(some_lower);
        CHECK(exact.roughness == fast.roughness);  // the surface outputs do not depend on V
    }
}

TEST_CASE("shade batches in SIMD with fast_smith give the scalar bits on every target", "[quality]") {
    const Batch batch(1100, 12);
    wc::DryParams dry;
    dry.roughness = 0.35f;
    wc::WetParams wet;
    wet.f = 1.5f;  // powf per lane: the mask is bit-exact, so every output is
    for (int light_count : {0, 1, 8})
        for_each_target([&] {
            const wc::AnalyticLighting lighting = wc::test::random_lights(light_count);
            const wc::WetFrame frame = wc::make_wet_frame(wet, 0.4);
            for (size_t n : {size_t(0), size_t(1), size_t(7), size_t(17), size_t(33), size_t(257), size_t(1100)})
                for (size_t shift : {size_t(0), size_t(1)}) {
                    if (n + shift > batch.n + 3) continue;
                    INFO("lights " << light_count << " n " << n << " shift " << shift);
                    Outputs simd(n), ref(n), wet_simd(n), wet_ref(n);
                    wc::shade_dry_batch_simd(dry, lighting, batch.inputs(shift, n, kFast), simd.view());
                    wc::shade_dry_batch_reference(dry, lighting, batch.inputs(shift, n, kFast), ref.view());
                    CHECK(simd.r == ref.r);
                    CHECK(simd.g == ref.g);
                    CHECK(simd.b == ref.b);
                    wc::shade_wet_batch_simd(wet, frame, lighting, batch.inputs(shift, n, kFast), wet_simd.view());
                    wc::shade_wet_batch_reference(wet, frame, lighting, batch.inputs(shift, n, kFast), wet_ref.view());
                    CHECK(wet_simd.mask == wet_ref.mask);
                    CHECK(wet_simd.r == wet_ref.r);
                    CHECK(wet_simd.g == wet_ref.g);
                    CHECK(wet_simd.b == wet_ref.b);
                    CHECK(wet_simd.roughness == wet_ref.roughness);
                }
        });
}

// --- Mask filter ----------------------------------------------------------------------------

TEST_CASE("mask_M_filtered is the box-filtered step and the hard step without a footprint", "[quality]") {
    CHECK(wc::mask_M_filtered(0.3f, 0.0f, 0.5f) == wc::mask_M(0.3f, 0.5f));
    CHECK(wc::mask_M_filtered(0.6f, 0.0f, 0.5f) == 0.0f);
    CHECK(wc::mask_M_filtered(0.3f, kNaN, 0.5f) == wc::mask_M(0.3f, 0.5f));
    CHECK(wc::mask_M_filtered(0.3f, kInf, 0.5f) == wc::mask_M(0.3f, 0.5f));
    CHECK(wc::mask_M_filtered(0.3f, -0.1f, 0.5f) == wc::mask_M(0.3f, 0.5f));
    // D = w: half the footprint is wet.
    CHECK(wc::mask_M_filtered(0.5f, 0.1f, 0.5f) == 0.5f * 0.5f);
    // A quarter of the footprint (width 0.2) from the edge: 3/4 or 1/4 wet.
    CHECK(wc::mask_M_filtered(0.45f, 0.2f, 0.5f) == Approx(0.55 * 0.75).epsilon(1e-6));
    CHECK(wc::mask_M_filtered(0.55f, 0.2f, 0.5f) == Approx(0.45 * 0.25).epsilon(1e-6));
    // Past half the footprint: the hard step's values.
    CHECK(wc::mask_M_filtered(0.3f, 0.2f, 0.5f) == 1.0f - 0.3f);
    CHECK(wc::mask_M_filtered(0.7f, 0.2f, 0.5f) == 0.0f);
    // NaN or infinite w, tiny fw, D outside [0, 1].
    CHECK(wc::mask_M_filtered(0.3f, 0.2f, kNaN) == 0.0f);
    CHECK(wc::mask_M_filtered(0.3f, 0.2f, kInf) == 1.0f - 0.3f);
    CHECK(wc::mask_M_filtered(0.3f, 0.2f, -kInf) == 0.0f);
    CHECK(wc::mask_M_filtered(0.3f, 1e-45f, 0.3f + 1e-7f) == 1.0f - 0.3f);
    CHECK(wc::mask_M_filtered(-0.1f, 0.2f, 0.5f) == 0.0f);
    // From uv: zero, NaN or infinite derivatives give the hard step.
    const wc::WetParams params;
    const glm::vec2 uv(0.37f, 0.81f);
    const float D = wc::mask_D(params, uv);
    for (float w : {D - 0.01f, D, D + 0.01f}) {
        const float hard = wc::mask_M(D, w);
        CHECK(wc::mask_M_filtered(params, uv, {0, 0}, {0, 0}, w) == hard);
        CHECK(wc::mask_M_filtered(params, uv, {kNaN, 0.001f}, {0, 0.001f}, w) == hard);
        CHECK(wc::mask_M_filtered(params, uv, {0.001f, 0}, {0, kInf}, w) == hard);
        const float huge = wc::mask_M_filtered(params, uv, {3e38f, 0}, {0, 3e38f}, w);
        CHECK((huge >= 0.0f && huge <= 1.0f - D));
    }
}

TEST_CASE("filtered M stays in 0 to 1-D and equals the hard M for zero derivatives", "[quality]") {
    const wc::WetParams params;
    std::mt19937 rng(5);
    std::uniform_real_distribution<float> unit(0.0f, 1.0f), signed_unit(-1.0f, 1.0f);
    bool in_range = true, zero_is_hard = true;
    size_t partial = 0;
    for (int k = 0; k < 20000; ++k) {
        const glm::vec2 uv(unit(rng), unit(rng));
        const float scale = std::pow(10.0f, -4.0f + 4.0f * unit(rng));
        const glm::vec2 dx(scale * signed_unit(rng), scale * signed_unit(rng));
        const glm::vec2 dy(scale * signed_unit(rng), scale * signed_unit(rng));
        const float w = 1.2f * unit(rng) - 0.1f;
        const float D = wc::mask_D(params, uv);
        const float M = wc::mask_M_filtered(params, uv, dx, dy, w);
        in_range &= M >= 0.0f && M <= 1.0f - D;
        partial += M > 0.0f && M < 1.0f - D;
        zero_is_hard &= wc::mask_M_filtered(params, uv, {0, 0}, {0, 0}, w) == wc::mask_M(D, w);
    }
    CHECK(in_range);
    CHECK(zero_is_hard);
    CHECK(partial > 1000);  // the filter does act on edges

    // The shading batches: zero derivatives, or none, with mask_filter on give today's bits.
    const Batch batch(700, 6, false);
    std::vector<float> zeros(batch.n + 3, 0.0f);
    const wc::WetFrame frame = wc::make_wet_frame(params, 0.3);
    const wc::AnalyticLighting lighting = wc::test::random_lights(2);
    const auto zero_derivatives = [&] {
        wc::ShadeInputs in = batch.inputs(0, batch.n, kFilter);
        in.dudx = in.dvdx = in.dudy = in.dvdy = zeros.data();
        return in;
    };
    Outputs hard(batch.n), zero(batch.n), none(batch.n);
    wc::shade_wet_batch_reference(params, frame, lighting, batch.inputs(0, batch.n, {}), hard.view());
    wc::shade_wet_batch_reference(params, frame, lighting, zero_derivatives(), zero.view());
    wc::shade_wet_batch_reference(params, frame, lighting, batch.inputs(0, batch.n, kFilter, false), none.view());
    CHECK(zero.mask == hard.mask);
    CHECK(zero.r == hard.r);
    CHECK(none.mask == hard.mask);
    CHECK(none.b == hard.b);
    for_each_target([&] {
        Outputs simd_hard(batch.n), simd_zero(batch.n), simd_none(batch.n);
        wc::shade_wet_batch_simd(params, frame, lighting, batch.inputs(0, batch.n, {}), simd_hard.view());
        wc::shade_wet_batch_simd(params, frame, lighting, zero_derivatives(), simd_zero.view());
        wc::shade_wet_batch_simd(params, frame, lighting, batch.inputs(0, batch.n, kFilter, false), simd_none.view());
        CHECK(simd_zero.mask == simd_hard.mask);
        CHECK(simd_zero.r == simd_hard.r);
        CHECK(simd_zero.g == simd_hard.g);
        CHECK(simd_none.mask == simd_hard.mask);
        CHECK(simd_none.b == simd_hard.b);
    });
}

TEST_CASE("mask_M_filtered_batch_simd gives the bits of mask_M_filtered on every target", "[quality]") {
    const Batch batch(3000, 7);
    wc::WetParams params_set[3];
    params_set[1].f = 1.5f;  // powf per lane: w and so M bit-exact to the scalar everywhere
    params_set[2].mask_octaves = 4;
    for (const wc::WetParams& params : params_set)
        for (double t : {0.0, 0.3, 0.6, 2.0})
            for_each_target([&] {
                const wc::WetFrame frame = wc::make_wet_frame(params, t);
                for (size_t n : {size_t(0), size_t(1), size_t(7), size_t(31), size_t(257), size_t(3000)})
                    for (size_t shift : {size_t(0), size_t(3)}) {
                        if (n + shift > batch.n + 3) continue;
                        INFO("f " << params.f << " octaves " << params.mask_octaves << " t " << t << " n " << n
                                  << " shift " << shift);
                        const size_t s = shift;
                        std::vector<float> M(n + 2, 7.0f), w(n + 1);
                        wc::mask_M_filtered_batch_simd(
                            params, frame, batch.u.data() + s, batch.v.data() + s, batch.dudx.data() + s,
                            batch.dvdx.data() + s, batch.dudy.data() + s, batch.dvdy.data() + s, batch.px.data() + s,
                            batch.py.data() + s, batch.pz.data() + s, M.data(), n);
                        wc::mask_threshold_batch_simd(params, frame, batch.px.data() + s, batch.py.data() + s,
                                                      batch.pz.data() + s, w.data(), n);
                        bool same_given_w = true;
                        size_t differs = 0;
                        for (size_t k = 0; k < n; ++k) {
                            const size_t j = k + s;
                            const glm::vec2 uv(batch.u[j], batch.v[j]);
                            const glm::vec2 dx(batch.dudx[j], batch.dvdx[j]), dy(batch.dudy[j], batch.dvdy[j]);
                            same_given_w &= M[k] == wc::mask_M_filtered(params, uv, dx, dy, w[k]);
                            const glm::vec3 p(batch.px[j], batch.py[j], batch.pz[j]);
                            const float w_ref = wc::mask_threshold(frame.time, wc::moving_term(params, frame, p),
                                                                   wc::static_term(params, p));
                            differs += M[k] != wc::mask_M_filtered(params, uv, dx, dy, w_ref);
                        }
                        CHECK(same_given_w);
                        if (params.f != 2.0f) CHECK(differs == 0);
                        CHECK(differs * 500 <= n);
                        CHECK(M[n] == 7.0f);  // nothing written past n
                        CHECK(M[n + 1] == 7.0f);
                    }
            });
}

TEST_CASE("shade_wet_batch_simd with mask_filter follows shade_wet_batch_reference on every target", "[quality]") {
    const Batch batch(2000, 8);
    wc::WetParams params_set[2];
    params_set[1].f = 1.5f;
    params_set[1].roughness_wet = 0.0f;
    for (const wc::WetParams& params : params_set)
        for (const wc::ShadeQuality quality : {kFilter, kBoth})
            for (double t : {0.0, 0.3, 0.6})
                for_each_target([&] {
                    const wc::WetFrame frame = wc::make_wet_frame(params, t);
                    const wc::AnalyticLighting lighting = wc::test::random_lights(2);
                    for (size_t n : {size_t(1), size_t(7), size_t(31), size_t(257), size_t(2000)})
                        for (size_t shift : {size_t(0), size_t(3)}) {
                            if (n + shift > batch.n + 3) continue;
                            INFO("f " << params.f << " fast " << quality.fast_smith << " t " << t << " n " << n
                                      << " shift " << shift);
                            Outputs simd(n), ref(n);
                            wc::shade_wet_batch_simd(params, frame, lighting, batch.inputs(shift, n, quality),
                                                     simd.view());
                            wc::shade_wet_batch_reference(params, frame, lighting, batch.inputs(shift, n, quality),
                                                          ref.view());
                            bool same = true;
                            size_t mask_differs = 0;
                            for (size_t k = 0; k < n; ++k) {
                                if (simd.mask[k] != ref.mask[k]) {
                                    ++mask_differs;
                                    continue;
                                }
                                same &= simd.r[k] == ref.r[k] && simd.g[k] == ref.g[k] && simd.b[k] == ref.b[k] &&
                                        simd.cr[k] == ref.cr[k] && simd.roughness[k] == ref.roughness[k] &&
                                        simd.specular[k] == ref.specular[k];
                            }
                            CHECK(same);
                            if (params.f != 2.0f) CHECK(mask_differs == 0);
                            CHECK(mask_differs * 500 <= n);
                        }
                });
}

TEST_CASE("quality options keep every output finite for hostile input", "[quality]") {
    // Hostile derivatives (zero, NaN, infinite, 1e30, 3e38, 1e-30) on every 23rd point, and
    // degenerate normals and view vectors on every 37th.
    const Batch batch(2300, 9);
    wc::WetParams params;
    params.roughness_wet = 0.0f;
    const wc::AnalyticLighting lighting = wc::test::random_lights(3);
    for (double t : {0.0, 0.3, 1e30})
        for (const wc::ShadeQuality quality : {kFast, kFilter, kBoth}) {
            const wc::WetFrame frame = wc::make_wet_frame(params, t);
            INFO("t " << t << " fast " << quality.fast_smith << " filter " << quality.mask_filter);
            const auto check = [&](Outputs& o) {
                CHECK(o.all_finite());
                bool in_range = true;
                for (size_t k = 0; k < batch.n; ++k)
                    in_range &= o.mask[k] >= 0.0f && o.mask[k] <= 1.0f - wc::mask_D(params, {batch.u[k], batch.v[k]});
                CHECK(in_range);
            };
            Outputs ref(batch.n), dry(batch.n);
            wc::shade_wet_batch_reference(params, frame, lighting, batch.inputs(0, batch.n, quality), ref.view());
            wc::shade_dry_batch_reference(wc::DryParams{0.0f, 1.0f, 1.0f, 1.0f}, lighting,
                                          batch.inputs(0, batch.n, quality), dry.view());
            check(ref);
            CHECK(dry.all_finite());
            for_each_target([&] {
                Outputs simd(batch.n), simd_dry(batch.n);
                wc::shade_wet_batch_simd(params, frame, lighting, batch.inputs(0, batch.n, quality), simd.view());
                wc::shade_dry_batch_simd(wc::DryParams{0.0f, 1.0f, 1.0f, 1.0f}, lighting,
                                         batch.inputs(0, batch.n, quality), simd_dry.view());
                check(simd);
                CHECK(simd_dry.all_finite());
            });
        }
}

// On a strip of uv across prints (256 x 16 pixels of 1/256 uv each: about 5 pixels per period
// of the mask's finer octave, 48 per uv unit), each pixel's M against the average of the hard
// M over 16 x 16 subsamples of the pixel: the filtered M (forward differences at the pixel's
// centre, duv/dx = (s, 0), duv/dy = (0, s)) has a lower mean absolute and RMS error than the
// point-sampled hard M. w is held constant (its own gradient is left out by design).
TEST_CASE("filtered M is closer to a supersampled hard M than the point-sampled hard M", "[quality]") {
    const wc::WetParams params;
    const auto measure = [&](float s, float w, int columns, int rows, double& hard_mae, double& filtered_mae,
                             double& hard_rms, double& filtered_rms, double& mean_bias) {
        constexpr int kSub = 16;
        const float u0 = 0.1f, v0 = 0.6f;
        double hard_abs = 0, filtered_abs = 0, hard_sq = 0, filtered_sq = 0, bias = 0;
        for (int y = 0; y < rows; ++y)
            for (int x = 0; x < columns; ++x) {
                const float uc = u0 + (x + 0.5f) * s, vc = v0 + (y + 0.5f) * s;
                double reference = 0;
                for (int j = 0; j < kSub; ++j)
                    for (int i = 0; i < kSub; ++i) {
                        const float us = u0 + (x + (i + 0.5f) / kSub) * s, vs = v0 + (y + (j + 0.5f) / kSub) * s;
                        reference += wc::mask_M(wc::mask_D(params, {us, vs}), w);
                    }
                reference /= kSub * kSub;
                const double hard = wc::mask_M(wc::mask_D(params, {uc, vc}), w);
                const double filtered = wc::mask_M_filtered(params, {uc, vc}, {s, 0.0f}, {0.0f, s}, w);
                hard_abs += std::fabs(hard - reference), filtered_abs += std::fabs(filtered - reference);
                hard_sq += (hard - reference) * (hard - reference);
                filtered_sq += (filtered - reference) * (filtered - reference);
                bias += filtered - reference;
            }
        const double count = double(columns) * rows;
        hard_mae = hard_abs / count, filtered_mae = filtered_abs / count;
        hard_rms = std::sqrt(hard_sq / count), filtered_rms = std::sqrt(filtered_sq / count);
        mean_bias = bias / count;
    };
    // Measured (MAE, RMS): w = 0.35: hard 0.0191, 0.0624, filtered 0.0072, 0.0226;
    // w = 0.5: hard 0.0219, 0.0584, filtered 0.0089, 0.0226 (40% of the hard step's error).
    for (float w : {0.35f, 0.5f}) {
        double hard_mae, filtered_mae, hard_rms, filtered_rms, bias;
        measure(1.0f / 256.0f, w, 256, 16, hard_mae, filtered_mae, hard_rms, filtered_rms, bias);
        CAPTURE(w, hard_mae, filtered_mae, hard_rms, filtered_rms, bias);
        CHECK(filtered_mae < 0.5 * hard_mae);
        CHECK(filtered_rms < 0.5 * hard_rms);
        CHECK(std::fabs(bias) < 0.01);
    }
    // Minified (1/64 uv per pixel, 1.3 pixels per period of the finer octave): the linearized
    // footprint is coarse, but still closer. Measured at w = 0.5 (MAE, RMS): hard 0.094, 0.128,
    // filtered 0.049, 0.069.
    {
        double hard_mae, filtered_mae, hard_rms, filtered_rms, bias;
        measure(1.0f / 64.0f, 0.5f, 64, 8, hard_mae, filtered_mae, hard_rms, filtered_rms, bias);
        CAPTURE(hard_mae, filtered_mae, hard_rms, filtered_rms, bias);
        CHECK(filtered_mae < hard_mae);
        CHECK(filtered_rms < hard_rms);
    }
}
