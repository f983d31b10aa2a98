// Scalar references of the tile kernels (the readable spec). engine/raster/tile_kernels.cpp holds the
// Highway versions, which evaluate the same float formulas in the same order.
#include "engine/raster/tile_kernels.h"
#include "engine/raster/tile_kernels_internal.h"

#include <bit>
#include <cfloat>
#include <cmath>

namespace wc {
namespace {

using detail::count_helpers;
using detail::local_bounds;
using detail::LocalBounds;

// Perspective-correct source barycentrics of pixel offset (fx, fy) from the triangle's corner,
// in the order the SIMD kernel uses.
struct Bary {
    float b0, b1, b2;
};
inline Bary pixel_bary(const SetupTriangle& t, float fx, float fy) {
    float l1 = (t.l1_0 + t.l1_dx * fx) + t.l1_dy * fy;
    float l2 = (t.l2_0 + t.l2_dx * fx) + t.l2_dy * fy;
    float l0 = (1.0f - l1) - l2;
    float q0 = l0 * t.inv_w[0], q1 = l1 * t.inv_w[1], q2 = l2 * t.inv_w[2];
    float s = (q0 + q1) + q2;
    Bary b{l0, l1, l2};
    // Helper positions extrapolated past the horizon can make s vanish: fall back to affine.
    if (std::fabs(s) > FLT_MIN) {
        float r = 1.0f / s;
        b = {q0 * r, q1 * r, q2 * r};
    }
    if (t.clipped) {
        const glm::vec3* S = t.source_bary;
        b = {(b.b0 * S[0].x + b.b1 * S[1].x) + b.b2 * S[2].x, (b.b0 * S[0].y + b.b1 * S[1].y) + b.b2 * S[2].y,
             (b.b0 * S[0].z + b.b1 * S[1].z) + b.b2 * S[2].z};
    }
    return b;
}
inline float lerp3(const Bary& b, float a0, float a1, float a2) { return (b.b0 * a0 + b.b1 * a1) + b.b2 * a2; }

}  // namespace

void raster_triangle_reference(const SetupTriangle& tri, uint32_t id, const TileRegion& tile, float* depth,
                               uint32_t* ids, RasterCounts& counts) {
    LocalBounds lb = local_bounds(tri, tile);
    if (lb.lx0 > lb.lx1 || lb.ly0 > lb.ly1) return;
    for (int by = lb.ly0 >> 3; by <= lb.ly1 >> 3; ++by)
        for (int bx = lb.lx0 >> 3; bx <= lb.lx1 >> 3; ++bx) {
            uint64_t mask = block_coverage(tri, tile.x0 + bx * kBlockSize, tile.y0 + by * kBlockSize);
            ++counts.blocks;
            if (counts.block_triangles) ++counts.block_triangles[by * kBlocksPerTile + bx];
            for (; mask; mask &= mask - 1) {
                int bit = std::countr_zero(mask);
                int lx = bx * kBlockSize + (bit & 7), ly = by * kBlockSize + (bit >> 3);
                if (lx >= tile.width || ly >= tile.height) continue;
                ++counts.covered;
                if (counts.block_covered) ++counts.block_covered[by * kBlocksPerTile + bx];
                float z = triangle_depth(tri, tile.x0 + lx, tile.y0 + ly);
                int p = tile_pixel_index(lx, ly);
                if (z < depth[p] && z >= -1.0f) {
                    depth[p] = z;
                    ids[p] = id;
                }
            }
        }
}

void gather_triangle_reference(const GatherTriangle& g, uint32_t id, const TileRegion& tile, const uint32_t* ids,
                               GatherBatch& batch, GatherCounts& counts) {
    const SetupTriangle& t = *g.setup;
    LocalBounds lb = local_bounds(t, tile);
    if (lb.lx0 > lb.lx1 || lb.ly0 > lb.ly1) return;
    for (int by = lb.ly0 >> 3; by <= lb.ly1 >> 3; ++by)
        for (int bx = lb.lx0 >> 3; bx <= lb.lx1 >> 3; ++bx) {
            const int block = by * kBlocksPerTile + bx;
            uint64_t visible = 0;
            for (int p = 0; p < 64; ++p) {
                if (ids[block * 64 + p] != id) continue;
                visible |= uint64_t(1) << p;
                int x = tile.x0 + bx * kBlockSize + (p & 7), y = tile.y0 + by * kBlockSize + (p >> 3);
                float fx = float(x - t.min_x), fy = float(y - t.min_y);
                Bary b = pixel_bary(t, fx, fy);
                uint32_t k = batch.count++;
                const GatherVertex &A = *g.vertex[0], &B = *g.vertex[1], &C = *g.vertex[2];
                if (g.needs_uv) {
                    batch.u[k] = lerp3(b, A.u, B.u, C.u);
                    batch.v[k] = lerp3(b, A.v, B.v, C.v);
                }
                if (g.has_static) batch.st[k] = lerp3(b, A.st, B.st, C.st);
                if (g.needs_position) {
                    batch.px[k] = lerp3(b, A.p[0], B.p[0], C.p[0]);
                    batch.py[k] = lerp3(b, A.p[1], B.p[1], C.p[1]);
                    batch.pz[k] = lerp3(b, A.p[2], B.p[2], C.p[2]);
                }
                // The sign after interpolating: negation is exact, so this equals interpolating
                // the negated normals.
                batch.nx[k] = g.normal_sign * lerp3(b, A.n[0], B.n[0], C.n[0]);
                batch.ny[k] = g.normal_sign * lerp3(b, A.n[1], B.n[1], C.n[1]);
                batch.nz[k] = g.normal_sign * lerp3(b, A.n[2], B.n[2], C.n[2]);
                batch.vx[k] = g.camera[0] - lerp3(b, A.wp[0], B.wp[0], C.wp[0]);
                batch.vy[k] = g.camera[1] - lerp3(b, A.wp[1], B.wp[1], C.wp[1]);
                batch.vz[k] = g.camera[2] - lerp3(b, A.wp[2], B.wp[2], C.wp[2]);
                if (g.derivatives) {
                    // The triangle's planes one pixel right and one pixel down: what the 2x2 quad's
                    // helper lanes evaluate.
                    Bary bx1 = pixel_bary(t, fx + 1.0f, fy), by1 = pixel_bary(t, fx, fy + 1.0f);
                    const float u = lerp3(b, A.u, B.u, C.u), v = lerp3(b, A.v, B.v, C.v);
                    batch.dudx[k] = lerp3(bx1, A.u, B.u, C.u) - u;
                    batch.dvdx[k] = lerp3(bx1, A.v, B.v, C.v) - v;
                    batch.dudy[k] = lerp3(by1, A.u, B.u, C.u) - u;
                    batch.dvdy[k] = lerp3(by1, A.v, B.v, C.v) - v;
                }
                batch.pixel[k] = uint32_t(block * 64 + p);
            }
            int n = std::popcount(visible);
            counts.shaded += n;
            if (g.derivatives) count_helpers(visible, n, by * kBlocksPerTile + bx, counts);
        }
}

void resolve_tile_reference(const TileRegion& tile, const uint32_t* ids, const float* r, const float* g, const float* b,
                            const float background[3], float* frame_rgb, int frame_width) {
    for (int ly = 0; ly < tile.height; ++ly) {
        float* row = frame_rgb + (size_t(tile.y0 + ly) * size_t(frame_width) + size_t(tile.x0)) * 3;
        for (int lx = 0; lx < tile.width; ++lx)
            detail::resolve_pixel(ids, r, g, b, tile_pixel_index(lx, ly), background, row + 3 * lx);
    }
}

void resolve_tile_srgb8_reference(const TileRegion& tile, const uint32_t* ids, const float* r, const float* g,
                                  const float* b, const float background[3], float scale, uint8_t* frame_srgb8,
                                  int frame_width) {
    for (int ly = 0; ly < tile.height; ++ly) {
        uint8_t* row = frame_srgb8 + (size_t(tile.y0 + ly) * size_t(frame_width) + size_t(tile.x0)) * 3;
        for (int lx = 0; lx < tile.width; ++lx)
            detail::resolve_pixel_srgb8(ids, r, g, b, tile_pixel_index(lx, ly), background, scale, row + 3 * lx);
    }
}

void encode_srgb8_words_reference(const float* r, const float* g, const float* b, float scale, uint32_t n,
                                  uint32_t* out) {
    for (uint32_t k = 0; k < n; ++k) {
        const float rgb[3] = {r[k], g[k], b[k]};
        uint8_t bytes[3];
        srgb8_encode_batch(rgb, scale, bytes, 3);
        out[k] = pack_srgb8(bytes);
    }
}

void resolve_tile_packed_reference(const TileRegion& tile, const uint32_t* ids, const uint32_t* words,
                                   uint32_t background, uint8_t* frame_srgb8, int frame_width) {
    for (int ly = 0; ly < tile.height; ++ly) {
        uint8_t* row = frame_srgb8 + (size_t(tile.y0 + ly) * size_t(frame_width) + size_t(tile.x0)) * 3;
        for (int lx = 0; lx < tile.width; ++lx)
            detail::resolve_pixel_packed(ids, words, tile_pixel_index(lx, ly), background, row + 3 * lx);
    }
}

void mark_visible_reference(const uint32_t* ids, uint32_t count, uint8_t* seen) {
    for (int p = 0; p < kTilePixels; ++p) seen[std::min(ids[p], count)] = 1;
}

}  // namespace wc
