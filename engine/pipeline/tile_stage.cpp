// The tile stage, one tile per task: raster and depth into the tile's visibility buffer, the
// gather of each visible triangle's pixels into per-material batches (shaded as they fill:
// batch_shading.cpp), and the resolve of the tile's colours into the framebuffer (README
// "Pipeline": raster, gather, resolve).
#include "engine/pipeline/renderer_impl.h"
#include "wetcloth/material/colour.h"

#include <algorithm>

namespace wc {

using pipeline_detail::binned;
using pipeline_detail::BinnedTriangle;
using pipeline_detail::Clock;
using pipeline_detail::ms_since;

namespace {

// The reference raster over a tile's bin list, with the signature of raster_triangles_simd.
void raster_triangles_reference(const SetupTriangle* const* tris, uint32_t count, const TileRegion& tile, float* depth,
                                uint32_t* ids, RasterCounts& counts) {
    for (uint32_t k = 0; k < count; ++k) raster_triangle_reference(*tris[k], k, tile, depth, ids, counts);
}

}  // namespace

void Renderer::Impl::tile_stage(int tile_index, Frame& frame) {
    TileScratch& s = scratch.local();
    const int tx = tile_index % tiles_x, ty = tile_index / tiles_x;
    TileRegion region{tx * kTileSize, ty * kTileSize, 0, 0};
    region.width = std::min(kTileSize, settings.width - region.x0);
    region.height = std::min(kTileSize, settings.height - region.y0);
    const uint32_t begin = tile_offsets[tile_index], count = tile_offsets[tile_index + 1] - begin;
    const SetupTriangle* const* bin = tile_triangles.data() + begin;  // data(): the list may be empty
    s.packed = packed_tile(tile_index);
    raster_tile(s, region, bin, count, frame);
    gather_tile(s, region, bin, count, frame);
    if (!rain_tile_list.empty()) rain_tile(s, tile_index, region, frame);
    resolve_tile(s, region, frame);
}

// Whether the tile takes the packed 8-bit path (tile_kernels.h): an 8-bit output and nothing
// blended over the shaded colours afterwards (no streak over the tile). Otherwise the batches
// write float planes, the rain blends over them, and the resolve encodes.
bool Renderer::Impl::packed_tile(int tile_index) const {
    if (settings.output != FrameOutput::Srgb8) return false;
    return rain_tile_list.empty() || rain_tile_offsets[size_t(tile_index) + 1] == rain_tile_offsets[size_t(tile_index)];
}

// The tile's streaks over its shaded colours, after the opaque pass: depth-tested, not written.
void Renderer::Impl::rain_tile(TileScratch& s, int tile_index, const TileRegion& region, Frame& frame) {
    const uint32_t begin = rain_tile_offsets[size_t(tile_index)];
    const uint32_t count = rain_tile_offsets[size_t(tile_index) + 1] - begin;
    if (count == 0) return;
    const auto start = Clock::now();
    const float background[3] = {lighting.ambient_radiance.r, lighting.ambient_radiance.g, lighting.ambient_radiance.b};
    float block_max[kBlocksPerTile * kBlocksPerTile];
    rain_block_max_depth(region, s.depth, block_max);
    const auto blend = settings.kernels == KernelPath::Simd ? rain_tile_simd : rain_tile_reference;
    blend(rain, rain_tile_list.data() + begin, count, region, rain_color, background, s.depth, block_max, s.ids,
          s.color_r, s.color_g, s.color_b, s.rain);
    const double ms = ms_since(start);
    s.rain_ms += ms;
    if (settings.profile) charge_blocks(s, [&] { spread_over_tile(region, ms, frame); });
}

// Visibility: depth (far plane) and triangle ids, then every binned triangle; marks the bin
// entries that own a visible pixel.
void Renderer::Impl::raster_tile(TileScratch& s, const TileRegion& region, const SetupTriangle* const* bin,
                                 uint32_t count, Frame& frame) {
    const auto start = Clock::now();
    std::fill_n(s.depth, kTilePixels, 1.0f);
    std::fill_n(s.ids, kTilePixels, kNoTriangle);
    RasterCounts rc;
    if (settings.profile) {
        std::fill_n(s.block_triangles, kBlocksPerTile * kBlocksPerTile, 0u);
        std::fill_n(s.block_covered, kBlocksPerTile * kBlocksPerTile, 0u);
        rc.block_triangles = s.block_triangles;
        rc.block_covered = s.block_covered;
    }
    tile->raster_triangles(bin, count, region, s.depth, s.ids, rc);
    s.counters.tiles_touched += count > 0;
    s.counters.blocks_touched += rc.blocks;
    s.counters.covered_pixels += rc.covered;
    // The bin entries that own a visible pixel; empty pixels mark the spare last entry.
    s.seen.assign(size_t(count) + 1, 0);
    tile->mark_visible(s.ids, count, s.seen.data());
    const double raster_ms = ms_since(start);
    s.raster_ms += raster_ms;
    if (settings.profile) charge_blocks(s, [&] { profile_tile_raster(s, region, raster_ms, frame); });
}

// Gathers the visible pixels of each triangle that owns some, batched per material (and probe).
void Renderer::Impl::gather_tile(TileScratch& s, const TileRegion& region, const SetupTriangle* const* bin,
                                 uint32_t count, Frame& frame) {
    GatherCounts gc;
    if (settings.profile) {
        std::fill_n(s.block_helpers, kBlocksPerTile * kBlocksPerTile, 0u);
        gc.block_helpers = s.block_helpers;
    }
    const auto start = Clock::now();
    const double flushed_before = s.shade_ms + s.write_ms + s.profile_ms;
    s.batch->count = 0;
    s.batch_material = -1;
    s.batch_probe = -1;
    gather_visible(s, region, bin, count, tile->gather_triangle(), gc, frame);
    flush_batch(s, region, frame);
    // Flushes inside the loop are shading and writing time (and, profiled, block charges), timed there.
    const double gather_ms = ms_since(start) - (s.shade_ms + s.write_ms + s.profile_ms - flushed_before);
    s.gather_ms += gather_ms;
    s.counters.helper_pixels += gc.helpers;
    if (settings.profile) charge_blocks(s, [&] { profile_tile_gather(s, region, gather_ms, frame); });
}

// The gather loop over a tile's bin list with one gather kernel (TileKernels::gather_triangle):
// a batch is shaded when the material or probe changes or the next triangle may not fit.
void Renderer::Impl::gather_visible(TileScratch& s, const TileRegion& region, const SetupTriangle* const* bin,
                                    uint32_t count, GatherTriangleFn gather, GatherCounts& gc, Frame& frame) {
    GatherBatch& batch = *s.batch;
    for (uint32_t k = 0; k < count; ++k) {
        if (!s.seen[k]) continue;
        const BinnedTriangle& bt = binned(bin[k]);
        const InstanceVertices& iv = vertices[bt.instance];
        if (iv.material != s.batch_material || iv.probe != s.batch_probe ||
            batch.count + bounds_pixels_in_tile(bt.setup, region) > GatherBatch::kCapacity) {
            flush_batch(s, region, frame);
            s.batch_material = iv.material;
            s.batch_probe = iv.probe;
        }
        GatherTriangle g;
        g.setup = &bt.setup;
        const uint32_t* idx = iv.indices + 3 * size_t(bt.mesh_triangle);
        for (int v = 0; v < 3; ++v) g.vertex[v] = &iv.gather[idx[v]];
        g.normal_sign = bt.setup.back_facing ? -1.0f : 1.0f;  // glTF: back faces use -n
        g.camera[0] = camera_position.x, g.camera[1] = camera_position.y, g.camera[2] = camera_position.z;
        g.has_static = iv.has_static;
        g.derivatives = iv.derivatives;
        g.needs_uv = iv.needs_uv;
        g.needs_position = iv.needs_position;
        gather(g, k, region, s.ids, batch, gc);
    }
}

// The tile's colours into the framebuffer, and where nothing was drawn the flat ambient colour:
// one pass over the tile's rows.
void Renderer::Impl::resolve_tile(TileScratch& s, const TileRegion& region, Frame& frame) {
    const auto start = Clock::now();
    const float background[3] = {lighting.ambient_radiance.r, lighting.ambient_radiance.g, lighting.ambient_radiance.b};
    if (settings.output == FrameOutput::Srgb8) {
        if (s.packed) {
            uint8_t bytes[3];
            srgb8_encode_batch(background, frame.exposure, bytes, 3);
            tile->resolve_tile_packed(region, s.ids, s.words, pack_srgb8(bytes), frame.srgb8.data(), settings.width);
        } else {
            tile->resolve_tile_srgb8(region, s.ids, s.color_r, s.color_g, s.color_b, background, frame.exposure,
                                     frame.srgb8.data(), settings.width);
        }
        s.counters.framebuffer_bytes += uint64_t(region.width) * region.height * 3;
    } else {
        tile->resolve_tile(region, s.ids, s.color_r, s.color_g, s.color_b, background, frame.rgb.data(),
                           settings.width);
        s.counters.framebuffer_bytes += uint64_t(region.width) * region.height * 3 * sizeof(float);
    }
    const double resolve_ms = ms_since(start);
    s.write_ms += resolve_ms;
    if (settings.profile) charge_blocks(s, [&] { spread_over_tile(region, resolve_ms, frame); });
}

const Renderer::Impl::TileKernels& Renderer::Impl::tile_kernels(KernelPath path) {
    static const TileKernels simd{raster_triangles_simd,   mark_visible_simd,       gather_triangle_simd_target,
                                  resolve_tile_simd,       resolve_tile_srgb8_simd, encode_srgb8_words_simd,
                                  resolve_tile_packed_simd};
    static const TileKernels reference{raster_triangles_reference,
                                       mark_visible_reference,
                                       [] { return GatherTriangleFn(gather_triangle_reference); },
                                       resolve_tile_reference,
                                       resolve_tile_srgb8_reference,
                                       encode_srgb8_words_reference,
                                       resolve_tile_packed_reference};
    return path == KernelPath::Simd ? simd : reference;
}

}  // namespace wc
