#include "apps/commands.h"
#include "apps/wet_options.h"

#include "engine/core/error.h"
#include "engine/gltf/gltf_loader.h"
#include "engine/image/image_io.h"
#include "engine/pipeline/pipeline.h"
#include "engine/probe/probe.h"
#include "engine/profile/profile.h"
#include "engine/raster/raster.h"
#include "engine/scene/scene.h"
#include "engine/video/video_writer.h"
#include "wetcloth/material/noise.h"
#include "wetcloth/material/wet_mask.h"

#include <CLI/CLI.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <sstream>
#include <unistd.h>

namespace wc::app {

void add_scene_options(CLI::App& command, SceneOptions& o) {
    command.add_option("scene", o.path, "glTF 2.0 scene (.gltf or .glb); none: the built-in scene");
    command.add_option("--size", o.size, "Image size WxH")->capture_default_str();
    command.add_option("--threads", o.threads, "Worker threads (0: all cores)")->capture_default_str();
    command
        .add_option("--mode", o.mode,
                    "Shading mode: analytic (spec), wetmask (debug view of M) or probe (reflection probes)")
        ->capture_default_str();
    command.add_option("--kernels", o.kernels, "Per-pixel kernels: simd (default) or reference (plain scalar spec)")
        ->capture_default_str();
    command.add_option("--grid", o.grid, "Built-in scene only: cloth grid quads per side (default 160)");
    command.add_option("--set", o.set, "Override a wet parameter, NAME=VALUE (vectors: a,b,c); repeatable");
    command.add_option("--wet", o.wet, "Make the named material wet (\"all\": every material); repeatable");
    command.add_option("--env", o.env,
                       "Probe mode: equirectangular HDR environment for the probe bake (default: a procedural sky)");
    command.add_option("--probe-size", o.probe_size,
                       "Probe mode: texels per cube face edge of the bake (4..2048, default 128)");
    command.add_flag("--fast-smith", o.fast_smith,
                     "Quality: the fast Smith-GGX visibility approximation (Hammon 2017)");
    command.add_flag("--mask-filter", o.mask_filter, "Quality: filter the print edge over the pixel footprint");
    command.add_flag("--static-per-vertex", o.static_per_vertex,
                     "Quality: the static term n01(F_a p)^f per vertex, interpolated (spec 2.2), not per pixel");
    command
        .add_option("--wet-rate", o.wet_rate, "Quality: evaluate the wet mask per pixel (1) or once per 2x2 quad (2)")
        ->capture_default_str();
    command
        .add_option("--env-brdf", o.env_brdf,
                    "Probe mode: environment BRDF, split-sum (table) or analytic (Karis 2014 mobile fit)")
        ->capture_default_str();
    command.add_option("--probe", o.probe_dir,
                       "Probe mode: load baked probes from this folder (wetcloth bake-probe) instead of baking");
    command.add_option("--animation", o.animation,
                       "Pose the scene by this glTF animation (name or index; wetcloth info lists them)");
    command.add_option("--anim-time", o.anim_time,
                       "Second of --animation to draw (clamped to its keys; default: its first key)");
    command.add_option("--rain", o.rain,
                       "Rain at DENSITY drops per m^3 (on, or overriding the scene's extras.rain density)");
    command.add_flag("--no-rain", o.no_rain, "No rain, whatever the scene's extras.rain says");
}

namespace {

// --animation and --anim-time: the scene posed at that second. A scene without its own camera
// is framed once in the rest pose, so the view stays still while the character moves.
void pose_prepared(Prepared& p, const SceneOptions& o) {
    if (o.anim_time && !std::isfinite(*o.anim_time)) fail("--anim-time must be a finite number of seconds");
    if (o.animation.empty()) {
        if (o.anim_time) fail("--anim-time needs --animation NAME|INDEX (wetcloth info lists them)");
        return;
    }
    p.animation = find_animation(p.scene, o.animation);
    p.anim_seconds = o.anim_time.value_or(p.scene.animations[size_t(p.animation)].start);
    if (!p.scene.camera.present) {
        p.scene.camera = frame_scene_bounds(p.scene, float(p.settings.width) / float(p.settings.height));
        p.scene.camera.present = true;
    }
    pose_scene(p.scene, p.animation, p.anim_seconds, p.settings.kernels == KernelPath::Reference);
}

// --rain and --no-rain over the scene's extras.rain.
void apply_rain_options(Scene& scene, const SceneOptions& o) {
    if (o.rain && o.no_rain) fail("--rain and --no-rain: give one of them");
    if (o.no_rain) scene.rain.enabled = false;
    if (!o.rain) return;
    RainParams rain = scene.rain;
    rain.enabled = true;
    rain.density = *o.rain;
    // The same ranges as extras.rain (the scene's other keys passed them when it loaded).
    if (const std::string problem = rain_params_problem(rain); !problem.empty()) {
        char text[64];
        std::snprintf(text, sizeof text, "%g", *o.rain);
        fail(std::string("--rain ") + text + " (drops per m^3): " + problem);
    }
    scene.rain = rain;
}

void parse_size(const std::string& text, int& width, int& height) {
    int w = 0, h = 0;
    char x = 0, extra = 0;
    if (std::sscanf(text.c_str(), "%d%c%d%c", &w, &x, &h, &extra) != 3 || (x != 'x' && x != 'X'))
        fail("--size " + text + ": expected WxH, e.g. 1280x720");
    if (w < 1 || h < 1 || w > kMaxImageSide || h > kMaxImageSide)
        fail("--size " + text + ": each side must be 1.." + std::to_string(kMaxImageSide));
    width = w;
    height = h;
}

void apply_quality_options(const SceneOptions& o, RenderSettings& settings) {
    settings.quality.fast_smith = o.fast_smith;
    settings.quality.mask_filter = o.mask_filter;
    if (o.wet_rate != 1 && o.wet_rate != 2) fail("--wet-rate " + std::to_string(o.wet_rate) + ": expected 1 or 2");
    settings.wet_shading_rate = o.wet_rate;
    settings.static_per_vertex = o.static_per_vertex;
    if (o.static_per_vertex && o.wet_rate != 1)
        fail("--static-per-vertex applies to the per-pixel mask only (--wet-rate 1)");
    if (o.env_brdf == "split-sum")
        settings.env_brdf = EnvBrdfMode::SplitSum;
    else if (o.env_brdf == "analytic")
        settings.env_brdf = EnvBrdfMode::Analytic;
    else
        fail("--env-brdf " + o.env_brdf + ": expected split-sum or analytic");
}

// --env, --probe-size and --probe apply to probe mode only; --probe loads what those would bake.
void check_probe_options(const SceneOptions& o, ShadingMode mode) {
    const char* given = !o.env.empty()         ? "--env"
                        : o.probe_size         ? "--probe-size"
                        : !o.probe_dir.empty() ? "--probe"
                                               : nullptr;
    if (given && mode != ShadingMode::Probe) fail(std::string(given) + " applies to --mode probe only");
    if (!o.probe_dir.empty() && (!o.env.empty() || o.probe_size))
        fail(std::string("--probe ") + o.probe_dir + ": loads baked probes, so " +
             (o.env.empty() ? "--probe-size" : "--env") + " does not apply");
    if (o.probe_size && (*o.probe_size < 4 || *o.probe_size > 2048))
        fail("--probe-size " + std::to_string(*o.probe_size) + ": must be 4..2048 texels per face edge");
}

Environment probe_environment(const SceneOptions& o) {
    return o.env.empty() ? Environment::procedural_sky() : Environment::load_equirect(o.env);
}

std::string mib(size_t bytes) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.2f", double(bytes) / (1024.0 * 1024.0));
    return buf;
}

// One line per probe: name, position, size, levels, bake time, memory.
std::string probe_line(const BakedProbe& probe) {
    const glm::vec3 p = probe.spec.box.position;
    const int size = probe.specular.levels.empty() ? 0 : probe.specular.levels[0].size;
    char buf[512];
    std::snprintf(buf, sizeof buf, "probe '%s' at (%.4g, %.4g, %.4g): %dx%d x 6 faces, %d levels, bake %.1f ms, %s MiB",
                  probe.spec.name.c_str(), double(p.x), double(p.y), double(p.z), size, size,
                  int(probe.specular.levels.size()), probe.bake_ms, mib(probe.bytes()).c_str());
    return buf;
}

}  // namespace

// Probe mode: bakes the probes plan_probes picks for the frame's camera (at `time`), or loads
// --probe DIR and assigns each visible wet instance the loaded probe whose box holds its centre
// (else the nearest), as plan_probes does with glTF probe nodes.
void setup_probes(Prepared& p, const SceneOptions& o, double time) {
    if (p.settings.mode != ShadingMode::Probe) return;
    const FrameSetup setup = make_frame_setup(p.scene, p.settings.width, p.settings.height);
    if (!o.probe_dir.empty()) {
        p.probes = load_probes(o.probe_dir);
        std::vector<ProbeBox> boxes;
        for (const BakedProbe& probe : p.probes) boxes.push_back(probe.spec.box);
        p.instance_probe = assign_probes(p.scene, setup.view_proj, boxes);
        return;
    }
    const Environment environment = probe_environment(o);
    const ProbePlan plan = plan_probes(p.scene, setup.view_proj);
    p.instance_probe = plan.instance_probe;
    if (plan.probes.empty()) return;
    ProbeBaker baker(p.scene, environment);
    BakeSettings bake;
    bake.size = o.probe_size.value_or(bake.size);
    bake.time = time;
    bake.threads = p.settings.threads;
    for (const ProbeSpec& spec : plan.probes) p.probes.push_back(baker.bake(spec, bake));
}

void attach_probes(const Prepared& p, Renderer& renderer) {
    if (p.settings.mode != ShadingMode::Probe) return;
    std::vector<ProbeView> views = probe_views(p);
    std::vector<int> assignment = p.instance_probe;
    assignment.resize(p.scene.instances.size(), -1);
    renderer.set_probes(std::move(views), std::move(assignment));
}

Prepared prepare(const SceneOptions& o) {
    Prepared p;
    parse_size(o.size, p.settings.width, p.settings.height);
    if (o.threads < 0) fail("--threads must be >= 0");
    p.settings.threads = o.threads;
    if (!parse_shading_mode(o.mode, p.settings.mode))
        fail("--mode " + o.mode + ": expected analytic, wetmask or probe");
    if (!parse_kernel_path(o.kernels, p.settings.kernels))
        fail("--kernels " + o.kernels + ": expected simd or reference");
    check_probe_options(o, p.settings.mode);
    apply_quality_options(o, p.settings);
    if (!o.env.empty()) {
        std::error_code ec;
        if (!std::filesystem::is_regular_file(o.env, ec)) fail(o.env + ": no such file (--env)");
    }
    if (o.grid && !o.path.empty()) fail("--grid applies to the built-in scene only, not to " + o.path);
    p.scene = o.path.empty() ? make_default_scene(o.grid.value_or(kDefaultClothQuads)) : load_gltf(o.path);
    make_materials_wet(p.scene, o.wet);
    apply_wet_overrides(p.scene, o.set);
    p.settings.time = p.scene.time.value_or(0.3);
    apply_rain_options(p.scene, o);
    pose_prepared(p, o);
    // A posed scene's rain falls on the animation's clock (README "Rain").
    if (p.animation >= 0) p.settings.rain_seconds = p.anim_seconds;
    return p;
}

void ensure_parent_folder(const std::string& file) {
    std::filesystem::path parent = std::filesystem::path(file).parent_path();
    std::error_code ec;
    if (!parent.empty()) std::filesystem::create_directories(parent, ec);
    if (ec) fail(file + ": cannot create folder " + parent.string() + " (" + ec.message() + ")");
}

void check_frame_files(const std::string& srgb_path, const std::string& linear_path) {
    if (!srgb_path.empty()) check_image_path(srgb_path);
    if (!linear_path.empty()) check_image_path(linear_path);
    if (!srgb_path.empty() && !linear_path.empty()) {
        std::error_code ec1, ec2;
        if (std::filesystem::weakly_canonical(srgb_path, ec1) == std::filesystem::weakly_canonical(linear_path, ec2))
            fail("--out and --linear-out name the same file " + srgb_path);
    }
}

// Both files are staged and renamed into place only once both are written.
std::string write_frame_files(const Frame& frame, const std::string& srgb_path, const std::string& linear_path) {
    std::vector<std::unique_ptr<StagedImage>> staged;
    std::string written;
    for (const std::string* path : {&srgb_path, &linear_path}) {
        if (path->empty()) continue;
        ensure_parent_folder(*path);
        staged.push_back(std::make_unique<StagedImage>(*path));
        if (path == &srgb_path)
            staged.back()->write_srgb(frame);
        else
            staged.back()->write_linear(frame);
        written += (written.empty() ? "" : ", ") + *path;
    }
    for (auto& image : staged) image->commit();
    return written;
}

std::vector<ProbeView> probe_views(const Prepared& p) {
    std::vector<ProbeView> views;
    for (const BakedProbe& probe : p.probes) views.push_back(probe.view(p.settings.env_brdf));
    return views;
}

namespace {

void check_time(const char* option, double t) {
    if (!std::isfinite(t) || t < 0.0) fail(std::string(option) + ": time must be a finite number >= 0");
}

std::string summary(const Frame& f, double t, double ms) {
    const FrameCounters& c = f.counters;
    std::ostringstream s;
    s << f.width << "x" << f.height << " t=" << t << " " << ms << " ms, " << c.triangles_in << " triangles, "
      << c.shaded_pixels << " shaded px";
    if (c.wet_material_pixels > 0)
        s << ", wet " << (100.0 * double(c.wet_pixels) / double(c.wet_material_pixels)) << "% of cloth px";
    return s.str();
}

}  // namespace

void add_render_options(CLI::App& command, RenderOptions& o) {
    add_scene_options(command, o.scene);
    command.add_option("--time", o.time, "Wet animation time t (default: the scene's, else 0.3)");
    command.add_option("--out", o.out, "8-bit sRGB image (PNG)")->capture_default_str();
    command.add_option("--linear-out", o.linear_out, "Linear float image (EXR)");
}

int run_render(const RenderOptions& o) {
    if (o.time) check_time("--time", *o.time);
    // Refuse unwritable outputs before any work or any folder is made.
    check_frame_files(o.out, o.linear_out);
    Prepared p = prepare(o.scene);
    if (o.time) p.settings.time = *o.time;
    setup_probes(p, o.scene, p.settings.time);
    Renderer renderer(p.scene);
    attach_probes(p, renderer);
    for (const BakedProbe& probe : p.probes) std::printf("%s\n", probe_line(probe).c_str());
    Frame frame;
    // The float framebuffer only when the linear image is asked for; else the tiles write 8-bit.
    p.settings.output = o.linear_out.empty() ? FrameOutput::Srgb8 : FrameOutput::Linear;
    auto start = std::chrono::steady_clock::now();
    renderer.render(p.settings, frame);
    double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    const std::string written = write_frame_files(frame, o.out, o.linear_out);
    std::printf("%s: %s\n", written.empty() ? "rendered (no file written)" : ("wrote " + written).c_str(),
                summary(frame, p.settings.time, ms).c_str());
    return 0;
}

void add_animate_options(CLI::App& command, AnimateOptions& o) {
    add_scene_options(command, o.scene);
    command.add_option("--from", o.from, "Time of the first frame")->required();
    command.add_option("--to", o.to, "Time of the last frame")->required();
    command.add_option("--frames", o.frames, "Number of frames in the whole sequence")->required();
    command.add_option("--out-dir", o.out_dir, "Folder for frame_NNNN.png (needed unless --video is given)");
    command.add_option("--video", o.video,
                       "Also (or, without --out-dir, only) encode the frames into this video "
                       "(.mp4, .mov or .mkv; H.264, else MPEG-4)");
    command.add_option("--fps", o.fps, "With --video: frames per second (1..240, default 24)");
    command.add_option("--video-codec", o.video_codec, "With --video: auto (H.264 if the build has it), h264 or mpeg4")
        ->capture_default_str();
    command.add_option("--first", o.first, "First frame index to render (sharding)");
    command.add_option("--last", o.last, "Last frame index to render, inclusive (sharding)");
    command.add_option("--anim-from", o.anim_from,
                       "With --animation: its second at the first frame (default: its first key)");
    command.add_option("--anim-to", o.anim_to,
                       "With --animation: its second at the last frame (default: its last key); past the last "
                       "key it loops");
}

namespace {

// Frame i of `frames` spread evenly from `from` to `to` (both included; one frame: `from`).
double sequence_value(double from, double to, int i, int frames) {
    return frames == 1 ? from : from + (to - from) * double(i) / double(frames - 1);
}

// The animation clock of frame i of `frames`: --anim-from to --anim-to linearly, wrapped into
// the animation's [first key, last key] past its end, so a walk cycle keeps walking.
double anim_seconds_at(const Animation& a, double from, double to, int i, int frames) {
    const double s = sequence_value(from, to, i, frames);
    if (s <= a.end || !(a.duration() > 0.0)) return s;
    return a.start + std::fmod(s - a.start, a.duration());
}

}  // namespace

int run_animate(const AnimateOptions& o) {
    check_time("--from", o.from);
    check_time("--to", o.to);
    if (o.frames < 1) fail("--frames must be >= 1");
    int first = o.first.value_or(0), last = o.last.value_or(o.frames - 1);
    if (first < 0 || last >= o.frames || first > last)
        fail("--first/--last: need 0 <= first <= last < frames (" + std::to_string(o.frames) + ")");
    if (o.scene.anim_time) fail("--anim-time: animate takes --anim-from and --anim-to");
    if ((o.anim_from || o.anim_to) && o.scene.animation.empty())
        fail("--anim-from/--anim-to need --animation NAME|INDEX (wetcloth info lists them)");
    for (const auto& [name, value] : {std::pair{"--anim-from", o.anim_from}, std::pair{"--anim-to", o.anim_to}})
        if (value && !std::isfinite(*value)) fail(std::string(name) + " must be a finite number of seconds");
    if (o.out_dir.empty() && o.video.empty()) fail("animate needs --out-dir DIR (PNG frames), --video FILE, or both");
    VideoSettings video_settings;
    if (o.video.empty() && (o.fps || o.video_codec != "auto"))
        fail(std::string(o.fps ? "--fps" : "--video-codec") + " applies to --video only");
    if (!parse_video_codec(o.video_codec, video_settings.codec))
        fail("--video-codec " + o.video_codec + ": expected auto, h264 or mpeg4");
    video_settings.fps = o.fps.value_or(video_settings.fps);
    if (o.fps && (*o.fps < 1 || *o.fps > 240)) fail("--fps " + std::to_string(*o.fps) + ": must be 1..240");
    if (!o.video.empty())
        if (const std::string problem = check_video_path(o.video); !problem.empty()) fail(o.video + ": " + problem);
    Prepared p = prepare(o.scene);
    // The video is opened (staged) before any frame is drawn, so a bad path or a missing
    // encoder stops the command at once; it lands in place only when every frame is in.
    std::unique_ptr<VideoWriter> video;
    if (!o.video.empty()) {
        video_settings.width = p.settings.width;
        video_settings.height = p.settings.height;
        ensure_parent_folder(o.video);
        video = std::make_unique<VideoWriter>(o.video, video_settings);
    }
    const Animation* animation = p.animation >= 0 ? &p.scene.animations[size_t(p.animation)] : nullptr;
    const double anim_from = o.anim_from.value_or(animation ? animation->start : 0.0);
    const double anim_to = o.anim_to.value_or(animation ? animation->end : 0.0);
    const bool kernels_ref = p.settings.kernels == KernelPath::Reference;
    if (animation)
        pose_scene(p.scene, p.animation, anim_seconds_at(*animation, anim_from, anim_to, first, o.frames), kernels_ref);
    if (!o.out_dir.empty()) {
        std::error_code ec;
        std::filesystem::create_directories(o.out_dir, ec);
        if (ec) fail(o.out_dir + ": cannot create folder (" + ec.message() + ")");
    }
    // Probes are baked once, at the first frame's time and pose.
    setup_probes(p, o.scene, sequence_value(o.from, o.to, first, o.frames));
    Renderer renderer(p.scene);
    attach_probes(p, renderer);
    Frame frame;
    bool tty = ::isatty(STDERR_FILENO);
    int count = last - first + 1;
    p.settings.output = FrameOutput::Srgb8;  // PNG frames: the tiles write the 8-bit image
    for (int i = first; i <= last; ++i) {
        double t = sequence_value(o.from, o.to, i, o.frames);
        p.settings.time = t;
        if (animation)
            pose_scene(p.scene, p.animation, anim_seconds_at(*animation, anim_from, anim_to, i, o.frames), kernels_ref);
        // The rain's clock: the animation's seconds, not wrapped (the rain keeps falling), else t.
        p.settings.rain_seconds = animation ? sequence_value(anim_from, anim_to, i, o.frames) : t;
        renderer.render(p.settings, frame);
        if (!o.out_dir.empty()) {
            char name[32];
            std::snprintf(name, sizeof name, "frame_%04d.png", i);
            write_srgb_image((std::filesystem::path(o.out_dir) / name).string(), frame);
        }
        if (video) video->add_frame(frame.srgb8.data(), frame.width, frame.height);
        int done = i - first + 1;
        if (tty) {
            const int width = 30;
            int filled = done * width / count;
            std::fprintf(stderr, "\r[%s%s] %d/%d frames  t=%.3f", std::string(filled, '#').c_str(),
                         std::string(width - filled, '.').c_str(), done, count, t);
            std::fflush(stderr);
        }
    }
    if (tty) std::fprintf(stderr, "\n");
    if (video) {
        video->finish();
        const bool h264 = video->encoder_name() == "libx264";
        std::printf("wrote %s: %d frames %dx%d at %d fps, %s (%s)\n", o.video.c_str(), video->frames(),
                    video_settings.width, video_settings.height, video_settings.fps, h264 ? "H.264" : "MPEG-4 part 2",
                    video->encoder_name().c_str());
    }
    if (!o.out_dir.empty())
        std::printf("wrote %d frames (%d..%d of %d) to %s\n", count, first, last, o.frames, o.out_dir.c_str());
    return 0;
}

void add_bench_options(CLI::App& command, BenchOptions& o) {
    add_scene_options(command, o.scene);
    command.add_option("--time", o.time, "Wet animation time t (default: the scene's, else 0.3)");
    command.add_option("--frames", o.frames, "Timed frames")->capture_default_str();
    command.add_option("--warmup", o.warmup, "Untimed frames first")->capture_default_str();
    command.add_flag("--stages", o.stages, "Also print per-stage medians");
}

int run_bench(const BenchOptions& o) {
    if (o.time) check_time("--time", *o.time);
    if (o.frames < 1) fail("--frames must be >= 1");
    if (o.warmup < 0) fail("--warmup must be >= 0");
    Prepared p = prepare(o.scene);
    if (o.time) p.settings.time = *o.time;
    setup_probes(p, o.scene, p.settings.time);  // not timed: a frame samples baked probes
    Renderer renderer(p.scene);
    attach_probes(p, renderer);
    Frame frame;
    // A frame ends in its finished 8-bit sRGB image, as the peer's ends in its RGBA8 target.
    p.settings.output = FrameOutput::Srgb8;
    for (int i = 0; i < o.warmup; ++i) renderer.render(p.settings, frame);
    // A frame is timed as the peer times it: from its start to the finished 8-bit framebuffer
    // (scene loading and file output excluded).
    std::vector<double> ms, pose_ms, skin_ms;
    std::vector<FrameTimings> stages;
    PoseTimings pose;
    for (int i = 0; i < o.frames; ++i) {
        auto start = std::chrono::steady_clock::now();
        // A posed scene is posed again in every timed frame, as an animation's frames are.
        if (p.animation >= 0) {
            pose = pose_scene(p.scene, p.animation, p.anim_seconds, p.settings.kernels == KernelPath::Reference);
            pose_ms.push_back(pose.nodes_ms + pose.skinning_ms);
            skin_ms.push_back(pose.skinning_ms);
        }
        renderer.render(p.settings, frame);
        ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count());
        stages.push_back(frame.timings);
    }
    std::vector<double> sorted = ms;
    std::sort(sorted.begin(), sorted.end());
    double median = sorted.size() % 2 ? sorted[sorted.size() / 2]
                                      : 0.5 * (sorted[sorted.size() / 2 - 1] + sorted[sorted.size() / 2]);
    const FrameCounters& c = frame.counters;
    std::printf("median_ms=%.3f min_ms=%.3f frames=%d threads=%d size=%dx%d mode=%s kernels=%s triangles=%llu "
                "shaded_px=%llu ns_per_shaded_px=%.2f frame_ends=srgb8\n",
                median, sorted.front(), o.frames, p.settings.threads, p.settings.width, p.settings.height,
                shading_mode_name(p.settings.mode), kernel_path_name(p.settings.kernels),
                (unsigned long long)c.triangles_in, (unsigned long long)c.shaded_pixels,
                median * 1e6 / double(std::max<uint64_t>(1, c.shaded_pixels)));
    if (p.animation >= 0) {
        const double pose_median = median_of(pose_ms);
        const double skin_median = median_of(skin_ms);
        const double per_vertex = pose.skinned_vertices ? 1e6 / double(pose.skinned_vertices) : 0.0;
        std::printf("pose_ms=%.4f skinning_ms=%.4f skinned_vertices=%llu ns_per_skinned_vertex=%.2f "
                    "ns_per_vertex_with_nodes=%.2f (one thread, medians)\n",
                    pose_median, skin_median, (unsigned long long)pose.skinned_vertices, skin_median * per_vertex,
                    pose_median * per_vertex);
    }
    if (renderer.rain_stats().enabled) {
        const RainStats& r = renderer.rain_stats();
        std::printf("rain_streaks_generated=%llu rain_streaks_drawn=%llu rain_bin_entries=%llu rain_pixels=%llu "
                    "rain_generate_ms=%.3f rain_blend_thread_ms=%.3f (last frame)\n",
                    (unsigned long long)r.generated, (unsigned long long)r.drawn, (unsigned long long)r.bin_entries,
                    (unsigned long long)r.pixels, r.generate_ms, r.blend_thread_ms);
    }
    if (o.stages) {
        // Per-stage medians over the timed frames.
        auto med = [&](double FrameTimings::*field) {
            std::vector<double> v;
            v.reserve(stages.size());
            for (const FrameTimings& t : stages) v.push_back(t.*field);
            std::sort(v.begin(), v.end());
            return v[v.size() / 2];
        };
        std::printf("stages_ms vertex=%.3f setup_bin=%.3f merge=%.3f tiles=%.3f | thread_ms raster=%.3f gather=%.3f "
                    "shade=%.3f write=%.3f\n",
                    med(&FrameTimings::vertex_ms), med(&FrameTimings::setup_bin_ms), med(&FrameTimings::merge_ms),
                    med(&FrameTimings::tiles_ms), med(&FrameTimings::raster_thread_ms),
                    med(&FrameTimings::gather_thread_ms), med(&FrameTimings::shade_thread_ms),
                    med(&FrameTimings::write_thread_ms));
    }
    return 0;
}

namespace {

// Splits one CSV line into fields; returns false on a malformed number or a wrong field count
// (an empty field, trailing commas included, is malformed).
bool parse_csv_numbers(const std::string& line, double* values, int expected) {
    if (std::count(line.begin(), line.end(), ',') != expected - 1) return false;
    std::istringstream s(line);
    std::string field;
    int n = 0;
    while (std::getline(s, field, ',')) {
        if (n == expected) return false;
        char* end = nullptr;
        const char* begin = field.c_str();
        while (*begin == ' ') ++begin;
        values[n] = std::strtod(begin, &end);
        while (*end == ' ' || *end == '\r') ++end;
        if (end == begin || *end != '\0' || !std::isfinite(values[n])) return false;
        ++n;
    }
    return n == expected;
}

}  // namespace

void add_eval_options(CLI::App& command, EvalOptions& o) {
    command.add_option("--set", o.set, "Override a wet parameter, NAME=VALUE (vectors: a,b,c)");
    command.add_option("--precision", o.precision, "float (the renderer's path) or double (reference)")
        ->check(CLI::IsMember({"float", "double"}))
        ->capture_default_str();
}

int run_eval(const EvalOptions& o) {
    WetParams params;
    for (const std::string& a : o.set) {
        size_t eq = a.find('=');
        if (eq == std::string::npos) fail("--set " + a + ": expected NAME=VALUE");
        std::string problem = set_wet_param(params, a.substr(0, eq), a.substr(eq + 1));
        if (!problem.empty()) fail("--set " + a + ": " + problem);
    }
    bool use_double = o.precision == "double";
    std::string line;
    if (!std::getline(std::cin, line)) fail("stdin: empty input, expected the header u,v,x,y,z,t");
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line != "u,v,x,y,z,t") fail("stdin line 1: expected the header u,v,x,y,z,t, got '" + line + "'");
    std::vector<std::array<double, 6>> points;
    for (int number = 2; std::getline(std::cin, line); ++number) {
        if (line.empty() || line == "\r") continue;
        std::array<double, 6> p{};
        if (!parse_csv_numbers(line, p.data(), 6))
            fail("stdin line " + std::to_string(number) + ": expected 6 finite numbers u,v,x,y,z,t");
        if (p[5] < 0.0) fail("stdin line " + std::to_string(number) + ": time t must be >= 0");
        points.push_back(p);
    }
    std::string out = "u,v,x,y,z,t,noise3,D,moving,static,w,M\n";
    char buf[512];
    for (const auto& q : points) {
        double noise, D, moving, stat, w, M;
        if (use_double) {
            noise = noise3_double(q[2], q[3], q[4]);
            D = mask_D_double(params, q[0], q[1]);
            moving = moving_term_double(params, q[5], q[2], q[3], q[4]);
            stat = static_term_double(params, q[2], q[3], q[4]);
            w = (q[5] + moving) - stat;
            M = mask_M_double(D, w);
        } else {
            glm::vec3 p{float(q[2]), float(q[3]), float(q[4])};
            noise = noise3(p.x, p.y, p.z);
            float Df = mask_D(params, glm::vec2(float(q[0]), float(q[1])));
            WetFrame frame = make_wet_frame(params, q[5]);
            float mf = moving_term(params, frame, p), sf = static_term(params, p);
            float wf = mask_threshold(frame.time, mf, sf);
            D = Df, moving = mf, stat = sf, w = wf, M = mask_M(Df, wf);
        }
        std::snprintf(buf, sizeof buf, "%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g\n", q[0], q[1],
                      q[2], q[3], q[4], q[5], noise, D, moving, stat, w, M);
        out += buf;
    }
    std::fwrite(out.data(), 1, out.size(), stdout);
    return 0;
}

void add_bake_probe_options(CLI::App& command, BakeProbeOptions& o) {
    add_scene_options(command, o.scene);
    command.add_option("--out", o.out, "Folder for probes.json and probe<i>/ (probe.json, level<L>_<face>.exr)")
        ->required();
    command.add_option(
        "--time", o.time,
        "Wet animation time at which the bake evaluates the wet material (default: the scene's, else 0.3)");
}

int run_bake_probe(const BakeProbeOptions& o) {
    if (o.time) check_time("--time", *o.time);
    if (!o.scene.probe_dir.empty())
        fail("--probe " + o.scene.probe_dir + ": bake-probe bakes probes (--out DIR), it loads none");
    if (o.out.empty()) fail("--out: the output folder name is empty");
    {
        std::error_code ec;
        if (std::filesystem::exists(o.out, ec) && !std::filesystem::is_directory(o.out, ec))
            fail(o.out + ": is a file, not a folder (--out)");
    }
    SceneOptions scene_options = o.scene;
    scene_options.mode = "probe";  // bake-probe is probe mode's first half, whatever --mode says
    Prepared p = prepare(scene_options);
    if (o.time) p.settings.time = *o.time;
    const auto start = std::chrono::steady_clock::now();
    setup_probes(p, scene_options, p.settings.time);
    const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    save_probes(o.out, p.probes);
    size_t bytes = 0;
    for (const BakedProbe& probe : p.probes) {
        std::printf("%s\n", probe_line(probe).c_str());
        bytes += probe.bytes();
    }
    std::printf("wrote %zu probe(s) to %s: t=%g, %s, %.1f ms in all, %s MiB%s\n", p.probes.size(), o.out.c_str(),
                p.settings.time, o.scene.env.empty() ? "procedural sky" : o.scene.env.c_str(), ms, mib(bytes).c_str(),
                p.probes.empty() ? " (no visible wet instance)" : "");
    return 0;
}

}  // namespace wc::app
