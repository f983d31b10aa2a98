// wetcloth profile: per-stage costs of a frame, its counters, a cost heatmap and the device
// budget verdicts (engine/profile/ has the model).
#include "apps/commands.h"

#include "engine/core/error.h"
#include "engine/core/staged_file.h"
#include "engine/pipeline/pipeline.h"
#include "engine/profile/budget.h"
#include "engine/profile/device.h"
#include "engine/profile/heatmap.h"
#include "engine/profile/host.h"
#include "engine/profile/profile.h"
#include "engine/profile/report.h"
#include "engine/scene/scene.h"
#include "wetcloth/material/simd_target.h"

#include <CLI/CLI.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>

#ifndef WETCLOTH_DEVICES_DIR
#define WETCLOTH_DEVICES_DIR "devices"
#endif

namespace wc::app {

namespace {

namespace fs = std::filesystem;

constexpr double kDefaultHostGhz = 3.6;  // ../shared/spec/platform-notes.md: a dependent-add chain

// Refuses bad numbers before any work; returns the heatmap's field.
HeatmapField check_profile_options(const ProfileOptions& o) {
    if (o.frames < 1 || o.frames > 1000) fail("--frames " + std::to_string(o.frames) + ": must be 1..1000");
    if (o.time && (!std::isfinite(*o.time) || *o.time < 0.0)) fail("--time: time must be a finite number >= 0");
    HeatmapField field;
    if (!parse_heatmap_field(o.heatmap, field))
        fail("--heatmap " + o.heatmap + ": expected time, covered, shaded, helper, triangles or wet");
    if (o.core_factor && !(std::isfinite(*o.core_factor) && *o.core_factor > 0.0 && *o.core_factor <= 1000.0))
        fail("--core-factor: must be a finite number > 0 and <= 1000");
    if (o.host_ghz && !(std::isfinite(*o.host_ghz) && *o.host_ghz > 0.0 && *o.host_ghz <= 10.0))
        fail("--host-ghz: must be a finite number > 0 and <= 10");
    if (o.out.empty()) fail("--out: the folder name is empty");
    return field;
}

// Every device file is read before any frame is drawn: a bad one fails fast.
std::vector<DeviceProfile> load_devices(const ProfileOptions& o) {
    std::vector<std::string> files = o.devices.empty() ? device_files_in(WETCLOTH_DEVICES_DIR) : o.devices;
    std::vector<DeviceProfile> devices;
    for (const std::string& f : files) {
        devices.push_back(load_device_profile(f));
        if (o.core_factor) devices.back().core_factor = *o.core_factor;
    }
    return devices;
}

}  // namespace

// --host-ghz, else devices/host.json's clock, else kDefaultHostGhz.
double host_clock_ghz(std::optional<double> given) {
    if (given) return *given;
    fs::path host_file = fs::path(WETCLOTH_DEVICES_DIR) / "host.json";
    std::error_code ec;
    if (fs::is_regular_file(host_file, ec)) return load_device_profile(host_file.string()).clock_ghz;
    return kDefaultHostGhz;
}

namespace {

// Each device: its threads (up to the host's cores), its SIMD width, its size; the requested
// run is reused where the device would render it the same way.
std::vector<DeviceVerdict> judge_devices(const Scene& scene, const ProfileRequest& request, const ProfileResult& run,
                                         const std::vector<DeviceProfile>& devices, double host_ghz) {
    const int host_cores = host_core_count();
    std::vector<DeviceVerdict> verdicts;
    for (const DeviceProfile& d : devices) {
        ProfileRequest dr = request;
        dr.settings.threads = std::min(d.cores, host_cores);
        if (d.width > 0) {
            dr.settings.width = d.width;
            dr.settings.height = d.height;
        }
        dr.simd_bits = d.simd_bits;
        const SimdTarget target = best_simd_target_up_to(d.simd_bits);
        const bool same = dr.settings.width == run.width && dr.settings.height == run.height &&
                          dr.settings.threads == run.threads && run.simd_target == target.name;
        verdicts.push_back(judge_device(d, same ? run : profile_scene(scene, dr), host_ghz, host_cores));
    }
    return verdicts;
}

}  // namespace

void add_profile_options(CLI::App& cmd, ProfileOptions& o) {
    add_scene_options(cmd, o.scene);
    cmd.add_option("--time", o.time, "Wet animation time t (default: the scene's, else 0.3)");
    cmd.add_option("--device", o.devices,
                   "Device profile (JSON) to judge against; repeatable (default: every file in " +
                       std::string(WETCLOTH_DEVICES_DIR) + ")");
    cmd.add_option("--out", o.out, "Folder for report.json, heatmap.png and blocks.csv")->capture_default_str();
    cmd.add_option("--frames", o.frames, "Profiled frames (their median is reported), after one warm-up")
        ->capture_default_str();
    cmd.add_option("--heatmap", o.heatmap, "What heatmap.png shows: time|covered|shaded|helper|triangles|wet")
        ->capture_default_str();
    cmd.add_option("--core-factor", o.core_factor,
                   "Device cycles per host cycle of the same work, for every device (default: each file's)");
    cmd.add_option("--host-ghz", o.host_ghz,
                   "Host clock for the cycle conversion (default: host.json's clock_ghz, else 3.6)");
}

int run_profile(const ProfileOptions& o) {
    const HeatmapField field = check_profile_options(o);
    const std::vector<DeviceProfile> devices = load_devices(o);
    const double host_ghz = host_clock_ghz(o.host_ghz);

    Prepared prepared = prepare(o.scene);
    if (o.time) prepared.settings.time = *o.time;
    setup_probes(prepared, o.scene, prepared.settings.time);

    std::error_code ec;
    fs::create_directories(o.out, ec);
    if (ec || !fs::is_directory(o.out))
        fail(o.out + ": cannot create the output folder" + (ec ? " (" + ec.message() + ")" : ""));
    const std::string report_path = (fs::path(o.out) / "report.json").string();
    const std::string heatmap_path = (fs::path(o.out) / "heatmap.png").string();
    const std::string csv_path = (fs::path(o.out) / "blocks.csv").string();

    // The requested frame: its stages, counters and heatmap; then each device's verdict.
    ProfileRequest request;
    request.settings = prepared.settings;
    request.frames = o.frames;
    request.warmup = 1;
    request.probes = probe_views(prepared);
    request.instance_probe = prepared.instance_probe;
    request.animation = prepared.animation;
    request.anim_seconds = prepared.anim_seconds;
    const ProfileResult run = profile_scene(prepared.scene, request);
    const HostInfo host = describe_host(host_ghz);
    const std::vector<DeviceVerdict> verdicts = judge_devices(prepared.scene, request, run, devices, host_ghz);

    write_heatmap_png(heatmap_path, make_heatmap(run.profile, run.width, run.height, field));
    write_blocks_csv(csv_path, run.profile);
    write_text_file(report_path, report_json(run, host, verdicts, heatmap_field_name(field)));
    std::string text = format_report(run, host, verdicts);
    std::fwrite(text.data(), 1, text.size(), stdout);
    std::printf("\nwrote %s, %s (%s per 8x8 block), %s\n", report_path.c_str(), heatmap_path.c_str(),
                heatmap_field_name(field), csv_path.c_str());
    return 0;
}

}  // namespace wc::app
