// The rain of a scene (the paper's Fig. 5): drops falling through the view volume, drawn as
// motion-blurred streaks after the opaque pass (engine/pipeline/rain.h). Read from the glTF
// root's extras.rain or turned on by --rain; README "Rain" lists the keys and their ranges.
#pragma once

#include <glm/vec3.hpp>

#include <cstdint>
#include <string>

namespace wc {

struct RainParams {
    bool enabled = false;          // extras.rain present (or --rain)
    double density = 0.0;          // drops per cubic metre of the view volume
    double speed = 8.0;            // fall speed, m/s (about a 2-3 mm drop's terminal speed)
    glm::dvec3 wind{0.0};          // added to the fall velocity, m/s
    double width = 0.002;          // streak width: the drop's diameter, metres
    double brightness = 1.0;       // radiance scale of a streak (README "Rain": what it scales)
    uint64_t seed = 0;             // the drops' positions
    double exposure = 1.0 / 60.0;  // seconds a streak is smeared over (its length)
    double extent = 20.0;          // metres of view depth drops are generated in (from the near plane)
};

// The ranges extras.rain and --rain are checked against. The density cap keeps a frame's streak
// count sane (heavy rain holds a few hundred to a thousand drops per m^3 of every size; Garg and
// Nayar 2006); kMaxRainStreaks caps what one frame may generate, whatever the view.
inline constexpr double kMaxRainDensity = 2000.0;
inline constexpr double kMaxRainSpeed = 100.0, kMaxRainWind = 100.0;
inline constexpr double kMaxRainWidth = 0.1, kMaxRainBrightness = 1000.0;
inline constexpr double kMaxRainExposure = 1.0, kMaxRainExtent = 500.0;
inline constexpr uint64_t kMaxRainSeed = 2147483647;  // 2^31 - 1: the loader's integer range
inline constexpr uint64_t kMaxRainStreaks = uint64_t(1) << 22;

// The first value out of range, as "NAME: PROBLEM" (NAME the extras.rain key), or "" when every
// value is valid.
std::string rain_params_problem(const RainParams& rain);

}  // namespace wc
