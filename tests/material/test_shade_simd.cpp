// SIMD batch shading (shade_simd.h) against the scalar batches of shade.h on every target:
// dry bit-exact; wet bit-exact wherever the mask M agrees, and M differing only on print
// edges (the static term's stated 1-ulp budget for f = 2); odd counts, misaligned pointers,
// degenerate and non-finite normals and view vectors, 0 to 8 lights.
#include <catch2/catch.hpp>
#include "tests/material/simd_support.h"

#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "wetcloth/material/noise_simd.h"
#include "wetcloth/material/shade.h"
#include "wetcloth/material/shade_simd.h"
#include "wetcloth/material/wet_mask.h"

namespace {

constexpr size_t kGuard = 3;

// Inputs with a few floats of slack in front, so a batch can start misaligned.
struct Batch {
    std::vector<float> u, v, px, py, pz, nx, ny, nz, vx, vy, vz, br, bg, bb;
    size_t n;

    Batch(size_t count, unsigned seed) : n(count) {
        std::mt19937 rng(seed);
        std::uniform_real_distribution<float> unit(0.0f, 1.0f), signed_unit(-1.0f, 1.0f);
        for (auto* a : {&u, &v, &px, &py, &pz, &nx, &ny, &nz, &vx, &vy, &vz, &br, &bg, &bb}) a->resize(count + kGuard);
        const float nan = std::numeric_limits<float>::quiet_NaN();
        const float inf = std::numeric_limits<float>::infinity();
        for (size_t k = 0; k < count + kGuard; ++k) {
            u[k] = 2.0f * unit(rng), v[k] = 2.0f * unit(rng) - 0.5f;
            px[k] = 2.0f * signed_unit(rng), py[k] = 0.3f * signed_unit(rng), pz[k] = 2.0f * signed_unit(rng);
            nx[k] = 0.4f * signed_unit(rng), ny[k] = 0.4f * signed_unit(rng) + 0.5f, nz[k] = 0.4f * signed_unit(rng);
            vx[k] = 3.0f * signed_unit(rng), vy[k] = 2.0f + 3.0f * unit(rng), vz[k] = 3.0f * signed_unit(rng);
            br[k] = unit(rng), bg[k] = unit(rng), bb[k] = unit(rng);
            // Every 37th point has a degenerate normal or view vector.
            switch (k % 37) {
                case 5: nx[k] = ny[k] = nz[k] = 0.0f; break;
                case 9: vx[k] = vy[k] = vz[k] = 0.0f; break;
                case 13: nx[k] = ny[k] = nz[k] = 0.0f, vx[k] = vy[k] = vz[k] = 0.0f; break;
                case 17: ny[k] = nan; break;
                case 21: vz[k] = inf; break;
                case 25: nx[k] = 3e19f, ny[k] = 3e19f; break;                    // |n|^2 overflows
                case 29: vx[k] = 1e-16f, vy[k] = vz[k] = 0.0f; break;            // |v|^2 underflows the bound
                case 33: nx[k] = -vx[k], ny[k] = -vy[k], nz[k] = -vz[k]; break;  // back-facing
                default: break;
            }
        }
    }
    wc::ShadeInputs inputs(size_t shift, size_t count) const {
        wc::ShadeInputs in;
        in.count = count;
        in.u = u.data() + shift, in.v = v.data() + shift;
        in.px = px.data() + shift, in.py = py.data() + shift, in.pz = pz.data() + shift;
        in.nx = nx.data() + shift, in.ny = ny.data() + shift, in.nz = nz.data() + shift;
        in.vx = vx.data() + shift, in.vy = vy.data() + shift, in.vz = vz.data() + shift;
        in.br = br.data() + shift, in.bg = bg.data() + shift, in.bb = bb.data() + shift;
        return in;
    }
};

// Outputs with guard values around them.
struct Outputs {
    std::vector<float> r, g, b, mask;
    size_t shift;
    Outputs(size_t n, size_t s) : shift(s) {
        for (auto* a : {&r, &g, &b, &mask}) a->assign(n + s + 2 * kGuard, 1234.5f);
    }
    wc::ShadeOutputs view(bool with_mask) {
        const size_t o = kGuard + shift;
        return {r.data() + o, g.data() + o, b.data() + o, with_mask ? mask.data() + o : nullptr};
    }
    bool guards_intact(size_t n) const {
        bool ok = true;
        for (const auto* a : {&r, &g, &b, &mask}) {
            for (size_t k = 0; k < kGuard + shift; ++k) ok &= (*a)[k] == 1234.5f;
            for (size_t k = kGuard + shift + n; k < a->size(); ++k) ok &= (*a)[k] == 1234.5f;
        }
        return ok;
    }
};

using wc::test::for_each_target;

}  // namespace

TEST_CASE("shade_dry_batch_simd is bit-exact to shade_dry_batch_reference", "[shade_simd]") {
    const Batch batch(1100, 1);
    wc::DryParams params_set[3];
    params_set[1].roughness = 0.0f;  // R = 0: the alpha floor
    params_set[1].specular = 1.0f;
    params_set[2].roughness = 0.35f;
    params_set[2].k_d = 0.7f;
    params_set[2].k_s = 2.0f;
    for (const wc::DryParams& params : params_set)
        for (int light_count : {0, 1, 3, 8, 11, -2})
            for_each_target([&] {
                const wc::AnalyticLighting lighting = wc::test::random_lights(light_count);
                for (size_t n : {0, 1, 5, 16, 17, 33, 1000})
                    for (size_t shift : {0, 1}) {
                        INFO("lights " << light_count << " n " << n << " shift " << shift);
                        Outputs simd(n, shift), ref(n, shift);
                        wc::shade_dry_batch_simd(params, lighting, batch.inputs(shift, n), simd.view(true));
                        wc::shade_dry_batch_reference(params, lighting, batch.inputs(shift, n), ref.view(true));
                        bool same = true;
                        for (size_t k = 0; k < simd.r.size(); ++k)
                            same &= simd.r[k] == ref.r[k] && simd.g[k] == ref.g[k] && simd.b[k] == ref.b[k] &&
                                    simd.mask[k] == ref.mask[k];
                        CHECK(same);
                        CHECK(simd.guards_intact(n));
                    }
            });
}

TEST_CASE("shade_wet_batch_simd is bit-exact to shade_wet_batch_reference where the mask agrees", "[shade_simd]") {
    const Batch batch(3000, 2);
    wc::WetParams params_set[3];
    params_set[1].f = 1.5f;  // powf per lane: M bit-exact everywhere
    params_set[1].roughness_wet = 0.0f;
    params_set[2].mask_octaves = 4;
    params_set[2].k_s = 0.5f;
    params_set[2].beta = 0.9f;
    for (const wc::WetParams& params : params_set)
        for (double t : {0.0, 0.3, 0.6, 1e6})
            for (int light_count : {0, 2, 8})
                for_each_target([&] {
                    const wc::WetFrame frame = wc::make_wet_frame(params, t);
                    const wc::AnalyticLighting lighting = wc::test::random_lights(light_count);
                    for (size_t n : {size_t(0), size_t(1), size_t(7), size_t(31), size_t(257), size_t(3000)})
                        for (size_t shift : {0, 3}) {
                            if (n + shift > batch.n + kGuard) continue;
                            INFO("t " << t << " f " << params.f << " lights " << light_count << " n " << n << " shift "
                                      << shift);
                            Outputs simd(n, shift), ref(n, shift);
                            wc::shade_wet_batch_simd(params, frame, lighting, batch.inputs(shift, n), simd.view(true));
                            wc::shade_wet_batch_reference(params, frame, lighting, batch.inputs(shift, n),
                                                          ref.view(true));
                            bool same = true;
                            size_t mask_differs = 0;
                            for (size_t k = 0; k < simd.r.size(); ++k) {
                                if (simd.mask[k] != ref.mask[k]) {
                                    ++mask_differs;
                                    continue;
                                }
                                same &= simd.r[k] == ref.r[k] && simd.g[k] == ref.g[k] && simd.b[k] == ref.b[k];
                            }
                            CHECK(same);
                            if (params.f != 2.0f) CHECK(mask_differs == 0);
                            CHECK(mask_differs * 500 <= n);
                            CHECK(simd.guards_intact(n));
                            // Without a mask output the colours are the same.
                            Outputs nomask(n, shift);
                            wc::shade_wet_batch_simd(params, frame, lighting, batch.inputs(shift, n),
                                                     nomask.view(false));
                            CHECK(nomask.r == simd.r);
                            CHECK(nomask.b == simd.b);
                        }
                });
}

TEST_CASE("shade batches in SIMD give no NaN for degenerate input", "[shade_simd]") {
    const Batch batch(2000, 3);
    const wc::WetParams params;
    const wc::WetFrame frame = wc::make_wet_frame(params, 0.4);
    const wc::AnalyticLighting lighting = wc::test::random_lights(3);
    for_each_target([&] {
        Outputs wet(batch.n, 0), dry(batch.n, 0);
        wc::shade_wet_batch_simd(params, frame, lighting, batch.inputs(0, batch.n), wet.view(true));
        wc::shade_dry_batch_simd(wc::DryParams{}, lighting, batch.inputs(0, batch.n), dry.view(true));
        bool finite = true;
        for (size_t k = 0; k < wet.r.size(); ++k)
            finite &= std::isfinite(wet.r[k]) && std::isfinite(wet.g[k]) && std::isfinite(wet.b[k]) &&
                      std::isfinite(dry.r[k]) && std::isfinite(dry.g[k]) && std::isfinite(dry.b[k]);
        CHECK(finite);
    });
}
