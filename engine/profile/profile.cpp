#include "engine/profile/profile.h"

#include "engine/core/error.h"
#include "engine/core/json_fields.h"
#include "engine/image/image_io.h"
#include "engine/core/named_values.h"
#include "engine/raster/raster.h"
#include "engine/core/staged_file.h"
#include "wetcloth/material/noise_simd.h"

#include <OpenImageIO/imageio.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <memory>
#include <optional>
#include <sstream>
#include <thread>
#include <sched.h>

namespace wc {

namespace fs = std::filesystem;
using ojson = nlohmann::ordered_json;

// --- Devices ---------------------------------------------------------------------------------

DeviceProfile parse_device_profile(const std::string& text, const std::string& file) {
    nlohmann::json j;
    try {
        j = nlohmann::json::parse(text);
    } catch (const nlohmann::json::parse_error& e) {
        fail(file + ": not valid JSON (byte " + std::to_string(e.byte) + ")");
    } catch (const nlohmann::json::exception&) {
        fail(file + ": not valid JSON (a number out of range)");
    }
    if (!j.is_object()) fail(file + ": expected a JSON object with the device's fields");
    static const char* const known[] = {"name",   "cores",  "clock_ghz",   "simd_bits", "width",
                                        "height", "fps",    "core_factor", "source",    "notes"};
    for (auto it = j.begin(); it != j.end(); ++it)
        if (std::find_if(std::begin(known), std::end(known), [&](const char* k) { return it.key() == k; }) ==
            std::end(known))
            field_fail(file, it.key(), "unknown field (known: name, cores, clock_ghz, simd_bits, width, height, fps, "
                                       "core_factor, source, notes)");
    DeviceProfile d;
    d.file = file;
    const nlohmann::json& name = require_field(j, file, "name");
    if (!name.is_string() || name.get<std::string>().empty()) field_fail(file, "name", "expected a non-empty string");
    d.name = name.get<std::string>();
    d.cores = int_field(j, file, "cores", 1, 1024);
    d.clock_ghz = positive_real_field(j, file, "clock_ghz", 10.0);
    d.simd_bits = int_field(j, file, "simd_bits", 32, 2048);
    d.width = int_field(j, file, "width", 0, kMaxImageSide);
    d.height = int_field(j, file, "height", 0, kMaxImageSide);
    if ((d.width == 0) != (d.height == 0))
        field_fail(file, d.width == 0 ? "width" : "height",
                   "0 only together with the other side (0 x 0: the size the profile is asked for)");
    d.fps = positive_real_field(j, file, "fps", 1000.0);
    d.core_factor = positive_real_field(j, file, "core_factor", 1000.0);
    for (const char* f : {"source", "notes"}) {
        auto it = j.find(f);
        if (it == j.end()) continue;
        if (!it->is_string()) field_fail(file, f, "expected a string");
        d.source += (d.source.empty() ? "" : " ") + it->get<std::string>();
    }
    return d;
}

DeviceProfile load_device_profile(const std::string& path) {
    std::error_code ec;
    if (fs::is_directory(path, ec)) fail(path + ": is a folder, not a device profile (.json)");
    std::ifstream in(path, std::ios::binary);
    if (!in) fail(path + ": cannot read device profile (no such file or not readable)");
    std::ostringstream s;
    s << in.rdbuf();
    if (s.str().size() > (1u << 20)) fail(path + ": device profile larger than 1 MiB");
    return parse_device_profile(s.str(), path);
}

std::vector<std::string> device_files_in(const std::string& dir) {
    std::error_code ec;
    if (!fs::is_directory(dir, ec)) fail(dir + ": device folder missing (name device files with --device FILE)");
    std::vector<std::string> files;
    for (const auto& e : fs::directory_iterator(dir, ec))
        if (e.path().extension() == ".json" && e.is_regular_file()) files.push_back(e.path().string());
    if (ec) fail(dir + ": cannot list device folder (" + ec.message() + ")");
    if (files.empty()) fail(dir + ": no device profile (*.json) in the folder");
    std::sort(files.begin(), files.end());
    return files;
}

double budget_cycles_per_frame(const DeviceProfile& d) { return double(d.cores) * d.clock_ghz * 1e9 / d.fps; }

double budget_cycles_per_pixel(const DeviceProfile& d, int width, int height) {
    return budget_cycles_per_frame(d) / (double(width) * double(height));
}

int host_core_count() {
    cpu_set_t set;
    CPU_ZERO(&set);
    if (sched_getaffinity(0, sizeof set, &set) == 0 && CPU_COUNT(&set) > 0) return CPU_COUNT(&set);
    return int(std::max(1u, std::thread::hardware_concurrency()));
}

// --- Profiling -------------------------------------------------------------------------------

double median_of(std::vector<double> v) {
    if (v.empty()) return 0.0;
    std::sort(v.begin(), v.end());
    size_t n = v.size();
    return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

std::vector<StageCost> frame_stages(const Frame& frame, double srgb_ms) {
    const FrameTimings& t = frame.timings;
    const FrameProfile& p = frame.profile;
    const double thread_sum = t.raster_thread_ms + t.gather_thread_ms + t.shade_thread_ms + t.write_thread_ms;
    // Thread-ms of the tile stage -> its wall time.
    const double scale = thread_sum > 0.0 ? t.tiles_ms / thread_sum : 0.0;
    std::vector<StageCost> s;
    s.push_back({"vertex", "wall", t.vertex_ms});
    s.push_back({"clip+setup+bin", "wall, parallel chunks", t.setup_bin_ms});
    s.push_back({"bin merge", "wall, one thread", t.merge_ms, t.merge_ms});
    s.push_back({"raster+depth", "tiles; one fused kernel: coverage and depth test are not timed apart",
                 t.raster_thread_ms * scale});
    s.push_back({"interpolation", "tiles; 2x2 quads, helpers included", t.gather_thread_ms * scale});
    const double split = p.texture_ms + p.mask_noise_ms + p.threshold_noise_ms + p.brdf_ms + p.probe_ms;
    if (split > 0.0) {
        // The parts are timed inside shade_thread_ms; a rounding-size rest is spread over them
        // in proportion, a larger one gets its own row.
        const double rest = t.shade_thread_ms - split;
        const bool small_rest = std::fabs(rest) <= 0.005 * t.shade_thread_ms;
        const double part = scale * (small_rest ? t.shade_thread_ms / split : 1.0);
        s.push_back({"texture", "tiles; shading part", p.texture_ms * part});
        s.push_back({"mask noise", "tiles; shading part: D, 2D Perlin", p.mask_noise_ms * part});
        s.push_back({"threshold noise", "tiles; shading part: w_P(t), 3D Perlin", p.threshold_noise_ms * part});
        s.push_back({"BRDF", "tiles; shading part: wet mix + Lambert + Cook-Torrance", p.brdf_ms * part});
        s.push_back({"probe sampling", "tiles; shading part", p.probe_ms * part});
        if (!small_rest)
            s.push_back({"shading rest", "tiles; shade_thread_ms not in the parts", rest * scale});
    } else {
        s.push_back({"shading", "tiles; not split (the pipeline gave no FrameProfile parts)",
                     t.shade_thread_ms * scale});
    }
    double resolve = t.write_thread_ms * scale + srgb_ms;
    if (thread_sum <= 0.0) resolve += t.tiles_ms;  // nothing timed inside the tiles: background fill only
    s.push_back({"resolve+output", "tiles' framebuffer writes + 8-bit sRGB conversion (one thread)", resolve, srgb_ms});
    const double other = t.total_ms - (t.vertex_ms + t.setup_bin_ms + t.merge_ms + t.tiles_ms);
    s.push_back({"other", "frame set-up, counter sums (total_ms - timed stages), one thread", other, other});
    return s;
}

ProfileResult profile_scene(const Scene& scene, const ProfileRequest& request) {
    if (request.frames < 1) fail("profile: frames must be >= 1");
    if (request.warmup < 0) fail("profile: warm-up frames must be >= 0");
    RenderSettings settings = request.settings;
    settings.profile = true;
    validate_settings(settings);
    std::optional<ScopedSimdTarget> scope;
    SimdTarget target = active_simd_target();
    if (request.simd_bits > 0) {
        target = best_simd_target_up_to(request.simd_bits);
        scope.emplace(target);
    }
    Renderer renderer(scene);
    if (!request.instance_probe.empty()) renderer.set_probes(request.probes, request.instance_probe);
    Frame frame;
    for (int i = 0; i < request.warmup; ++i) renderer.render(settings, frame);
    std::vector<std::vector<StageCost>> stages;
    std::vector<double> frame_ms, total_ms, srgb_ms;
    std::vector<std::vector<float>> block_ns;
    ProfileResult r;
    for (int i = 0; i < request.frames; ++i) {
        renderer.render(settings, frame);
        auto start = std::chrono::steady_clock::now();
        std::vector<unsigned char> bytes = frame_to_srgb8(frame);
        double srgb = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
        (void)bytes;
        stages.push_back(frame_stages(frame, srgb));
        total_ms.push_back(frame.timings.total_ms);
        srgb_ms.push_back(srgb);
        frame_ms.push_back(frame.timings.total_ms + srgb);
        std::vector<float> ns(frame.profile.blocks.size());
        for (size_t b = 0; b < ns.size(); ++b) ns[b] = frame.profile.blocks[b].time_ns;
        block_ns.push_back(std::move(ns));
        if (i == 0) r.counters = frame.counters;
    }
    r.width = settings.width;
    r.height = settings.height;
    r.threads = settings.threads > 0 ? settings.threads : host_core_count();
    r.frames = request.frames;
    r.simd_target = target.name;
    r.simd_bits = target.vector_bits;
    r.profile = frame.profile;
    const FrameProfile& p = frame.profile;
    r.shade_split = p.texture_ms + p.mask_noise_ms + p.threshold_noise_ms + p.brdf_ms + p.probe_ms > 0.0;
    // The median frame (by its time; the lower middle one for an even count) gives the stages, so
    // they add up to the frame as reported.
    std::vector<size_t> order(frame_ms.size());
    for (size_t i = 0; i < order.size(); ++i) order[i] = i;
    std::sort(order.begin(), order.end(), [&](size_t a, size_t b) { return frame_ms[a] < frame_ms[b]; });
    const size_t mid = order[(order.size() - 1) / 2];
    r.stages = stages[mid];
    r.frame_ms = frame_ms[mid];
    r.total_ms = total_ms[mid];
    r.srgb_ms = srgb_ms[mid];
    for (size_t b = 0; b < r.profile.blocks.size(); ++b) {
        std::vector<double> v;
        for (const auto& ns : block_ns)
            if (b < ns.size()) v.push_back(ns[b]);
        r.profile.blocks[b].time_ns = float(median_of(v));
    }
    return r;
}

// --- The device verdict ------------------------------------------------------------------------

DeviceVerdict judge_device(const DeviceProfile& device, const ProfileResult& run, double host_ghz, int host_cores) {
    DeviceVerdict v;
    v.device = device;
    v.width = run.width;
    v.height = run.height;
    v.threads_used = run.threads;
    v.host_cores = host_cores;
    v.host_has_fewer_cores = host_cores < device.cores;
    v.simd_target = run.simd_target;
    v.simd_bits = run.simd_bits;
    v.host_ghz = host_ghz;
    const double pixels = double(run.width) * double(run.height);
    v.budget_cycles_per_pixel = budget_cycles_per_pixel(device, run.width, run.height);
    v.budget_frame_ms = 1000.0 / device.fps;
    // ms x 1e6 x GHz = cycles; parallel work on every thread the run used, a serial part on one
    // thread while every device core waits; then the device's cycles for them.
    auto cycles_px = [&](double ms, double serial_ms) {
        const double core_ms = (ms - serial_ms) * double(run.threads) + serial_ms * double(device.cores);
        return core_ms * 1e6 * host_ghz * device.core_factor / pixels;
    };
    v.cycles_per_pixel = 0.0;
    for (const StageCost& s : run.stages) v.cycles_per_pixel += cycles_px(s.wall_ms, s.serial_ms);
    v.device_frame_ms = v.cycles_per_pixel * pixels / (double(device.cores) * device.clock_ghz * 1e6);
    v.headroom_cycles_per_pixel = v.budget_cycles_per_pixel - v.cycles_per_pixel;
    v.fits = v.cycles_per_pixel <= v.budget_cycles_per_pixel;
    double largest = -1.0;
    for (const StageCost& s : run.stages) {
        StageBudget b{s.name, cycles_px(s.wall_ms, s.serial_ms), 0.0};
        b.budget_share = b.device_cycles_per_pixel / v.budget_cycles_per_pixel;
        if (s.name != "other" && b.device_cycles_per_pixel > largest) {
            largest = b.device_cycles_per_pixel;
            v.cut_first = s.name;
        }
        v.stages.push_back(b);
    }
    return v;
}

// --- Heatmap ----------------------------------------------------------------------------------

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

}  // namespace

HeatmapImage make_heatmap(const FrameProfile& p, int frame_width, int frame_height, HeatmapField field) {
    HeatmapImage img;
    const int map_w = p.blocks_x * kBlockSize, map_h = p.blocks_y * kBlockSize;
    img.width = std::max(map_w, kHeatmapMinWidth);
    img.map_height = map_h;
    img.height = map_h + kHeatmapLegendHeight;
    img.rgb.assign(size_t(img.width) * img.height * 3, 24);  // dark grey background
    std::vector<double> values(p.blocks.size(), 0.0);
    for (int by = 0; by < p.blocks_y; ++by)
        for (int bx = 0; bx < p.blocks_x; ++bx) {
            size_t i = size_t(by) * p.blocks_x + bx;
            if (i >= p.blocks.size()) break;
            const BlockCost& b = p.blocks[i];
            int pw = std::clamp(frame_width - bx * kBlockSize, 1, kBlockSize);
            int ph = std::clamp(frame_height - by * kBlockSize, 1, kBlockSize);
            double v = 0.0;
            switch (field) {
            case HeatmapField::Time: v = double(b.time_ns) / double(pw * ph); break;
            case HeatmapField::Covered: v = b.covered; break;
            case HeatmapField::Shaded: v = b.shaded; break;
            case HeatmapField::Helper: v = b.helper; break;
            case HeatmapField::Triangles: v = b.triangles; break;
            case HeatmapField::Wet: v = b.wet; break;
            }
            values[i] = std::isfinite(v) ? v : 0.0;
        }
    if (!values.empty()) {
        img.min_value = *std::min_element(values.begin(), values.end());
        img.max_value = img.data_max = *std::max_element(values.begin(), values.end());
        if (field == HeatmapField::Time) {
            // A block timer that caught a preemption must not turn the rest dark: the colour
            // scale ends at the 99th percentile (labelled "+" when blocks lie above it).
            std::vector<double> sorted = values;
            std::sort(sorted.begin(), sorted.end());
            img.max_value = sorted[size_t(0.99 * double(sorted.size() - 1))];
        }
    }
    const double range = img.max_value - img.min_value;
    for (int by = 0; by < p.blocks_y; ++by)
        for (int bx = 0; bx < p.blocks_x; ++bx) {
            size_t i = size_t(by) * p.blocks_x + bx;
            if (i >= values.size()) break;
            uint8_t c[3];
            viridis(range > 0.0 ? (values[i] - img.min_value) / range : 0.0, c);
            for (int y = by * kBlockSize; y < (by + 1) * kBlockSize; ++y)
                for (int x = bx * kBlockSize; x < (bx + 1) * kBlockSize; ++x) {
                    uint8_t* px = &img.rgb[(size_t(y) * img.width + x) * 3];
                    px[0] = c[0], px[1] = c[1], px[2] = c[2];
                }
        }
    // Legend: a bar from min to max, labelled below: "<min>", the unit, "<max>".
    const int margin = 6, bar_y = map_h + 5, bar_h = 12, label_y = bar_y + bar_h + 4;
    const int bar_w = img.width - 2 * margin;
    for (int x = 0; x < bar_w; ++x) {
        uint8_t c[3];
        viridis(bar_w > 1 ? double(x) / double(bar_w - 1) : 0.0, c);
        for (int y = bar_y; y < bar_y + bar_h; ++y) {
            uint8_t* px = &img.rgb[(size_t(y) * img.width + margin + x) * 3];
            px[0] = c[0], px[1] = c[1], px[2] = c[2];
        }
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

void write_blocks_csv(const std::string& path, const FrameProfile& p) {
    std::string out = "bx,by,x,y,time_ns,triangles,covered,shaded,helper,wet\n";
    char buf[160];
    for (int by = 0; by < p.blocks_y; ++by)
        for (int bx = 0; bx < p.blocks_x; ++bx) {
            size_t i = size_t(by) * p.blocks_x + bx;
            if (i >= p.blocks.size()) break;
            const BlockCost& b = p.blocks[i];
            std::snprintf(buf, sizeof buf, "%d,%d,%d,%d,%.1f,%u,%u,%u,%u,%u\n", bx, by, bx * kBlockSize,
                          by * kBlockSize, double(b.time_ns), b.triangles, b.covered, b.shaded, b.helper, b.wet);
            out += buf;
        }
    write_text_file(path, out);
}

// --- Report -----------------------------------------------------------------------------------

HostInfo describe_host(double clock_ghz) {
    HostInfo h;
    h.cores = host_core_count();
    h.clock_ghz = clock_ghz;
    std::ifstream cpuinfo("/proc/cpuinfo");
    std::string line;
    while (std::getline(cpuinfo, line))
        if (line.rfind("model name", 0) == 0) {
            size_t colon = line.find(':');
            if (colon != std::string::npos) h.cpu = line.substr(colon + 1 + (colon + 1 < line.size()));
            break;
        }
    if (h.cpu.empty()) h.cpu = "unknown";
    const auto& targets = supported_simd_targets();
    if (!targets.empty()) {
        h.best_simd = targets.front().name;
        h.best_simd_bits = targets.front().vector_bits;
    }
    return h;
}

namespace {

struct CounterRow {
    const char* name;
    uint64_t FrameCounters::*field;
};
const CounterRow kCounters[] = {
    {"triangles_in", &FrameCounters::triangles_in},
    {"triangles_culled", &FrameCounters::triangles_culled},
    {"triangles_clipped", &FrameCounters::triangles_clipped},
    {"triangles_nonfinite", &FrameCounters::triangles_nonfinite},
    {"triangles_out_of_range", &FrameCounters::triangles_out_of_range},
    {"triangles_setup", &FrameCounters::triangles_setup},
    {"bin_entries", &FrameCounters::bin_entries},
    {"tiles_touched", &FrameCounters::tiles_touched},
    {"blocks_touched", &FrameCounters::blocks_touched},
    {"covered_pixels", &FrameCounters::covered_pixels},
    {"shaded_pixels", &FrameCounters::shaded_pixels},
    {"helper_pixels", &FrameCounters::helper_pixels},
    {"wet_material_pixels", &FrameCounters::wet_material_pixels},
    {"wet_pixels", &FrameCounters::wet_pixels},
    {"probe_pixels", &FrameCounters::probe_pixels},
    {"noise_evaluations", &FrameCounters::noise_evaluations},
    {"texel_fetches", &FrameCounters::texel_fetches},
    {"framebuffer_bytes", &FrameCounters::framebuffer_bytes},
};

double per_shaded_ns(const ProfileResult& r, double ms) {
    return ms * 1e6 / double(std::max<uint64_t>(1, r.counters.shaded_pixels));
}

const char* kModelStatement =
    "a model, not a measurement on the device: device cycles = host wall ms x threads x host GHz x 1e6 x "
    "core_factor (a one-thread part: x the device's cores, which wait for it); budget = cores x clock / (width x "
    "height x fps); it assumes the parallel work spreads evenly over the device's cores and that core_factor "
    "captures the per-clock speed difference at equal SIMD width";

}  // namespace

std::string report_json(const ProfileResult& r, const HostInfo& host, const std::vector<DeviceVerdict>& verdicts,
                        const std::string& heatmap_field) {
    ojson j;
    j["tool"] = "wetcloth profile";
    j["model"] = kModelStatement;
    j["host"] = {{"cpu", host.cpu},
                 {"cores", host.cores},
                 {"clock_ghz", host.clock_ghz},
                 {"best_simd", host.best_simd},
                 {"best_simd_bits", host.best_simd_bits}};
    ojson run;
    run["width"] = r.width;
    run["height"] = r.height;
    run["threads"] = r.threads;
    run["simd_target"] = r.simd_target;
    run["simd_bits"] = r.simd_bits;
    run["frames"] = r.frames;
    run["frame_ms"] = r.frame_ms;
    run["pipeline_total_ms"] = r.total_ms;
    run["srgb_ms"] = r.srgb_ms;
    run["shading_split"] = r.shade_split;
    ojson stages = ojson::array();
    double sum = 0.0;
    for (const StageCost& s : r.stages) {
        sum += s.wall_ms;
        double ns = per_shaded_ns(r, s.wall_ms);
        stages.push_back({{"name", s.name},
                          {"wall_ms", s.wall_ms},
                          {"share", r.frame_ms > 0 ? s.wall_ms / r.frame_ms : 0.0},
                          {"ns_per_shaded_px", ns},
                          {"host_core_cycles_per_shaded_px", ns * host.clock_ghz * r.threads},
                          {"note", s.note}});
    }
    run["stages"] = stages;
    run["stages_sum_ms"] = sum;
    ojson counters;
    for (const CounterRow& c : kCounters) counters[c.name] = r.counters.*c.field;
    run["counters"] = counters;
    run["heatmap"] = heatmap_field;
    j["run"] = run;
    ojson devices = ojson::array();
    for (const DeviceVerdict& v : verdicts) {
        ojson d;
        d["name"] = v.device.name;
        d["file"] = v.device.file;
        d["cores"] = v.device.cores;
        d["clock_ghz"] = v.device.clock_ghz;
        d["simd_bits"] = v.device.simd_bits;
        d["width"] = v.width;
        d["height"] = v.height;
        d["fps"] = v.device.fps;
        d["core_factor"] = v.device.core_factor;
        d["source"] = v.device.source;
        d["threads_used"] = v.threads_used;
        d["host_has_fewer_cores"] = v.host_has_fewer_cores;
        d["simd_target"] = v.simd_target;
        d["budget_cycles_per_px"] = v.budget_cycles_per_pixel;
        d["cycles_per_px"] = v.cycles_per_pixel;
        d["budget_share"] = v.cycles_per_pixel / v.budget_cycles_per_pixel;
        d["headroom_cycles_per_px"] = v.headroom_cycles_per_pixel;
        d["device_frame_ms"] = v.device_frame_ms;
        d["budget_frame_ms"] = v.budget_frame_ms;
        d["fits"] = v.fits;
        d["verdict"] = v.fits ? "fits" : "over budget";
        d["cut_first"] = v.cut_first;
        ojson st = ojson::array();
        for (const StageBudget& s : v.stages)
            st.push_back({{"name", s.name}, {"cycles_per_px", s.device_cycles_per_pixel}, {"budget_share", s.budget_share}});
        d["stages"] = st;
        devices.push_back(d);
    }
    j["devices"] = devices;
    return j.dump(2) + "\n";
}

namespace {

std::string fmt(const char* format, ...) __attribute__((format(printf, 1, 2)));
std::string fmt(const char* format, ...) {
    char buf[512];
    va_list args;
    va_start(args, format);
    std::vsnprintf(buf, sizeof buf, format, args);
    va_end(args);
    return buf;
}

}  // namespace

std::string format_report(const ProfileResult& r, const HostInfo& host, const std::vector<DeviceVerdict>& verdicts) {
    std::string s;
    s += fmt("Frame %dx%d, %d thread%s, SIMD %s (%d-bit), median of %d profiled frame%s\n", r.width, r.height,
             r.threads, r.threads == 1 ? "" : "s", r.simd_target.c_str(), r.simd_bits, r.frames,
             r.frames == 1 ? "" : "s");
    s += fmt("Host: %s, %d cores, %.2f GHz assumed for cycles\n", host.cpu.c_str(), host.cores, host.clock_ghz);
    s += fmt("Frame time %.3f ms = pipeline %.3f ms + sRGB conversion %.3f ms; %llu shaded pixels\n\n", r.frame_ms,
             r.total_ms, r.srgb_ms, (unsigned long long)r.counters.shaded_pixels);
    s += "Stages (wall time; per-tile stages scaled from thread time to the tile stage's wall time)\n";
    s += fmt("  %-16s %10s %7s %13s %15s\n", "stage", "wall ms", "share", "ns/shaded px", "core cyc/sh px");
    double sum = 0.0;
    for (const StageCost& st : r.stages) {
        sum += st.wall_ms;
        double ns = per_shaded_ns(r, st.wall_ms);
        s += fmt("  %-16s %10.3f %6.1f%% %13.2f %15.1f\n", st.name.c_str(), st.wall_ms,
                 r.frame_ms > 0 ? 100.0 * st.wall_ms / r.frame_ms : 0.0, ns, ns * host.clock_ghz * r.threads);
    }
    s += fmt("  %-16s %10.3f %6.1f%% %13.2f\n", "sum", sum, r.frame_ms > 0 ? 100.0 * sum / r.frame_ms : 0.0,
             per_shaded_ns(r, sum));
    s += "  raster+depth is one fused kernel (coverage and depth test are not timed apart).\n";
    s += "  core cyc/sh px: host cycles on all threads per shaded pixel (wall ns x threads x GHz).\n";
    if (!r.shade_split) s += "  shading is not split: this build's pipeline gave no FrameProfile parts.\n";
    s += "\nCounters (deterministic: the same for any thread count)\n";
    for (size_t i = 0; i < std::size(kCounters); ++i) {
        s += fmt("  %-24s %14llu", kCounters[i].name, (unsigned long long)(r.counters.*kCounters[i].field));
        s += i % 2 ? "\n" : "";
    }
    if (std::size(kCounters) % 2) s += "\n";
    for (const DeviceVerdict& v : verdicts) {
        const DeviceProfile& d = v.device;
        s += fmt("\nDevice %s (%s)\n", d.name.c_str(), d.file.c_str());
        s += fmt("  %d cores x %.2f GHz, %d-bit SIMD, %dx%d at %g fps, core factor %g\n", d.cores, d.clock_ghz,
                 d.simd_bits, v.width, v.height, d.fps, d.core_factor);
        s += fmt("  ran as: %d thread%s, SIMD %s (%d-bit), %dx%d\n", v.threads_used, v.threads_used == 1 ? "" : "s",
                 v.simd_target.c_str(), v.simd_bits, v.width, v.height);
        if (v.host_has_fewer_cores)
            s += fmt("  note: the host has %d cores, fewer than the device's %d: ran %d threads and assumed the work "
                     "spreads evenly over all %d\n",
                     v.host_cores, d.cores, v.threads_used, d.cores);
        s += fmt("  budget: %.1f cycles/px (%d x %.2f GHz / (%dx%d x %g fps)) = %.1f ms a frame\n",
                 v.budget_cycles_per_pixel, d.cores, d.clock_ghz, v.width, v.height, d.fps, v.budget_frame_ms);
        s += fmt("    %-16s %12s %10s\n", "stage", "cycles/px", "of budget");
        for (const StageBudget& b : v.stages)
            s += fmt("    %-16s %12.1f %9.1f%%\n", b.name.c_str(), b.device_cycles_per_pixel, 100.0 * b.budget_share);
        s += fmt("    %-16s %12.1f %9.1f%%\n", "total", v.cycles_per_pixel,
                 100.0 * v.cycles_per_pixel / v.budget_cycles_per_pixel);
        if (v.fits)
            s += fmt("  verdict: FITS, %.0f%% of the budget, headroom %.1f cycles/px (model frame %.1f ms of %.1f ms)\n",
                     100.0 * v.cycles_per_pixel / v.budget_cycles_per_pixel, v.headroom_cycles_per_pixel,
                     v.device_frame_ms, v.budget_frame_ms);
        else
            s += fmt("  verdict: OVER BUDGET, %.0f%% of the budget, overrun %.1f cycles/px (model frame %.1f ms of "
                     "%.1f ms)\n",
                     100.0 * v.cycles_per_pixel / v.budget_cycles_per_pixel, -v.headroom_cycles_per_pixel,
                     v.device_frame_ms, v.budget_frame_ms);
        s += fmt("  cut first: %s (the largest stage)\n", v.cut_first.c_str());
    }
    if (!verdicts.empty()) s += std::string("\nThe device verdicts are ") + kModelStatement + ".\n";
    return s;
}

}  // namespace wc
