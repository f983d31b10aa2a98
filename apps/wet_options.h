// The command line's wet options: --wet NAME (make materials wet) and --set NAME=VALUE (wet
// parameter overrides and the animation time), applied to a loaded scene with the messages the
// CLI reports.
#pragma once

#include "engine/scene/scene.h"

#include <string>
#include <vector>

namespace wc {

// Makes every material named in `names` wet (with default parameters unless already wet);
// "all" makes every material wet. Throws wc::Error naming an unknown material.
void make_materials_wet(Scene& scene, const std::vector<std::string>& names);

// Applies "NAME=VALUE" overrides to every wet material (and "time" to the scene's time).
// Throws wc::Error("--set NAME=VALUE: <problem>").
void apply_wet_overrides(Scene& scene, const std::vector<std::string>& assignments);

}  // namespace wc
