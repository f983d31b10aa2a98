// Lambert + Cook-Torrance (GGX, height-correlated Smith-GGX, Schlick), spec 2.3, and the wet
// colour/roughness/specular mix of paper 2.3.1-2.3.2. Scalar references.
#pragma once

#include "wetcloth/material/wet_params.h"

#include <glm/vec3.hpp>

#include <cstddef>

namespace wc {

inline constexpr float kPi = 3.14159265358979323846f;

// Clamps of the model (README "Clamps"), each protecting one equation:
// GGX alpha floor: D_GGX is a delta at a = 0; punctual lights need a finite lobe (spec 2.3).
inline constexpr float kMinGgxAlpha = 1.0e-3f;
// n.v floor: interpolated normals give n.v <= 0 at silhouettes; V_SmithGGXCorrelated divides by it.
inline constexpr float kMinNdotV = 1.0e-4f;

// T = beta A + (1 - beta) B  (paper 2.3.1)
glm::vec3 wet_dark_color(const WetParams& params, glm::vec3 base_color);

// The wet mix of paper 2.3.1-2.3.2: C = (1-M) B + M T, R = (1-M) J + M K, S = (1-M) Y + M Z.
struct SurfaceMix {
    glm::vec3 color;  // C
    float roughness;  // R (perceptual)
    float specular;   // S (UE4 convention, F0 = 0.08 S)
};
SurfaceMix wet_surface_mix(const WetParams& params, float M, glm::vec3 base_color);

// D_GGX(n.h; a) = a^2 / (pi ((n.h)^2 (a^2 - 1) + 1)^2)  (spec 2.3; Walter et al. 2007)
float d_ggx(float n_dot_h, float alpha);
// V_SmithGGXCorrelated = 0.5 / (n.l sqrt((n.v)^2 (1-a^2) + a^2) + n.v sqrt((n.l)^2 (1-a^2) + a^2))
// (spec 2.3; Heitz 2014, as in Filament)
float v_smith_ggx_correlated(float n_dot_v, float n_dot_l, float alpha);
// Quality option "fast Smith-GGX" (ShadeQuality::fast_smith):
// V = 0.5 / (n.l (n.v (1-a) + a) + n.v (n.l (1-a) + a))  (Hammon 2017, "PBR Diffuse Lighting
// for GGX+Smith Microsurfaces", GDC; Filament's V_SmithGGXCorrelated_Fast). Each square root
// sqrt(x^2 (1-a^2) + a^2) is replaced by its chord x (1-a) + a: equal at x = 0 and 1, above it
// in between (the root is convex in x), and at most sqrt(2) times it ((p + q)^2 <= 2 (p^2 + q^2)
// and (1-a)^2 <= 1-a^2). So V_fast / V is in [1/sqrt(2), 1]: at most 29.3% low, the worst near
// n.v = n.l = a for small a (grazing on wet cloth); tests/material/test_quality.cpp measures it.
float v_smith_ggx_correlated_fast(float n_dot_v, float n_dot_l, float alpha);
// F_Schlick = F0 + (1 - F0)(1 - v.h)^5  (spec 2.3; Schlick 1994)
float f_schlick(float v_dot_h, float f0);

// alpha = max(R^2, kMinGgxAlpha)  (spec 2.3: perceptual roughness squared, bounded)
float ggx_alpha(float roughness);

// f(l, v) n.l for one directional light: (k_d C / pi + k_s f_CT) max(n.l, 0)  (spec 2.3).
// n, v, l are unit vectors. Returns reflected radiance per unit irradiance. fast_smith: V is
// v_smith_ggx_correlated_fast instead of v_smith_ggx_correlated (ShadeQuality::fast_smith).
glm::vec3 brdf_cos(glm::vec3 n, glm::vec3 v, glm::vec3 l, glm::vec3 color, float roughness, float specular, float k_d,
                   float k_s, bool fast_smith = false);

// Specular lobe only, f_CT(l, v) max(n.l, 0), for the white-furnace tests.
float cook_torrance_cos(glm::vec3 n, glm::vec3 v, glm::vec3 l, float roughness, float specular,
                        bool fast_smith = false);

}  // namespace wc
