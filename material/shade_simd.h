// SIMD versions of the batch shading kernels of shade.h (spec 2.1-2.3, "analytic" lighting),
// same interface, chosen at run time like the noise kernels (noise_simd.h; ScopedSimdTarget
// forces a target). The scalar shade_wet_batch_reference / shade_dry_batch_reference stay the readable spec.
//
// shade_dry_batch_simd gives the bits of shade_dry_batch_reference. shade_wet_batch_simd evaluates the
// mask with the fused kernels of noise_simd.h (D, w_P(t), M in blocks) and then the same BRDF
// operations in the same order, so its output has the bits of shade_wet_batch_reference wherever M does;
// M differs only where the static term's 1-ulp budget for f == 2 (see static_term_batch_simd)
// moves w_P(t) across D, i.e. exactly on a print's edge. Zeros may differ in sign.
// Both honour in.quality as the scalar batches do, with the same contract: fast_smith changes
// V in both alike (bit-exact); mask_filter computes M with mask_M_filtered_batch_simd, which has the
// bits of mask_M_filtered except where the same 1-ulp budget moves w (then M moves by at most
// (1 - D) min(1, |dw| / fw) on an edge pixel), and the colours follow M bit for bit.
#pragma once

#include "wetcloth/material/shade.h"

namespace wc {

void shade_wet_batch_simd(const WetParams& params, const WetFrame& frame, const AnalyticLighting& lighting,
                          const ShadeInputs& in, const ShadeOutputs& out);

void shade_dry_batch_simd(const DryParams& params, const AnalyticLighting& lighting, const ShadeInputs& in,
                          const ShadeOutputs& out);

}  // namespace wc
