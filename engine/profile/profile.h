// Frame profiling. No command line here: apps/ calls these. The device files, the
// budget model, the heatmap and the report are beside it: device.h, budget.h, heatmap.h,
// report.h; the host's description is host.h.
//
// A profile renders a scene several times with RenderSettings::profile on and breaks the median
// frame into stages: vertex, clip+setup+bin, bin merge, raster+depth, interpolation, the shading
// parts (texture, mask noise, threshold noise, BRDF, probe), resolve+output. The per-tile stages
// are thread-milliseconds summed over workers; they are scaled by tiles_ms / (their sum) so that
// every stage is in frame wall time and the stages add up to the frame.
#pragma once

#include "engine/pipeline/pipeline.h"
#include "engine/scene/scene.h"

#include <cstdint>
#include <string>
#include <vector>

namespace wc {

struct StageCost {
    std::string name;
    std::string note;        // how it was measured
    double wall_ms = 0.0;    // frame wall time attributed to the stage
    double serial_ms = 0.0;  // the part of wall_ms that runs on one thread (the others idle)
};

// The row of a profiled frame's own bookkeeping (the per-block charges of FrameProfile): shown
// with the stages so that they add up to the frame, charged to no device (budget.cpp).
inline constexpr const char* kProfilingStage = "profiling";

// The stages of one profiled frame, in frame wall time. An 8-bit frame is encoded inside the
// tiles' resolve, so "resolve+output" holds it. The last stage, "other", is total_ms minus the
// timed front-end and tile stages (frame set-up, counter sums), so the stages add up to total_ms
// exactly. With `rain` enabled, a stage "rain": the streaks' generation (parallel) and binning,
// and their blending in the tiles (whose thread time joins the tile stage's sum). A profiled
// frame's per-block charges are the stage kProfilingStage, before "other".
std::vector<StageCost> frame_stages(const Frame& frame, const RainStats* rain = nullptr);

// The ways a profile can be told to render.
struct ProfileRequest {
    RenderSettings settings;  // profile is forced on
    int frames = 5;           // profiled frames (median), after `warmup` untimed ones
    int warmup = 1;
    int simd_bits = 0;  // > 0: dispatch to the best SIMD target at most this wide
    // Probe mode: the probes and each instance's probe (Renderer::set_probes); empty: none.
    std::vector<ProbeView> probes;
    std::vector<int> instance_probe;
    // >= 0: every frame first poses the scene at this animation's `anim_seconds` (pose_scene),
    // timed as the stage "skinning", before the renderer's stages.
    int animation = -1;
    double anim_seconds = 0.0;
};

struct ProfileResult {
    int width = 0, height = 0, threads = 0, frames = 0;
    std::string simd_target;
    int simd_bits = 0;
    FrameCounters counters;  // deterministic: identical in every frame
    // The median frame (by frame_ms; the lower middle one for an even count): its stages, which
    // add up to its time.
    std::vector<StageCost> stages;
    double frame_ms = 0.0;           // its total_ms + the pose (skinning stage), if any
    double total_ms = 0.0;           // its pipeline total_ms
    bool shade_split = false;        // the pipeline filled FrameProfile's shading parts
    bool static_per_vertex = false;  // the static term came from the vertices (one 3D sample a pixel)
    uint64_t skinned_vertices = 0;   // per frame, when the request poses an animation
    RainStats rain;                  // the median frame's rain (enabled false: the scene has none)
    FrameProfile profile;            // the last frame's blocks, time_ns the per-block median
};

// Renders request.frames profiled frames (after the warm-up) and keeps the median one. Throws wc::Error
// on bad settings.
ProfileResult profile_scene(const Scene& scene, const ProfileRequest& request);

// Median of a list (mean of the middle two for an even count); 0 for an empty list.
double median_of(std::vector<double> values);

}  // namespace wc
