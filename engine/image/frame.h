// A rendered frame and what it cost: the linear framebuffer the image writers and the metrics
// read, the deterministic work counters, the stage timings and the per-block cost profile.
// The renderer (engine/pipeline) fills it; nothing here depends on the renderer.
#pragma once

#include <cstdint>
#include <vector>

namespace wc {

// Deterministic work counters of one frame (identical for any thread count).
struct FrameCounters {
    uint64_t triangles_in = 0;            // source triangles submitted
    uint64_t triangles_nonfinite = 0;     // dropped: NaN/Inf position after the vertex stage
    uint64_t triangles_culled = 0;        // outside the frustum, back-facing, zero area or between pixel centres
    uint64_t triangles_clipped = 0;       // source triangles that needed homogeneous clipping
    uint64_t triangles_out_of_range = 0;  // refused: clip coordinates beyond kMaxClipRatio times w
    uint64_t triangles_setup = 0;         // triangles rasterized (after clipping, so may exceed triangles_in)
    uint64_t bin_entries = 0;             // (triangle, tile) pairs
    uint64_t tiles_touched = 0;           // tiles with at least one binned triangle
    uint64_t blocks_touched = 0;          // 8x8 blocks whose coverage was evaluated
    uint64_t covered_pixels = 0;          // fragments inside a triangle (before the depth test)
    uint64_t shaded_pixels = 0;           // visible pixels, each shaded exactly once
    uint64_t helper_pixels = 0;           // 2x2 quad lanes of triangles whose material reads derivatives
    uint64_t wet_material_pixels = 0;     // shaded pixels of wet materials
    uint64_t wet_pixels = 0;              // of those, pixels with M > 0
    uint64_t probe_pixels = 0;            // shaded pixels that sampled a probe (probe mode)
    uint64_t noise_evaluations = 0;       // 3D Perlin evaluations: (O + 2) per wet-material pixel
    uint64_t texel_fetches = 0;           // texels read: 4 per bilinear sample, 8 per trilinear
    uint64_t framebuffer_bytes = 0;       // bytes written to the framebuffer: 12 a pixel linear, 3 sRGB8

    bool operator==(const FrameCounters&) const = default;
    // Sums another part's counters into these (chunks of the front end, threads of the tile
    // stage): every counter is a plain count.
    FrameCounters& operator+=(const FrameCounters& o) {
        triangles_in += o.triangles_in;
        triangles_nonfinite += o.triangles_nonfinite;
        triangles_culled += o.triangles_culled;
        triangles_clipped += o.triangles_clipped;
        triangles_out_of_range += o.triangles_out_of_range;
        triangles_setup += o.triangles_setup;
        bin_entries += o.bin_entries;
        tiles_touched += o.tiles_touched;
        blocks_touched += o.blocks_touched;
        covered_pixels += o.covered_pixels;
        shaded_pixels += o.shaded_pixels;
        helper_pixels += o.helper_pixels;
        wet_material_pixels += o.wet_material_pixels;
        wet_pixels += o.wet_pixels;
        probe_pixels += o.probe_pixels;
        noise_evaluations += o.noise_evaluations;
        texel_fetches += o.texel_fetches;
        framebuffer_bytes += o.framebuffer_bytes;
        return *this;
    }
};
// operator+= names every counter: a new one must be added there too.
static_assert(sizeof(FrameCounters) == 18 * sizeof(uint64_t), "FrameCounters::operator+= misses a counter");

// Wall time of each stage of one frame, in milliseconds. The front-end stages are timed as a
// whole; the per-tile stages are the sum over worker threads of time spent in each, so
// `raster + gather + shade + write` relates to `tiles` by the thread count.
struct FrameTimings {
    double vertex_ms = 0, setup_bin_ms = 0, merge_ms = 0, tiles_ms = 0, total_ms = 0;
    double merge_serial_ms = 0;  // the part of merge_ms on one thread (the prefix over tiles and chunks)
    double raster_thread_ms = 0, gather_thread_ms = 0, shade_thread_ms = 0, write_thread_ms = 0;
    // Profiled frames: the tile stage's thread time in the profile's own per-block charges
    // (block_costs.cpp), which no stage above includes and an unprofiled frame does not spend.
    double profile_thread_ms = 0;
};

// Per-frame cost profile (RenderSettings::profile). Blocks are the rasterizer's 8x8 blocks in
// image space, row-major, blocks_x = ceil(width / 8). A block's time is a model built from
// batch timers, never from a timer per pixel: each shading batch's time (texture, mask, BRDF,
// probe, write) is split evenly over its pixels; each tile's raster time over its blocks in
// proportion to the triangles whose bounds overlap each block.
struct BlockCost {
    float time_ns = 0.0f;
    uint32_t triangles = 0;  // binned triangles whose bounds overlap the block
    uint32_t covered = 0, shaded = 0, helper = 0, wet = 0;
};
struct FrameProfile {
    int blocks_x = 0, blocks_y = 0;
    std::vector<BlockCost> blocks;
    // Thread-milliseconds of the shading stage's parts (their sum is FrameTimings'
    // shade_thread_ms).
    double texture_ms = 0, mask_noise_ms = 0, threshold_noise_ms = 0, brdf_ms = 0, probe_ms = 0;
};

// A rendered frame: linear radiance (before exposure), RGB interleaved, rows top to bottom; or,
// for an 8-bit output (FrameOutput::Srgb8), only its 8-bit sRGB bytes (exposure applied), the
// same rows, and rgb empty.
struct Frame {
    int width = 0, height = 0;
    float exposure = 1.0f;
    std::vector<float> rgb;
    std::vector<uint8_t> srgb8;
    FrameCounters counters;
    FrameTimings timings;
    FrameProfile profile;  // filled when RenderSettings::profile
};

}  // namespace wc
