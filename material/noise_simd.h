// SIMD batch kernels of Perlin's Improved Noise (spec "Noise") and of the rainprint mask
// (paper 2.1-2.2, spec 2.1-2.2), chosen at run time for the CPU (Highway dynamic dispatch).
//
// Contract: every noise kernel gives the value of the scalar float reference in noise.h for
// every input (NaN, infinity and |x| >= 2^24 included) on every target: out == reference. On
// the AVX-512 targets noise3 gives its very bits, the sign of a zero included. Elsewhere (and
// for the z = 0 slice everywhere) a zero result may come back as -0 where the reference gives
// +0 or the other way round: the reference's gx x + gy y + gz z adds a signed zero term that
// those kernels skip. Compare with ==, not memcmp. The mask kernels give the values of the
// scalar references in wet_mask.h, except where the static term's exponent is f == 2 (a
// stated 1-ulp budget, see static_term_batch_simd).
//
// This header carries no SIMD types: it is the porting unit's public face (material/ depends
// only on GLM-level maths and Highway, and only the .cpp files see Highway).
#pragma once

#include "wetcloth/material/wet_mask.h"
#include "wetcloth/material/simd_target.h"
#include "wetcloth/material/wet_params.h"

#include <cstddef>
#include <cstdint>

namespace wc {

// --- Noise -----------------------------------------------------------------------------------

// out[k] = noise3(x[k], y[k], z[k]). Any n (0 included), any alignment; out may alias none of
// the inputs.
void noise3_batch_simd(const float* x, const float* y, const float* z, float* out, size_t n);

// out[k] = noise3_lattice(ix, iy, iz, x[k], y[k], z[k]): one integer lattice offset for the
// whole batch (the moving term's F_a s t split by make_wet_frame), added in integers mod 256.
void noise3_lattice_batch_simd(int32_t ix, int32_t iy, int32_t iz, const float* x, const float* y, const float* z,
                               float* out, size_t n);

// The z = 0 slice used by the mask (spec 2.1): out[k] = noise3(x[k], y[k], 0). It skips the
// four z = 1 corners (their weight fade(0) is exactly 0), about half the work of noise3.
void noise2_slice_simd(const float* x, const float* y, float* out, size_t n);

// --- Mask kernels over a shading batch (structure of arrays) -------------------------------

// out[k] = mask_D(params, (u[k], v[k]))  (spec 2.1; bit-exact).
void mask_D_batch_simd(const WetParams& params, const float* u, const float* v, float* out, size_t n);

// out[k] = moving_term(params, frame, p[k]) = n01(F_a (p + s t))  (paper 2.2; bit-exact).
void moving_term_batch_simd(const WetParams& params, const WetFrame& frame, const float* px, const float* py,
                            const float* pz, float* out, size_t n);

// out[k] = static_term(params, p[k]) = n01(F_a p)^f  (paper 2.2).
// The reference calls powf. For f == 2 this kernel squares instead (x * x, correctly rounded),
// and glibc's powf(x, 2) is not always correctly rounded (its bound is 0.82 ulp): the two
// differ by exactly 1 ulp for about 0.04% of x in [0, 1] (measured exhaustively, glibc 2.36).
// Budget: |out - static_term| <= 1 ulp for f == 2. Every other f calls powf per lane and is
// bit-exact (slower; the static term may be precomputed, spec 2.2).
void static_term_batch_simd(const WetParams& params, const float* px, const float* py, const float* pz, float* out,
                            size_t n);

// out[k] = w_P(t) = (t + moving) - static at p[k]  (paper 2.2): mask_threshold of the two
// terms above, so it inherits static_term_batch_simd's budget (bit-exact except where the static
// term's 1-ulp difference moves w by one rounding step).
void mask_threshold_batch_simd(const WetParams& params, const WetFrame& frame, const float* px, const float* py,
                               const float* pz, float* out, size_t n);

// out[k] = M = mask_M(D(uv[k]), w_P(t) at p[k])  (paper 2.1-2.2), fused. Bit-exact where the
// threshold is; where the 1-ulp static-term difference moves w across D, M switches between
// 0 and 1 - D (only when D is within an ulp or two of w, i.e. exactly on a print's edge).
void mask_M_batch_simd(const WetParams& params, const WetFrame& frame, const float* u, const float* v, const float* px,
                       const float* py, const float* pz, float* out, size_t n);

// out[k] = mask_M_filtered(params, uv[k], (dudx[k], dvdx[k]), (dudy[k], dvdy[k]), w_P(t) at p[k])
// (wet_mask.h: the print edge box-filtered over the pixel footprint, spec 2.2's quality
// option), fused: three D evaluations per point (uv, uv + duv/dx, uv + duv/dy) and the
// threshold of mask_threshold_batch_simd. Bit-exact to that reference fed mask_threshold_batch_simd's w,
// so bit-exact where the threshold is (every f but 2); where the static term's 1-ulp budget
// for f == 2 moves w, M moves with it: by at most (1 - D) min(1, |dw| / fw) on an edge pixel
// (coverage strictly between 0 and 1), or, where fw = 0, the switch of mask_M_batch_simd.
void mask_M_filtered_batch_simd(const WetParams& params, const WetFrame& frame, const float* u, const float* v,
                                const float* dudx, const float* dvdx, const float* dudy, const float* dvdy,
                                const float* px, const float* py, const float* pz, float* out, size_t n);

// The permutation lookup the noise kernels use on the target dispatch picks now (see
// noise_simd.cpp): "byte permutes in registers (vpermi2b)" on AVX3_DL, and so on.
const char* noise_lookup_name();

}  // namespace wc
