// Pieces shared by the scalar and SIMD tile kernels (private to engine/tile_kernels*.cpp).
#pragma once

#include "engine/raster/tile_kernels.h"
#include "wetcloth/material/colour.h"

#include <algorithm>
#include <bit>
#include <cstdint>

namespace wc::detail {

// 2x2 quads of an 8x8 block touched by a 64-bit row-major pixel mask.
inline int quads_touched(uint64_t mask) {
    uint64_t pairs = (mask | (mask >> 1)) & 0x5555555555555555ull;    // even columns
    uint64_t quads = (pairs | (pairs >> 8)) & 0x00ff00ff00ff00ffull;  // even rows
    return std::popcount(quads);
}

// The helper lanes of a triangle's visible pixels in one block (mask `visible`, n of them): the
// lanes of their 2x2 quads it does not own, which a derivative reads. Counted only for
// triangles whose material reads derivatives: no lane is evaluated for the others.
inline void count_helpers(uint64_t visible, int n, int block, GatherCounts& counts) {
    const int helpers = 4 * quads_touched(visible) - n;
    counts.helpers += uint64_t(helpers);
    if (counts.block_helpers) counts.block_helpers[block] += uint32_t(helpers);
}

// Compress indices of 4- and 8-lane vectors: entry m holds, in 4-bit fields from the lowest,
// the lanes whose bit is set in m, in order (then the others). The x86 targets without AVX-512
// and NEON pack a gather's pixel indices with it: Highway 1.0.3's Compress keeps its table as a
// local constexpr array, which GCC 12 rebuilds on the stack at every call (1 KiB on AVX2: most
// of the gather's instructions there, by callgrind; 256 bytes on NEON, 16 of the 52
// instructions of the aarch64 pack loop, by its assembly).
template <int kLanes>
struct CompressTable {
    uint32_t packed[1 << kLanes] = {};
    constexpr CompressTable() {
        for (uint32_t m = 0; m < (1u << kLanes); ++m) {
            uint32_t out = 0, n = 0;
            for (uint32_t i = 0; i < uint32_t(kLanes); ++i)
                if ((m >> i) & 1) out |= i << (4 * n++);
            for (uint32_t i = 0; i < uint32_t(kLanes); ++i)
                if (!((m >> i) & 1)) out |= i << (4 * n++);
            packed[m] = out;
        }
    }
};
inline constexpr CompressTable<8> kCompress8{};
inline constexpr CompressTable<4> kCompress4{};

// One framebuffer pixel of a tile's resolve: its colour from the planes, or the background.
inline void resolve_pixel(const uint32_t* ids, const float* r, const float* g, const float* b, int p,
                          const float background[3], float* out) {
    const bool drawn = ids[p] != kNoTriangle;
    out[0] = drawn ? r[p] : background[0];
    out[1] = drawn ? g[p] : background[1];
    out[2] = drawn ? b[p] : background[2];
}

// The same pixel encoded to 8-bit sRGB (x scale), as srgb8_encode_batch encodes it.
inline void resolve_pixel_srgb8(const uint32_t* ids, const float* r, const float* g, const float* b, int p,
                                const float background[3], float scale, uint8_t* out) {
    float rgb[3];
    resolve_pixel(ids, r, g, b, p, background, rgb);
    srgb8_encode_batch(rgb, scale, out, 3);
}

// One framebuffer pixel of the packed resolve: its word, or the background's.
inline void resolve_pixel_packed(const uint32_t* ids, const uint32_t* words, int p, uint32_t background, uint8_t* out) {
    const uint32_t w = ids[p] != kNoTriangle ? words[p] : background;
    out[0] = uint8_t(w), out[1] = uint8_t(w >> 8), out[2] = uint8_t(w >> 16);
}

}  // namespace wc::detail
