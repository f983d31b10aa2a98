// Lambert + Cook-Torrance of spec 2.3 with its clamps, the wet mix of paper 2.3.1-2.3.2, and
// the sRGB curve.
#include <catch2/catch.hpp>
#include <cmath>
#include <cstring>
#include <vector>
#include <glm/geometric.hpp>
#include <limits>
#include <random>

#include "wetcloth/material/brdf.h"
#include "wetcloth/material/colour.h"

#include "tests/srgb8_steps.h"

namespace {

glm::vec3 random_unit(std::mt19937& rng) {
    std::normal_distribution<float> normal(0.0f, 1.0f);
    for (;;) {
        const glm::vec3 x(normal(rng), normal(rng), normal(rng));
        const float length = glm::length(x);
        if (length > 1e-3f) return x / length;
    }
}

bool finite(glm::vec3 x) { return std::isfinite(x.x) && std::isfinite(x.y) && std::isfinite(x.z); }

const glm::vec3 kUp(0.0f, 0.0f, 1.0f);

// GGX D in double, the density the furnace samples from.
double ggx_density(double n_dot_h, double alpha) {
    const double a2 = alpha * alpha;
    const double d = n_dot_h * n_dot_h * (a2 - 1.0) + 1.0;
    return a2 / (M_PI * d * d);
}

// The white furnace: the integral over the hemisphere of l of D_GGX V max(n.l, 0), i.e. the
// specular lobe with F = 1 (F0 = 1 is outside the S range, so the lobe is built from the
// library's d_ggx and v_smith_ggx_correlated directly), with n = +z. Importance sampling of
// the half vector by D (n.h) on a jittered grid: l = reflect(-v, h), pdf(l) = D n.h / (4 v.h).
// With which = 1, it integrates D (n.h) over half vectors instead (must be 1).
double furnace(glm::vec3 v, float roughness, int which = 0) {
    const float alpha = wc::ggx_alpha(roughness);
    std::mt19937 rng(77);
    std::uniform_real_distribution<double> jitter(0.0, 1.0);
    const int n = 256;
    double sum = 0.0;
    for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j) {
            const double u1 = (i + jitter(rng)) / n, u2 = (j + jitter(rng)) / n;
            const double tan2 = double(alpha) * alpha * u1 / (1.0 - u1);
            const double cos_h = 1.0 / std::sqrt(1.0 + tan2);
            const double sin_h = std::sqrt(std::max(0.0, 1.0 - cos_h * cos_h));
            const double phi = 2.0 * M_PI * u2;
            const glm::vec3 h(float(sin_h * std::cos(phi)), float(sin_h * std::sin(phi)), float(cos_h));
            const float n_dot_h = h.z;
            const double density_h = ggx_density(n_dot_h, alpha) * n_dot_h;
            if (which == 1) {
                sum += wc::d_ggx(n_dot_h, alpha) * double(n_dot_h) / density_h;
                continue;
            }
            const float v_dot_h = glm::dot(v, h);
            if (v_dot_h <= 0.0f) continue;
            const glm::vec3 l = 2.0f * v_dot_h * h - v;
            const float n_dot_l = l.z;
            if (n_dot_l <= 0.0f) continue;
            const float n_dot_v = std::max(v.z, wc::kMinNdotV);
            const double lobe =
                double(wc::d_ggx(n_dot_h, alpha)) * wc::v_smith_ggx_correlated(n_dot_v, n_dot_l, alpha) * n_dot_l;
            sum += lobe * 4.0 * v_dot_h / density_h;
        }
    return sum / (double(n) * n);
}

}  // namespace

TEST_CASE("the BRDF terms at hand-computed points", "[brdf]") {
    CHECK(wc::d_ggx(1.0f, 1.0f) == Approx(1.0 / M_PI).epsilon(1e-6));
    CHECK(wc::d_ggx(0.3f, 1.0f) == Approx(1.0 / M_PI).epsilon(1e-6));           // a = 1: uniform
    CHECK(wc::d_ggx(0.0f, 0.5f) == Approx(0.25 / M_PI).epsilon(1e-6));          // a^2 / pi
    CHECK(wc::d_ggx(1.0f, 0.5f) == Approx(1.0 / (M_PI * 0.25)).epsilon(1e-6));  // 1 / (pi a^2)
    CHECK(wc::v_smith_ggx_correlated(1.0f, 1.0f, 0.3f) == Approx(0.25).epsilon(1e-6));
    CHECK(wc::v_smith_ggx_correlated(0.5f, 0.5f, 1.0f) == Approx(0.5).epsilon(1e-6));  // 0.5/(2 nl nv)
    CHECK(wc::f_schlick(1.0f, 0.04f) == 0.04f);
    CHECK(wc::f_schlick(0.0f, 0.04f) == 1.0f);
    CHECK(wc::f_schlick(0.5f, 0.0f) == Approx(1.0 / 32.0).epsilon(1e-6));
    CHECK(wc::ggx_alpha(0.0f) == wc::kMinGgxAlpha);
    CHECK(wc::ggx_alpha(0.5f) == 0.25f);
    CHECK(wc::ggx_alpha(1.0f) == 1.0f);
    CHECK(wc::ggx_alpha(std::numeric_limits<float>::quiet_NaN()) == wc::kMinGgxAlpha);

    // n = v = l, R = 1, S = 0.5: D = 1/pi, V = 1/4, F = F0 = 0.04, n.l = 1.
    const glm::vec3 c(0.5f, 0.25f, 0.1f);
    const glm::vec3 f = wc::brdf_cos(kUp, kUp, kUp, c, 1.0f, 0.5f, 1.0f, 1.0f);
    CHECK(f.x == Approx((0.5 + 0.01) / M_PI).epsilon(1e-6));
    CHECK(f.y == Approx((0.25 + 0.01) / M_PI).epsilon(1e-6));
    CHECK(f.z == Approx((0.1 + 0.01) / M_PI).epsilon(1e-6));
    CHECK(wc::cook_torrance_cos(kUp, kUp, kUp, 1.0f, 0.5f) == Approx(0.01 / M_PI).epsilon(1e-6));
    // k_d and k_s weight the two lobes.
    const glm::vec3 g = wc::brdf_cos(kUp, kUp, kUp, c, 1.0f, 0.5f, 2.0f, 0.0f);
    CHECK(g.x == Approx(1.0 / M_PI).epsilon(1e-6));
    // The light at 60 degrees: everything scales with n.l = 1/2 (the half vector moves too).
    const glm::vec3 l60(std::sqrt(0.75f), 0.0f, 0.5f);
    const glm::vec3 d60 = wc::brdf_cos(kUp, kUp, l60, c, 1.0f, 0.5f, 1.0f, 0.0f);
    CHECK(d60.x == Approx(0.25 / M_PI).epsilon(1e-6));
}

TEST_CASE("brdf_cos equals the product of its terms", "[brdf]") {
    std::mt19937 rng(4);
    std::uniform_real_distribution<float> unit(0.0f, 1.0f);
    for (int k = 0; k < 5000; ++k) {
        const glm::vec3 n = random_unit(rng), v = random_unit(rng), l = random_unit(rng);
        const float R = unit(rng), S = unit(rng);
        const glm::vec3 c(unit(rng), unit(rng), unit(rng));
        const glm::vec3 h = glm::normalize(v + l);
        const float nl = std::max(glm::dot(n, l), 0.0f), nv = std::max(glm::dot(n, v), wc::kMinNdotV);
        const float nh = std::max(glm::dot(n, h), 0.0f), vh = std::max(glm::dot(v, h), 0.0f);
        const float a = std::max(R * R, wc::kMinGgxAlpha);
        const double spec =
            double(wc::d_ggx(nh, a)) * wc::v_smith_ggx_correlated(nv, nl, a) * wc::f_schlick(vh, 0.08f * S);
        const glm::vec3 f = wc::brdf_cos(n, v, l, c, R, S, 0.7f, 1.3f);
        const double scale = 1e-4 * (1.0 + spec);
        REQUIRE(std::fabs(f.x - (0.7 * c.x / M_PI + 1.3 * spec) * nl) <= scale);
        REQUIRE(std::fabs(f.z - (0.7 * c.z / M_PI + 1.3 * spec) * nl) <= scale);
        REQUIRE(std::fabs(wc::cook_torrance_cos(n, v, l, R, S) - spec * nl) <= scale);
    }
}

TEST_CASE("brdf_cos is non-negative and finite for random directions", "[brdf]") {
    std::mt19937 rng(17);
    std::uniform_real_distribution<float> unit(0.0f, 1.0f);
    for (int k = 0; k < 50000; ++k) {
        const glm::vec3 n = random_unit(rng), v = random_unit(rng), l = random_unit(rng);
        const float R = k % 10 == 0 ? 0.0f : unit(rng), S = unit(rng);
        const glm::vec3 f = wc::brdf_cos(n, v, l, glm::vec3(unit(rng), unit(rng), unit(rng)), R, S, 1.0f, 1.0f);
        INFO("R " << R << " S " << S << " n.v " << glm::dot(n, v) << " n.l " << glm::dot(n, l));
        REQUIRE(finite(f));
        REQUIRE(f.x >= 0.0f);
        REQUIRE(f.y >= 0.0f);
        REQUIRE(f.z >= 0.0f);
        if (glm::dot(n, l) <= 0.0f) REQUIRE((f.x == 0.0f && f.y == 0.0f && f.z == 0.0f));
    }
}

TEST_CASE("brdf_cos / n.l is reciprocal in l and v", "[brdf]") {
    std::mt19937 rng(23);
    std::uniform_real_distribution<float> unit(0.0f, 1.0f);
    int tested = 0;
    for (int k = 0; k < 20000; ++k) {
        const glm::vec3 v = random_unit(rng), l = random_unit(rng);
        const float nv = glm::dot(kUp, v), nl = glm::dot(kUp, l);
        if (nv < 0.01f || nl < 0.01f) continue;
        ++tested;
        const float R = unit(rng), S = unit(rng);
        const glm::vec3 c(unit(rng), unit(rng), unit(rng));
        const glm::vec3 forward = wc::brdf_cos(kUp, v, l, c, R, S, 1.0f, 1.0f) / nl;
        const glm::vec3 backward = wc::brdf_cos(kUp, l, v, c, R, S, 1.0f, 1.0f) / nv;
        INFO("R " << R << " n.v " << nv << " n.l " << nl);
        REQUIRE(forward.x == Approx(backward.x).epsilon(1e-4));
        REQUIRE(forward.y == Approx(backward.y).epsilon(1e-4));
        REQUIRE(forward.z == Approx(backward.z).epsilon(1e-4));
    }
    CHECK(tested > 4000);
}

TEST_CASE("brdf_cos stays finite at grazing angles and degenerate input", "[brdf]") {
    const glm::vec3 c(0.8f, 0.5f, 0.2f);
    const glm::vec3 side(1.0f, 0.0f, 0.0f);
    const glm::vec3 below = glm::normalize(glm::vec3(1.0f, 0.0f, -1e-3f));
    const glm::vec3 diagonal = glm::normalize(glm::vec3(1.0f, 0.0f, 1.0f));
    struct Case {
        const char* what;
        glm::vec3 v, l;
    };
    const Case cases[] = {
        {"n.v = 0", side, kUp},
        {"n.l = 0", kUp, side},
        {"n.v = n.l = 0 and n.h = 0", side, side},
        {"n.v slightly negative", below, diagonal},
        {"n.l slightly negative", diagonal, below},
        {"l = -v (v + l = 0)", diagonal, -diagonal},
        {"l = -v along n", kUp, -kUp},
        {"l = -v, v just below the horizon", below, -below},
        {"n.h = 1", kUp, kUp},
        {"n.h = 1 off the normal", diagonal, glm::vec3(-diagonal.x, 0.0f, diagonal.z)},
    };
    for (const Case& test : cases)
        for (float R : {0.0f, 1e-4f, 0.05f, 0.5f, 1.0f})
            for (float S : {0.0f, 1.0f}) {
                INFO(test.what << ", R = " << R << ", S = " << S);
                const glm::vec3 f = wc::brdf_cos(kUp, test.v, test.l, c, R, S, 1.0f, 1.0f);
                const float ct = wc::cook_torrance_cos(kUp, test.v, test.l, R, S);
                REQUIRE(finite(f));
                REQUIRE(std::isfinite(ct));
                REQUIRE(f.x >= 0.0f);
                REQUIRE(ct >= 0.0f);
                if (glm::dot(kUp, test.l) <= 0.0f) REQUIRE(f.x == 0.0f);
            }
    // The mirror (R = 0) is the floored lobe: D(n.h = 1) = 1 / (pi kMinGgxAlpha^2).
    const double peak = 1.0 / (M_PI * double(wc::kMinGgxAlpha) * wc::kMinGgxAlpha);
    CHECK(wc::d_ggx(1.0f, wc::ggx_alpha(0.0f)) == Approx(peak).epsilon(0.15));
    CHECK(wc::cook_torrance_cos(kUp, kUp, kUp, 0.0f, 1.0f) == Approx(peak * 0.25 * 0.08).epsilon(0.15));
}

TEST_CASE("white furnace: the GGX lobe with F = 1 reflects at most all the light", "[brdf]") {
    const glm::vec3 views[] = {kUp, glm::vec3(std::sin(1.0f), 0.0f, std::cos(1.0f)),
                               glm::vec3(std::sin(1.45f), 0.0f, std::cos(1.45f))};
    for (float R : {0.05f, 0.1f, 0.2f, 0.35f, 0.5f, 0.7f, 0.85f, 1.0f}) {
        const double normalization = furnace(kUp, R, 1);
        INFO("R = " << R << ": integral of D n.h = " << normalization);
        CHECK(normalization == Approx(1.0).epsilon(0.01));
        for (int i = 0; i < 3; ++i) {
            const double albedo = furnace(views[i], R);
            INFO("R = " << R << ", n.v = " << views[i].z << ": albedo " << albedo);
            CHECK(albedo <= 1.005);
            CHECK(albedo > 0.3);
            if (i == 0 && R <= 0.2f) CHECK(albedo >= 0.98);
        }
    }
    // Rougher lobes lose more to the single-scattering model at normal incidence.
    CHECK(furnace(kUp, 1.0f) < furnace(kUp, 0.5f));
    CHECK(furnace(kUp, 0.5f) < furnace(kUp, 0.1f));
}

TEST_CASE("the wet mix of paper 2.3.1 and 2.3.2", "[brdf]") {
    const wc::WetParams params;
    const glm::vec3 b(0.6f, 0.3f, 0.15f);
    const glm::vec3 t = wc::wet_dark_color(params, b);
    CHECK(t.x == Approx(0.6 * 0.02 + 0.4 * 0.6).epsilon(1e-6));
    CHECK(t.z == Approx(0.6 * 0.025 + 0.4 * 0.15).epsilon(1e-6));

    const wc::SurfaceMix dry = wc::wet_surface_mix(params, 0.0f, b);
    CHECK(dry.color.x == b.x);
    CHECK(dry.color.y == b.y);
    CHECK(dry.color.z == b.z);
    CHECK(dry.roughness == params.roughness_dry);
    CHECK(dry.specular == params.specular_dry);

    const wc::SurfaceMix wet = wc::wet_surface_mix(params, 1.0f, b);
    CHECK(wet.color.x == t.x);
    CHECK(wet.color.y == t.y);
    CHECK(wet.color.z == t.z);
    CHECK(wet.roughness == params.roughness_wet);
    CHECK(wet.specular == params.specular_wet);

    const wc::SurfaceMix half = wc::wet_surface_mix(params, 0.25f, b);
    CHECK(half.color.y == Approx(0.75 * b.y + 0.25 * t.y).epsilon(1e-6));
    CHECK(half.roughness == Approx(0.75 * 0.9 + 0.25 * 0.15).epsilon(1e-6));
    CHECK(half.specular == Approx(0.75 * 0.3 + 0.25 * 1.0).epsilon(1e-6));
}

TEST_CASE("sRGB transfer function of IEC 61966-2-1", "[brdf]") {
    const float nan = std::numeric_limits<float>::quiet_NaN();
    CHECK(wc::srgb_encode(0.0f) == 0.0f);
    CHECK(wc::srgb_encode(1.0f) == 1.0f);
    CHECK(wc::srgb_encode(-0.5f) == 0.0f);
    CHECK(wc::srgb_encode(7.0f) == 1.0f);
    CHECK(wc::srgb_encode(std::numeric_limits<float>::infinity()) == 1.0f);
    CHECK(wc::srgb_encode(nan) == 0.0f);
    CHECK(wc::srgb_decode(nan) == 0.0f);
    CHECK(wc::srgb_decode(2.0f) == 1.0f);
    CHECK(wc::srgb_encode(0.002f) == 12.92f * 0.002f);
    CHECK(wc::srgb_encode(0.5f) == Approx(0.7353569831).epsilon(1e-6));
    CHECK(wc::srgb_encode(0.18f) == Approx(1.055 * std::pow(0.18, 1.0 / 2.4) - 0.055).epsilon(1e-6));
    CHECK(wc::srgb_decode(0.5f) == Approx(0.2140411405).epsilon(1e-6));
    CHECK(wc::srgb_decode(0.04f) == Approx(0.04 / 12.92).epsilon(1e-6));
    // The two pieces meet at the threshold (to the precision of the standard's constants).
    CHECK(wc::srgb_encode(0.0031308f) == Approx(wc::srgb_encode(std::nextafter(0.0031308f, 1.0f))).epsilon(1e-4));
    for (int i = 0; i <= 1000; ++i) {
        const float x = i / 1000.0f;
        REQUIRE(wc::srgb_decode(wc::srgb_encode(x)) == Approx(x).margin(1e-6).epsilon(1e-5));
        if (i > 0) REQUIRE(wc::srgb_encode(x) > wc::srgb_encode((i - 1) / 1000.0f));
    }
}

TEST_CASE("srgb8_encode_batch gives lrint(srgb_encode(x) * 255) for every kind of input", "[brdf][srgb]") {
    // Every 61st float bit pattern in [0, 1.25] plus the extremes: the batch against the scalar.
    std::vector<float> in;
    for (uint32_t bits = 0; bits <= 0x3fa00000u; bits += 61) {
        float x;
        std::memcpy(&x, &bits, sizeof x);
        in.push_back(x);
        in.push_back(-x);
    }
    for (float x :
         {0.0f, -0.0f, 1.0f, 1e30f, std::numeric_limits<float>::infinity(), -std::numeric_limits<float>::infinity(),
          std::numeric_limits<float>::quiet_NaN(), std::numeric_limits<float>::denorm_min(), 0.0031308f, 0.04045f})
        in.push_back(x);
    for (float scale : {1.0f, 0.7f, 3.0f}) {
        std::vector<unsigned char> out(in.size());
        wc::srgb8_encode_batch(in.data(), scale, out.data(), in.size());
        size_t mismatches = 0;
        for (size_t i = 0; i < in.size(); ++i)
            mismatches += out[i] != (unsigned char)std::lrint(wc::srgb_encode(in[i] * scale) * 255.0f);
        INFO("scale " << scale << ": " << in.size() << " values");
        REQUIRE(mismatches == 0);
    }
    // Every step, and the float just below it, exactly: the table's boundaries are the curve's.
    const std::vector<uint32_t> steps = wc::test::srgb8_steps();
    for (int k = 1; k < 256; ++k) {
        const uint32_t lo = steps[size_t(k - 1)];
        float step, below;
        std::memcpy(&step, &lo, sizeof step);
        const uint32_t below_bits = lo - 1;
        std::memcpy(&below, &below_bits, sizeof below);
        unsigned char got[2];
        const float xs[2] = {step, below};
        wc::srgb8_encode_batch(xs, 1.0f, got, 2);
        REQUIRE(int(got[0]) == k);
        REQUIRE(int(got[1]) == k - 1);
    }
}
