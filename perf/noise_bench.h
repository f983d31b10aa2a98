// The noise benchmark behind `wetcloth bench-noise [--points N]`: ns per sample of
// the SIMD noise kernels on every instruction-set target this CPU runs.
#pragma once

#include <cstddef>
#include <cstdio>

namespace wc {

// Prints one line per target, best first:
//   target=<name> bits=<vector bits> noise3_ns=<x> mask2d_ns=<y> shade_batch_ns=<z>
// noise3_ns: noise3_batch_simd at `points` random points in [-128, 128)^3;
// mask2d_ns: noise2_slice_simd (the mask's z = 0 slice) at their (x, y);
// shade_batch_ns: shade_wet_batch_simd (mask D with 2 octaves, w_P(t) at t = 0.3, M, one
// directional light plus ambient) at `points` random cloth points.
// Each figure is the median of several runs on this thread (CPU time of the calling thread,
// so time the scheduler gives to other processes is not counted). Before timing, each target's
// noise3 is checked against the scalar reference on the first 4096 points.
// Returns 0, or 1 (with a message on `out`) if points is 0 or a check fails.
int run_bench_noise(size_t points, FILE* out);

}  // namespace wc
