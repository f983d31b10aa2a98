// Rain streaks (the paper's Fig. 5): each falling drop in the view frustum becomes a
// camera-facing quad stretched along its screen-space motion over the exposure time (Tatarchuk
// 2006, "Artist-directable real-time rain rendering in city environments"), thin, bright and
// semi-transparent as Garg and Nayar 2006 ("Photorealistic rendering of rain streaks") describe
// them. The front end generates the frame's streaks and bins them to tiles; each tile blends its
// streaks into its shaded colours after the opaque pass, depth-tested against the tile's depth
// without writing it (README "Rain").
#pragma once

#include "engine/raster/tile_kernels.h"
#include "engine/scene/rain.h"

#include <glm/mat4x4.hpp>
#include <glm/vec3.hpp>

#include <cstdint>
#include <vector>

namespace wc {

// What generation needs of the frame: its camera, image and the rain's clock.
struct RainView {
    glm::mat4 view_proj{1.0f};
    glm::vec3 camera_position{0.0f};
    float proj_y = 1.0f;  // proj[1][1] = 1 / tan(yfov / 2): metres at depth 1 to pixels with height / 2
    float zfar = 0.0f;    // the camera's far plane (0: infinite)
    int width = 1, height = 1;
    double seconds = 0.0;    // the rain's clock (RenderSettings::rain_seconds)
    float min_alpha = 0.0f;  // streaks fainter than this are not drawn
    // Cells whose every drop is fainter than min_alpha (a bound from the cell's depth and screen
    // extent, the rain's width and motion) are not generated at all; false generates them, to
    // test that the cut draws the same streaks.
    bool skip_invisible_cells = true;
};

// The frame's drawn streaks, structure of arrays, in id order (the drops' generation order,
// which blending follows at every pixel). Screen coordinates are pixels, rows top to bottom;
// a streak is the segment from its tail (x0, y0) to its head (x0 + dx, y0 + dy), covered out to
// half_width (at least half a pixel), depth z0 + s dz at segment parameter s.
struct RainStreaks {
    std::vector<float> x0, y0, dx, dy, inv_len2, z0, dz, half_width, alpha;
    std::vector<int32_t> min_x, min_y, max_x, max_y;  // pixel bounds, inside the image
    std::vector<float> wx, wy, wz;                    // the drop's world position (the head)
    size_t size() const { return x0.size(); }
    void clear();
    void append(const RainStreaks& other);
    std::vector<RainStreaks> slabs;  // generate_rain's per-layer lists, kept between frames
    void push(float x0, float y0, float dx, float dy, float z0, float dz, float half_width, float alpha, int min_x,
              int min_y, int max_x, int max_y, const glm::dvec3& world);
};

struct RainGenCounts {
    uint64_t cells = 0;      // 1 m cells of the rain volume that the frustum touches
    uint64_t generated = 0;  // drops made whose head or tail lies in the frustum (within the extent)
};

// Generates the streaks of every drop of `rain` whose head or tail lies in the view frustum, cut
// at the rain's extent (view depth). Drops are fixed points of a lattice of 1 m cells that falls
// with the rain's velocity (speed down, plus wind): cell (i, j, k) holds floor(m) drops, one more
// with probability frac(m), m = density x 1 m^3, placed by a hash of (seed, i, j, k, drop), so a
// frame depends on the seed and the clock only. Only the frustum's cells are visited, and of
// those only the ones that can hold a streak at least view.min_alpha opaque. Throws
// wc::Error when the view would hold more than kMaxRainStreaks drops.
void generate_rain(const RainParams& rain, const RainView& view, RainStreaks& out, RainGenCounts& counts);

// Per tile: the streaks binned to each tile in id order, offsets (tiles + 1) into list.
void bin_rain(const RainStreaks& streaks, int tiles_x, int tiles_y, std::vector<uint32_t>& offsets,
              std::vector<uint32_t>& list);

// A tile pixel that no triangle drew but a streak did: its colour planes hold the background
// blended with the streak, so the resolve reads them (it tests only for kNoTriangle).
inline constexpr uint32_t kRainOverBackground = 0xfffffffeu;

struct RainTileCounts {
    uint64_t pixels = 0;  // pixel blends: covered by a streak and in front of the depth
};

// Each 8x8 block's deepest depth (block-major tile buffer), the early-out of rain_tile_reference.
void rain_block_max_depth(const TileRegion& tile, const float* depth, float* block_max);

// Blends streaks list[0..count) (ids into `streaks`, in id order) into the tile's colour planes:
// at each covered pixel whose depth the streak's is LESS than, c += a (colour - c), a the
// streak's alpha times its coverage. Depth is read, never written; `block_max`
// (rain_block_max_depth) skips the rows of a streak hidden behind whole blocks. Pixels with
// kNoTriangle take the background first and become kRainOverBackground. The scalar reference of
// rain_tile_simd.
void rain_tile_reference(const RainStreaks& streaks, const uint32_t* list, uint32_t count, const TileRegion& tile,
                         const float color[3], const float background[3], const float* depth, const float* block_max,
                         uint32_t* ids, float* r, float* g, float* b, RainTileCounts& counts);

// rain_tile_reference on the best SIMD target (rain_simd.cpp): the same bits, a block row of a
// streak's row of pixels per vector. What the tile stage runs.
void rain_tile_simd(const RainStreaks& streaks, const uint32_t* list, uint32_t count, const TileRegion& tile,
                    const float color[3], const float background[3], const float* depth, const float* block_max,
                    uint32_t* ids, float* r, float* g, float* b, RainTileCounts& counts);

// What a frame's rain did, for the profile and bench (identical for any thread count, times
// aside).
struct RainStats {
    bool enabled = false;
    uint64_t cells = 0, generated = 0;
    uint64_t drawn = 0;            // streaks binned (on screen, visible alpha)
    uint64_t bin_entries = 0;      // (streak, tile) pairs
    uint64_t pixels = 0;           // pixel blends
    double generate_ms = 0.0;      // generation (parallel) and binning (one thread), wall
    double blend_thread_ms = 0.0;  // the tiles' blending, summed over threads
};

}  // namespace wc
