// wetcloth: the command-line front end. Thin: it parses options (CLI11) and calls engine/.
#include "apps/commands.h"

#include "engine/core/error.h"
#include "perf/core_scaling.h"
#include "perf/noise_bench.h"

#include <CLI/CLI.hpp>

#include <cstdio>
#include <cstring>
#include <exception>
#include <string>

namespace {

// Error messages quote the user's text; a newline in it must not split the one-line message.
void print_error(const std::string& message, const char* suffix = "") {
    std::string line;
    for (char c : message) line += (c == '\n' || c == '\r') ? std::string("\\n") : std::string(1, c);
    std::fprintf(stderr, "wetcloth: %s%s\n", line.c_str(), suffix);
}

}  // namespace

int main(int argc, char** argv) {
    CLI::App app{"wetcloth: a CPU tile rasterizer for rain-wet cloth (Kwon, Kim, Lee).\n"
                 "Run 'wetcloth COMMAND --help' for a command's options."};
    app.require_subcommand(1);
    app.set_help_all_flag("--help-all", "Every command's options");

    wc::app::RenderOptions render_opts;
    CLI::App* render = app.add_subcommand("render", "Render one frame (no SCENE: the built-in scene)");
    wc::app::add_scene_options(*render, render_opts.scene);
    render->add_option("--time", render_opts.time, "Wet animation time t (default: the scene's, else 0.3)");
    render->add_option("--out", render_opts.out, "8-bit sRGB image (PNG)")->capture_default_str();
    render->add_option("--linear-out", render_opts.linear_out, "Linear float image (EXR)");

    wc::app::AnimateOptions animate_opts;
    CLI::App* animate = app.add_subcommand("animate", "Render a frame sequence over a time range");
    wc::app::add_scene_options(*animate, animate_opts.scene);
    animate->add_option("--from", animate_opts.from, "Time of the first frame")->required();
    animate->add_option("--to", animate_opts.to, "Time of the last frame")->required();
    animate->add_option("--frames", animate_opts.frames, "Number of frames in the whole sequence")->required();
    animate->add_option("--out-dir", animate_opts.out_dir, "Folder for frame_NNNN.png")->required();
    animate->add_option("--first", animate_opts.first, "First frame index to render (sharding)");
    animate->add_option("--last", animate_opts.last, "Last frame index to render, inclusive (sharding)");

    wc::app::EvalOptions eval_opts;
    CLI::App* eval = app.add_subcommand(
        "eval", "Evaluate the material's noise and mask terms at points read as CSV (u,v,x,y,z,t) on stdin");
    eval->add_option("--set", eval_opts.set, "Override a wet parameter, NAME=VALUE (vectors: a,b,c)");
    eval->add_option("--precision", eval_opts.precision, "float (the renderer's path) or double (reference)")
        ->check(CLI::IsMember({"float", "double"}))
        ->capture_default_str();

    wc::app::BenchOptions bench_opts;
    CLI::App* bench = app.add_subcommand("bench", "Time frames of a scene (median and min ms per frame)");
    wc::app::add_scene_options(*bench, bench_opts.scene);
    bench->add_option("--time", bench_opts.time, "Wet animation time t (default: the scene's, else 0.3)");
    bench->add_option("--frames", bench_opts.frames, "Timed frames")->capture_default_str();
    bench->add_option("--warmup", bench_opts.warmup, "Untimed frames first")->capture_default_str();
    bench->add_flag("--stages", bench_opts.stages, "Also print per-stage medians");

    size_t noise_points = 1000000;
    CLI::App* bench_noise = app.add_subcommand(
        "bench-noise", "Time noise3, the mask slice and the fused shading batch on every SIMD target (one core)");
    bench_noise->add_option("--points", noise_points, "Random points per measurement")
        ->check(CLI::Range(size_t(1), size_t(1) << 28))
        ->capture_default_str();

    int core_reps = 5;
    CLI::App* bench_cores = app.add_subcommand(
        "bench-cores", "Time latency-, throughput- and memory-bound kernels on one thread and on two at once");
    bench_cores->add_option("--reps", core_reps, "Runs per figure (medians)")
        ->check(CLI::Range(1, 1000))
        ->capture_default_str();

    wc::app::BakeProbeOptions bake_probe_opts;
    wc::app::add_bake_probe_command(app, bake_probe_opts);
    wc::app::ReferenceOptions reference_opts;
    wc::app::add_reference_command(app, reference_opts);
    wc::app::CompareOptions compare_opts;
    wc::app::add_compare_command(app, compare_opts);
    wc::app::ProfileOptions profile_opts;
    wc::app::add_profile_command(app, profile_opts);

    // CLI11 reports an unknown command word only as "a subcommand is required": name it.
    if (argc > 1 && argv[1][0] != '-') {
        bool known = false;
        for (const CLI::App* command : app.get_subcommands({})) known |= command->get_name() == argv[1];
        if (!known) {
            print_error(std::string("unknown command '") + argv[1] + "'", " (commands: render, animate, eval, bench, bench-noise, bench-cores, bake-probe, profile, reference, compare; see --help)");
            return 2;
        }
    }
    try {
        app.parse(argc, argv);
    } catch (const CLI::CallForHelp& e) {
        return app.exit(e);
    } catch (const CLI::CallForAllHelp& e) {
        return app.exit(e);
    } catch (const CLI::ParseError& e) {
        print_error(e.what(), " (see --help)");
        return 2;
    }

    try {
        if (*render) return wc::app::run_render(render_opts);
        if (*animate) return wc::app::run_animate(animate_opts);
        if (*eval) return wc::app::run_eval(eval_opts);
        if (*bench) return wc::app::run_bench(bench_opts);
        if (*bench_noise) return wc::run_bench_noise(noise_points, stdout);
        if (*bench_cores) return wc::run_bench_cores(core_reps, stdout);
        if (*bake_probe_opts.command) return wc::app::run_bake_probe(bake_probe_opts);
        if (*reference_opts.command) return wc::app::run_reference(reference_opts);
        if (*compare_opts.command) return wc::app::run_compare(compare_opts);
        if (*profile_opts.command) return wc::app::run_profile(profile_opts);
    } catch (const wc::Error& e) {
        print_error(e.what());
        return 1;
    } catch (const std::bad_alloc&) {
        print_error("out of memory");
        return 1;
    } catch (const std::exception& e) {
        print_error(e.what());
        return 1;
    }
    return 2;
}
