// wetcloth view: its options and their checks; the window itself is view_session.cpp.
#include "apps/view/view_command.h"

#include "apps/view/view_camera.h"
#include "apps/view/view_keys.h"

#include "engine/core/error.h"
#include "engine/image/image_io.h"

#include <CLI/CLI.hpp>

#include <cmath>

namespace wc::app {

void add_view_options(CLI::App& command, ViewOptions& o) {
    add_scene_options(command, o.scene);
    command.add_option("--time", o.time, "Start time t (default: the scene's, else 0.3)");
    command.add_option("--fps", o.fps, "Frame-rate cap (0: paced by the display, else as fast as frames come)")
        ->capture_default_str();
    command.add_option("--frames", o.frames, "Exit after this many frames (0: when the window closes)")
        ->capture_default_str();
    command.add_option("--screenshot", o.screenshot, "On exit, write the last presented frame (PNG) here");
    command.add_option("--script", o.script, "Timed key and mouse events to play (README \"wetcloth view\")");
    command.add_option("--device", o.device, "Device profile (JSON) for the HUD's live budget verdict");
    command.add_option("--orbit", o.orbit, "Start camera YAW,PITCH,DISTANCE,X,Y,Z (as the exit line prints it)");
    command.add_flag("--no-hud", o.no_hud, "Start with the HUD off (Tab toggles it)");
    command.add_flag("--cost", o.cost, "Start with the cost overlay on (c toggles it)");
    command.add_option("--speed", o.speed, "t per second while playing")->capture_default_str();
    command.add_flag("--play", o.play, "Start playing (space toggles it)");
    std::string footer = "Keys and mouse:\n";
    for (const std::string& line : view_key_lines()) footer += line + "\n";
    footer += "The window is resizable: the frame follows it unless --size is given.";
    command.footer(footer);
    CLI::App* c = &command;
    command.final_callback([c, &o] { o.size_given = c->get_option("--size")->count() > 0; });
}

// Refuses bad numbers and files before any window opens.
void check_view_options(const ViewOptions& o) {
    if (o.time && (!std::isfinite(*o.time) || *o.time < 0.0)) fail("--time: time must be a finite number >= 0");
    if (!std::isfinite(o.fps) || o.fps < 0.0 || o.fps > 1000.0) fail("--fps: must be a number 0..1000");
    if (o.frames < 0) fail("--frames " + std::to_string(o.frames) + ": must be >= 0");
    if (!std::isfinite(o.speed) || o.speed < kMinSpeed || o.speed > kMaxSpeed)
        fail("--speed: must be a number 1/1024..1024");
    if (!o.screenshot.empty()) check_image_path(o.screenshot);
    if (!o.orbit.empty()) (void)parse_orbit(o.orbit);
}

}  // namespace wc::app
