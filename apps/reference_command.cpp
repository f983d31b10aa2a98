// wetcloth reference / wetcloth compare: the reference renderer and the error metrics
// (engine/reference.h, engine/image_compare.h).
#include "apps/commands.h"

#include "engine/error.h"
#include "engine/image_compare.h"
#include "engine/image_io.h"
#include "engine/pipeline.h"
#include "engine/raster.h"
#include "engine/reference.h"
#include "engine/scene.h"

#include <CLI/CLI.hpp>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>

namespace wc::app {

namespace {

void parse_reference_size(const std::string& text, int& width, int& height) {
    int w = 0, h = 0;
    char x = 0, extra = 0;
    if (std::sscanf(text.c_str(), "%d%c%d%c", &w, &x, &h, &extra) != 3 || (x != 'x' && x != 'X'))
        fail("--size " + text + ": expected WxH, e.g. 1280x720");
    if (w < 1 || h < 1 || w > kMaxImageSide || h > kMaxImageSide)
        fail("--size " + text + ": each side must be 1.." + std::to_string(kMaxImageSide));
    width = w;
    height = h;
}

void make_parent_folder(const std::string& file) {
    std::filesystem::path parent = std::filesystem::path(file).parent_path();
    std::error_code ec;
    if (!parent.empty()) std::filesystem::create_directories(parent, ec);
    if (ec) fail(file + ": cannot create folder " + parent.string() + " (" + ec.message() + ")");
}

}  // namespace

void add_reference_command(CLI::App& app, ReferenceOptions& o) {
    CLI::App* cmd = app.add_subcommand(
        "reference", "Render the reference image: ray cast (Embree), double precision, N x N samples per pixel");
    add_scene_options(*cmd, o.scene);
    cmd->add_option("--time", o.time, "Wet animation time t (default: the scene's, else 0.3)");
    cmd->add_option("--spp", o.spp, "N: N x N stratified samples per pixel (1..64)")->capture_default_str();
    cmd->add_flag("--no-jitter", o.no_jitter, "Samples at the strata centres (N = 1: the pixel centre)");
    cmd->add_option("--out", o.out, "8-bit sRGB image (PNG)")->capture_default_str();
    cmd->add_option("--linear-out", o.linear_out, "Linear float image (EXR)");
    o.command = cmd;
}

void add_compare_command(CLI::App& app, CompareOptions& o) {
    CLI::App* cmd = app.add_subcommand(
        "compare", "Error metrics between two images: rms, psnr (8-bit sRGB, peak 255), max, ssim");
    cmd->add_option("a", o.a, "First image (PNG: sRGB; EXR: linear)")->required();
    cmd->add_option("b", o.b, "Second image, same size")->required();
    cmd->add_flag("--json", o.json, "Print one JSON object instead of NAME=VALUE pairs");
    o.command = cmd;
}

int run_reference(const ReferenceOptions& o) {
    if (o.time && (!std::isfinite(*o.time) || *o.time < 0.0)) fail("--time: time must be a finite number >= 0");
    if (o.spp < 1 || o.spp > 64) fail("--spp " + std::to_string(o.spp) + ": must be 1..64 (N x N samples)");
    if (!o.out.empty()) check_image_path(o.out);
    if (!o.linear_out.empty()) check_image_path(o.linear_out);
    if (!o.out.empty() && !o.linear_out.empty()) {
        std::error_code ec1, ec2;
        if (std::filesystem::weakly_canonical(o.out, ec1) == std::filesystem::weakly_canonical(o.linear_out, ec2))
            fail("--out and --linear-out name the same file " + o.out);
    }
    ReferenceSettings settings;
    parse_reference_size(o.scene.size, settings.width, settings.height);
    if (o.scene.threads < 0) fail("--threads must be >= 0");
    settings.threads = o.scene.threads;
    if (!parse_shading_mode(o.scene.mode, settings.mode)) fail("--mode " + o.scene.mode + ": expected analytic or wetmask");
    if (settings.mode == ShadingMode::Probe)
        fail("--mode probe: the reference renderer has analytic and wetmask modes only");
    KernelPath kernels;  // accepted for a common command line; the reference has one path
    if (!parse_kernel_path(o.scene.kernels, kernels)) fail("--kernels " + o.scene.kernels + ": expected simd or reference");
    if (o.scene.grid && !o.scene.path.empty()) fail("--grid applies to the built-in scene only, not to " + o.scene.path);
    Scene scene = o.scene.path.empty() ? make_default_scene(o.scene.grid.value_or(kDefaultClothQuads))
                                       : load_gltf(o.scene.path);
    make_materials_wet(scene, o.scene.wet);
    apply_wet_overrides(scene, o.scene.set);
    settings.time = o.time ? *o.time : scene.time.value_or(0.3);
    settings.samples_per_side = o.spp;
    settings.jitter = !o.no_jitter;

    Frame frame;
    const ReferenceStats stats = render_reference(scene, settings, frame);
    std::vector<std::unique_ptr<StagedImage>> staged;
    std::string written;
    for (const std::string* path : {&o.out, &o.linear_out}) {
        if (path->empty()) continue;
        make_parent_folder(*path);
        staged.push_back(std::make_unique<StagedImage>(*path));
        if (path == &o.out)
            staged.back()->write_srgb(frame);
        else
            staged.back()->write_linear(frame);
        written += (written.empty() ? "" : ", ") + *path;
    }
    for (auto& image : staged) image->commit();
    std::printf("%s: %dx%d t=%g reference spp=%dx%d %.1f ms, samples=%llu hits=%llu",
                written.empty() ? "rendered (no file written)" : ("wrote " + written).c_str(), settings.width,
                settings.height, settings.time, o.spp, o.spp, stats.total_ms, (unsigned long long)stats.samples,
                (unsigned long long)stats.hits);
    if (stats.wet_material_hits > 0)
        std::printf(", wet %.4g%% of cloth samples", 100.0 * double(stats.wet_samples) / double(stats.wet_material_hits));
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
