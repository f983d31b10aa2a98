// Double-precision twins of brdf.cpp and shade.cpp's analytic lighting, for the reference
// renderer. Every equation cites ../shared/spec/wet-material.md.
#include "wetcloth/material/reference_shade.h"

#include "wetcloth/material/brdf.h"
#include "wetcloth/material/wet_mask.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace wc {

namespace {

inline double dot3(const glm::dvec3& a, const glm::dvec3& b) { return a.x * b.x + a.y * b.y + a.z * b.z; }

// Normalizes a vector with a direction (finite, not zero); false otherwise.
bool normalize_into(glm::dvec3 x, glm::dvec3& out) {
    const double largest = std::max({std::fabs(x.x), std::fabs(x.y), std::fabs(x.z)});
    if (!(largest > 0.0 && largest <= std::numeric_limits<double>::max())) return false;
    x /= largest;  // no under- or overflow in the square
    const double length2 = dot3(x, x);
    if (!(length2 >= 1.0 && length2 <= 3.0)) return false;  // NaN component
    out = x / std::sqrt(length2);
    return true;
}

constexpr double kMinHalfVectorLength2 = 1.0e-24;

}  // namespace

// Spec 2.3: D_GGX = a^2 / (pi ((n.h)^2 (a^2 - 1) + 1)^2).
double d_ggx_double(double n_dot_h, double alpha) {
    const double a2 = alpha * alpha;
    const double d = n_dot_h * n_dot_h * (a2 - 1.0) + 1.0;
    return a2 / (kPiDouble * d * d);
}

// Spec 2.3: V = 0.5 / (n.l sqrt((n.v)^2 (1 - a^2) + a^2) + n.v sqrt((n.l)^2 (1 - a^2) + a^2)).
double v_smith_ggx_correlated_double(double n_dot_v, double n_dot_l, double alpha) {
    const double a2 = alpha * alpha;
    const double lambda_v = n_dot_l * std::sqrt(n_dot_v * n_dot_v * (1.0 - a2) + a2);
    const double lambda_l = n_dot_v * std::sqrt(n_dot_l * n_dot_l * (1.0 - a2) + a2);
    return 0.5 / (lambda_v + lambda_l);
}

// Spec 2.3: F = F0 + (1 - F0)(1 - v.h)^5.
double f_schlick_double(double v_dot_h, double f0) {
    const double x = 1.0 - v_dot_h;
    const double x2 = x * x;
    return f0 + (1.0 - f0) * (x2 * x2 * x);
}

// Spec 2.3: a = R^2, bounded below by the model's kMinGgxAlpha (NaN gives the floor).
double ggx_alpha_double(double roughness) {
    const double a = roughness * roughness;
    const double floor = static_cast<double>(kMinGgxAlpha);
    return a > floor ? a : floor;
}

// Spec 2.3 (paper 2.3.1-2.3.2).
SurfaceMixDouble wet_surface_mix_double(const WetParams& params, double M, const glm::dvec3& base_color) {
    const double beta = params.beta;
    const glm::dvec3 dark = glm::dvec3(params.dark_color);
    const glm::dvec3 t = beta * dark + (1.0 - beta) * base_color;  // T = beta A + (1 - beta) B
    SurfaceMixDouble mix;
    mix.color = (1.0 - M) * base_color + M * t;                                                   // C
    mix.roughness = (1.0 - M) * double(params.roughness_dry) + M * double(params.roughness_wet);  // R
    mix.specular = (1.0 - M) * double(params.specular_dry) + M * double(params.specular_wet);     // S
    return mix;
}

// Spec 2.1 (D, M) and 2.2 (w_P(t)).
WetMaskDouble wet_mask_double(const WetParams& params, double t, double u, double v, const glm::dvec3& p) {
    WetMaskDouble m;
    m.D = mask_D_double(params, u, v);
    m.w = (t + moving_term_double(params, t, p.x, p.y, p.z)) - static_term_double(params, p.x, p.y, p.z);
    m.M = mask_M_double(m.D, m.w);
    return m;
}

// Spec 2.3: (k_d C / pi + k_s D_GGX V F) max(n.l, 0), F0 = 0.08 S (UE4 convention).
glm::dvec3 brdf_cos_double(const glm::dvec3& n, const glm::dvec3& v, const glm::dvec3& l, const glm::dvec3& color,
                           double roughness, double specular, double k_d, double k_s) {
    glm::dvec3 h = v + l;
    const double h_length2 = dot3(h, h);
    h = h_length2 > kMinHalfVectorLength2 ? h / std::sqrt(h_length2) : n;  // l = -v: h = n
    const double n_dot_l = std::max(dot3(n, l), 0.0);
    const double n_dot_v = std::max(dot3(n, v), static_cast<double>(kMinNdotV));
    const double n_dot_h = std::clamp(dot3(n, h), 0.0, 1.0);
    const double v_dot_h = std::clamp(dot3(v, h), 0.0, 1.0);
    const double alpha = ggx_alpha_double(roughness);
    const double f0 = 0.08 * specular;
    const double lobe = d_ggx_double(n_dot_h, alpha) * v_smith_ggx_correlated_double(n_dot_v, n_dot_l, alpha) *
                        f_schlick_double(v_dot_h, f0);
    return (k_d * color / kPiDouble + glm::dvec3(k_s * lobe)) * n_dot_l;
}

// Spec "Lighting for the cross-check mode": L_o = sum_i f(l_i, v) E_i max(n.l_i, 0) + L_a C.
glm::dvec3 analytic_radiance_double(const AnalyticLighting& lighting, glm::dvec3 n, glm::dvec3 v,
                                    const glm::dvec3& color, double roughness, double specular, double k_d,
                                    double k_s) {
    glm::dvec3 un, uv;
    const bool has_n = normalize_into(n, un), has_v = normalize_into(v, uv);
    if (!has_n && !has_v) {
        un = uv = glm::dvec3(0.0, 0.0, 1.0);
    } else if (!has_n) {
        un = uv;
    } else if (!has_v) {
        uv = un;
    }
    glm::dvec3 sum(0.0);
    const int light_count = std::min(lighting.light_count, kMaxDirectionalLights);
    for (int i = 0; i < light_count; ++i) {
        // The light direction as the float path has it (a unit float vector), normalized in
        // double so the reference does not inherit its last-bit error.
        glm::dvec3 l;
        if (!normalize_into(glm::dvec3(lighting.to_light[i]), l)) continue;
        sum += brdf_cos_double(un, uv, l, color, roughness, specular, k_d, k_s) * glm::dvec3(lighting.irradiance[i]);
    }
    return sum + glm::dvec3(lighting.ambient_radiance) * color;
}

}  // namespace wc
