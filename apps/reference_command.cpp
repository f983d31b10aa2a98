// wetcloth reference / wetcloth compare: the reference renderer and the error metrics
// (engine/reference/reference.h, engine/image/image_compare.h).
#include "apps/commands.h"

#include "engine/core/error.h"
#include "engine/image/image_compare.h"
#include "engine/image/image_io.h"
#include "engine/pipeline/pipeline.h"
#include "engine/raster/raster.h"
#include "engine/reference/reference.h"
#include "engine/scene/scene.h"

#include <CLI/CLI.hpp>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>

namespace wc::app {

void add_reference_options(CLI::App& cmd, ReferenceOptions& o) {
    add_scene_options(cmd, o.scene);
    cmd.add_option("--time", o.time, "Wet animation time t (default: the scene's, else 0.3)");
    cmd.add_option("--spp", o.spp, "N: N x N stratified samples per pixel (1..64)")->capture_default_str();
    cmd.add_flag("--no-jitter", o.no_jitter, "Samples at the strata centres (N = 1: the pixel centre)");
    cmd.add_option("--out", o.out, "8-bit sRGB image (PNG)")->capture_default_str();
    cmd.add_option("--linear-out", o.linear_out, "Linear float image (EXR)");
}

void add_compare_options(CLI::App& cmd, CompareOptions& o) {
    cmd.add_option("a", o.a, "First image (PNG: sRGB; EXR: linear)")->required();
    cmd.add_option("b", o.b, "Second image, same size")->required();
    cmd.add_flag("--json", o.json, "Print one JSON object instead of NAME=VALUE pairs");
}

int run_reference(const ReferenceOptions& o) {
    if (o.time && (!std::isfinite(*o.time) || *o.time < 0.0)) fail("--time: time must be a finite number >= 0");
    if (o.spp < 1 || o.spp > 64) fail("--spp " + std::to_string(o.spp) + ": must be 1..64 (N x N samples)");
    check_frame_files(o.out, o.linear_out);
    // The scene options as every command reads them; the reference has one kernel path, no
    // probes and no quality options (it is the yardstick those are measured against).
    Prepared prepared = prepare(o.scene);
    const Scene& scene = prepared.scene;
    if (prepared.settings.mode == ShadingMode::Probe)
        fail("--mode probe: the reference renderer has analytic and wetmask modes only");
    ReferenceSettings settings;
    settings.width = prepared.settings.width;
    settings.height = prepared.settings.height;
    settings.threads = prepared.settings.threads;
    settings.mode = prepared.settings.mode;
    settings.time = o.time ? *o.time : scene.time.value_or(0.3);
    settings.samples_per_side = o.spp;
    settings.jitter = !o.no_jitter;

    Frame frame;
    const ReferenceStats stats = render_reference(scene, settings, frame);
    const std::string written = write_frame_files(frame, o.out, o.linear_out);
    std::printf("%s: %dx%d t=%g reference spp=%dx%d %.1f ms, samples=%llu hits=%llu",
                written.empty() ? "rendered (no file written)" : ("wrote " + written).c_str(), settings.width,
                settings.height, settings.time, o.spp, o.spp, stats.total_ms, (unsigned long long)stats.samples,
                (unsigned long long)stats.hits);
    if (stats.wet_material_hits > 0)
        std::printf(", wet %.4g%% of cloth samples",
                    100.0 * double(stats.wet_samples) / double(stats.wet_material_hits));
    // README "Rain": the streaks are a screen-space picture of motion blur, not geometry a ray
    // can hit; the reference measures the wet material, so it draws none.
    if (scene.rain.enabled) std::printf(" (rain-free: the reference draws no rain; compare against --no-rain)");
    std::printf("\n");
    return 0;
}

int run_compare(const CompareOptions& o) {
    const CompareImage a = load_compare_image(o.a);
    const CompareImage b = load_compare_image(o.b);
    const ImageMetrics m = compare_images(a, b);
    if (o.json)
        std::printf("%s\n", format_metrics_json(m, o.a, o.b).c_str());
    else
        std::printf("%s\n", format_metrics(m).c_str());
    return 0;
}

}  // namespace wc::app
