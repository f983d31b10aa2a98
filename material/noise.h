// Ken Perlin's Improved Noise (SIGGRAPH 2002), the noise3 of spec "Noise": scalar references.
// These are the readable spec of the noise; the SIMD kernels must reproduce the float path.
#pragma once

#include <cstddef>
#include <cstdint>

namespace wc {

// Perlin's 256-entry permutation; index with (i & 255) (equivalent to his doubled table).
extern const uint8_t kPerlinPermutation[256];

// noise3(x, y, z) in float and in double, output about [-1, 1].
float noise3(float x, float y, float z);
double noise3_double(double x, double y, double z);

// noise3 at the point (ix + x, iy + y, iz + z): the integer lattice offset is added after the
// floor in integer arithmetic (wrapped mod 256), so the float fraction keeps full precision
// however large the full coordinate is (spec "Large coordinates").
float noise3_lattice(int32_t ix, int32_t iy, int32_t iz, float x, float y, float z);

// A coordinate split into an integer lattice part (mod 256, in [0, 256)) and a fraction in [0, 1).
struct LatticeSplit {
    int32_t i;
    float frac;
};
LatticeSplit split_lattice(double x);

// n01(p) = clamp(0.5 + 0.5 noise3(p), 0, 1) (spec "Noise").
float n01(float noise_value);
double n01_double(double noise_value);

// Batch reference over structure-of-arrays input: out[k] = noise3(x[k], y[k], z[k]).
void noise3_batch_reference(const float* x, const float* y, const float* z, float* out, size_t n);

}  // namespace wc
