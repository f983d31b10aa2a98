// Hard cases of the material: every clamp of the model at its edge, the BRDF over a
// grid of grazing and degenerate directions against its analytic bound, every wet parameter at
// the ends of its range, times from 0 to 1e9 (float path against the double path, in value and
// in small steps), and noise coordinates up to 1e5. Nothing may be NaN, infinite, negative or
// above the bound the clamps guarantee.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include <glm/geometric.hpp>

#include "wetcloth/material/brdf.h"
#include "wetcloth/material/noise.h"
#include "wetcloth/material/shade.h"
#include "wetcloth/material/wet_mask.h"
#include "wetcloth/material/wet_params.h"

namespace {

constexpr double kPiD = 3.14159265358979323846;
const glm::vec3 kUp(0.0f, 0.0f, 1.0f);

bool finite3(glm::vec3 x) { return std::isfinite(x.x) && std::isfinite(x.y) && std::isfinite(x.z); }

// The brdf.cpp dot product, in its order of operations.
float dot3(glm::vec3 a, glm::vec3 b) { return (a.x * b.x + a.y * b.y) + a.z * b.z; }

// A direction in the XZ-plane rotated by `azimuth` about +z whose n.v with n = +z is exactly
// `cosine` (the z component enters dot3 as z * 1 with the other terms 0).
glm::vec3 with_cosine(float cosine, float azimuth) {
    const float s = std::sqrt(std::max(0.0f, 1.0f - cosine * cosine));
    return {s * std::cos(azimuth), s * std::sin(azimuth), cosine};
}

// Upper bound of f_CT max(n.l, 0) that the clamps guarantee for F <= 1: D_GGX <= 1 / (pi a^2)
// (its value at n.h = 1; 1.07 x that for the float rounding of a^2 - 1 at the alpha floor) and
// V n.l <= 0.5 / sqrt(n.v^2 (1 - a^2) + a^2) <= 0.5 / a.
double specular_bound(float roughness) {
    const double a = wc::ggx_alpha(roughness);
    return 1.07 / (kPiD * a * a) * (0.5 / a);
}

// The specular lobe rebuilt from the public terms with the documented clamps (README "Clamps
// of the model"): h = n when v + l vanishes, n.l, n.h and v.h at 0, n.v at kMinNdotV.
double lobe_from_terms(glm::vec3 n, glm::vec3 v, glm::vec3 l, float roughness, float specular) {
    glm::vec3 h = v + l;
    const float h2 = dot3(h, h);
    h = h2 > 1.0e-12f ? h * (1.0f / std::sqrt(h2)) : n;
    const float nl = std::fmax(dot3(n, l), 0.0f);
    const float nv = std::fmax(dot3(n, v), wc::kMinNdotV);
    const float nh = std::fmax(dot3(n, h), 0.0f);
    const float vh = std::fmax(dot3(v, h), 0.0f);
    const float a = wc::ggx_alpha(roughness);
    return double(wc::d_ggx(nh, a)) * wc::v_smith_ggx_correlated(nv, nl, a) * wc::f_schlick(vh, 0.08f * specular) * nl;
}

struct HardBatch {
    std::vector<float> u, v, px, py, pz, nx, ny, nz, vx, vy, vz, br, bg, bb, r, g, b, mask;
    size_t size() const { return u.size(); }
    void push(glm::vec2 uv, glm::vec3 p, glm::vec3 n, glm::vec3 view, glm::vec3 base) {
        u.push_back(uv.x), v.push_back(uv.y);
        px.push_back(p.x), py.push_back(p.y), pz.push_back(p.z);
        nx.push_back(n.x), ny.push_back(n.y), nz.push_back(n.z);
        vx.push_back(view.x), vy.push_back(view.y), vz.push_back(view.z);
        br.push_back(base.x), bg.push_back(base.y), bb.push_back(base.z);
        r.push_back(-1), g.push_back(-1), b.push_back(-1), mask.push_back(-1);
    }
    wc::ShadeInputs inputs() const {
        wc::ShadeInputs in;
        in.count = size();
        in.u = u.data(), in.v = v.data();
        in.px = px.data(), in.py = py.data(), in.pz = pz.data();
        in.nx = nx.data(), in.ny = ny.data(), in.nz = nz.data();
        in.vx = vx.data(), in.vy = vy.data(), in.vz = vz.data();
        in.br = br.data(), in.bg = bg.data(), in.bb = bb.data();
        return in;
    }
    wc::ShadeOutputs outputs() { return {r.data(), g.data(), b.data(), mask.data()}; }
};

// Points that hit every degenerate branch of the kernels: grazing, below-horizon and l = -v
// geometry, zero, tiny, huge, NaN and infinite normals and view vectors, uv and p from 0 to
// the noise's large-coordinate range, NaN and infinite uv and p, black and white base colours.
HardBatch hard_batch(const glm::vec3& to_light) {
    HardBatch batch;
    const float nan = std::numeric_limits<float>::quiet_NaN(), inf = std::numeric_limits<float>::infinity();
    const glm::vec3 views[] = {kUp,
                               with_cosine(0.0f, 0.3f),
                               with_cosine(-1e-3f, 0.3f),
                               with_cosine(wc::kMinNdotV, 1.0f),
                               with_cosine(0.5f * wc::kMinNdotV, 2.0f),
                               -to_light,  // l = -v
                               to_light,   // v = l: n.h = 1 when n = l
                               {0, 0, 0},
                               {1e-20f, 0, 0},
                               {3e19f, -2e19f, 1e19f},
                               {nan, 0, 1},
                               {inf, 0, 0}};
    const glm::vec3 normals[] = {kUp,       to_light,          {0, 0, 0},   {0, 0, 1e-20f}, {0, 0, 1e-14f},
                                 {0, 0, 5}, {0, 1e19f, 1e19f}, {nan, 0, 0}, {0, -inf, 0},   -kUp};
    const glm::vec2 uvs[] = {{0, 0},       {0.37f, 0.61f}, {-2.5f, 7.25f}, {4166.7f, -4166.7f},
                             {1e5f, 1e5f}, {nan, 0.5f},    {0.5f, inf}};
    const glm::vec3 ps[] = {{0, 0, 0},           {0.1f, -0.7f, 0.3f}, {33333.3f, -1.0f, 2.0f},
                            {1e5f, 1e5f, -1e5f}, {nan, 0, 0},         {0, 0, -inf}};
    const glm::vec3 bases[] = {{0, 0, 0}, {1, 1, 1}, {0.55f, 0.12f, 0.1f}};
    size_t k = 0;
    for (const glm::vec3& view : views)
        for (const glm::vec3& n : normals) {
            batch.push(uvs[k % std::size(uvs)], ps[(k / 3) % std::size(ps)], n, view, bases[k % std::size(bases)]);
            ++k;
        }
    return batch;
}

wc::AnalyticLighting hard_lighting() {
    wc::AnalyticLighting lighting;
    lighting.light_count = 3;
    lighting.to_light[0] = kUp;  // n.l = 1 for the upright normal
    lighting.irradiance[0] = glm::vec3(3.0f, 2.91f, 2.76f);
    lighting.to_light[1] = with_cosine(0.0f, 0.0f);  // grazing
    lighting.irradiance[1] = glm::vec3(1.0f);
    lighting.to_light[2] = glm::normalize(glm::vec3(0.3f, 0.8f, 0.5f));
    lighting.irradiance[2] = glm::vec3(0.5f, 0.25f, 1.0f);
    lighting.ambient_radiance = glm::vec3(0.18f, 0.2f, 0.24f);
    return lighting;
}

// The largest radiance the model can return for base colours and A in [0, 1]:
// sum_i E_i (k_d / pi + k_s bound) + L_a, with the lobe bound at the alpha floor.
double radiance_bound(const wc::WetParams& params, const wc::AnalyticLighting& lighting) {
    double e = 0.0;
    for (int i = 0; i < lighting.light_count; ++i) {
        const glm::vec3 x = lighting.irradiance[i];
        e += std::max({x.x, x.y, x.z});
    }
    const glm::vec3 la = lighting.ambient_radiance;
    return e * (params.k_d / kPiD + params.k_s * specular_bound(0.0f)) + std::max({la.x, la.y, la.z});
}

struct Edge {
    const char* name;
    std::vector<std::string> values;  // the ends of the documented range (README table)
    std::string just_outside;         // refused
};

const std::vector<Edge>& parameter_edges() {
    static const std::vector<Edge> edges = {
        {"mask_frequency", {"1e-30", "1e-6", "1", "10000"}, "10000.001"},
        {"mask_octaves", {"1", "8"}, "9"},
        {"mask_gain", {"0", "1"}, "1.0000001"},
        {"anim_frequency", {"1e-30", "1e-6", "1", "10000"}, "0"},
        {"drift", {"0,0,0", "10000,-10000,10000", "-10000,-10000,-10000", "1e-30,0,-1e-30"}, "0,0,10001"},
        {"f", {"0", "1", "2", "64"}, "64.0001"},
        {"dark_color", {"0,0,0", "1,1,1"}, "0,0,-1e-9"},
        {"beta", {"0", "1"}, "-1e-9"},
        {"roughness_dry", {"0", "1"}, "1.01"},
        {"roughness_wet", {"0", "1"}, "-0.01"},
        {"specular_dry", {"0", "1"}, "2"},
        {"specular_wet", {"0", "1"}, "nan"},
        {"k_d", {"0", "10"}, "10.001"},
        {"k_s", {"0", "10"}, "inf"},
    };
    return edges;
}

// Shades the hard batch with `params` at time t and checks every output.
void require_bounded_shading(const wc::WetParams& params, double t, const std::string& what) {
    const wc::AnalyticLighting lighting = hard_lighting();
    HardBatch batch = hard_batch(lighting.to_light[2]);
    const wc::WetFrame frame = wc::make_wet_frame(params, t);
    wc::shade_wet_batch_reference(params, frame, lighting, batch.inputs(), batch.outputs());
    const double bound = radiance_bound(params, lighting);
    for (size_t k = 0; k < batch.size(); ++k) {
        const glm::vec3 lo(batch.r[k], batch.g[k], batch.b[k]);
        if (!(finite3(lo) && lo.x >= 0 && lo.y >= 0 && lo.z >= 0 && lo.x <= bound && lo.y <= bound && lo.z <= bound &&
              batch.mask[k] >= 0.0f && batch.mask[k] <= 1.0f)) {
            FAIL(what << ", t = " << t << ", point " << k << ": L = (" << lo.x << ", " << lo.y << ", " << lo.z
                      << "), M = " << batch.mask[k] << ", bound " << bound);
        }
    }
    wc::DryParams dry{params.roughness_dry, params.specular_dry, params.k_d, params.k_s};
    wc::shade_dry_batch_reference(dry, lighting, batch.inputs(), batch.outputs());
    for (size_t k = 0; k < batch.size(); ++k) {
        const glm::vec3 lo(batch.r[k], batch.g[k], batch.b[k]);
        if (!(finite3(lo) && lo.x >= 0 && lo.x <= bound && batch.mask[k] == 0.0f))
            FAIL(what << " (dry), point " << k << ": L = (" << lo.x << ", " << lo.y << ", " << lo.z << ")");
    }
}

}  // namespace

TEST_CASE("hard: the GGX alpha floor kMinGgxAlpha at its edge", "[hard][brdf][clamp]") {
    const float edge = std::sqrt(wc::kMinGgxAlpha);  // R whose R^2 is the floor
    CHECK(wc::ggx_alpha(0.0f) == wc::kMinGgxAlpha);
    CHECK(wc::ggx_alpha(-0.0f) == wc::kMinGgxAlpha);
    CHECK(wc::ggx_alpha(std::numeric_limits<float>::quiet_NaN()) == wc::kMinGgxAlpha);
    CHECK(wc::ggx_alpha(std::nextafter(edge, 0.0f)) == wc::kMinGgxAlpha);
    const float above = edge * 1.001f;
    CHECK(wc::ggx_alpha(above) == above * above);
    CHECK(wc::ggx_alpha(above) > wc::kMinGgxAlpha);
    CHECK(wc::ggx_alpha(1.0f) == 1.0f);
    // Below the floor every R gives the same lobe, bit for bit: the mirror R = 0 is the floor.
    const glm::vec3 v = with_cosine(0.8f, 0.0f), l = with_cosine(0.8f, float(kPiD));  // n.h = 1
    const float mirror = wc::cook_torrance_cos(kUp, v, l, 0.0f, 1.0f);
    CHECK(wc::cook_torrance_cos(kUp, v, l, 0.5f * edge, 1.0f) == mirror);
    CHECK(wc::cook_torrance_cos(kUp, v, l, std::nextafter(edge, 0.0f), 1.0f) == mirror);
    // The peak it protects is finite and, within the float rounding of d = n.h^2 (a^2 - 1) + 1
    // near n.h = 1, the floored density 1 / (pi a^2).
    const double peak = 1.0 / (kPiD * double(wc::kMinGgxAlpha) * wc::kMinGgxAlpha);
    const float d = wc::d_ggx(1.0f, wc::kMinGgxAlpha);
    REQUIRE(std::isfinite(d));
    CHECK(d == Approx(peak).epsilon(0.05));
    CHECK(std::isfinite(mirror));
    CHECK(mirror <= specular_bound(0.0f));
    // n.h = 1 with R = 1: GGX is uniform, D = 1 / pi, and the lobe is tiny and finite.
    CHECK(wc::d_ggx(1.0f, wc::ggx_alpha(1.0f)) == Approx(1.0 / kPiD).epsilon(1e-6));
    CHECK(wc::d_ggx(0.0f, wc::ggx_alpha(1.0f)) == Approx(1.0 / kPiD).epsilon(1e-6));
    CHECK(wc::d_ggx(0.0f, wc::kMinGgxAlpha) >= 0.0f);
    CHECK(wc::d_ggx(0.0f, wc::kMinGgxAlpha) < 1e-5f);
}

TEST_CASE("hard: the n.v floor kMinNdotV and the n.l n.h v.h clamps at their edges", "[hard][brdf][clamp]") {
    const glm::vec3 l = glm::normalize(glm::vec3(0.3f, 0.2f, 0.9f));
    for (float nv : {-0.5f, -1e-6f, -0.0f, 0.0f, 0.25f * wc::kMinNdotV, std::nextafter(wc::kMinNdotV, 0.0f),
                     wc::kMinNdotV, std::nextafter(wc::kMinNdotV, 1.0f), 2.0f * wc::kMinNdotV, 1e-2f, 1.0f})
        for (float R : {0.0f, 0.15f, 1.0f})
            for (float azimuth : {0.0f, 1.3f, 3.1f}) {
                const glm::vec3 v = with_cosine(nv, azimuth);
                INFO("n.v = " << nv << ", R = " << R << ", azimuth " << azimuth);
                REQUIRE(dot3(kUp, v) == nv);
                const float got = wc::cook_torrance_cos(kUp, v, l, R, 1.0f);
                const double want = lobe_from_terms(kUp, v, l, R, 1.0f);
                REQUIRE(std::isfinite(got));
                REQUIRE(got >= 0.0f);
                REQUIRE(got == Approx(want).epsilon(1e-6));
                REQUIRE(got <= specular_bound(R));
            }
    // At and below the floor V takes n.v = kMinNdotV: its largest value, finite for every alpha.
    for (float a : {wc::kMinGgxAlpha, 0.0225f, 1.0f}) {
        const float at_floor = wc::v_smith_ggx_correlated(wc::kMinNdotV, 0.0f, a);
        CHECK(std::isfinite(at_floor));
        CHECK(at_floor == Approx(0.5 / (double(wc::kMinNdotV) * a)).epsilon(1e-4));
        CHECK(wc::v_smith_ggx_correlated(wc::kMinNdotV, 1.0f, a) <= at_floor);
    }
    // n.l at 0 and just below: exactly 0, whatever the rest.
    for (float nl : {0.0f, -1e-7f, -1.0f}) {
        const glm::vec3 below = with_cosine(nl, 0.5f);
        CHECK(wc::cook_torrance_cos(kUp, kUp, below, 0.0f, 1.0f) == 0.0f);
        CHECK(wc::brdf_cos(kUp, with_cosine(0.0f, 2.0f), below, glm::vec3(1.0f), 0.0f, 1.0f, 10.0f, 10.0f) ==
              glm::vec3(0.0f));
    }
    // n.l exactly 1 and n.v exactly 1: the normal-incidence mirror.
    const float normal_incidence = wc::cook_torrance_cos(kUp, kUp, kUp, 0.0f, 1.0f);
    CHECK(normal_incidence == Approx(lobe_from_terms(kUp, kUp, kUp, 0.0f, 1.0f)).epsilon(1e-6));
}

TEST_CASE("hard: l = -v takes h = n and stays finite next to the degenerate half vector", "[hard][brdf][clamp]") {
    for (float nv : {1.0f, 0.5f, 1e-3f, 0.0f, -0.2f})
        for (float R : {0.0f, 0.5f, 1.0f}) {
            const glm::vec3 v = with_cosine(nv, 0.7f);
            INFO("n.v = " << nv << ", R = " << R);
            const float exact = wc::cook_torrance_cos(kUp, v, -v, R, 1.0f);
            CHECK(std::isfinite(exact));
            CHECK(exact == Approx(lobe_from_terms(kUp, v, -v, R, 1.0f)).epsilon(1e-6));
            // |v + l| from 1e-7 (below the 1e-6 cut-off: h = n) to 1e-5 (a real, if noisy, h).
            for (float gap : {1e-7f, 1e-6f, 3e-6f, 1e-5f}) {
                const glm::vec3 side = glm::normalize(glm::cross(v, glm::vec3(0.3f, 1.0f, 0.1f)));
                const glm::vec3 l = glm::normalize(-v + gap * side);
                const float f = wc::cook_torrance_cos(kUp, v, l, R, 1.0f);
                const glm::vec3 full = wc::brdf_cos(kUp, v, l, glm::vec3(1.0f), R, 1.0f, 10.0f, 10.0f);
                CHECK(std::isfinite(f));
                CHECK(f >= 0.0f);
                CHECK(f <= specular_bound(R));
                CHECK(finite3(full));
            }
        }
}

TEST_CASE("hard: brdf_cos over grazing and degenerate directions stays under the clamp bound", "[hard][brdf]") {
    const float cosines[] = {1.0f,  0.999999f, 0.5f,   1e-3f, wc::kMinNdotV, 0.5f * wc::kMinNdotV, 1e-7f, 0.0f,
                             -0.0f, -1e-7f,    -1e-3f, -0.3f, -1.0f};
    const float azimuths[] = {0.0f, 0.5f, float(kPiD) * 0.5f, float(kPiD)};
    const float roughness[] = {0.0f, 1e-4f, std::sqrt(wc::kMinGgxAlpha), 0.15f, 0.9f, 1.0f};
    long checked = 0;
    double largest = 0.0;
    for (float cv : cosines)
        for (float cl : cosines)
            for (float az : azimuths)
                for (float R : roughness)
                    for (float S : {0.0f, 1.0f}) {
                        const glm::vec3 v = with_cosine(cv, 0.0f), l = with_cosine(cl, az);
                        const glm::vec3 f = wc::brdf_cos(kUp, v, l, glm::vec3(1.0f), R, S, 10.0f, 10.0f);
                        const double bound = 10.0 / kPiD + 10.0 * specular_bound(R);
                        if (!(finite3(f) && f.x >= 0.0f && f.x <= bound && f == glm::vec3(f.x)))
                            FAIL("n.v " << cv << ", n.l " << cl << ", azimuth " << az << ", R " << R << ", S " << S
                                        << ": f = (" << f.x << ", " << f.y << ", " << f.z << "), bound " << bound);
                        if (cl <= 0.0f && f.x != 0.0f) FAIL("n.l " << cl << " <= 0 but f = " << f.x);
                        largest = std::max(largest, double(f.x));
                        ++checked;
                    }
    INFO("largest f n.l " << largest << " over " << checked << " direction pairs");
    CHECK(checked == 13L * 13 * 4 * 6 * 2);
    CHECK(largest > 1e3);  // the mirror's peak was reached
}

TEST_CASE("hard: the shading fallbacks for degenerate normals and views at their edges", "[hard][shade][clamp]") {
    // material/shade.cpp: squared lengths in (kMinLength2 = 1e-30, FLT_MAX] are normalized
    // directly; a vector whose square under- or overflows is rescaled first; only zero, NaN or
    // infinite vectors take the fallback (n = v, v = n, both +z).
    const wc::WetParams params;
    const wc::WetFrame frame = wc::make_wet_frame(params, 0.3);
    const wc::AnalyticLighting lighting = hard_lighting();
    const glm::vec3 view = glm::normalize(glm::vec3(0.2f, 0.3f, 0.9f));
    const auto shade_one = [&](glm::vec3 n, glm::vec3 v) {
        HardBatch batch;
        batch.push({0.3f, 0.7f}, {0.1f, 0.2f, 0.3f}, n, v, {0.5f, 0.4f, 0.3f});
        wc::shade_wet_batch_reference(params, frame, lighting, batch.inputs(), batch.outputs());
        return glm::vec3(batch.r[0], batch.g[0], batch.b[0]);
    };
    const auto near = [](glm::vec3 a, glm::vec3 b) { return glm::length(a - b) <= 1e-5f * glm::length(b); };
    const glm::vec3 tilted = glm::normalize(glm::vec3(0.1f, -0.2f, 1.0f));
    const glm::vec3 unit_n = shade_one(tilted, view);
    const glm::vec3 as_view = shade_one(view, view);
    REQUIRE(!near(unit_n, as_view));  // the two outcomes can be told apart
    // Any length from the smallest float to the largest names the same direction.
    for (float length : {1e-37f, 1e-30f, 1e-16f, 1e-15f, 1e-14f, 0.5f, 12345.0f, 1e19f, 2e19f, 1e30f, 3e38f}) {
        INFO("normal length " << length);
        CHECK(near(shade_one(length * tilted, view), unit_n));
        CHECK(near(shade_one(tilted, length * view), unit_n));
    }
    // Subnormal components keep only a few bits of direction, but a direction all the same.
    CHECK(finite3(shade_one(glm::vec3(1e-45f, 0, 3e-45f), view)));
    // No direction: the normal faces the viewer.
    CHECK(shade_one(glm::vec3(0, 0, 0), view) == as_view);
    CHECK(shade_one(glm::vec3(-0.0f, 0, -0.0f), view) == as_view);
    CHECK(shade_one(glm::vec3(0, std::nanf(""), 1), view) == as_view);
    CHECK(shade_one(glm::vec3(std::nanf(""), 1e30f, 0), view) == as_view);
    CHECK(shade_one(glm::vec3(0, 0, INFINITY), view) == as_view);
    CHECK(shade_one(glm::vec3(1e30f, -INFINITY, 0), view) == as_view);
    // A zero view looks along the normal; both gone: n = v = +z.
    CHECK(shade_one(glm::vec3(0, 0, 1), glm::vec3(0)) == shade_one(kUp, kUp));
    CHECK(shade_one(glm::vec3(0, 0, 1), glm::vec3(std::nanf(""))) == shade_one(kUp, kUp));
    CHECK(shade_one(glm::vec3(0), glm::vec3(0)) == shade_one(kUp, kUp));
}

TEST_CASE("hard: every wet parameter at the ends of its range shades finite and bounded", "[hard][shade][params]") {
    const double times[] = {0.0, 1e-7, 0.3, 1.0, 1e3, 1e6, 1e9};
    // One parameter at a time at each end, with the others at their defaults.
    for (const Edge& edge : parameter_edges()) {
        for (const std::string& value : edge.values) {
            wc::WetParams params;
            REQUIRE(wc::set_wet_param(params, edge.name, value).empty());
            REQUIRE(wc::validate_wet_params(params).empty());
            for (double t : times) require_bounded_shading(params, t, std::string(edge.name) + " = " + value);
        }
        wc::WetParams params;
        const std::string problem = wc::set_wet_param(params, edge.name, edge.just_outside);
        INFO(edge.name << " = " << edge.just_outside);
        CHECK(!problem.empty());
        CHECK(problem.find(edge.name) != std::string::npos);
    }
    // Every parameter at its low end together, then at its high end together.
    for (int end = 0; end < 2; ++end) {
        wc::WetParams params;
        for (const Edge& edge : parameter_edges())
            REQUIRE(wc::set_wet_param(params, edge.name, end ? edge.values.back() : edge.values.front()).empty());
        for (double t : times) require_bounded_shading(params, t, end ? "all parameters high" : "all parameters low");
    }
}

TEST_CASE("hard: the wet mix at beta J K Y Z = 0 and 1 is the documented corner", "[hard][brdf][params]") {
    const glm::vec3 B(0.55f, 0.12f, 0.1f);
    for (float beta : {0.0f, 1.0f})
        for (float J : {0.0f, 1.0f})
            for (float K : {0.0f, 1.0f})
                for (float Y : {0.0f, 1.0f})
                    for (float Z : {0.0f, 1.0f})
                        for (float M : {0.0f, 1e-7f, 0.5f, 1.0f}) {
                            wc::WetParams p;
                            p.beta = beta, p.roughness_dry = J, p.roughness_wet = K, p.specular_dry = Y,
                            p.specular_wet = Z;
                            const wc::SurfaceMix mix = wc::wet_surface_mix(p, M, B);
                            const glm::vec3 T = beta * p.dark_color + (1.0f - beta) * B;
                            INFO("beta " << beta << " J " << J << " K " << K << " Y " << Y << " Z " << Z << " M " << M);
                            REQUIRE(mix.roughness == Approx((1 - M) * J + M * K).margin(1e-7));
                            REQUIRE(mix.specular == Approx((1 - M) * Y + M * Z).margin(1e-7));
                            REQUIRE(mix.roughness >= 0.0f);
                            REQUIRE(mix.roughness <= 1.0f);
                            for (int c = 0; c < 3; ++c)
                                REQUIRE(mix.color[c] == Approx((1 - M) * B[c] + M * T[c]).margin(1e-7));
                            if (M == 1.0f) REQUIRE(mix.color == T);
                            if (M == 0.0f) REQUIRE(mix.color == B);
                        }
}

TEST_CASE("hard: w below 0 leaves nothing wet and w above 1 wets everything", "[hard][wet]") {
    std::mt19937 rng(5);
    std::uniform_real_distribution<float> coord(-3.0f, 3.0f), unit(0.0f, 1.0f);
    wc::WetParams never;  // f = 0: static = 1, so at t = 0 w = moving - 1 <= 0
    never.f = 0.0f;
    const wc::WetFrame t0 = wc::make_wet_frame(never, 0.0);
    const wc::WetParams params;
    int wet = 0, below = 0;
    for (int k = 0; k < 5000; ++k) {
        const glm::vec3 p(coord(rng), coord(rng), coord(rng));
        const glm::vec2 uv(unit(rng), unit(rng));
        const float D = wc::mask_D(never, uv);
        const float w = wc::mask_threshold(t0.time, wc::moving_term(never, t0, p), wc::static_term(never, p));
        REQUIRE(wc::static_term(never, p) == 1.0f);
        REQUIRE(w <= 0.0f);
        below += w < 0.0f;
        wet += wc::mask_M(D, w) > 0.0f;
        for (double t : {1.0 + 1e-6, 2.0, 1e3, 1e6, 1e9}) {  // w = t + moving - static > 1
            const wc::WetFrame frame = wc::make_wet_frame(params, t);
            const float wt =
                wc::mask_threshold(frame.time, wc::moving_term(params, frame, p), wc::static_term(params, p));
            const float Dt = wc::mask_D(params, uv);
            if (t >= 2.0) REQUIRE(wt > 1.0f);
            if (wt > 1.0f) REQUIRE(wc::mask_M(Dt, wt) == 1.0f - Dt);
        }
    }
    CHECK(below >= 4990);  // w = 0 only where the moving term reaches n01 = 1
    CHECK(wet == 0);
}

TEST_CASE("hard: D exactly equal to w counts as wet through the float path", "[hard][wet]") {
    // With drift 0 the moving term does not depend on t, so a float t can be chosen that makes
    // w = (t + moving) - static land exactly on D; M must then be 1 - D (paper 2.1: D <= w).
    wc::WetParams params;
    params.drift = glm::vec3(0.0f);
    std::mt19937 rng(17);
    std::uniform_real_distribution<float> coord(-2.0f, 2.0f), unit(0.0f, 1.0f);
    const wc::AnalyticLighting lighting = hard_lighting();
    int exact = 0;
    for (int k = 0; k < 5000 && exact < 50; ++k) {
        const glm::vec3 p(coord(rng), coord(rng), coord(rng));
        const glm::vec2 uv(unit(rng), unit(rng));
        const float D = wc::mask_D(params, uv);
        const float moving = wc::moving_term(params, wc::make_wet_frame(params, 0.0), p);
        const float stat = wc::static_term(params, p);
        float t = std::max(0.0f, (D - moving) + stat);
        for (int step = 0; step < 8 && wc::mask_threshold(t, moving, stat) != D; ++step)
            t = std::nextafter(t, wc::mask_threshold(t, moving, stat) < D ? 1e30f : 0.0f);
        if (wc::mask_threshold(t, moving, stat) != D) continue;
        ++exact;
        HardBatch batch;
        batch.push(uv, p, kUp, kUp, {0.5f, 0.5f, 0.5f});
        wc::WetFrame frame = wc::make_wet_frame(params, double(t));
        REQUIRE(frame.time == t);
        wc::shade_wet_batch_reference(params, frame, lighting, batch.inputs(), batch.outputs());
        INFO("D = w = " << D << " at t = " << t);
        REQUIRE(batch.mask[0] == 1.0f - D);
        // One float step less time: w < D, dry.
        frame.time = std::nextafter(t, -1.0f);
        if (wc::mask_threshold(frame.time, moving, stat) < D) {
            wc::shade_wet_batch_reference(params, frame, lighting, batch.inputs(), batch.outputs());
            REQUIRE(batch.mask[0] == 0.0f);
        }
    }
    CHECK(exact >= 10);
}

TEST_CASE("hard: time from 0 to 1e9 neither freezes nor turns blocky against the double path", "[hard][wet][time]") {
    const wc::WetParams params;
    std::mt19937 rng(23);
    std::uniform_real_distribution<float> coord(-1.5f, 1.5f);
    for (double t : {0.0, 1e-7, 0.3, 1e3, 1e6, 1e9}) {
        INFO("t = " << t);
        // Value: the float moving term follows the double one.
        double worst = 0.0;
        for (int k = 0; k < 1000; ++k) {
            const glm::vec3 p(coord(rng), coord(rng), coord(rng));
            worst = std::max(worst, std::fabs(wc::moving_term(params, wc::make_wet_frame(params, t), p) -
                                              wc::moving_term_double(params, t, p.x, p.y, p.z)));
        }
        INFO("max |float - double| " << worst);
        CHECK(worst < 2e-6);

        // Steps in time (dt = 1e-3 and 1e-5): each float step follows the double step; the mask
        // moves at every point (no freezing) and by the same amount (no blocks of equal value).
        for (double dt : {1e-3, 1e-5}) {
            double worst_step = 0.0, sum_f = 0.0, sum_d = 0.0;
            int moved = 0, steps = 0;
            for (int k = 0; k < 200; ++k) {
                const glm::vec3 p(coord(rng), coord(rng), coord(rng));
                double prev_f = wc::moving_term(params, wc::make_wet_frame(params, t), p);
                double prev_d = wc::moving_term_double(params, t, p.x, p.y, p.z);
                for (int s = 1; s <= 3; ++s) {
                    const double ts = t + s * dt;
                    const double now_f = wc::moving_term(params, wc::make_wet_frame(params, ts), p);
                    const double now_d = wc::moving_term_double(params, ts, p.x, p.y, p.z);
                    worst_step = std::max(worst_step, std::fabs((now_f - prev_f) - (now_d - prev_d)));
                    sum_f += std::fabs(now_f - prev_f);
                    sum_d += std::fabs(now_d - prev_d);
                    moved += now_f != prev_f;
                    ++steps;
                    prev_f = now_f, prev_d = now_d;
                }
            }
            INFO("dt = " << dt << ": worst step difference " << worst_step << ", mean step float " << sum_f / steps
                         << " double " << sum_d / steps << ", moved " << moved << " of " << steps);
            CHECK(worst_step < 2e-6);
            CHECK(std::fabs(sum_f - sum_d) <= 0.02 * sum_d + 1e-6 * steps);
            if (dt == 1e-3) CHECK(moved >= steps * 95 / 100);
        }

        // Space at this t: neighbours 1e-3 apart along a line differ as in the double path.
        double worst_space = 0.0;
        const wc::WetFrame frame = wc::make_wet_frame(params, t);
        for (int k = 0; k < 400; ++k) {
            const glm::vec3 a(-0.2f + 1e-3f * float(k), 0.37f, -0.11f), b(a.x + 1e-3f, a.y, a.z);
            const double df = double(wc::moving_term(params, frame, b)) - wc::moving_term(params, frame, a);
            const double dd =
                wc::moving_term_double(params, t, b.x, b.y, b.z) - wc::moving_term_double(params, t, a.x, a.y, a.z);
            worst_space = std::max(worst_space, std::fabs(df - dd));
        }
        INFO("worst neighbour difference " << worst_space);
        CHECK(worst_space < 3e-6);

        // The threshold: finite, and from t >= 2 on everything is wet.
        for (int k = 0; k < 200; ++k) {
            const glm::vec3 p(coord(rng), coord(rng), coord(rng));
            const float w =
                wc::mask_threshold(frame.time, wc::moving_term(params, frame, p), wc::static_term(params, p));
            REQUIRE(std::isfinite(w));
            const double wd =
                (t + wc::moving_term_double(params, t, p.x, p.y, p.z)) - wc::static_term_double(params, p.x, p.y, p.z);
            REQUIRE(std::fabs(w - wd) <= 2e-6 + 1e-7 * t);  // float t has a relative ulp of 6e-8
            if (t >= 2.0) REQUIRE(w > 1.0f);
        }
    }
}

TEST_CASE("hard: time at 1e9 with the largest drift and frequency stays finite", "[hard][wet][time]") {
    // F_a s t = 1e4 * 1e4 * 1e9 = 1e17: past 2^53 even the double loses the fraction. Both paths
    // stay finite and in range; the fraction is documented to vanish there.
    wc::WetParams params;
    params.anim_frequency = wc::kMaxFrequency;
    params.drift = glm::vec3(1e4f, -1e4f, 1e4f);
    for (double t : {0.0, 1e-7, 1e3, 1e6, 1e9}) {
        const wc::WetFrame frame = wc::make_wet_frame(params, t);
        for (int i = 0; i < 3; ++i) {
            REQUIRE(frame.offset_i[i] >= 0);
            REQUIRE(frame.offset_i[i] < 256);
            REQUIRE(frame.offset_f[i] >= 0.0f);
            REQUIRE(frame.offset_f[i] < 1.0f);
        }
        for (float x : {0.0f, 0.1234f, -7.5f, 100.0f}) {
            const glm::vec3 p(x, -x, 0.5f * x);
            const float m = wc::moving_term(params, frame, p);
            const double md = wc::moving_term_double(params, t, p.x, p.y, p.z);
            REQUIRE(m >= 0.0f);
            REQUIRE(m <= 1.0f);
            REQUIRE(md >= 0.0);
            REQUIRE(md <= 1.0);
        }
    }
}

TEST_CASE("hard: noise coordinates up to 1e5 agree with the double path at the same point", "[hard][noise]") {
    std::mt19937 rng(41);
    for (float range : {1e3f, 1e4f, 3e4f, 1e5f}) {
        std::uniform_real_distribution<float> box(-range, range);
        double worst = 0.0, largest = 0.0;
        for (int k = 0; k < 20000; ++k) {
            const float x = box(rng), y = box(rng), z = box(rng);
            const float f = wc::noise3(x, y, z);
            REQUIRE(std::isfinite(f));
            worst = std::max(worst, std::fabs(double(f) - wc::noise3_double(x, y, z)));
            largest = std::max(largest, std::fabs(double(f)));
        }
        INFO("|x| <= " << range << ": max |float - double| " << worst << ", max |noise| " << largest);
        CHECK(worst < 2e-6);
        CHECK(largest <= 1.0);
        CHECK(largest > 0.5);
    }
    // Not blocky at the float resolution: consecutive floats near 1e5 give distinct values.
    int distinct = 0;
    float x = 1e5f + 0.3f, previous = wc::noise3(x, 7.7f, -3.3f);
    for (int k = 0; k < 100; ++k) {
        x = std::nextafter(x, 2e5f);
        const float now = wc::noise3(x, 7.7f, -3.3f);
        distinct += now != previous;
        previous = now;
    }
    CHECK(distinct >= 95);

    // The mask and both wet terms where their scaled coordinates reach 1e5.
    const wc::WetParams params;
    const wc::WetFrame frame = wc::make_wet_frame(params, 0.3);
    std::uniform_real_distribution<float> uv_range(-1e5f / params.mask_frequency, 1e5f / params.mask_frequency);
    std::uniform_real_distribution<float> p_range(-1e5f / params.anim_frequency, 1e5f / params.anim_frequency);
    double worst_static = 0.0;
    for (int k = 0; k < 5000; ++k) {
        const float D = wc::mask_D(params, {uv_range(rng), uv_range(rng)});
        REQUIRE(D >= 0.0f);
        REQUIRE(D <= 1.0f);
        const glm::vec3 p(p_range(rng), p_range(rng), p_range(rng));
        const float m = wc::moving_term(params, frame, p), s = wc::static_term(params, p);
        REQUIRE(m >= 0.0f);
        REQUIRE(m <= 1.0f);
        REQUIRE(s >= 0.0f);
        REQUIRE(s <= 1.0f);
        // Same float noise coordinates as the float path forms, evaluated in double.
        const double n =
            wc::noise3_double(params.anim_frequency * p.x, params.anim_frequency * p.y, params.anim_frequency * p.z);
        worst_static = std::max(worst_static, std::fabs(s - std::pow(wc::n01_double(n), double(params.f))));
    }
    CHECK(worst_static < 4e-6);
}

TEST_CASE("hard: Schlick's factor stays non-negative when rounding puts v.h above 1", "[hard][brdf][clamp]") {
    // h = normalize(v + l) for nearly equal v and l can give dot(v, h) = 1 + ulp in float; with
    // S = 0 (F0 = 0), F = (1 - v.h)^5 must not turn negative (fuzz_shade finding). v.h is
    // clamped to [0, 1].
    std::mt19937 rng(12);
    std::normal_distribution<float> normal(0.0f, 1.0f);
    int above_one = 0;
    for (int k = 0; k < 200000 && above_one < 50; ++k) {
        glm::vec3 v = glm::normalize(glm::vec3(normal(rng), normal(rng), std::fabs(normal(rng)) + 0.1f));
        glm::vec3 l = glm::normalize(v + 1e-4f * glm::vec3(normal(rng), normal(rng), normal(rng)));
        glm::vec3 h = v + l;
        h = h * (1.0f / std::sqrt(dot3(h, h)));
        if (!(dot3(v, h) > 1.0f)) continue;
        ++above_one;
        INFO("v.h = " << dot3(v, h));
        for (float R : {0.0f, 0.5f, 1.0f}) {
            REQUIRE(wc::cook_torrance_cos(kUp, v, l, R, 0.0f) >= 0.0f);
            const glm::vec3 f = wc::brdf_cos(kUp, v, l, glm::vec3(0.0f), R, 0.0f, 1.0f, 1.0f);
            REQUIRE(f.x >= 0.0f);
        }
    }
    CHECK(above_one >= 10);  // the case was reached
    CHECK(wc::f_schlick(1.0f, 0.0f) == 0.0f);
}

TEST_CASE("hard: a time past float's range keeps the float path finite", "[hard][wet][time]") {
    // `wetcloth eval` accepts any finite t; the float path took float(t) = inf for t > 3.4e38
    // and printed w = inf (fuzz_eval finding). The float time saturates at FLT_MAX: w stays
    // finite and above 1, so M = 1 - D as for any t > 1.
    const wc::WetParams params;
    for (double t : {3.5e38, 1e57, 1e300, std::numeric_limits<double>::max()}) {
        const wc::WetFrame frame = wc::make_wet_frame(params, t);
        INFO("t = " << t);
        REQUIRE(std::isfinite(frame.time));
        const glm::vec3 p(0.3f, -0.2f, 0.1f);
        const float w = wc::mask_threshold(frame.time, wc::moving_term(params, frame, p), wc::static_term(params, p));
        REQUIRE(std::isfinite(w));
        REQUIRE(w > 1.0f);
        REQUIRE(wc::mask_M(0.4f, w) == 1.0f - 0.4f);
    }
    CHECK(wc::make_wet_frame(params, 3e38).time == 3e38f);
}

TEST_CASE("hard: n.h above 1 by rounding does not inflate the mirror peak", "[hard][brdf][clamp]") {
    // n and h = normalize(v + l) are unit only to within an ulp or two, so n.h can be 1 + ulp:
    // then d = n.h^2 (a^2 - 1) + 1 falls below a^2 = 1e-6 (by 2.4e-7 per ulp) and D_GGX grew by
    // 1.7x and more (fuzz_shade finding). n.h is clamped to [0, 1]; what is left is the float
    // rounding of a^2 - 1 near n.h = 1 (at most 3%, so D <= 1.07 / (pi a^2)).
    std::mt19937 rng(29);
    std::normal_distribution<float> normal(0.0f, 1.0f);
    int above_one = 0;
    double worst = 0.0;
    for (int k = 0; k < 400000 && above_one < 200; ++k) {
        const glm::vec3 raw(normal(rng), normal(rng), normal(rng));
        const glm::vec3 n = raw * (1.0f / std::sqrt(dot3(raw, raw)));
        glm::vec3 h = n + n;
        h = h * (1.0f / std::sqrt(dot3(h, h)));
        if (!(dot3(n, h) > 1.0f)) continue;
        ++above_one;
        const double peak = wc::cook_torrance_cos(n, n, n, 0.0f, 1.0f) / (0.25 * 0.08);  // V = 1/4, F = F0 at n.h = 1
        worst = std::max(worst, peak * kPiD * double(wc::kMinGgxAlpha) * wc::kMinGgxAlpha);
    }
    INFO(above_one << " directions with n.h > 1; largest D / (1 / (pi a^2)) = " << worst);
    CHECK(above_one >= 20);
    CHECK(worst <= 1.07);
}
