// The reference renderer: the "speed against error" yardstick. Independent of the
// rasterizer: primary visibility by ray casting (Embree 3), every term of the wet material
// evaluated exactly in double at every sample (material/reference_shade.h), N x N stratified
// samples per pixel averaged with a box filter. Slow by design.
#pragma once

#include "engine/pipeline/pipeline.h"
#include "engine/scene/scene.h"

#include <cstdint>

namespace wc {

struct ReferenceSettings {
    int width = 1280;
    int height = 720;
    int threads = 0;                           // 0: every core
    double time = 0.3;                         // wet animation time t (spec 2.2)
    ShadingMode mode = ShadingMode::Analytic;  // analytic or wetmask; probe is refused
    int samples_per_side = 8;                  // N: N x N stratified samples per pixel (1..64)
    // Jitter each sample inside its stratum (a fixed hash of pixel and sample: deterministic).
    // Off: samples at the strata centres, so N = 1 samples the pixel centre as the rasterizer.
    bool jitter = true;
};

struct ReferenceStats {
    uint64_t samples = 0;      // primary rays cast
    uint64_t hits = 0;         // of those, rays that hit a visible (front or double-sided) face
    uint64_t wet_samples = 0;  // hits on wet materials with M > 0
    uint64_t wet_material_hits = 0;
    double total_ms = 0;  // scene build + rendering
};

// Renders `scene` into `frame` (linear radiance before exposure, RGB, rows top to bottom;
// frame.exposure = scene.exposure). Same camera, lights and background as the rasterizer
// (make_frame_setup); same culling (back faces of single-sided materials are invisible;
// back faces of double-sided ones are shaded with -n); same near (and far) plane. Throws
// wc::Error on bad settings, probe mode, or an Embree error. The image is identical for any
// thread count.
ReferenceStats render_reference(const Scene& scene, const ReferenceSettings& settings, Frame& frame);

}  // namespace wc
