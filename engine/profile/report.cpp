// The profile's report: report.json, the terminal text and blocks.csv (engine/profile/report.h).
#include "engine/profile/report.h"

#include "engine/core/staged_file.h"
#include "engine/raster/raster.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <iterator>

namespace wc {

using ojson = nlohmann::ordered_json;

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
    "a model, not a measurement on the device: budget = cores x clock / (width x height x fps). cost_source "
    "\"llvm-mca <core>\": per stage, the frame's element counts x llvm-mca-14's cycles per element of the stage's "
    "kernels on that core at the device's SIMD width (devices/mca/cycles.json, perf/mca.py), plus the memory term "
    "framebuffer_bytes / memory_gb_s (every core waiting); stages without a kernel row and one-thread parts by "
    "core_factor; the range scales each kernel's cycles by its host validation ratios (measured / llvm-mca). "
    "cost_source \"core_factor estimate\" (and the factor column of every device): host wall ms x threads x host "
    "GHz x 1e6 x core_factor (a one-thread part: x the device's cores, which wait for it). Both assume the "
    "parallel work spreads evenly over the device's cores";

// report.json's "run": the frame, its stages and its counters.
ojson run_json(const ProfileResult& r, const HostInfo& host, const std::string& heatmap_field) {
    ojson run;
    run["width"] = r.width;
    run["height"] = r.height;
    run["threads"] = r.threads;
    run["simd_target"] = r.simd_target;
    run["simd_bits"] = r.simd_bits;
    run["frames"] = r.frames;
    run["frame_ms"] = r.frame_ms;
    run["pipeline_total_ms"] = r.total_ms;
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
    if (r.rain.enabled) {
        // The rain stage's own counters (README "Rain"), deterministic as the frame's.
        run["rain"] = {{"cells", r.rain.cells},
                       {"streaks_generated", r.rain.generated},
                       {"streaks_drawn", r.rain.drawn},
                       {"bin_entries", r.rain.bin_entries},
                       {"pixels_blended", r.rain.pixels},
                       {"generate_ms", r.rain.generate_ms},
                       {"blend_thread_ms", r.rain.blend_thread_ms}};
    }
    run["heatmap"] = heatmap_field;
    return run;
}

// One entry of report.json's "devices": the device, how it ran, its budget and verdict.
ojson device_json(const DeviceVerdict& v) {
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
    d["verdict"] = v.verdict;
    d["cut_first"] = v.cut_first;
    d["cost_source"] = v.cost_source;
    d["core_factor_cycles_per_px"] = v.factor_cycles_per_pixel;
    d["core_factor_budget_share"] = v.factor_cycles_per_pixel / v.budget_cycles_per_pixel;
    if (v.has_mca) {
        const McaCosts& m = *v.device.mca;
        d["mca"] = {{"core", m.core},
                    {"build", m.build},
                    {"table", m.table_file},
                    {"memory_gb_s", v.device.memory_gb_s},
                    {"memory_cycles_per_px", v.memory_cycles_per_pixel},
                    {"ratio_low", v.ratio_low},
                    {"ratio_high", v.ratio_high},
                    {"low_cycles_per_px", v.low_cycles_per_pixel},
                    {"high_cycles_per_px", v.high_cycles_per_pixel},
                    {"low_budget_share", v.low_cycles_per_pixel / v.budget_cycles_per_pixel},
                    {"high_budget_share", v.high_cycles_per_pixel / v.budget_cycles_per_pixel}};
    }
    ojson st = ojson::array();
    for (const StageBudget& s : v.stages)
        st.push_back({{"name", s.name},
                      {"cycles_per_px", s.device_cycles_per_pixel},
                      {"budget_share", s.budget_share},
                      {"source", s.source},
                      {"core_factor_cycles_per_px", s.factor_cycles_per_pixel}});
    d["stages"] = st;
    return d;
}

std::string fmt(const char* format, ...) __attribute__((format(printf, 1, 2)));
std::string fmt(const char* format, ...) {
    char buf[512];
    va_list args;
    va_start(args, format);
    std::vsnprintf(buf, sizeof buf, format, args);
    va_end(args);
    return buf;
}

// The run's heading and its stage table (wall ms, share, ns and host cycles per shaded pixel).
std::string format_stages(const ProfileResult& r, const HostInfo& host) {
    std::string s;
    s += fmt("Frame %dx%d, %d thread%s, SIMD %s (%d-bit), median of %d profiled frame%s\n", r.width, r.height,
             r.threads, r.threads == 1 ? "" : "s", r.simd_target.c_str(), r.simd_bits, r.frames,
             r.frames == 1 ? "" : "s");
    s += fmt("Host: %s, %d cores, %.2f GHz assumed for cycles\n", host.cpu.c_str(), host.cores, host.clock_ghz);
    s += fmt("Frame time %.3f ms (pipeline %.3f ms, 8-bit sRGB encoded in the tiles); %llu shaded pixels\n\n",
             r.frame_ms, r.total_ms, (unsigned long long)r.counters.shaded_pixels);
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
    return s;
}

// The counters, two to a line.
std::string format_counters(const FrameCounters& counters) {
    std::string s = "\nCounters (deterministic: the same for any thread count)\n";
    for (size_t i = 0; i < std::size(kCounters); ++i) {
        s += fmt("  %-24s %14llu", kCounters[i].name, (unsigned long long)(counters.*kCounters[i].field));
        s += i % 2 ? "\n" : "";
    }
    if (std::size(kCounters) % 2) s += "\n";
    return s;
}

// The verdict line of one model: its share of the budget, headroom or overrun, the frame.
std::string format_verdict_line(const char* label, const char* verdict, double cycles, const DeviceVerdict& v) {
    const double share = 100.0 * cycles / v.budget_cycles_per_pixel;
    const double headroom = v.budget_cycles_per_pixel - cycles;
    const double frame_ms = v.device_frame_ms * cycles / std::max(v.cycles_per_pixel, 1e-30);
    return fmt("  %s: %s, %.0f%% of the budget, %s %.1f cycles/px (model frame %.1f ms of %.1f ms)\n", label, verdict,
               share, headroom >= 0 ? "headroom" : "overrun", std::fabs(headroom), frame_ms, v.budget_frame_ms);
}

// One device's block: the device, how it ran, its budget, the stages against it (llvm-mca and
// core_factor side by side where the device has both), the verdict.
std::string format_device(const DeviceVerdict& v) {
    const DeviceProfile& d = v.device;
    std::string s;
    s += fmt("\nDevice %s (%s)\n", d.name.c_str(), d.file.c_str());
    s += fmt("  %d cores x %.2f GHz, %d-bit SIMD, %dx%d at %g fps, core factor %g\n", d.cores, d.clock_ghz, d.simd_bits,
             v.width, v.height, d.fps, d.core_factor);
    s += fmt("  ran as: %d thread%s, SIMD %s (%d-bit), %dx%d\n", v.threads_used, v.threads_used == 1 ? "" : "s",
             v.simd_target.c_str(), v.simd_bits, v.width, v.height);
    s += "  cost source: " + v.cost_source;
    if (v.has_mca)
        s += fmt(" (%s build, %s; memory term at %g GB/s)", d.mca->build.c_str(), d.mca->table_file.c_str(),
                 d.memory_gb_s);
    s += "\n";
    if (v.host_has_fewer_cores)
        s += fmt("  note: the host has %d cores, fewer than the device's %d: ran %d threads and assumed the work "
                 "spreads evenly over all %d\n",
                 v.host_cores, d.cores, v.threads_used, d.cores);
    s += fmt("  budget: %.1f cycles/px (%d x %.2f GHz / (%dx%d x %g fps)) = %.1f ms a frame\n",
             v.budget_cycles_per_pixel, d.cores, d.clock_ghz, v.width, v.height, d.fps, v.budget_frame_ms);
    if (v.has_mca) {
        s += fmt("    %-16s %12s %10s %-23s %14s %10s\n", "stage", "mca cyc/px", "of budget", "source", "factor cyc/px",
                 "of budget");
        for (const StageBudget& b : v.stages)
            s += fmt("    %-16s %12.1f %9.1f%% %-23s %14.1f %9.1f%%\n", b.name.c_str(), b.device_cycles_per_pixel,
                     100.0 * b.budget_share, b.source.c_str(), b.factor_cycles_per_pixel,
                     100.0 * b.factor_cycles_per_pixel / v.budget_cycles_per_pixel);
        s += fmt("    %-16s %12.1f %9.1f%% %-23s\n", "memory term", v.memory_cycles_per_pixel,
                 100.0 * v.memory_cycles_per_pixel / v.budget_cycles_per_pixel, "framebuffer / memory_gb_s");
        s += fmt("    %-16s %12.1f %9.1f%% %-23s %14.1f %9.1f%%\n", "total", v.cycles_per_pixel,
                 100.0 * v.cycles_per_pixel / v.budget_cycles_per_pixel, "", v.factor_cycles_per_pixel,
                 100.0 * v.factor_cycles_per_pixel / v.budget_cycles_per_pixel);
        std::string verdict = v.verdict;
        std::transform(verdict.begin(), verdict.end(), verdict.begin(), [](char c) { return char(std::toupper(c)); });
        s += fmt("  verdict (llvm-mca %s): %s, %.0f%% of the budget, range %.0f%%-%.0f%% (each kernel x its host "
                 "validation ratio, x%.2f-x%.2f over all)\n",
                 d.mca->core.c_str(), verdict.c_str(), 100.0 * v.cycles_per_pixel / v.budget_cycles_per_pixel,
                 100.0 * v.low_cycles_per_pixel / v.budget_cycles_per_pixel,
                 100.0 * v.high_cycles_per_pixel / v.budget_cycles_per_pixel, v.ratio_low, v.ratio_high);
        const bool factor_fits = v.factor_cycles_per_pixel <= v.budget_cycles_per_pixel;
        s += format_verdict_line("core_factor estimate", factor_fits ? "fits" : "over budget",
                                 v.factor_cycles_per_pixel, v);
    } else {
        s += fmt("    %-16s %12s %10s\n", "stage", "cycles/px", "of budget");
        for (const StageBudget& b : v.stages)
            s += fmt("    %-16s %12.1f %9.1f%%\n", b.name.c_str(), b.device_cycles_per_pixel, 100.0 * b.budget_share);
        s += fmt("    %-16s %12.1f %9.1f%%\n", "total", v.cycles_per_pixel,
                 100.0 * v.cycles_per_pixel / v.budget_cycles_per_pixel);
        s += format_verdict_line("verdict", v.fits ? "FITS" : "OVER BUDGET", v.cycles_per_pixel, v);
    }
    s += fmt("  cut first: %s (the largest stage)\n", v.cut_first.c_str());
    return s;
}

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
    j["run"] = run_json(r, host, heatmap_field);
    ojson devices = ojson::array();
    for (const DeviceVerdict& v : verdicts) devices.push_back(device_json(v));
    j["devices"] = devices;
    return j.dump(2) + "\n";
}

std::string format_report(const ProfileResult& r, const HostInfo& host, const std::vector<DeviceVerdict>& verdicts) {
    std::string s = format_stages(r, host) + format_counters(r.counters);
    if (r.rain.enabled)
        s += fmt("  %-24s %14llu  %-24s %14llu\n  %-24s %14llu  %-24s %14llu\n", "rain_streaks_generated",
                 (unsigned long long)r.rain.generated, "rain_streaks_drawn", (unsigned long long)r.rain.drawn,
                 "rain_bin_entries", (unsigned long long)r.rain.bin_entries, "rain_pixels",
                 (unsigned long long)r.rain.pixels);
    for (const DeviceVerdict& v : verdicts) s += format_device(v);
    if (!verdicts.empty()) s += std::string("\nThe device verdicts are ") + kModelStatement + ".\n";
    return s;
}

}  // namespace wc
