// Lambert + Cook-Torrance (spec 2.3) and the wet mix of paper 2.3.1-2.3.2, scalar references.
// Dot products and every product are written out in a fixed order (no glm::dot, no pow for
// integer powers) so a SIMD kernel can reproduce the same bits under -ffp-contract=off.
#include "wetcloth/material/brdf.h"

#include <cmath>
#include <cstdint>
#include <limits>
#include <cstring>
#include <vector>

namespace wc {

namespace {

inline float dot3(glm::vec3 a, glm::vec3 b) { return (a.x * b.x + a.y * b.y) + a.z * b.z; }

// Below this squared length v + l has no usable direction (l = -v): h = n is used instead.
constexpr float kMinHalfVectorLength2 = 1.0e-12f;

// The specular lobe D_GGX V F for unit n, v, l, and max(n.l, 0), with every clamp of the model:
// n.l at 0, n.h and v.h to [0, 1], n.v at kMinNdotV, alpha at kMinGgxAlpha.
struct Lobe {
    float specular;  // D V F
    float n_dot_l;   // max(n.l, 0)
};

inline Lobe specular_lobe(glm::vec3 n, glm::vec3 v, glm::vec3 l, float roughness, float specular, bool fast_smith) {
    glm::vec3 h = v + l;
    const float h_length2 = dot3(h, h);
    if (h_length2 > kMinHalfVectorLength2) {
        const float inv_length = 1.0f / std::sqrt(h_length2);
        h = glm::vec3(h.x * inv_length, h.y * inv_length, h.z * inv_length);
    } else {
        h = n;
    }
    const float n_dot_l = std::fmax(dot3(n, l), 0.0f);
    const float n_dot_v = std::fmax(dot3(n, v), kMinNdotV);
    // n.h in [0, 1]: n and h are unit to within an ulp or two, and n.h = 1 + ulp would push
    // D_GGX's d = n.h^2 (a^2 - 1) + 1 below a^2 (D up to several times its peak 1 / (pi a^2)).
    const float n_dot_h = std::fmin(std::fmax(dot3(n, h), 0.0f), 1.0f);
    // v.h in [0, 1]: for v close to l, rounding can give 1 + ulp, and (1 - v.h)^5 < 0 would make
    // F, and with F0 = 0 the radiance, slightly negative.
    const float v_dot_h = std::fmin(std::fmax(dot3(v, h), 0.0f), 1.0f);
    const float alpha = ggx_alpha(roughness);
    const float f0 = 0.08f * specular;  // UE4 convention (spec 2.3)
    // n.l = 0 leaves every factor finite (V's denominator is at least kMinNdotV kMinGgxAlpha),
    // so the product with n.l is an exact 0 without a branch (the fast V's likewise).
    const float vis = fast_smith ? v_smith_ggx_correlated_fast(n_dot_v, n_dot_l, alpha)
                                 : v_smith_ggx_correlated(n_dot_v, n_dot_l, alpha);
    const float lobe = d_ggx(n_dot_h, alpha) * vis * f_schlick(v_dot_h, f0);
    return {lobe, n_dot_l};
}

}  // namespace

// Paper 2.3.1: T = beta A + (1 - beta) B.
glm::vec3 wet_dark_color(const WetParams& params, glm::vec3 base_color) {
    const float beta = params.beta;
    const float rest = 1.0f - beta;
    const glm::vec3 a = params.dark_color;
    return {beta * a.x + rest * base_color.x, beta * a.y + rest * base_color.y, beta * a.z + rest * base_color.z};
}

// Paper 2.3.1-2.3.2: C = (1-M) B + M T, R = (1-M) J + M K, S = (1-M) Y + M Z.
SurfaceMix wet_surface_mix(const WetParams& params, float M, glm::vec3 base_color) {
    const glm::vec3 t = wet_dark_color(params, base_color);
    const float dry = 1.0f - M;
    SurfaceMix mix;
    mix.color = {dry * base_color.x + M * t.x, dry * base_color.y + M * t.y, dry * base_color.z + M * t.z};
    mix.roughness = dry * params.roughness_dry + M * params.roughness_wet;
    mix.specular = dry * params.specular_dry + M * params.specular_wet;
    return mix;
}

// Spec 2.3: D_GGX = a^2 / (pi ((n.h)^2 (a^2 - 1) + 1)^2).
float d_ggx(float n_dot_h, float alpha) {
    const float a2 = alpha * alpha;
    const float d = n_dot_h * n_dot_h * (a2 - 1.0f) + 1.0f;
    return a2 / (kPi * d * d);
}

// Spec 2.3: V = 0.5 / (n.l sqrt((n.v)^2 (1 - a^2) + a^2) + n.v sqrt((n.l)^2 (1 - a^2) + a^2)).
float v_smith_ggx_correlated(float n_dot_v, float n_dot_l, float alpha) {
    const float a2 = alpha * alpha;
    const float one_minus_a2 = 1.0f - a2;
    const float lambda_v = n_dot_l * std::sqrt(n_dot_v * n_dot_v * one_minus_a2 + a2);
    const float lambda_l = n_dot_v * std::sqrt(n_dot_l * n_dot_l * one_minus_a2 + a2);
    return 0.5f / (lambda_v + lambda_l);
}

// Hammon 2017 (Filament's V_SmithGGXCorrelated_Fast): the square roots of the exact V replaced
// by their chords, V = 0.5 / (n.l (n.v (1 - a) + a) + n.v (n.l (1 - a) + a)).
float v_smith_ggx_correlated_fast(float n_dot_v, float n_dot_l, float alpha) {
    const float one_minus_a = 1.0f - alpha;
    const float lambda_v = n_dot_l * (n_dot_v * one_minus_a + alpha);
    const float lambda_l = n_dot_v * (n_dot_l * one_minus_a + alpha);
    return 0.5f / (lambda_v + lambda_l);
}

// Spec 2.3: F = F0 + (1 - F0)(1 - v.h)^5.
float f_schlick(float v_dot_h, float f0) {
    const float x = 1.0f - v_dot_h;
    const float x2 = x * x;
    const float x5 = x2 * x2 * x;
    return f0 + (1.0f - f0) * x5;
}

// Spec 2.3: a = max(R^2, kMinGgxAlpha); a NaN roughness also gives the floor.
float ggx_alpha(float roughness) {
    const float a = roughness * roughness;
    return a > kMinGgxAlpha ? a : kMinGgxAlpha;
}

// Spec 2.3: (k_d C / pi + k_s D_GGX V F) max(n.l, 0).
glm::vec3 brdf_cos(glm::vec3 n, glm::vec3 v, glm::vec3 l, glm::vec3 color, float roughness, float specular, float k_d,
                   float k_s, bool fast_smith) {
    const Lobe lobe = specular_lobe(n, v, l, roughness, specular, fast_smith);
    const float spec = k_s * lobe.specular;
    return {(k_d * color.x / kPi + spec) * lobe.n_dot_l, (k_d * color.y / kPi + spec) * lobe.n_dot_l,
            (k_d * color.z / kPi + spec) * lobe.n_dot_l};
}

// Spec 2.3: f_CT max(n.l, 0).
float cook_torrance_cos(glm::vec3 n, glm::vec3 v, glm::vec3 l, float roughness, float specular, bool fast_smith) {
    const Lobe lobe = specular_lobe(n, v, l, roughness, specular, fast_smith);
    return lobe.specular * lobe.n_dot_l;
}

}  // namespace wc
