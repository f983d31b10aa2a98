// The profile's per-block charges (RenderSettings::profile, frame.h FrameProfile): a model built
// from stage and batch timers, never from a timer per pixel. Raster time goes to a tile's
// blocks in proportion to the triangles whose bounds overlap them, gather time to its visible
// pixels, a batch's shading and writing time evenly to the batch's pixels, and work with nothing
// to charge it to evenly over the tile.
#include "engine/pipeline/renderer_impl.h"

namespace wc {

namespace {

// The profile entry of block (bx, by) of a tile.
BlockCost& block_cost(Frame& frame, const TileRegion& region, int bx, int by) {
    return frame.profile.blocks[size_t((region.y0 >> 3) + by) * frame.profile.blocks_x + (region.x0 >> 3) + bx];
}

// Whether block (bx, by) of the tile lies inside the image (edge tiles are partial).
bool block_in_tile(const TileRegion& region, int bx, int by) {
    return bx * kBlockSize < region.width && by * kBlockSize < region.height;
}

}  // namespace

void Renderer::Impl::profile_tile_raster(TileScratch& s, const TileRegion& region, double raster_ms,
                                         Frame& frame) const {
    // The tile's raster time spread over its blocks in proportion to the triangles whose
    // bounds each block lies in (the unit of the rasterizer's block work).
    uint64_t total = 0;
    for (int b = 0; b < kBlocksPerTile * kBlocksPerTile; ++b) total += s.block_triangles[b];
    const double ns_per_triangle = total ? raster_ms * 1e6 / double(total) : 0.0;
    for (int b = 0; b < kBlocksPerTile * kBlocksPerTile; ++b) {
        const int bx = b % kBlocksPerTile, by = b / kBlocksPerTile;
        if (!block_in_tile(region, bx, by)) continue;
        BlockCost& cost = block_cost(frame, region, bx, by);
        cost.triangles += s.block_triangles[b];
        cost.covered += s.block_covered[b];
        cost.time_ns += float(ns_per_triangle * s.block_triangles[b]);
    }
    if (total == 0) spread_over_tile(region, raster_ms, frame);
}

void Renderer::Impl::profile_tile_gather(TileScratch& s, const TileRegion& region, double gather_ms,
                                         Frame& frame) const {
    // The tile's gather time spread over its visible pixels, and its helper lanes per block.
    uint32_t owned[kBlocksPerTile * kBlocksPerTile] = {}, visible = 0;
    for (int b = 0; b < kBlocksPerTile * kBlocksPerTile; ++b) {
        for (int p = 0; p < 64; ++p) owned[b] += s.ids[b * 64 + p] != kNoTriangle;
        visible += owned[b];
    }
    const float ns = visible ? float(gather_ms * 1e6 / visible) : 0.0f;
    for (int b = 0; b < kBlocksPerTile * kBlocksPerTile; ++b) {
        const int bx = b % kBlocksPerTile, by = b / kBlocksPerTile;
        if (!block_in_tile(region, bx, by)) continue;
        BlockCost& cost = block_cost(frame, region, bx, by);
        cost.helper += s.block_helpers[b];
        cost.time_ns += ns * float(owned[b]);
    }
    if (visible == 0) spread_over_tile(region, gather_ms, frame);
}

void Renderer::Impl::profile_batch(TileScratch& s, const TileRegion& region, const Material& mat, double ms,
                                   Frame& frame) const {
    // The batch's shading and writing time, split evenly over its pixels: one charge per run of
    // pixels in one block (a triangle's pixels are gathered block by block).
    const GatherBatch& b = *s.batch;
    const float* mask = s.shade->mask;
    const uint32_t n = b.count;
    const float ns = float(ms * 1e6 / double(n));
    uint32_t block = b.pixel[0] >> 6, shaded = 0, wet = 0;
    const auto charge = [&] {
        BlockCost& cost = block_cost(frame, region, int(block) % kBlocksPerTile, int(block) / kBlocksPerTile);
        cost.time_ns += ns * float(shaded);
        cost.shaded += shaded;
        cost.wet += wet;
    };
    for (uint32_t k = 0; k < n; ++k) {
        const uint32_t pixel_block = b.pixel[k] >> 6;
        if (pixel_block != block) {
            charge();
            block = pixel_block, shaded = 0, wet = 0;
        }
        ++shaded;
        wet += mat.wet && mask[k] > 0.0f;
    }
    charge();
}

void Renderer::Impl::spread_over_tile(const TileRegion& region, double ms, Frame& frame) const {
    // Work with no pixel or triangle to charge (clearing an empty tile): evenly over its blocks.
    const int bw = (region.width + kBlockSize - 1) / kBlockSize, bh = (region.height + kBlockSize - 1) / kBlockSize;
    const float ns = float(ms * 1e6 / double(bw * bh));
    for (int by = 0; by < bh; ++by)
        for (int bx = 0; bx < bw; ++bx) block_cost(frame, region, bx, by).time_ns += ns;
}

}  // namespace wc
