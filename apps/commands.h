// The wetcloth commands, each a thin layer over engine/.
#pragma once

#include "engine/pipeline/pipeline.h"
#include "engine/probe/probe.h"
#include "engine/scene/scene.h"

#include <optional>
#include <string>
#include <vector>

namespace CLI {
class App;
}

namespace wc::app {

// Options every scene-rendering command shares.
struct SceneOptions {
    std::string path;  // empty: the built-in default scene
    std::string size = "1280x720";
    int threads = 0;
    std::string mode = "analytic";
    std::string kernels = "simd";
    std::optional<int> grid;       // built-in scene's cloth quads per side
    std::vector<std::string> set;  // NAME=VALUE wet overrides
    std::vector<std::string> wet;  // material names to make wet ("all")
    // Probe mode (--mode probe): the bake's environment (empty: the procedural sky), its face
    // size, or a folder of baked probes to load instead of baking.
    std::string env;
    std::optional<int> probe_size;
    std::string probe_dir;
    // Quality options (README "Quality options").
    bool fast_smith = false;
    bool mask_filter = false;
    int wet_rate = 1;
    bool static_per_vertex = false;
    std::string env_brdf = "split-sum";
    // The pose (README "Posing and animating a character"): a glTF animation by name or index
    // and the second of it to draw; no animation: the rest pose.
    std::string animation;
    std::optional<double> anim_time;
    // Rain (README "Rain"): --rain DENSITY turns it on (or overrides the scene's density),
    // --no-rain turns it off.
    std::optional<double> rain;
    bool no_rain = false;
};
void add_scene_options(CLI::App& command, SceneOptions& options);

// What the scene options name, ready to render: the scene (wet overrides applied), the
// settings, and in probe mode the probes (baked or loaded) with each instance's probe.
struct Prepared {
    Scene scene;
    RenderSettings settings;
    std::vector<BakedProbe> probes;   // probe mode: baked or loaded (the renderer points into them)
    std::vector<int> instance_probe;  // per instance: index into probes, or -1
    int animation = -1;               // Scene::animations index (--animation), or -1: rest pose
    double anim_seconds = 0.0;        // the second of it the scene is posed at
};
Prepared prepare(const SceneOptions& options);
// Probe mode: bakes the probes the frame needs at `time` (or loads --probe DIR); else nothing.
void setup_probes(Prepared& prepared, const SceneOptions& options, double time);
void attach_probes(const Prepared& prepared, Renderer& renderer);
std::vector<ProbeView> probe_views(const Prepared& prepared);
// Creates the folder an output file goes in; wc::Error naming the file when it cannot.
void ensure_parent_folder(const std::string& file);
// Refuses, before any work, output paths OIIO cannot write or --out and --linear-out naming
// the same file (empty paths skipped).
void check_frame_files(const std::string& srgb_path, const std::string& linear_path);
// Writes the frame as 8-bit sRGB and/or linear float (empty paths skipped), both staged and
// committed together; returns the paths written, comma-separated.
std::string write_frame_files(const Frame& frame, const std::string& srgb_path, const std::string& linear_path);

struct RenderOptions {
    SceneOptions scene;
    std::optional<double> time;
    std::string out = "render.png";
    std::string linear_out;
};

struct AnimateOptions {
    SceneOptions scene;
    double from = 0.0, to = 1.0;
    int frames = 0;
    std::string out_dir;
    std::optional<int> first, last;
    std::optional<double> anim_from, anim_to;  // default: the animation's first and last key
    // --video FILE: the frames encoded into one video (engine/video/); with --out-dir as well,
    // both the video and the PNG frames.
    std::string video;
    std::optional<int> fps;  // default 24
    std::string video_codec = "auto";
};

struct BenchOptions {
    SceneOptions scene;
    std::optional<double> time;
    int frames = 30;
    int warmup = 3;
    bool stages = false;
};

struct EvalOptions {
    std::vector<std::string> set;
    std::string precision = "float";
};

// Each command adds its options to its CLI11 subcommand (apps/command_registry.cpp names the
// commands and makes the subcommands) and runs once they are parsed.
void add_render_options(CLI::App& command, RenderOptions& options);
void add_animate_options(CLI::App& command, AnimateOptions& options);
void add_eval_options(CLI::App& command, EvalOptions& options);
void add_bench_options(CLI::App& command, BenchOptions& options);
int run_render(const RenderOptions& options);
int run_animate(const AnimateOptions& options);
int run_eval(const EvalOptions& options);
int run_bench(const BenchOptions& options);

// wetcloth info (apps/info_command.cpp): what a scene file holds.
struct InfoOptions {
    std::string path;
};
void add_info_options(CLI::App& command, InfoOptions& options);
int run_info(const InfoOptions& options);

// wetcloth bake-probe (apps/commands.cpp): bakes the probes plan_probes picks for the frame's
// camera into a folder that --mode probe --probe DIR loads.
struct BakeProbeOptions {
    SceneOptions scene;
    std::optional<double> time;
    std::string out;
};
void add_bake_probe_options(CLI::App& command, BakeProbeOptions& options);
int run_bake_probe(const BakeProbeOptions& options);

// wetcloth reference / wetcloth compare (apps/reference_command.cpp): the reference renderer
// and the error metrics of speed against error.
struct ReferenceOptions {
    SceneOptions scene;
    std::optional<double> time;
    int spp = 8;  // N: N x N samples per pixel
    bool no_jitter = false;
    std::string out = "reference.png";
    std::string linear_out;
};
struct CompareOptions {
    std::string a, b;
    bool json = false;
};
void add_reference_options(CLI::App& command, ReferenceOptions& options);
void add_compare_options(CLI::App& command, CompareOptions& options);
int run_reference(const ReferenceOptions& options);
int run_compare(const CompareOptions& options);

// wetcloth profile (apps/profile_command.cpp): per-stage costs, counters, a cost heatmap and
// the device budget verdicts (engine/profile/).
struct ProfileOptions {
    SceneOptions scene;
    std::optional<double> time;
    std::vector<std::string> devices;  // device JSON files; empty: every file in devices/
    std::string out = "profile";
    int frames = 5;
    std::string heatmap = "time";
    std::optional<double> core_factor, host_ghz;
};
void add_profile_options(CLI::App& command, ProfileOptions& options);
int run_profile(const ProfileOptions& options);
// The host clock the budget model converts host time with: `given` (--host-ghz), else
// devices/host.json's clock_ghz, else 3.6.
double host_clock_ghz(std::optional<double> given);

}  // namespace wc::app
