// SIMD version of the probe pass of probe.h (spec "Lighting for the full mode (probe)"), same
// interface, chosen at run time like the shading kernels (shade_simd.h; ScopedSimdTarget
// forces a target). The scalar probe_lighting_batch_reference stays the readable spec.
//
// Contract: bit-exact to probe_lighting_batch_reference on every target, for every input (degenerate and
// non-finite normals, view vectors, positions and roughness included): the lanes do the
// reference's float operations in its order and grouping (-ffp-contract=off), with its clamps
// as the same selects. Compare with ==. The arithmetic (normalization, reflection, box
// correction, face selection, texel coordinates, SH9 irradiance, the blends) runs in vectors;
// texel fetches are per-lane scalar loads (a level's six faces are separate arrays, so one
// gather base does not reach them), the split-sum table is read with gathers, and the
// analytic fit's exp2 is std::exp2 per lane.
#pragma once

#include "wetcloth/material/probe.h"

namespace wc {

void probe_lighting_batch_simd(const ProbeView& probe, const ProbeInputs& in, float* r, float* g, float* b);

}  // namespace wc
