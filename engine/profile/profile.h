// Frame profiling and the device budget model (issue 6). No command line here: apps/ calls these.
//
// A profile renders a scene several times with RenderSettings::profile on and breaks the median
// frame into stages: vertex, clip+setup+bin, bin merge, raster+depth, interpolation, the shading
// parts (texture, mask noise, threshold noise, BRDF, probe), resolve+output. The per-tile stages
// are thread-milliseconds summed over workers; they are scaled by tiles_ms / (their sum) so that
// every stage is in frame wall time and the stages add up to the frame.
//
// The budget model (Arm's method): a device has cores x clock cycles a second; a frame of
// width x height at fps leaves budget = cores x clock / (width x height x fps) cycles per pixel.
// The measured side renders the way the device would (its thread count, up to the host's cores;
// SIMD no wider than the device's; its resolution) and converts host time into device cycles:
// frame wall ms x threads x host GHz x 1e6 x core_factor. It is a model, not a measurement on
// the device: core_factor is an estimate of how many device cycles one host cycle's work takes.
#pragma once

#include "engine/pipeline/pipeline.h"
#include "engine/scene/scene.h"

#include <cstdint>
#include <string>
#include <vector>

namespace wc {

// --- Devices ---------------------------------------------------------------------------------

struct DeviceProfile {
    std::string file;  // where it was read from (for messages)
    std::string name;
    int cores = 0;
    double clock_ghz = 0.0;
    int simd_bits = 0;          // widest float vector the device has (128: NEON)
    int width = 0, height = 0;  // 0 x 0: the size the profile was asked for
    double fps = 0.0;
    double core_factor = 1.0;   // device cycles per host cycle of the same work
    std::string source;         // where the figures come from; notes
};

// Parses a device profile's JSON text. Fields: name (string), cores (integer 1..1024),
// clock_ghz (0, 10], simd_bits (integer 32..2048), width and height (integers 1..kMaxImageSide,
// or both 0), fps (0, 1000], core_factor (0, 1000], and optional source / notes strings; any
// other field is refused. Throws wc::Error("<file>: <field>: <problem>").
DeviceProfile parse_device_profile(const std::string& json_text, const std::string& file);
DeviceProfile load_device_profile(const std::string& path);

// The *.json files of a folder, sorted by name. Throws wc::Error when the folder is missing or
// has none.
std::vector<std::string> device_files_in(const std::string& dir);

// Cycles the device has per frame on all its cores: cores x clock / fps.
double budget_cycles_per_frame(const DeviceProfile& device);
// The same per pixel of a width x height frame: cores x clock / (width x height x fps).
double budget_cycles_per_pixel(const DeviceProfile& device, int width, int height);

// Cores this process may run on (its CPU affinity), at least 1.
int host_core_count();

// --- Profiling -------------------------------------------------------------------------------

struct StageCost {
    std::string name;
    std::string note;     // how it was measured
    double wall_ms = 0.0; // frame wall time attributed to the stage
    double serial_ms = 0.0;  // the part of wall_ms that runs on one thread (the others idle)
};

// The stages of one profiled frame, in frame wall time. srgb_ms is the 8-bit conversion the
// caller timed after the frame; it is added to "resolve+output". The last stage, "other", is
// total_ms minus the timed front-end and tile stages (frame set-up, counter sums), so the stages
// add up to total_ms + srgb_ms exactly.
std::vector<StageCost> frame_stages(const Frame& frame, double srgb_ms);

// The ways a profile can be told to render.
struct ProfileRequest {
    RenderSettings settings;  // profile is forced on
    int frames = 5;           // profiled frames (median), after `warmup` untimed ones
    int warmup = 1;
    int simd_bits = 0;        // > 0: dispatch to the best SIMD target at most this wide
    // Probe mode: the probes and each instance's probe (Renderer::set_probes); empty: none.
    std::vector<ProbeView> probes;
    std::vector<int> instance_probe;
};

struct ProfileResult {
    int width = 0, height = 0, threads = 0, frames = 0;
    std::string simd_target;
    int simd_bits = 0;
    FrameCounters counters;        // deterministic: identical in every frame
    // The median frame (by total_ms + srgb_ms; the lower middle one for an even count): its
    // stages, which add up to its time.
    std::vector<StageCost> stages;
    double frame_ms = 0.0;         // its total_ms + srgb_ms
    double total_ms = 0.0;         // its pipeline total_ms
    double srgb_ms = 0.0;          // its sRGB conversion
    bool shade_split = false;      // the pipeline filled FrameProfile's shading parts
    FrameProfile profile;          // the last frame's blocks, time_ns the per-block median
};

// Renders request.frames profiled frames (after the warm-up) and keeps the median one. Throws wc::Error
// on bad settings.
ProfileResult profile_scene(const Scene& scene, const ProfileRequest& request);

// Median of a list (mean of the middle two for an even count); 0 for an empty list.
double median_of(std::vector<double> values);

// --- The device verdict ------------------------------------------------------------------------

struct StageBudget {
    std::string name;
    double device_cycles_per_pixel = 0.0;
    double budget_share = 0.0;  // of the device's per-pixel budget
};

struct DeviceVerdict {
    DeviceProfile device;
    int width = 0, height = 0;
    int threads_used = 0, host_cores = 0;
    bool host_has_fewer_cores = false;  // ran fewer threads than the device has cores
    std::string simd_target;
    int simd_bits = 0;
    double host_ghz = 0.0;
    double budget_cycles_per_pixel = 0.0;
    double cycles_per_pixel = 0.0;  // the frame on the device (model), all cores, per pixel
    double device_frame_ms = 0.0;   // the frame's device time if it scaled to all its cores
    double budget_frame_ms = 0.0;   // 1000 / fps
    double headroom_cycles_per_pixel = 0.0;  // budget - cost; negative: overrun
    bool fits = false;
    std::string cut_first;          // the largest stage
    std::vector<StageBudget> stages;
};

// The model applied to a run: device cycles = wall ms x threads x host_ghz x 1e6 x core_factor
// for the parallel work; a serial part (bin merge, sRGB conversion, frame set-up) holds every
// device core for its time, so it counts wall ms x device cores instead.
DeviceVerdict judge_device(const DeviceProfile& device, const ProfileResult& run, double host_ghz, int host_cores);

// --- Heatmap, CSV, report ------------------------------------------------------------------------

enum class HeatmapField { Time, Covered, Shaded, Helper, Triangles, Wet };
bool parse_heatmap_field(const std::string& text, HeatmapField& field);
const char* heatmap_field_name(HeatmapField field);

struct HeatmapImage {
    int width = 0, height = 0;  // map: blocks_x*8 x blocks_y*8, then the legend below
    int map_height = 0;
    std::vector<uint8_t> rgb;   // 8-bit sRGB, interleaved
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
// bx,by,x,y,time_ns,triangles,covered,shaded,helper,wet (x, y: the block's top-left pixel;
// time_ns: the block's whole time).
void write_blocks_csv(const std::string& path, const FrameProfile& profile);

struct HostInfo {
    std::string cpu;
    int cores = 0;
    double clock_ghz = 0.0;  // the clock the model converts host time with
    std::string best_simd;
    int best_simd_bits = 0;
};
HostInfo describe_host(double clock_ghz);

// report.json: the run, its stages (wall ms, share, ns and host cycles per shaded pixel), the
// counters, the host, and each device's verdict.
std::string report_json(const ProfileResult& run, const HostInfo& host, const std::vector<DeviceVerdict>& verdicts,
                        const std::string& heatmap_field);
// The terminal report: the stage table, the counters, then one block per device.
std::string format_report(const ProfileResult& run, const HostInfo& host, const std::vector<DeviceVerdict>& verdicts);

}  // namespace wc
