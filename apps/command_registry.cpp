// The command table (apps/command_registry.h). bench-noise and bench-cores run perf/'s machine
// and kernel benchmarks: apps -> perf is the edge apps/CMakeLists.txt states.
#include "apps/command_registry.h"

#include "apps/commands.h"
#include "perf/core_scaling.h"
#include "perf/noise_bench.h"
#ifdef WETCLOTH_VIEW
#include "apps/view/view_command.h"
#endif

#include <CLI/CLI.hpp>

#include <cstddef>
#include <cstdio>
#include <memory>

namespace wc::app {

namespace {

// An entry whose options live as long as the entry: add binds them, run reads them.
template <class Options>
Command command(const char* name, const char* summary, void (*add)(CLI::App&, Options&), int (*run)(const Options&)) {
    auto options = std::make_shared<Options>();
    return {name, summary, [add, options](CLI::App& c) { add(c, *options); }, [run, options] { return run(*options); }};
}

struct NoiseBenchOptions {
    size_t points = 1000000;
};

void add_noise_bench_options(CLI::App& command, NoiseBenchOptions& o) {
    command.add_option("--points", o.points, "Random points per measurement")
        ->check(CLI::Range(size_t(1), size_t(1) << 28))
        ->capture_default_str();
}

int run_noise_bench(const NoiseBenchOptions& o) { return run_bench_noise(o.points, stdout); }

struct CoreBenchOptions {
    int reps = 5;
};

void add_core_bench_options(CLI::App& command, CoreBenchOptions& o) {
    command.add_option("--reps", o.reps, "Runs per figure (medians)")
        ->check(CLI::Range(1, 1000))
        ->capture_default_str();
}

int run_core_bench(const CoreBenchOptions& o) { return run_bench_cores(o.reps, stdout); }

}  // namespace

std::vector<Command> make_commands() {
    return {
        command("render", "Render one frame (no SCENE: the built-in scene)", add_render_options, run_render),
        command("animate", "Render a frame sequence over a time range", add_animate_options, run_animate),
        command("eval", "Evaluate the material's noise and mask terms at points read as CSV (u,v,x,y,z,t) on stdin",
                add_eval_options, run_eval),
        command("bench", "Time frames of a scene (median and min ms per frame)", add_bench_options, run_bench),
        command("bench-noise",
                "Time noise3, the mask slice and the fused shading batch on every SIMD target (one core)",
                add_noise_bench_options, run_noise_bench),
        command("bench-cores", "Time latency-, throughput- and memory-bound kernels on one thread and on two at once",
                add_core_bench_options, run_core_bench),
        command("bake-probe", "Bake the reflection probes the frame's camera needs (Embree ray casting) into a folder",
                add_bake_probe_options, run_bake_probe),
        command("reference", "Render the reference image: ray cast (Embree), double precision, N x N samples per pixel",
                add_reference_options, run_reference),
        command("compare", "Error metrics between two images: rms, psnr (8-bit sRGB, peak 255), max, ssim",
                add_compare_options, run_compare),
        command("info",
                "List what a scene holds: meshes, materials (wet or dry), skins, animations, camera, lights, "
                "probes",
                add_info_options, run_info),
        command("profile", "Per-stage costs of a frame, its counters, a cost heatmap, and a verdict per device budget",
                add_profile_options, run_profile),
#ifdef WETCLOTH_VIEW
        command("view",
                "Show the frames in a window (SDL2): camera, time, modes and quality under the keys, costs on screen",
                add_view_options, run_view),
#endif
    };
}

std::vector<CLI::App*> add_subcommands(CLI::App& app, const std::vector<Command>& commands) {
    std::vector<CLI::App*> subcommands;
    for (const Command& c : commands) {
        subcommands.push_back(app.add_subcommand(c.name, c.summary));
        c.add_options(*subcommands.back());
    }
    return subcommands;
}

bool is_command(const std::vector<Command>& commands, const std::string& word) {
    for (const Command& c : commands)
        if (word == c.name) return true;
    return false;
}

std::string command_names(const std::vector<Command>& commands) {
    std::string names;
    for (const Command& c : commands) names += (names.empty() ? "" : ", ") + std::string(c.name);
    return names;
}

}  // namespace wc::app
