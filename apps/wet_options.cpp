#include "apps/wet_options.h"

#include "engine/core/error.h"
#include "wetcloth/material/wet_params.h"

#include <cmath>
#include <cstdlib>
#include <string>
#include <vector>

namespace wc {

void make_materials_wet(Scene& scene, const std::vector<std::string>& names) {
    for (const std::string& name : names) {
        bool found = false;
        for (Material& m : scene.materials)
            if (name == "all" || m.name == name) {
                m.wet = true;
                found = true;
            }
        if (!found) fail("--wet " + name + ": no material of that name in " + scene.source);
    }
}

void apply_wet_overrides(Scene& scene, const std::vector<std::string>& assignments) {
    for (const std::string& a : assignments) {
        size_t eq = a.find('=');
        if (eq == std::string::npos || eq == 0) fail("--set " + a + ": expected NAME=VALUE");
        std::string name = a.substr(0, eq), value = a.substr(eq + 1);
        if (name == "time") {
            char* end = nullptr;
            double t = std::strtod(value.c_str(), &end);
            if (value.empty() || *end != '\0' || !std::isfinite(t) || t < 0.0)
                fail("--set " + a + ": time must be a finite number >= 0");
            scene.time = t;
            continue;
        }
        WetParams probe;  // validates the name and value even when no material is wet
        std::string problem = set_wet_param(probe, name, value);
        if (!problem.empty()) fail("--set " + a + ": " + problem);
        for (Material& m : scene.materials)
            if (m.wet) set_wet_param(m.wet_params, name, value);
    }
}

}  // namespace wc
