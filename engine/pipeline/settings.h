// What a frame is rendered with: the shading mode, the kernel path, the image size, the
// threads, the wet animation time and the quality options; their names and their validation.
#pragma once

#include "wetcloth/material/probe.h"
#include "wetcloth/material/shade.h"

#include <optional>
#include <string>

namespace wc {

enum class ShadingMode {
    Analytic,  // spec "analytic": directional lights + ambient on the diffuse term
    WetMask,   // debug view of the mask: red = M > 0, green = M (the peer's "wetmask")
    Probe,     // spec "probe": analytic direct light + image-based light from reflection probes
};
const char* shading_mode_name(ShadingMode mode);
bool parse_shading_mode(const std::string& text, ShadingMode& mode);

// Which implementation of the per-pixel kernels runs: the plain scalar references (the
// readable spec) or the SIMD versions (Highway, dynamic dispatch). Both give the same image
// within the tolerance the tests state.
enum class KernelPath { Simd, Reference };
const char* kernel_path_name(KernelPath path);
bool parse_kernel_path(const std::string& text, KernelPath& path);

// What a frame ends in: the linear float framebuffer (Frame::rgb: EXR, image comparison, the
// reference's metrics), or the finished 8-bit sRGB image (Frame::srgb8: PNG, the screen), which
// each tile's resolve encodes directly, with no float framebuffer and no second pass.
enum class FrameOutput { Linear, Srgb8 };

struct RenderSettings {
    int width = 1280;
    int height = 720;
    int threads = 0;    // 0: every core the machine has
    double time = 0.3;  // wet animation time t (spec 2.2)
    ShadingMode mode = ShadingMode::Analytic;
    KernelPath kernels = KernelPath::Simd;
    FrameOutput output = FrameOutput::Linear;
    // Collect Frame::profile (per-block costs, the shading stage split into texture, mask
    // noise, threshold noise, BRDF and probe). Times the mask kernels apart from the BRDF, so
    // a profiled frame runs unfused kernels: slightly slower, same image.
    bool profile = false;
    EnvBrdfMode env_brdf = EnvBrdfMode::SplitSum;  // probe mode's environment BRDF
    // Quality options (README "Quality options"), each measured by perf/sweep.py: fast
    // Smith-GGX, the print edge filtered over the pixel footprint (material/shade.h), and the
    // shading rate of the wet terms: 1 evaluates the mask per pixel, 2 once per 2x2 quad of a
    // batch (the first pixel of the quad that the batch holds), shared by the quad's pixels.
    ShadeQuality quality;
    int wet_shading_rate = 1;
    // The static term n01(F_a p)^f (spec 2.2: time-independent, "may be precomputed per
    // vertex") evaluated once per vertex of wet meshes and interpolated, instead of per pixel.
    // Per-pixel mask only (refused with wet_shading_rate 2).
    bool static_per_vertex = false;
    // The rain's clock in seconds (README "Rain"): drops fall at the scene's speed in m/s of it.
    // Unset: the wetting time t, read as seconds. The apps set the animation's seconds when a
    // scene is posed.
    std::optional<double> rain_seconds;
};

// Validates settings (sizes 1..kMaxImageSide, finite time >= 0, threads >= 0); throws wc::Error.
void validate_settings(const RenderSettings& settings);

}  // namespace wc
