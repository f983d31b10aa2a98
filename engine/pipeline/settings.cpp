#include "engine/pipeline/settings.h"

#include "engine/core/error.h"
#include "engine/core/named_values.h"
#include "engine/raster/raster.h"

#include <cmath>
#include <string>

namespace wc {

const char* shading_mode_name(ShadingMode mode) {
    switch (mode) {
        case ShadingMode::Analytic: return "analytic";
        case ShadingMode::WetMask: return "wetmask";
        case ShadingMode::Probe: return "probe";
    }
    return "?";
}

const char* kernel_path_name(KernelPath path) { return path == KernelPath::Simd ? "simd" : "reference"; }

bool parse_kernel_path(const std::string& text, KernelPath& path) {
    const KernelPath all[] = {KernelPath::Simd, KernelPath::Reference};
    return parse_named(text, all, kernel_path_name, path);
}

bool parse_shading_mode(const std::string& text, ShadingMode& mode) {
    const ShadingMode all[] = {ShadingMode::Analytic, ShadingMode::WetMask, ShadingMode::Probe};
    return parse_named(text, all, shading_mode_name, mode);
}

void validate_settings(const RenderSettings& s) {
    if (s.width < 1 || s.height < 1 || s.width > kMaxImageSide || s.height > kMaxImageSide)
        fail("image size " + std::to_string(s.width) + "x" + std::to_string(s.height) + " is outside 1x1.." +
             std::to_string(kMaxImageSide) + "x" + std::to_string(kMaxImageSide));
    if (!std::isfinite(s.time) || s.time < 0.0) fail("time must be a finite number >= 0");
    if (s.threads < 0) fail("threads must be >= 0 (0: all cores)");
    if (s.wet_shading_rate != 1 && s.wet_shading_rate != 2) fail("wet shading rate must be 1 or 2");
    if (s.static_per_vertex && s.wet_shading_rate != 1)
        fail("the static term per vertex applies to the per-pixel mask only (wet shading rate 1)");
    if (s.rain_seconds && !(std::isfinite(*s.rain_seconds) && std::fabs(*s.rain_seconds) <= 1e7))
        fail("rain clock must be a finite number of seconds within 1e7");
}

}  // namespace wc
