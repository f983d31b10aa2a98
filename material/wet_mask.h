// The rainprint mask and its animation: paper sections 2.1 and 2.2, spec 2.1 and 2.2.
#pragma once

#include "wetcloth/material/wet_params.h"

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include <cstddef>
#include <cstdint>

namespace wc {

// Per-frame constants of the moving term n01(F_a (p + s t)): the offset F_a s t is formed in
// double and split into an integer lattice part (mod 256) and a float fraction, so neither
// drift nor blockiness appears as t grows (spec "Large coordinates").
struct WetFrame {
    float time = 0.0f;  // t, as the float that enters w = (t + moving) - static
    int32_t offset_i[3] = {0, 0, 0};
    float offset_f[3] = {0, 0, 0};
};
WetFrame make_wet_frame(const WetParams& params, double t);

// D(uv) = clamp(0.5 + 0.5 sum_{o<O} g^o noise3(F_m 2^o u, F_m 2^o v, 0), 0, 1)  (spec 2.1)
float mask_D(const WetParams& params, glm::vec2 uv);
double mask_D_double(const WetParams& params, double u, double v);

// moving = n01(F_a (p + s t))  (paper 2.2, first bracket without t)
float moving_term(const WetParams& params, const WetFrame& frame, glm::vec3 p);
double moving_term_double(const WetParams& params, double t, double px, double py, double pz);

// static = n01(F_a p)^f  (paper 2.2, second bracket); time-independent, may be precomputed.
float static_term(const WetParams& params, glm::vec3 p);
double static_term_double(const WetParams& params, double px, double py, double pz);

// w_P(t) = (t + moving) - static  (paper 2.2)
float mask_threshold(float t, float moving, float static_value);

// M(P) = 1 - D where 0 <= D <= w, else 0  (paper 2.1)
float mask_M(float D, float w);
double mask_M_double(double D, double w);

// Quality option "mask filter" (spec 2.2: filtering the print edge over the pixel footprint).
// A box filter of the step D <= w over a footprint where D spans fw:
// M = (1 - D) clamp((w - D) / fw + 0.5, 0, 1) (0 where D < 0); the hard step mask_M(D, w)
// where fw is not in (0, FLT_MAX]. Result in [0, 1 - D] for D in [0, 1]; NaN w gives 0.
float mask_M_filtered(float D, float fw, float w);

// The footprint of a pixel from forward differences of D along its screen derivatives of uv
// (two more evaluations of D): fw = |D(uv + duv/dx) - D(uv)| + |D(uv + duv/dy) - D(uv)|, then
// mask_M_filtered(D(uv), fw, w). The threshold's own change over the pixel is left out: w
// varies with p at F_a = 3 per metre, D with uv at F_m 2^o = 24, 48 per uv unit, so across a
// print's edge D moves far more than w. A non-finite uv + duv (NaN or infinite derivatives)
// gives fw = 0: the hard step.
float mask_M_filtered(const WetParams& params, glm::vec2 uv, glm::vec2 duv_dx, glm::vec2 duv_dy, float w);

// --- Batch references ------------------------------------------------------------------------
// The scalar references of the batch mask kernels, with the signatures of their SIMD twins
// (noise_simd.h: mask_D_batch_simd and so on): the point functions above, one point at a time.

void mask_D_batch_reference(const WetParams& params, const float* u, const float* v, float* out, size_t n);
void moving_term_batch_reference(const WetParams& params, const WetFrame& wf, const float* px, const float* py,
                                 const float* pz, float* out, size_t n);
void mask_threshold_batch_reference(const WetParams& params, const WetFrame& wf, const float* px, const float* py,
                                    const float* pz, float* out, size_t n);
void mask_M_batch_reference(const WetParams& params, const WetFrame& wf, const float* u, const float* v,
                            const float* px, const float* py, const float* pz, float* out, size_t n);
void mask_M_filtered_batch_reference(const WetParams& params, const WetFrame& wf, const float* u, const float* v,
                                     const float* dudx, const float* dvdx, const float* dudy, const float* dvdy,
                                     const float* px, const float* py, const float* pz, float* out, size_t n);

}  // namespace wc
