// The cost heatmap of a profiled frame: one colour per 8x8 block, a legend below.
#pragma once

#include "engine/image/frame.h"

#include <cstdint>
#include <string>
#include <vector>

namespace wc {

enum class HeatmapField { Time, Covered, Shaded, Helper, Triangles, Wet };
bool parse_heatmap_field(const std::string& text, HeatmapField& field);
const char* heatmap_field_name(HeatmapField field);

struct HeatmapImage {
    int width = 0, height = 0;  // map: blocks_x*8 x blocks_y*8, then the legend below
    int map_height = 0;
    std::vector<uint8_t> rgb;                 // 8-bit sRGB, interleaved
    double min_value = 0.0, max_value = 0.0;  // the colour scale's ends (the legend's labels)
    double data_max = 0.0;  // the largest value; above max_value for time, whose scale ends at the 99th percentile
};

// Per 8x8 block: time per pixel in ns (time_ns / the block's pixels inside the image), or a
// counter. Viridis colour map from min (dark blue) to max (yellow; for time the 99th percentile,
// so one preempted block does not darken the rest, labelled "+" when blocks lie above it); a
// legend bar below with the two ends drawn in a built-in 3x5 font. Width is at least kHeatmapMinWidth for the legend.
inline constexpr int kHeatmapMinWidth = 192;
inline constexpr int kHeatmapLegendHeight = 40;
HeatmapImage make_heatmap(const FrameProfile& profile, int frame_width, int frame_height, HeatmapField field);
// 0..1 -> viridis, 8-bit sRGB (matplotlib's table, piecewise linear through 11 stops).
void viridis(double t, uint8_t rgb[3]);

void write_heatmap_png(const std::string& path, const HeatmapImage& image);

}  // namespace wc
