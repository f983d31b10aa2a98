// The wet material entirely in double precision, one point at a time: the reference renderer's
// shading (engine/reference/reference.h). Same model and clamps as brdf.h / shade.h (spec 2.1-2.3 and
// the "analytic" lighting), without float rounding or any of the float path's shortcuts.
#pragma once

#include "wetcloth/material/shade.h"
#include "wetcloth/material/wet_params.h"

#include <glm/vec3.hpp>

namespace wc {

inline constexpr double kPiDouble = 3.14159265358979323846;

// D_GGX(n.h; a) = a^2 / (pi ((n.h)^2 (a^2 - 1) + 1)^2)  (spec 2.3)
double d_ggx_double(double n_dot_h, double alpha);
// V = 0.5 / (n.l sqrt((n.v)^2 (1 - a^2) + a^2) + n.v sqrt((n.l)^2 (1 - a^2) + a^2))  (spec 2.3)
double v_smith_ggx_correlated_double(double n_dot_v, double n_dot_l, double alpha);
// F = F0 + (1 - F0)(1 - v.h)^5  (spec 2.3)
double f_schlick_double(double v_dot_h, double f0);
// a = max(R^2, kMinGgxAlpha)  (spec 2.3, README "Clamps of the model")
double ggx_alpha_double(double roughness);

// The wet mix of spec 2.3 (paper 2.3.1-2.3.2): T = beta A + (1 - beta) B, C = (1 - M) B + M T,
// R = (1 - M) J + M K, S = (1 - M) Y + M Z.
struct SurfaceMixDouble {
    glm::dvec3 color;
    double roughness;
    double specular;
};
SurfaceMixDouble wet_surface_mix_double(const WetParams& params, double M, const glm::dvec3& base_color);

// M at a point (spec 2.1, 2.2): D(uv), w_P(t) = (t + n01(F_a (p + s t))) - n01(F_a p)^f,
// M = 1 - D where 0 <= D <= w, else 0.
struct WetMaskDouble {
    double D, w, M;
};
WetMaskDouble wet_mask_double(const WetParams& params, double t, double u, double v, const glm::dvec3& p);

// (k_d C / pi + k_s D_GGX V F) max(n.l, 0) for unit n, v, l (spec 2.3), with brdf.h's clamps:
// n.l at 0, n.h and v.h to [0, 1], n.v at kMinNdotV, a at kMinGgxAlpha, h = n when v + l = 0.
glm::dvec3 brdf_cos_double(const glm::dvec3& n, const glm::dvec3& v, const glm::dvec3& l, const glm::dvec3& color,
                           double roughness, double specular, double k_d, double k_s);

// Spec "analytic": L_o = sum_i f(l_i, v) E_i max(n.l_i, 0) + L_a C. n and v need not be unit
// length; degenerate ones fall back as in shade.cpp (zero normal: n = v; zero view: v = n;
// both: +Z).
glm::dvec3 analytic_radiance_double(const AnalyticLighting& lighting, glm::dvec3 n, glm::dvec3 v,
                                    const glm::dvec3& color, double roughness, double specular, double k_d, double k_s);

}  // namespace wc
