// The rows of a tile's streaks that rain_tile_reference and rain_tile_simd blend: both walk
// them here (the same rows, the same spans), and differ only in how a row's pixels are done.
#pragma once

#include "engine/pipeline/rain.h"

#include <algorithm>
#include <cmath>
#include <cstdint>

namespace wc::rain_detail {

// floor and ceil to int, for |v| < 2^24 (pixel coordinates): std::floor is a libm call on the
// baseline x86-64 target (no SSE4.1 roundss), twice a row.
inline int floor_int(float v) {
    const int i = int(v);
    return float(i) > v ? i - 1 : i;
}
inline int ceil_int(float v) {
    const int i = int(v);
    return float(i) < v ? i + 1 : i;
}

// Whether rows y_first..y_last (one row of blocks) of a streak are hidden: the streak's nearest
// depth is not in front of the deepest pixel of any block that the rows' spans can reach (the
// spans as rain_tile_reference computes them per row, joined).
inline bool band_hidden(float x0, float y0, float dx, float dy, float inv_dy, float reach, float z_near, int y_first,
                        int y_last, int xmin, int xmax, const TileRegion& tile, const float* block_max) {
    const float cy_lo = (float(y_first) + 0.5f) - y0, cy_hi = (float(y_last) + 0.5f) - y0;
    float slo = 0.0f, shi = 1.0f;
    if (inv_dy != 0.0f) {
        const float s0 = (cy_lo - reach) * inv_dy, s1 = (cy_hi + reach) * inv_dy;
        slo = std::max(0.0f, std::min(s0, s1));
        shi = std::min(1.0f, std::max(s0, s1));
        if (slo > shi) return true;
    } else if (cy_lo > reach || cy_hi < -reach) {
        return true;
    }
    const float xa = x0 + slo * dx, xb = x0 + shi * dx;
    // One pixel of slack each side: the rows' own spans round in float on their own.
    const int xlo = std::max(xmin, floor_int(std::min(xa, xb) - reach) - 1);
    const int xhi = std::min(xmax, ceil_int(std::max(xa, xb) + reach) + 1);
    if (xlo > xhi) return true;
    const int row = ((y_first - tile.y0) >> 3) * kBlocksPerTile;
    float deepest = -2.0f;
    for (int bx = (xlo - tile.x0) >> 3; bx <= (xhi - tile.x0) >> 3; ++bx)
        deepest = std::max(deepest, block_max[row + bx]);
    return !(z_near < deepest);
}

// One row of one streak to blend: the streak's numbers, the row y (cy: its centre relative to
// the tail) and its pixel span [xlo, xhi], inside the tile.
struct StreakRow {
    float x0, y0, dx, dy, inv_len2, z0, dz, reach, alpha;
    float cy;
    int y, xlo, xhi;
};

// Calls pixels(row) for each row of streaks list[0..count) (in list order, rows top to bottom)
// whose span is not empty and not hidden behind its blocks' depths.
template <class Pixels>
void walk_rain_rows(const RainStreaks& s, const uint32_t* list, uint32_t count, const TileRegion& tile,
                    const float* block_max, Pixels&& pixels) {
    for (uint32_t k = 0; k < count; ++k) {
        const uint32_t n = list[k];
        const float x0 = s.x0[n], y0 = s.y0[n], dx = s.dx[n], dy = s.dy[n], inv_len2 = s.inv_len2[n];
        const float z0 = s.z0[n], dz = s.dz[n];
        const float z_near = std::min(z0, z0 + dz);
        const float inv_dy = std::fabs(dy) > 1e-6f ? 1.0f / dy : 0.0f;
        const float hw = s.half_width[n], reach = hw + 0.5f, alpha = s.alpha[n];
        const int ylo = std::max(s.min_y[n], tile.y0), yhi = std::min(s.max_y[n], tile.y0 + tile.height - 1);
        const int xmin = std::max(s.min_x[n], tile.x0), xmax = std::min(s.max_x[n], tile.x0 + tile.width - 1);
        for (int y = ylo; y <= yhi; ++y) {
            // A band of rows in one row of 8x8 blocks at once: the union of its rows' spans (the
            // segment within `reach` of the band, widened by reach) reaches every block a row's
            // span does, so when the streak's nearest depth is behind all of them, every row of
            // the band would be skipped below, and is skipped here at the cost of one row. Most
            // rows of a frame are so: behind the cloth, the streaks' far ends.
            if (((y - tile.y0) & 7) == 0 || y == ylo) {
                const int band_end = std::min(yhi, tile.y0 + (((y - tile.y0) >> 3) + 1) * 8 - 1);
                if (band_hidden(x0, y0, dx, dy, inv_dy, reach, z_near, y, band_end, xmin, xmax, tile, block_max)) {
                    y = band_end;
                    continue;
                }
            }
            const float cy = (float(y) + 0.5f) - y0;
            // The row's span: points of the segment within `reach` of the row, widened by reach
            // (a conservative bound of the capsule on the row), so a long diagonal streak costs
            // its pixels, not its bounding box.
            float slo = 0.0f, shi = 1.0f;
            if (inv_dy != 0.0f) {
                const float s0 = (cy - reach) * inv_dy, s1 = (cy + reach) * inv_dy;
                slo = std::max(0.0f, std::min(s0, s1));
                shi = std::min(1.0f, std::max(s0, s1));
                if (slo > shi) continue;
            } else if (std::fabs(cy) > reach) {
                continue;
            }
            const float xa = x0 + slo * dx, xb = x0 + shi * dx;
            const int xlo = std::max(xmin, floor_int(std::min(xa, xb) - reach));
            const int xhi = std::min(xmax, ceil_int(std::max(xa, xb) + reach));
            if (xlo > xhi) continue;
            // Hidden everywhere on the span: the streak's nearest depth is behind every pixel of
            // the span's blocks (what the depth test would find, pixel by pixel).
            const int row = ((y - tile.y0) >> 3) * kBlocksPerTile;
            float deepest = -2.0f;
            for (int bx = (xlo - tile.x0) >> 3; bx <= (xhi - tile.x0) >> 3; ++bx)
                deepest = std::max(deepest, block_max[row + bx]);
            if (!(z_near < deepest)) continue;
            pixels(StreakRow{x0, y0, dx, dy, inv_len2, z0, dz, reach, alpha, cy, y, xlo, xhi});
        }
    }
}

}  // namespace wc::rain_detail
