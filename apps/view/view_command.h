// wetcloth view: the CPU pipeline's frames in an SDL2 window, with the camera, the wetting time,
// the modes and the quality options under the keyboard and mouse, and the frame's costs on
// screen (README "wetcloth view"). SDL stays inside apps/view/: this header names none of it.
#pragma once

#include "apps/commands.h"

#include <optional>
#include <string>

namespace CLI {
class App;
}

namespace wc::app {

struct ViewOptions {
    SceneOptions scene;
    bool size_given = false;  // --size fixes the frame; else the frame follows the window
    std::optional<double> time;
    double fps = 0.0;  // cap; 0: paced by the display (vsync) or as fast as frames come
    int frames = 0;    // exit after this many frames; 0: run until the window closes
    std::string screenshot;
    std::string script;
    std::string device;  // device JSON for the live budget verdict
    std::string orbit;   // YAW,PITCH,DISTANCE,X,Y,Z: start the camera at this orbit
    bool no_hud = false;
    bool cost = false;   // start with the cost overlay on
    double speed = 0.1;  // t per second while playing
    bool play = false;   // start playing
};

void add_view_options(CLI::App& command, ViewOptions& options);
int run_view(const ViewOptions& options);

}  // namespace wc::app
