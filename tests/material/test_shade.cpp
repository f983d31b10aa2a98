// The batch kernels of spec "analytic" lighting against a per-point evaluation of the scalar
// functions, including odd counts and degenerate normals and view vectors.
#include <catch2/catch.hpp>
#include <cmath>
#include <random>
#include <vector>

#include "wetcloth/material/brdf.h"
#include "wetcloth/material/shade.h"
#include "wetcloth/material/wet_mask.h"

namespace {

struct Batch {
    std::vector<float> u, v, px, py, pz, nx, ny, nz, vx, vy, vz, br, bg, bb;
    std::vector<float> r, g, b, mask;

    explicit Batch(size_t n, unsigned seed) {
        std::mt19937 rng(seed);
        std::uniform_real_distribution<float> unit(0.0f, 1.0f), signed_unit(-1.0f, 1.0f);
        for (auto* a : {&u, &v, &px, &py, &pz, &nx, &ny, &nz, &vx, &vy, &vz, &br, &bg, &bb, &r, &g, &b, &mask})
            a->resize(n);
        for (size_t k = 0; k < n; ++k) {
            u[k] = unit(rng), v[k] = unit(rng);
            px[k] = 2.0f * u[k] - 1.0f, py[k] = 0.3f * signed_unit(rng), pz[k] = 2.0f * v[k] - 1.0f;
            // Not unit length: the kernels normalize.
            nx[k] = 0.4f * signed_unit(rng), ny[k] = 0.4f * signed_unit(rng) + 0.5f, nz[k] = 0.4f * signed_unit(rng);
            vx[k] = 3.0f * signed_unit(rng), vy[k] = 2.0f + 3.0f * unit(rng), vz[k] = 3.0f * signed_unit(rng);
            br[k] = unit(rng), bg[k] = unit(rng), bb[k] = unit(rng);
        }
    }
    wc::ShadeInputs inputs() const {
        wc::ShadeInputs in;
        in.count = u.size();
        in.u = u.data(), in.v = v.data();
        in.px = px.data(), in.py = py.data(), in.pz = pz.data();
        in.nx = nx.data(), in.ny = ny.data(), in.nz = nz.data();
        in.vx = vx.data(), in.vy = vy.data(), in.vz = vz.data();
        in.br = br.data(), in.bg = bg.data(), in.bb = bb.data();
        return in;
    }
    wc::ShadeOutputs outputs(bool with_mask = true) {
        return {r.data(), g.data(), b.data(), with_mask ? mask.data() : nullptr};
    }
};

wc::AnalyticLighting two_lights() {
    wc::AnalyticLighting lighting;
    lighting.light_count = 2;
    lighting.to_light[0] = glm::vec3(0.302f, 0.797f, 0.524f);
    lighting.irradiance[0] = glm::vec3(3.0f, 2.91f, 2.76f);
    lighting.to_light[1] = glm::vec3(-0.6f, 0.0f, 0.8f);
    lighting.irradiance[1] = glm::vec3(0.5f, 0.25f, 1.0f);
    lighting.ambient_radiance = glm::vec3(0.18f, 0.20f, 0.24f);
    return lighting;
}

// The kernels' normalization, written out in the same order of operations.
glm::vec3 unit(float x, float y, float z) {
    const float inv = 1.0f / std::sqrt((x * x + y * y) + z * z);
    return {x * inv, y * inv, z * inv};
}

// L_o at one point from the scalar functions (spec 2.1-2.3, "analytic").
glm::vec3 radiance(const wc::AnalyticLighting& lighting, glm::vec3 n, glm::vec3 v, glm::vec3 c, float R, float S,
                   float k_d, float k_s) {
    glm::vec3 sum(0.0f);
    for (int i = 0; i < lighting.light_count; ++i) {
        const glm::vec3 f = wc::brdf_cos(n, v, lighting.to_light[i], c, R, S, k_d, k_s);
        sum = glm::vec3(sum.x + f.x * lighting.irradiance[i].x, sum.y + f.y * lighting.irradiance[i].y,
                        sum.z + f.z * lighting.irradiance[i].z);
    }
    const glm::vec3 la = lighting.ambient_radiance;
    return {sum.x + la.x * c.x, sum.y + la.y * c.y, sum.z + la.z * c.z};
}

bool finite(float x) { return std::isfinite(x); }

}  // namespace

TEST_CASE("shade_wet_batch_reference equals the scalar functions point by point", "[shade]") {
    const wc::WetParams params;
    const wc::AnalyticLighting lighting = two_lights();
    for (size_t count : {size_t(1), size_t(7), size_t(33)})
        for (double t : {0.0, 0.3, 0.6, 1e6}) {
            Batch batch(count, unsigned(count * 31 + t * 10));
            const wc::WetFrame frame = wc::make_wet_frame(params, t);
            wc::shade_wet_batch_reference(params, frame, lighting, batch.inputs(), batch.outputs());
            int wet = 0;
            for (size_t k = 0; k < count; ++k) {
                const float D = wc::mask_D(params, {batch.u[k], batch.v[k]});
                const glm::vec3 p(batch.px[k], batch.py[k], batch.pz[k]);
                const float w =
                    wc::mask_threshold(frame.time, wc::moving_term(params, frame, p), wc::static_term(params, p));
                const float M = wc::mask_M(D, w);
                const wc::SurfaceMix mix = wc::wet_surface_mix(params, M, {batch.br[k], batch.bg[k], batch.bb[k]});
                const glm::vec3 expected = radiance(lighting, unit(batch.nx[k], batch.ny[k], batch.nz[k]),
                                                    unit(batch.vx[k], batch.vy[k], batch.vz[k]), mix.color,
                                                    mix.roughness, mix.specular, params.k_d, params.k_s);
                INFO("count " << count << ", t " << t << ", point " << k);
                REQUIRE(batch.mask[k] == M);
                REQUIRE(batch.r[k] == expected.x);
                REQUIRE(batch.g[k] == expected.y);
                REQUIRE(batch.b[k] == expected.z);
                wet += M > 0.0f;
            }
            if (count == 33 && t == 0.6) CHECK(wet > 0);  // the wet branch is exercised
        }
}

TEST_CASE("shade_wet_batch_reference without a mask output and with no lights", "[shade]") {
    const wc::WetParams params;
    Batch batch(9, 5);
    wc::AnalyticLighting ambient_only;
    ambient_only.ambient_radiance = glm::vec3(0.5f, 1.0f, 2.0f);
    const wc::WetFrame frame = wc::make_wet_frame(params, 0.6);
    std::vector<float> sentinel(9, -1.0f);
    batch.mask = sentinel;
    wc::shade_wet_batch_reference(params, frame, ambient_only, batch.inputs(), batch.outputs(false));
    CHECK(batch.mask == sentinel);
    for (size_t k = 0; k < 9; ++k) {
        const glm::vec3 p(batch.px[k], batch.py[k], batch.pz[k]);
        const float M =
            wc::mask_M(wc::mask_D(params, {batch.u[k], batch.v[k]}),
                       wc::mask_threshold(frame.time, wc::moving_term(params, frame, p), wc::static_term(params, p)));
        const glm::vec3 c = wc::wet_surface_mix(params, M, {batch.br[k], batch.bg[k], batch.bb[k]}).color;
        REQUIRE(batch.r[k] == 0.5f * c.x);  // L_a C only
        REQUIRE(batch.g[k] == 1.0f * c.y);
        REQUIRE(batch.b[k] == 2.0f * c.z);
    }
}

TEST_CASE("shade batches give no NaN for zero or non-finite normals and view vectors", "[shade]") {
    const wc::WetParams params;
    const wc::AnalyticLighting lighting = two_lights();
    const wc::WetFrame frame = wc::make_wet_frame(params, 0.6);
    Batch batch(6, 9);
    const float nan = std::nanf("");
    // 0: zero normal; 1: zero view; 2: both zero; 3: NaN normal; 4: infinite view; 5: tiny normal.
    batch.nx[0] = batch.ny[0] = batch.nz[0] = 0.0f;
    batch.vx[1] = batch.vy[1] = batch.vz[1] = 0.0f;
    batch.nx[2] = batch.ny[2] = batch.nz[2] = 0.0f;
    batch.vx[2] = batch.vy[2] = batch.vz[2] = 0.0f;
    batch.ny[3] = nan;
    batch.vz[4] = INFINITY;
    batch.nx[5] = 1e-20f, batch.ny[5] = 0.0f, batch.nz[5] = 0.0f;
    wc::shade_wet_batch_reference(params, frame, lighting, batch.inputs(), batch.outputs());
    for (size_t k = 0; k < 6; ++k) {
        INFO("point " << k);
        CHECK(finite(batch.r[k]));
        CHECK(finite(batch.g[k]));
        CHECK(finite(batch.b[k]));
        CHECK(batch.r[k] >= 0.0f);
    }
    // The documented fallbacks: a zero normal faces the viewer, a zero view looks along n,
    // both zero give n = v = +z.
    const auto expected_at = [&](size_t k, glm::vec3 n, glm::vec3 v) {
        const glm::vec3 p(batch.px[k], batch.py[k], batch.pz[k]);
        const float M =
            wc::mask_M(wc::mask_D(params, {batch.u[k], batch.v[k]}),
                       wc::mask_threshold(frame.time, wc::moving_term(params, frame, p), wc::static_term(params, p)));
        const wc::SurfaceMix mix = wc::wet_surface_mix(params, M, {batch.br[k], batch.bg[k], batch.bb[k]});
        return radiance(lighting, n, v, mix.color, mix.roughness, mix.specular, params.k_d, params.k_s);
    };
    const glm::vec3 v0 = unit(batch.vx[0], batch.vy[0], batch.vz[0]);
    CHECK(batch.r[0] == expected_at(0, v0, v0).x);
    const glm::vec3 n1 = unit(batch.nx[1], batch.ny[1], batch.nz[1]);
    CHECK(batch.g[1] == expected_at(1, n1, n1).y);
    const glm::vec3 z(0.0f, 0.0f, 1.0f);
    CHECK(batch.b[2] == expected_at(2, z, z).z);

    // The dry kernel uses the same fallbacks.
    wc::shade_dry_batch_reference(wc::DryParams{}, lighting, batch.inputs(), batch.outputs());
    for (size_t k = 0; k < 6; ++k) {
        CHECK(finite(batch.r[k]));
        CHECK(finite(batch.g[k]));
        CHECK(finite(batch.b[k]));
    }
}

TEST_CASE("shade_dry_batch_reference is the BRDF with C = B and the dry roughness and specular", "[shade]") {
    const wc::AnalyticLighting lighting = two_lights();
    wc::DryParams dry;
    dry.roughness = 0.6f;
    dry.specular = 0.5f;
    dry.k_s = 0.8f;
    for (size_t count : {size_t(1), size_t(7), size_t(33)}) {
        Batch batch(count, unsigned(count));
        wc::shade_dry_batch_reference(dry, lighting, batch.inputs(), batch.outputs());
        for (size_t k = 0; k < count; ++k) {
            const glm::vec3 expected = radiance(
                lighting, unit(batch.nx[k], batch.ny[k], batch.nz[k]), unit(batch.vx[k], batch.vy[k], batch.vz[k]),
                {batch.br[k], batch.bg[k], batch.bb[k]}, dry.roughness, dry.specular, dry.k_d, dry.k_s);
            REQUIRE(batch.r[k] == expected.x);
            REQUIRE(batch.g[k] == expected.y);
            REQUIRE(batch.b[k] == expected.z);
            REQUIRE(batch.mask[k] == 0.0f);
        }
    }
}

TEST_CASE("a wet batch where nothing is wet equals the dry batch with J and Y", "[shade]") {
    wc::WetParams params;
    params.k_s = 0.9f;
    const wc::AnalyticLighting lighting = two_lights();
    Batch wet(33, 2), dry(33, 2);
    // t = -10 puts w below 0 everywhere: M = 0, so C = B, R = J, S = Y exactly.
    wc::shade_wet_batch_reference(params, wc::make_wet_frame(params, -10.0), lighting, wet.inputs(), wet.outputs());
    wc::DryParams as_dry{params.roughness_dry, params.specular_dry, params.k_d, params.k_s};
    wc::shade_dry_batch_reference(as_dry, lighting, dry.inputs(), dry.outputs());
    CHECK(wet.mask == std::vector<float>(33, 0.0f));
    CHECK(wet.r == dry.r);
    CHECK(wet.g == dry.g);
    CHECK(wet.b == dry.b);
}
