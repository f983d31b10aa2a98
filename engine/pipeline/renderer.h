// The renderer: draws one scene, frame after frame, through the pipeline's stages (pipeline.h),
// and the camera and lights a frame is set up with.
#pragma once

#include "engine/image/frame.h"
#include "engine/pipeline/rain.h"
#include "engine/pipeline/settings.h"
#include "engine/scene/scene.h"
#include "wetcloth/material/probe.h"
#include "wetcloth/material/shade.h"

#include <cstdint>
#include <memory>
#include <vector>

namespace wc {

// Draws one scene repeatedly; keeps its buffers between frames (no per-frame allocation once
// warm). Not thread-safe: one frame at a time per Renderer.
class Renderer {
public:
    explicit Renderer(const Scene& scene);
    ~Renderer();
    Renderer(const Renderer&) = delete;
    Renderer& operator=(const Renderer&) = delete;

    void render(const RenderSettings& settings, Frame& frame);
    // The frame as its finished 8-bit sRGB image (RGB, rows top to bottom, exposure applied;
    // settings.output is taken as FrameOutput::Srgb8): frame.srgb8, for a screen or a PNG.
    const std::vector<uint8_t>& render_srgb8(RenderSettings settings, Frame& frame);

    // Probe mode: the probes wet instances sample (kept by pointer: they must outlive the
    // renderer's use) and, per Scene::instances entry, its probe's index or -1 (no probe: the
    // analytic ambient stays). Without this call probe mode renders like analytic.
    void set_probes(std::vector<ProbeView> probes, std::vector<int> instance_probe);

    // The last frame's rain (counters and times; enabled false when the scene has none), and its
    // streaks (README "Rain").
    const RainStats& rain_stats() const;
    const RainStreaks& rain_streaks() const;

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

// What a frame's camera and lights are, exactly as the renderer sets them up (camera framed
// to the scene bounds when the file has none, the image's aspect, a default sun and ambient
// when the file has no light). The reference renderer and the probe planner use the same.
struct FrameSetup {
    glm::mat4 view{1.0f}, proj{1.0f}, view_proj{1.0f};
    glm::mat4 camera_world{1.0f};
    glm::vec3 camera_position{0.0f};
    AnalyticLighting lighting;  // ambient_radiance is also the background colour
};
FrameSetup make_frame_setup(const Scene& scene, int width, int height);

}  // namespace wc
