// The cost heatmap: per-block values, the viridis colour scale, the legend in a 3x5 font, and
// its PNG file (engine/profile/heatmap.h).
#include "engine/profile/heatmap.h"

#include "engine/core/error.h"
#include "engine/core/named_values.h"
#include "engine/core/staged_file.h"
#include "engine/raster/raster.h"

#include <OpenImageIO/imageio.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>

namespace wc {

namespace fs = std::filesystem;

bool parse_heatmap_field(const std::string& text, HeatmapField& field) {
    const HeatmapField all[] = {HeatmapField::Time,   HeatmapField::Covered,   HeatmapField::Shaded,
                                HeatmapField::Helper, HeatmapField::Triangles, HeatmapField::Wet};
    return parse_named(text, all, heatmap_field_name, field);
}

const char* heatmap_field_name(HeatmapField field) {
    switch (field) {
        case HeatmapField::Time: return "time";
        case HeatmapField::Covered: return "covered";
        case HeatmapField::Shaded: return "shaded";
        case HeatmapField::Helper: return "helper";
        case HeatmapField::Triangles: return "triangles";
        case HeatmapField::Wet: return "wet";
    }
    return "?";
}

void viridis(double t, uint8_t rgb[3]) {
    // matplotlib's viridis at 0, 0.1, ..., 1 (8-bit sRGB).
    static const uint8_t stops[11][3] = {{0x44, 0x01, 0x54}, {0x48, 0x24, 0x75}, {0x41, 0x44, 0x87}, {0x35, 0x5f, 0x8d},
                                         {0x2a, 0x78, 0x8e}, {0x21, 0x91, 0x8c}, {0x22, 0xa8, 0x84}, {0x44, 0xbf, 0x70},
                                         {0x7a, 0xd1, 0x51}, {0xbd, 0xdf, 0x26}, {0xfd, 0xe7, 0x25}};
    if (!(t > 0.0)) t = 0.0;  // NaN -> 0
    if (t > 1.0) t = 1.0;
    double x = t * 10.0;
    int i = std::min(9, int(x));
    double f = x - i;
    for (int c = 0; c < 3; ++c) rgb[c] = uint8_t(std::lrint(stops[i][c] + f * (stops[i + 1][c] - stops[i][c])));
}

namespace {

// A 3x5 bitmap font: per glyph five rows of three bits (bit 2: left column).
uint16_t glyph(char c) {
    auto g = [](int a, int b, int c2, int d, int e) { return uint16_t(a << 12 | b << 9 | c2 << 6 | d << 3 | e); };
    if (c >= 'a' && c <= 'z') c = char(c - 'a' + 'A');
    switch (c) {
        case '0': return g(7, 5, 5, 5, 7);
        case '1': return g(2, 6, 2, 2, 7);
        case '2': return g(7, 1, 7, 4, 7);
        case '3': return g(7, 1, 7, 1, 7);
        case '4': return g(5, 5, 7, 1, 1);
        case '5': return g(7, 4, 7, 1, 7);
        case '6': return g(7, 4, 7, 5, 7);
        case '7': return g(7, 1, 1, 1, 1);
        case '8': return g(7, 5, 7, 5, 7);
        case '9': return g(7, 5, 7, 1, 7);
        case 'A': return g(2, 5, 7, 5, 5);
        case 'B': return g(6, 5, 6, 5, 6);
        case 'C': return g(3, 4, 4, 4, 3);
        case 'D': return g(6, 5, 5, 5, 6);
        case 'E': return g(7, 4, 6, 4, 7);
        case 'F': return g(7, 4, 6, 4, 4);
        case 'G': return g(3, 4, 5, 5, 3);
        case 'H': return g(5, 5, 7, 5, 5);
        case 'I': return g(7, 2, 2, 2, 7);
        case 'J': return g(1, 1, 1, 5, 2);
        case 'K': return g(5, 5, 6, 5, 5);
        case 'L': return g(4, 4, 4, 4, 7);
        case 'M': return g(5, 7, 7, 5, 5);
        case 'N': return g(6, 5, 5, 5, 5);
        case 'O': return g(2, 5, 5, 5, 2);
        case 'P': return g(6, 5, 6, 4, 4);
        case 'Q': return g(2, 5, 5, 6, 3);
        case 'R': return g(6, 5, 6, 5, 5);
        case 'S': return g(3, 4, 2, 1, 6);
        case 'T': return g(7, 2, 2, 2, 2);
        case 'U': return g(5, 5, 5, 5, 7);
        case 'V': return g(5, 5, 5, 5, 2);
        case 'W': return g(5, 5, 7, 7, 5);
        case 'X': return g(5, 5, 2, 5, 5);
        case 'Y': return g(5, 5, 2, 2, 2);
        case 'Z': return g(7, 1, 2, 4, 7);
        case '.': return g(0, 0, 0, 0, 2);
        case ',': return g(0, 0, 0, 2, 4);
        case '-': return g(0, 0, 7, 0, 0);
        case '+': return g(0, 2, 7, 2, 0);
        case '/': return g(1, 1, 2, 4, 4);
        case '%': return g(5, 1, 2, 4, 5);
        case ':': return g(0, 2, 0, 2, 0);
        case '=': return g(0, 7, 0, 7, 0);
        case '(': return g(1, 2, 2, 2, 1);
        case ')': return g(4, 2, 2, 2, 4);
        default: return 0;
    }
}

// Glyphs drawn 2x (3x on images 640 px wide and more), 1 px of spacing per scale step.
int font_scale(const HeatmapImage& img) { return img.width >= 640 ? 3 : 2; }

int text_width(const HeatmapImage& img, const std::string& s) {
    return int(s.size()) * 4 * font_scale(img) - font_scale(img);
}

void draw_text(HeatmapImage& img, int x0, int y0, const std::string& s, uint8_t value) {
    const int scale = font_scale(img), advance = 4 * scale;
    for (size_t i = 0; i < s.size(); ++i) {
        uint16_t g = glyph(s[i]);
        for (int row = 0; row < 5; ++row)
            for (int col = 0; col < 3; ++col) {
                if (!(g >> (3 * (4 - row) + (2 - col)) & 1)) continue;
                for (int dy = 0; dy < scale; ++dy)
                    for (int dx = 0; dx < scale; ++dx) {
                        int x = x0 + int(i) * advance + col * scale + dx, y = y0 + row * scale + dy;
                        if (x < 0 || y < 0 || x >= img.width || y >= img.height) continue;
                        uint8_t* p = &img.rgb[(size_t(y) * img.width + x) * 3];
                        p[0] = p[1] = p[2] = value;
                    }
            }
    }
}

std::string short_number(double v) {
    char buf[32];
    double a = std::fabs(v);
    if (a != 0.0 && (a >= 1e5 || a < 1e-2))
        std::snprintf(buf, sizeof buf, "%.2e", v);
    else if (a >= 100.0 || v == std::floor(v))
        std::snprintf(buf, sizeof buf, "%.0f", v);
    else
        std::snprintf(buf, sizeof buf, "%.2f", v);
    return buf;
}

const char* heatmap_unit(HeatmapField field) {
    switch (field) {
        case HeatmapField::Time: return "NS/PX";
        case HeatmapField::Covered: return "COVERED PX";
        case HeatmapField::Shaded: return "SHADED PX";
        case HeatmapField::Helper: return "HELPER PX";
        case HeatmapField::Triangles: return "TRIANGLES";
        case HeatmapField::Wet: return "WET PX";
    }
    return "";
}

// The block's value: time per pixel inside the image (ns), or one of its counters; 0 if not finite.
double block_value(const BlockCost& b, int pixels, HeatmapField field) {
    double v = 0.0;
    switch (field) {
        case HeatmapField::Time: v = double(b.time_ns) / double(pixels); break;
        case HeatmapField::Covered: v = b.covered; break;
        case HeatmapField::Shaded: v = b.shaded; break;
        case HeatmapField::Helper: v = b.helper; break;
        case HeatmapField::Triangles: v = b.triangles; break;
        case HeatmapField::Wet: v = b.wet; break;
    }
    return std::isfinite(v) ? v : 0.0;
}

std::vector<double> block_values(const FrameProfile& p, int frame_width, int frame_height, HeatmapField field) {
    std::vector<double> values(p.blocks.size(), 0.0);
    for (int by = 0; by < p.blocks_y; ++by)
        for (int bx = 0; bx < p.blocks_x; ++bx) {
            size_t i = size_t(by) * p.blocks_x + bx;
            if (i >= p.blocks.size()) break;
            int pw = std::clamp(frame_width - bx * kBlockSize, 1, kBlockSize);
            int ph = std::clamp(frame_height - by * kBlockSize, 1, kBlockSize);
            values[i] = block_value(p.blocks[i], pw * ph, field);
        }
    return values;
}

// The colour scale's ends: the values' min and max; for time the max is the 99th percentile, so a
// block timer that caught a preemption does not turn the rest dark.
void set_scale(HeatmapImage& img, const std::vector<double>& values, HeatmapField field) {
    if (values.empty()) return;
    img.min_value = *std::min_element(values.begin(), values.end());
    img.max_value = img.data_max = *std::max_element(values.begin(), values.end());
    if (field == HeatmapField::Time) {
        std::vector<double> sorted = values;
        std::sort(sorted.begin(), sorted.end());
        img.max_value = sorted[size_t(0.99 * double(sorted.size() - 1))];
    }
}

void fill_rect(HeatmapImage& img, int x0, int y0, int w, int h, const uint8_t c[3]) {
    for (int y = y0; y < y0 + h; ++y)
        for (int x = x0; x < x0 + w; ++x) {
            uint8_t* px = &img.rgb[(size_t(y) * img.width + x) * 3];
            px[0] = c[0], px[1] = c[1], px[2] = c[2];
        }
}

void paint_blocks(HeatmapImage& img, const FrameProfile& p, const std::vector<double>& values) {
    const double range = img.max_value - img.min_value;
    for (int by = 0; by < p.blocks_y; ++by)
        for (int bx = 0; bx < p.blocks_x; ++bx) {
            size_t i = size_t(by) * p.blocks_x + bx;
            if (i >= values.size()) break;
            uint8_t c[3];
            viridis(range > 0.0 ? (values[i] - img.min_value) / range : 0.0, c);
            fill_rect(img, bx * kBlockSize, by * kBlockSize, kBlockSize, kBlockSize, c);
        }
}

// Legend: a bar from min to max, labelled below: "<min>", the unit (where it fits), "<max>".
void draw_legend(HeatmapImage& img, HeatmapField field) {
    const int margin = 6, bar_y = img.map_height + 5, bar_h = 12, label_y = bar_y + bar_h + 4;
    const int bar_w = img.width - 2 * margin;
    for (int x = 0; x < bar_w; ++x) {
        uint8_t c[3];
        viridis(bar_w > 1 ? double(x) / double(bar_w - 1) : 0.0, c);
        fill_rect(img, margin + x, bar_y, 1, bar_h, c);
    }
    std::string lo = short_number(img.min_value), unit = heatmap_unit(field);
    std::string hi = short_number(img.max_value) + (img.data_max > img.max_value ? "+" : "");
    draw_text(img, margin, label_y, lo, 235);
    draw_text(img, img.width - margin - text_width(img, hi), label_y, hi, 235);
    const int gap = 4 * font_scale(img);
    int unit_x = (img.width - text_width(img, unit)) / 2;
    if (unit_x > margin + text_width(img, lo) + gap &&
        unit_x + text_width(img, unit) < img.width - margin - text_width(img, hi) - gap)
        draw_text(img, unit_x, label_y, unit, 170);
}

}  // namespace

HeatmapImage make_heatmap(const FrameProfile& p, int frame_width, int frame_height, HeatmapField field) {
    HeatmapImage img;
    img.width = std::max(p.blocks_x * kBlockSize, kHeatmapMinWidth);
    img.map_height = p.blocks_y * kBlockSize;
    img.height = img.map_height + kHeatmapLegendHeight;
    img.rgb.assign(size_t(img.width) * img.height * 3, 24);  // dark grey background
    const std::vector<double> values = block_values(p, frame_width, frame_height, field);
    set_scale(img, values, field);
    paint_blocks(img, p, values);
    draw_legend(img, field);
    return img;
}

void write_heatmap_png(const std::string& path, const HeatmapImage& image) {
    std::string temp = staged_path(path);
    auto out = OIIO::ImageOutput::create(path);
    if (!out) fail(path + ": cannot write images of this type");
    OIIO::ImageSpec spec(image.width, image.height, 3, OIIO::TypeDesc::UINT8);
    if (!out->open(temp, spec) || !out->write_image(OIIO::TypeDesc::UINT8, image.rgb.data()) || !out->close()) {
        std::error_code ec;
        fs::remove(temp, ec);
        fail(path + ": cannot write image (" + out->geterror() + ")");
    }
    rename_into_place(temp, path);
}

}  // namespace wc
