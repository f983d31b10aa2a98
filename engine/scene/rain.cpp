#include "engine/scene/rain.h"

#include <cmath>
#include <cstdio>

namespace wc {

namespace {

std::string in_range(const char* name, double v, double lo, double hi, bool lo_open) {
    const bool ok = std::isfinite(v) && (lo_open ? v > lo : v >= lo) && v <= hi;
    if (ok) return "";
    char buf[200];
    std::snprintf(buf, sizeof buf, "%s: must be a finite number in %s%g, %g], got %g", name, lo_open ? "(" : "[", lo,
                  hi, v);
    return buf;
}

}  // namespace

std::string rain_params_problem(const RainParams& r) {
    for (const std::string& p : {in_range("density", r.density, 0.0, kMaxRainDensity, false),
                                 in_range("speed", r.speed, 0.0, kMaxRainSpeed, false),
                                 in_range("wind", r.wind.x, -kMaxRainWind, kMaxRainWind, false),
                                 in_range("wind", r.wind.y, -kMaxRainWind, kMaxRainWind, false),
                                 in_range("wind", r.wind.z, -kMaxRainWind, kMaxRainWind, false),
                                 in_range("width", r.width, 0.0, kMaxRainWidth, true),
                                 in_range("brightness", r.brightness, 0.0, kMaxRainBrightness, false),
                                 in_range("exposure", r.exposure, 0.0, kMaxRainExposure, true),
                                 in_range("extent", r.extent, 0.0, kMaxRainExtent, true)})
        if (!p.empty()) return p;
    if (r.seed > kMaxRainSeed) return "seed: must be an integer in [0, 2^31 - 1]";
    return "";
}

}  // namespace wc
