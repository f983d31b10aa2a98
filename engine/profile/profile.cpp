// Frame profiling: the stages of a frame in wall time, and the median of several profiled
// frames (engine/profile/profile.h).
#include "engine/profile/profile.h"

#include "engine/core/error.h"
#include "engine/image/image_io.h"
#include "engine/profile/host.h"
#include "wetcloth/material/simd_target.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <optional>

namespace wc {

double median_of(std::vector<double> v) {
    if (v.empty()) return 0.0;
    std::sort(v.begin(), v.end());
    size_t n = v.size();
    return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

std::vector<StageCost> frame_stages(const Frame& frame, const RainStats* rain) {
    const FrameTimings& t = frame.timings;
    const FrameProfile& p = frame.profile;
    const bool rained = rain && rain->enabled;
    const double rain_thread_ms = rained ? rain->blend_thread_ms : 0.0;
    const double rain_generate_ms = rained ? rain->generate_ms : 0.0;
    const double thread_sum = t.raster_thread_ms + t.gather_thread_ms + t.shade_thread_ms + t.write_thread_ms +
                              rain_thread_ms + t.profile_thread_ms;
    // Thread-ms of the tile stage -> its wall time.
    const double scale = thread_sum > 0.0 ? t.tiles_ms / thread_sum : 0.0;
    std::vector<StageCost> s;
    s.push_back({"vertex", "wall", t.vertex_ms});
    s.push_back({"clip+setup+bin", "wall, parallel chunks", t.setup_bin_ms});
    s.push_back({"bin merge", "wall; its prefix on one thread", t.merge_ms, t.merge_serial_ms});
    s.push_back({"raster+depth", "tiles; one fused kernel: coverage and depth test are not timed apart",
                 t.raster_thread_ms * scale});
    s.push_back({"interpolation", "tiles; visible pixels, and helper lanes where a material reads derivatives",
                 t.gather_thread_ms * scale});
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
        if (!small_rest) s.push_back({"shading rest", "tiles; shade_thread_ms not in the parts", rest * scale});
    } else {
        s.push_back(
            {"shading", "tiles; not split (the pipeline gave no FrameProfile parts)", t.shade_thread_ms * scale});
    }
    if (rained) {
        const double ms = rain_generate_ms + rain_thread_ms * scale;
        char note[320];
        std::snprintf(note, sizeof note,
                      "generation (parallel over cell layers) + binning (one thread), then tile blending: %llu "
                      "streaks generated, %llu drawn, %llu pixels blended; %.1f ns wall per streak generated, %.2f "
                      "thread-ns per pixel blended",
                      (unsigned long long)rain->generated, (unsigned long long)rain->drawn,
                      (unsigned long long)rain->pixels,
                      rain->generated ? rain_generate_ms * 1e6 / double(rain->generated) : 0.0,
                      rain->pixels ? rain_thread_ms * 1e6 / double(rain->pixels) : 0.0);
        // Generation runs on every thread (one task per cell layer); the one-thread binning after it
        // is a small part, not split out, so none of the stage counts as serial.
        s.push_back({"rain", note, ms, 0.0});
    }
    double resolve = t.write_thread_ms * scale;
    if (thread_sum <= 0.0) resolve += t.tiles_ms;  // nothing timed inside the tiles: background fill only
    s.push_back({"resolve+output", "batches' 8-bit sRGB encoding, tiles' resolve", resolve});
    if (t.profile_thread_ms > 0.0)
        s.push_back({kProfilingStage, "tiles; the profile's own per-block charges: no renderer work, no device's cost",
                     t.profile_thread_ms * scale});
    const double other = t.total_ms - (t.vertex_ms + t.setup_bin_ms + t.merge_ms + t.tiles_ms + rain_generate_ms);
    s.push_back({"other", "frame set-up, counter sums (total_ms - timed stages), one thread", other, other});
    return s;
}

ProfileResult profile_scene(const Scene& scene, const ProfileRequest& request) {
    if (request.frames < 1) fail("profile: frames must be >= 1");
    if (request.warmup < 0) fail("profile: warm-up frames must be >= 0");
    RenderSettings settings = request.settings;
    settings.profile = true;
    settings.output = FrameOutput::Srgb8;  // the frame ends in its 8-bit image, encoded by the tiles
    validate_settings(settings);
    std::optional<ScopedSimdTarget> scope;
    SimdTarget target = active_simd_target();
    if (request.simd_bits > 0) {
        target = best_simd_target_up_to(request.simd_bits);
        scope.emplace(target);
    }
    // An animated request poses its own copy each frame (the renderer reads it by reference).
    Scene posed = request.animation >= 0 ? scene : Scene{};
    const Scene& drawn = request.animation >= 0 ? posed : scene;
    Renderer renderer(drawn);
    if (!request.instance_probe.empty()) renderer.set_probes(request.probes, request.instance_probe);
    Frame frame;
    for (int i = 0; i < request.warmup; ++i) renderer.render(settings, frame);
    std::vector<std::vector<StageCost>> stages;
    std::vector<double> frame_ms, total_ms;
    std::vector<std::vector<float>> block_ns;
    std::vector<RainStats> rain;
    ProfileResult r;
    for (int i = 0; i < request.frames; ++i) {
        PoseTimings pose;
        if (request.animation >= 0) pose = pose_scene(posed, request.animation, request.anim_seconds);
        const double pose_ms = pose.nodes_ms + pose.skinning_ms;
        renderer.render(settings, frame);
        stages.push_back(frame_stages(frame, &renderer.rain_stats()));
        rain.push_back(renderer.rain_stats());
        if (request.animation >= 0) {
            const double ns = pose.skinned_vertices ? pose_ms * 1e6 / double(pose.skinned_vertices) : 0.0;
            stages.back().insert(stages.back().begin(), {"skinning",
                                                         "pose_scene: node transforms and linear blend skinning, " +
                                                             std::to_string(pose.skinned_vertices) + " vertices, " +
                                                             std::to_string(ns) + " ns/vertex, one thread",
                                                         pose_ms, pose_ms});
            r.skinned_vertices = pose.skinned_vertices;
        }
        total_ms.push_back(frame.timings.total_ms + pose_ms);
        frame_ms.push_back(frame.timings.total_ms + pose_ms);
        std::vector<float> ns(frame.profile.blocks.size());
        for (size_t b = 0; b < ns.size(); ++b) ns[b] = frame.profile.blocks[b].time_ns;
        block_ns.push_back(std::move(ns));
        if (i == 0) r.counters = frame.counters;
    }
    r.width = settings.width;
    r.height = settings.height;
    r.threads = settings.threads > 0 ? settings.threads : host_core_count();
    r.frames = request.frames;
    r.static_per_vertex = settings.static_per_vertex;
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
    r.rain = rain[mid];
    r.frame_ms = frame_ms[mid];
    r.total_ms = total_ms[mid];
    for (size_t b = 0; b < r.profile.blocks.size(); ++b) {
        std::vector<double> v;
        for (const auto& ns : block_ns)
            if (b < ns.size()) v.push_back(ns[b]);
        r.profile.blocks[b].time_ns = float(median_of(v));
    }
    return r;
}

}  // namespace wc
