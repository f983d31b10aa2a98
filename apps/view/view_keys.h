// The view's keys and mouse controls, one table for --help and the 'h' overlay.
#pragma once

#include <string>
#include <vector>

namespace wc::app {

inline constexpr double kTimeStep = 0.05;  // t per press of '.' or ','
inline constexpr double kMinSpeed = 1.0 / 1024.0, kMaxSpeed = 1024.0;

struct KeyHelp {
    const char* keys;
    const char* what;
};

inline const std::vector<KeyHelp>& view_key_help() {
    static const std::vector<KeyHelp> keys = {
        {"left drag, arrows", "orbit (0.25 deg per pixel, 5 deg per press)"},
        {"right/middle/shift drag", "pan in the view plane"},
        {"wheel, = and -", "zoom (distance x 0.9 per notch or press)"},
        {"0 or home", "camera back to the scene's (or default) view"},
        {"space", "play or pause the wetting time t"},
        {". and ,", "step t by +0.05 / -0.05"},
        {"r", "reset t to the start time"},
        {"] and [", "play faster / slower (speed x2 / /2)"},
        {"1 2 3", "mode: analytic, probe (baked at first use), wetmask"},
        {"f g w v", "mask filter, fast Smith, wet rate 1/2, static per vertex"},
        {"k", "kernels: simd / reference"},
        {"c", "cost overlay: per-block time heatmap (the profile's)"},
        {"tab", "HUD on or off"},
        {"h", "this help"},
        {"escape", "quit"},
    };
    return keys;
}

// "  KEYS  what" lines, the keys column padded to one width.
inline std::vector<std::string> view_key_lines() {
    std::vector<std::string> lines;
    for (const KeyHelp& k : view_key_help()) {
        std::string keys = k.keys;
        keys.resize(24, ' ');
        lines.push_back("  " + keys + k.what);
    }
    return lines;
}

}  // namespace wc::app
