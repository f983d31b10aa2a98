// Per-tile kernels of the rasterizer: visibility (coverage, depth test, triangle ids) and the
// gather of visible pixels into structure-of-arrays shading batches. Each has a plain scalar
// reference (`*_reference`) and a Highway SIMD version with dynamic dispatch; both compute the
// same formulas in the same order, so they give the same bits (tested on every target).
#pragma once

#include "engine/raster/raster.h"

#include <algorithm>
#include <cstdint>

namespace wc {

inline constexpr int kTilePixels = kTileSize * kTileSize;

// Tile buffers are block-major: an 8x8 block's 64 pixels are contiguous, rows of 8.
inline int tile_pixel_index(int lx, int ly) {
    return ((ly >> 3) * kBlocksPerTile + (lx >> 3)) * 64 + (ly & 7) * 8 + (lx & 7);
}

struct TileRegion {
    int x0, y0;         // tile origin in pixels
    int width, height;  // tile size (smaller at the image's right and bottom edges)
};

inline constexpr uint32_t kNoTriangle = 0xffffffffu;

struct RasterCounts {
    uint64_t blocks = 0;   // 8x8 blocks whose coverage was evaluated
    uint64_t covered = 0;  // fragments inside the triangle (before the depth test)
    // Optional per-block tallies (the profiler's), indexed by * kBlocksPerTile + bx: blocks of
    // the triangle's bounds evaluated, and fragments covered.
    uint32_t* block_triangles = nullptr;
    uint32_t* block_covered = nullptr;
};

// Rasterizes one triangle into the tile: every covered pixel with z < depth and z >= -1 takes
// depth z and id `id` (depth test LESS, visibility buffer).
void raster_triangle_reference(const SetupTriangle& tri, uint32_t id, const TileRegion& tile, float* depth,
                               uint32_t* ids, RasterCounts& counts);
// The SIMD version over a tile's bin list: tris[k] for k in [0, count), in order, with id k.
// One call per tile rather than per triangle keeps the kernel's constants in registers and lets
// it fetch the next triangles ahead (a bin's triangles lie in their chunks' arrays, not in order).
void raster_triangles_simd(const SetupTriangle* const* tris, uint32_t count, const TileRegion& tile, float* depth,
                           uint32_t* ids, RasterCounts& counts);

// Marks the bin entries that own a visible pixel of the tile: seen[ids[p]] = 1 for every pixel,
// and seen[count] (a spare last entry) for the pixels no triangle drew (kNoTriangle). seen holds
// count + 1 entries, cleared by the caller.
void mark_visible_reference(const uint32_t* ids, uint32_t count, uint8_t* seen);
void mark_visible_simd(const uint32_t* ids, uint32_t count, uint8_t* seen);

// What the gather interpolates of one vertex, packed in one 48-byte record of the frame's
// vertex array (written by the vertex stage) rather than read from four arrays.
struct alignas(16) GatherVertex {
    float u, v;   // TEXCOORD_0
    float p[3];   // object-space position (noise domain)
    float n[3];   // world normal
    float wp[3];  // world position
    float st;     // the static term n01(F_a p)^f, when GatherTriangle::has_static
};

// What the gather needs of one triangle: its screen planes and its source vertices.
struct GatherTriangle {
    const SetupTriangle* setup;
    const GatherVertex* vertex[3];  // the source triangle's vertices, in order
    float normal_sign;              // -1 for a back face drawn double-sided (glTF: back faces use -n), else 1
    float camera[3];                // camera position, for the view vector
    // What the material reads, so a dry untextured one (the bench's ground: two thirds of its
    // pixels) gets only normals and view vectors: uv for textures and the wet mask (derivatives
    // imply it), the object position for the wet mask's noise.
    bool needs_uv = true;
    bool needs_position = true;
    bool derivatives;  // compute uv derivatives (textured materials)
    // Interpolate GatherVertex::st into GatherBatch::st (quality option
    // RenderSettings::static_per_vertex).
    bool has_static = false;
};

// Structure-of-arrays batch of visible pixels. Arrays are padded so SIMD stores may write a
// whole vector past `count`.
struct GatherBatch {
    static constexpr uint32_t kCapacity = kTilePixels;
    static constexpr uint32_t kPad = 64;
    uint32_t count = 0;
    alignas(64) float u[kCapacity + kPad], v[kCapacity + kPad];
    alignas(64) float px[kCapacity + kPad], py[kCapacity + kPad], pz[kCapacity + kPad];
    alignas(64) float nx[kCapacity + kPad], ny[kCapacity + kPad], nz[kCapacity + kPad];
    alignas(64) float vx[kCapacity + kPad], vy[kCapacity + kPad], vz[kCapacity + kPad];
    alignas(64) float dudx[kCapacity + kPad], dvdx[kCapacity + kPad], dudy[kCapacity + kPad], dvdy[kCapacity + kPad];
    alignas(64) float st[kCapacity + kPad];        // the static term, when the triangle has it
    alignas(64) uint32_t pixel[kCapacity + kPad];  // tile pixel index (block-major)
};

struct GatherCounts {
    uint64_t shaded = 0;                // visible pixels appended
    uint64_t helpers = 0;               // 2x2 quad lanes the triangle touches but does not own (derivatives only)
    uint32_t* block_helpers = nullptr;  // optional per-block tally (by * kBlocksPerTile + bx)
};

// Appends the pixels of the tile whose id is `id` and that lie in the triangle's bounds to the
// batch, with perspective-correct attributes (those the triangle needs, and uv derivatives, from
// the same planes at x + 1 and y + 1, when asked). The caller guarantees room for the bounds' pixels.
void gather_triangle_reference(const GatherTriangle& tri, uint32_t id, const TileRegion& tile, const uint32_t* ids,
                               GatherBatch& batch, GatherCounts& counts);
void gather_triangle_simd(const GatherTriangle& tri, uint32_t id, const TileRegion& tile, const uint32_t* ids,
                          GatherBatch& batch, GatherCounts& counts);
// The SIMD gather of the target the dispatch chose, for a caller that calls it per triangle:
// one indirect call instead of gather_triangle_simd's dispatch each time.
using GatherTriangleFn = void (*)(const GatherTriangle&, uint32_t, const TileRegion&, const uint32_t*, GatherBatch&,
                                  GatherCounts&);
GatherTriangleFn gather_triangle_simd_target();

// Writes the tile's colours (block-major planes, as ids) into the rows of a linear RGB
// framebuffer `frame_width` pixels wide, and `background` where ids holds kNoTriangle.
void resolve_tile_reference(const TileRegion& tile, const uint32_t* ids, const float* r, const float* g, const float* b,
                            const float background[3], float* frame_rgb, int frame_width);
void resolve_tile_simd(const TileRegion& tile, const uint32_t* ids, const float* r, const float* g, const float* b,
                       const float background[3], float* frame_rgb, int frame_width);

// The same pass for an 8-bit output: each channel x `scale` (the exposure) encoded to 8-bit
// sRGB, the bytes srgb8_encode_batch gives (material/colour.h), into the rows of an RGB8 image
// `frame_width` pixels wide. The frame then needs no float framebuffer and no second pass.
void resolve_tile_srgb8_reference(const TileRegion& tile, const uint32_t* ids, const float* r, const float* g,
                                  const float* b, const float background[3], float scale, uint8_t* frame_srgb8,
                                  int frame_width);
void resolve_tile_srgb8_simd(const TileRegion& tile, const uint32_t* ids, const float* r, const float* g,
                             const float* b, const float background[3], float scale, uint8_t* frame_srgb8,
                             int frame_width);

// The packed 8-bit path, for a tile whose colours need no float blend after shading (no rain
// over it): each shading batch encodes its colours x `scale` to 8-bit sRGB words, r | g << 8 |
// b << 16 (the bytes srgb8_encode_batch gives), which the caller scatters into the tile's word
// plane (block-major, as ids); the resolve then unpacks the plane, and `background` (a word)
// where ids holds kNoTriangle, into the RGB8 rows. The same bytes as resolve_tile_srgb8 over
// the float planes, at one store per pixel instead of three and no encoding in the tile pass.
inline uint32_t pack_srgb8(const uint8_t rgb[3]) {
    return uint32_t(rgb[0]) | uint32_t(rgb[1]) << 8 | uint32_t(rgb[2]) << 16;
}
void encode_srgb8_words_reference(const float* r, const float* g, const float* b, float scale, uint32_t n,
                                  uint32_t* out);
void encode_srgb8_words_simd(const float* r, const float* g, const float* b, float scale, uint32_t n, uint32_t* out);
void resolve_tile_packed_reference(const TileRegion& tile, const uint32_t* ids, const uint32_t* words,
                                   uint32_t background, uint8_t* frame_srgb8, int frame_width);
void resolve_tile_packed_simd(const TileRegion& tile, const uint32_t* ids, const uint32_t* words, uint32_t background,
                              uint8_t* frame_srgb8, int frame_width);

namespace detail {
// Tile-local bounds of a triangle (inclusive); empty when lx0 > lx1 or ly0 > ly1.
struct LocalBounds {
    int lx0, ly0, lx1, ly1;
    bool empty() const { return lx0 > lx1 || ly0 > ly1; }
};
inline LocalBounds local_bounds(const SetupTriangle& tri, const TileRegion& tile) {
    return {std::max(tri.min_x - tile.x0, 0), std::max(tri.min_y - tile.y0, 0),
            std::min(tri.max_x - tile.x0, tile.width - 1), std::min(tri.max_y - tile.y0, tile.height - 1)};
}

}  // namespace detail

// Number of pixels of the triangle's bounds inside the tile (an upper bound of what it appends).
// Inline: the gather loop asks it per triangle.
inline uint32_t bounds_pixels_in_tile(const SetupTriangle& tri, const TileRegion& tile) {
    const detail::LocalBounds lb = detail::local_bounds(tri, tile);
    if (lb.empty()) return 0;
    return uint32_t(lb.lx1 - lb.lx0 + 1) * uint32_t(lb.ly1 - lb.ly0 + 1);
}

}  // namespace wc
