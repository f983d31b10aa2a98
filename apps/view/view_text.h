// Text and overlays drawn into the view's 8-bit sRGB frame before it is uploaded: a 5x7 bitmap
// font (the classic HD44780-style glyph table, ASCII 32..126), panels of text lines on a darkened
// background, and the profile's cost heatmap blended over the frame.
#pragma once

#include "engine/profile/heatmap.h"

#include <cstdint>
#include <string>
#include <vector>

namespace wc::app {

// An 8-bit RGB image, interleaved, rows top to bottom (the frame as uploaded).
struct Rgb8View {
    uint8_t* rgb = nullptr;
    int width = 0, height = 0;
};

inline constexpr int kGlyphWidth = 5, kGlyphHeight = 7;
inline constexpr int kCellWidth = 6, kCellHeight = 9;  // a glyph with its spacing, at scale 1

// Glyph columns, bit 0 the top row; blank for characters outside ASCII 32..126.
const uint8_t* glyph5x7(char c);

// Draws s at (x, y) (top-left), each font pixel a scale x scale square; clipped to the image.
void draw_text(Rgb8View image, int x, int y, const std::string& s, int scale, const uint8_t colour[3]);

// Lines of text on a half-darkened box at (x, y); returns the box's height in pixels.
int draw_panel(Rgb8View image, int x, int y, const std::vector<std::string>& lines, int scale);

// The map part of a heatmap (one colour per 8x8 block) over the frame, alpha of 0..255 map.
void blend_heatmap(Rgb8View image, const HeatmapImage& map, int alpha);

}  // namespace wc::app
