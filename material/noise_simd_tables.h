// Lookup tables of the SIMD noise kernels (private to material/). Each is Perlin's permutation
// P (noise.h, kPerlinPermutation) rearranged so that one load or one in-register permute does
// the work of several of his `p[...]` lookups; the values are his, so results stay bit-exact.
#pragma once

#include <cstdint>

namespace wc::noise_simd_detail {

struct NoiseTables {
    // P itself (for in-register byte permutes: four 64-byte registers).
    alignas(64) uint8_t perm[256];
    // P[P[i]]: on the z = 0 slice the corner hash P[P[A] + Z] is P[P[A]] (Z = 0), one lookup.
    alignas(64) uint8_t perm2[256];
    // P[i & 255] | P[(i + 1) & 255] << 16 for i < 512: two of Perlin's lookups in one load,
    // packed so that adding Y | Y << 16 forms A = P[X] + Y and B = P[X + 1] + Y at once
    // (every sum stays below 512, so the halves never carry into each other).
    alignas(64) uint32_t pair16[512];
    // gradient_code(P[i & 255]) | gradient_code(P[(i + 1) & 255]) << 8 for i < 512: the last
    // two lookups of a cell's z = 0 and z = 1 corners, already turned into gradient codes.
    alignas(64) uint16_t code_pair[512];
    // The same for the z = 0 slice: gradient_code(P[P[i]]) | gradient_code(P[P[i + 1]]) << 8.
    alignas(64) uint16_t code_pair2[512];
    // code_pair and code_pair2 shifted into the high half of a word, so that two corner pairs
    // combine into one word with a single OR.
    alignas(64) uint32_t code_pair_high[512];
    alignas(64) uint32_t code_pair2_high[512];
    // Perlin's 16 gradients (the table of noise.cpp) as floats, for 16-lane permutes.
    alignas(64) float grad_x[16];
    alignas(64) float grad_y[16];
    alignas(64) float grad_z[16];
};

const NoiseTables& noise_tables();

// A gradient hash h (only h & 15 counts) as the 4 bits a vector kernel selects with:
// Perlin's 16 gradients are 12 distinct ones, h = 12..15 repeating 0, 9, 1, 11 (with the two
// terms swapped, and addition commutes). After that remap h' < 12, and
//   grad = (h' & 1 ? -u : u) + (h' & 2 ? -v : v),  u = h' < 8 ? x : y,  v = h' < 4 ? y : z,
// the same value as Perlin's grad(h, x, y, z) (up to the sign of a zero). Code bits:
// 7: u is y; 6: v is z; 5: negate u; 4: negate v.
uint8_t gradient_code(int h);

}  // namespace wc::noise_simd_detail
