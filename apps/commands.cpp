#include "apps/commands.h"

#include "engine/error.h"
#include "engine/image_io.h"
#include "engine/pipeline.h"
#include "engine/raster.h"
#include "engine/scene.h"
#include "material/noise.h"
#include "material/wet_mask.h"

#include <CLI/CLI.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <sstream>
#include <unistd.h>

namespace wc::app {

void add_scene_options(CLI::App& command, SceneOptions& o) {
    command.add_option("scene", o.path, "glTF 2.0 scene (.gltf or .glb); none: the built-in scene");
    command.add_option("--size", o.size, "Image size WxH")->capture_default_str();
    command.add_option("--threads", o.threads, "Worker threads (0: all cores)")->capture_default_str();
    command.add_option("--mode", o.mode, "Shading mode: analytic (spec) or wetmask (debug view of M)")
        ->capture_default_str();
    command.add_option("--kernels", o.kernels, "Per-pixel kernels: simd (default) or reference (plain scalar spec)")
        ->capture_default_str();
    command.add_option("--grid", o.grid, "Built-in scene only: cloth grid quads per side (default 160)");
    command.add_option("--set", o.set, "Override a wet parameter, NAME=VALUE (vectors: a,b,c); repeatable");
    command.add_option("--wet", o.wet, "Make the named material wet (\"all\": every material); repeatable");
}

namespace {

void parse_size(const std::string& text, int& width, int& height) {
    int w = 0, h = 0;
    char x = 0, extra = 0;
    if (std::sscanf(text.c_str(), "%d%c%d%c", &w, &x, &h, &extra) != 3 || (x != 'x' && x != 'X'))
        fail("--size " + text + ": expected WxH, e.g. 1280x720");
    if (w < 1 || h < 1 || w > kMaxImageSide || h > kMaxImageSide)
        fail("--size " + text + ": each side must be 1.." + std::to_string(kMaxImageSide));
    width = w;
    height = h;
}

struct Prepared {
    Scene scene;
    RenderSettings settings;
};

Prepared prepare(const SceneOptions& o) {
    Prepared p;
    parse_size(o.size, p.settings.width, p.settings.height);
    if (o.threads < 0) fail("--threads must be >= 0");
    p.settings.threads = o.threads;
    if (!parse_shading_mode(o.mode, p.settings.mode)) fail("--mode " + o.mode + ": expected analytic or wetmask");
    if (!parse_kernel_path(o.kernels, p.settings.kernels)) fail("--kernels " + o.kernels + ": expected simd or reference");
    if (o.grid && !o.path.empty()) fail("--grid applies to the built-in scene only, not to " + o.path);
    p.scene = o.path.empty() ? make_default_scene(o.grid.value_or(kDefaultClothQuads)) : load_gltf(o.path);
    make_materials_wet(p.scene, o.wet);
    apply_wet_overrides(p.scene, o.set);
    p.settings.time = p.scene.time.value_or(0.3);
    return p;
}

void check_time(const char* option, double t) {
    if (!std::isfinite(t) || t < 0.0) fail(std::string(option) + ": time must be a finite number >= 0");
}

void ensure_parent_folder(const std::string& file) {
    std::filesystem::path parent = std::filesystem::path(file).parent_path();
    std::error_code ec;
    if (!parent.empty()) std::filesystem::create_directories(parent, ec);
    if (ec) fail(file + ": cannot create folder " + parent.string() + " (" + ec.message() + ")");
}

std::string summary(const Frame& f, double t, double ms) {
    const FrameCounters& c = f.counters;
    std::ostringstream s;
    s << f.width << "x" << f.height << " t=" << t << " " << ms << " ms, " << c.triangles_in << " triangles, "
      << c.shaded_pixels << " shaded px";
    if (c.wet_material_pixels > 0)
        s << ", wet " << (100.0 * double(c.wet_pixels) / double(c.wet_material_pixels)) << "% of cloth px";
    return s.str();
}

}  // namespace

int run_render(const RenderOptions& o) {
    if (o.time) check_time("--time", *o.time);
    // Refuse unwritable outputs before any work or any folder is made.
    if (!o.out.empty()) check_image_path(o.out);
    if (!o.linear_out.empty()) check_image_path(o.linear_out);
    if (!o.out.empty() && !o.linear_out.empty()) {
        std::error_code ec1, ec2;
        if (std::filesystem::weakly_canonical(o.out, ec1) == std::filesystem::weakly_canonical(o.linear_out, ec2))
            fail("--out and --linear-out name the same file " + o.out);
    }
    Prepared p = prepare(o.scene);
    if (o.time) p.settings.time = *o.time;
    Renderer renderer(p.scene);
    Frame frame;
    auto start = std::chrono::steady_clock::now();
    renderer.render(p.settings, frame);
    double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    // Both files are staged and renamed into place only once both are written.
    std::vector<std::unique_ptr<StagedImage>> staged;
    std::string written;
    for (const std::string* path : {&o.out, &o.linear_out}) {
        if (path->empty()) continue;
        ensure_parent_folder(*path);
        staged.push_back(std::make_unique<StagedImage>(*path));
        if (path == &o.out)
            staged.back()->write_srgb(frame);
        else
            staged.back()->write_linear(frame);
        written += (written.empty() ? "" : ", ") + *path;
    }
    for (auto& image : staged) image->commit();
    std::printf("%s: %s\n", written.empty() ? "rendered (no file written)" : ("wrote " + written).c_str(),
                summary(frame, p.settings.time, ms).c_str());
    return 0;
}

int run_animate(const AnimateOptions& o) {
    check_time("--from", o.from);
    check_time("--to", o.to);
    if (o.frames < 1) fail("--frames must be >= 1");
    int first = o.first.value_or(0), last = o.last.value_or(o.frames - 1);
    if (first < 0 || last >= o.frames || first > last)
        fail("--first/--last: need 0 <= first <= last < frames (" + std::to_string(o.frames) + ")");
    Prepared p = prepare(o.scene);
    std::error_code ec;
    std::filesystem::create_directories(o.out_dir, ec);
    if (ec) fail(o.out_dir + ": cannot create folder (" + ec.message() + ")");
    Renderer renderer(p.scene);
    Frame frame;
    bool tty = ::isatty(STDERR_FILENO);
    int count = last - first + 1;
    for (int i = first; i <= last; ++i) {
        double t = o.frames == 1 ? o.from : o.from + (o.to - o.from) * double(i) / double(o.frames - 1);
        p.settings.time = t;
        renderer.render(p.settings, frame);
        char name[32];
        std::snprintf(name, sizeof name, "frame_%04d.png", i);
        write_srgb_image((std::filesystem::path(o.out_dir) / name).string(), frame);
        int done = i - first + 1;
        if (tty) {
            const int width = 30;
            int filled = done * width / count;
            std::fprintf(stderr, "\r[%s%s] %d/%d frames  t=%.3f", std::string(filled, '#').c_str(),
                         std::string(width - filled, '.').c_str(), done, count, t);
            std::fflush(stderr);
        }
    }
    if (tty) std::fprintf(stderr, "\n");
    std::printf("wrote %d frames (%d..%d of %d) to %s\n", count, first, last, o.frames, o.out_dir.c_str());
    return 0;
}

int run_bench(const BenchOptions& o) {
    if (o.time) check_time("--time", *o.time);
    if (o.frames < 1) fail("--frames must be >= 1");
    if (o.warmup < 0) fail("--warmup must be >= 0");
    Prepared p = prepare(o.scene);
    if (o.time) p.settings.time = *o.time;
    Renderer renderer(p.scene);
    Frame frame;
    for (int i = 0; i < o.warmup; ++i) renderer.render(p.settings, frame);
    // A frame is timed as the peer times it: from its start to the finished framebuffer
    // (scene loading and file output excluded).
    std::vector<double> ms;
    std::vector<FrameTimings> stages;
    for (int i = 0; i < o.frames; ++i) {
        auto start = std::chrono::steady_clock::now();
        renderer.render(p.settings, frame);
        ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count());
        stages.push_back(frame.timings);
    }
    std::vector<double> sorted = ms;
    std::sort(sorted.begin(), sorted.end());
    double median = sorted.size() % 2 ? sorted[sorted.size() / 2]
                                      : 0.5 * (sorted[sorted.size() / 2 - 1] + sorted[sorted.size() / 2]);
    const FrameCounters& c = frame.counters;
    std::printf("median_ms=%.3f min_ms=%.3f frames=%d threads=%d size=%dx%d mode=%s kernels=%s triangles=%llu "
                "shaded_px=%llu ns_per_shaded_px=%.2f\n",
                median, sorted.front(), o.frames, p.settings.threads, p.settings.width, p.settings.height,
                shading_mode_name(p.settings.mode), kernel_path_name(p.settings.kernels),
                (unsigned long long)c.triangles_in, (unsigned long long)c.shaded_pixels, median * 1e6 / double(std::max<uint64_t>(1, c.shaded_pixels)));
    if (o.stages) {
        // Per-stage medians over the timed frames.
        auto med = [&](double FrameTimings::*field) {
            std::vector<double> v;
            for (const FrameTimings& t : stages) v.push_back(t.*field);
            std::sort(v.begin(), v.end());
            return v[v.size() / 2];
        };
        std::printf("stages_ms vertex=%.3f setup_bin=%.3f merge=%.3f tiles=%.3f | thread_ms raster=%.3f gather=%.3f "
                    "shade=%.3f write=%.3f\n",
                    med(&FrameTimings::vertex_ms), med(&FrameTimings::setup_bin_ms), med(&FrameTimings::merge_ms),
                    med(&FrameTimings::tiles_ms), med(&FrameTimings::raster_thread_ms),
                    med(&FrameTimings::gather_thread_ms), med(&FrameTimings::shade_thread_ms),
                    med(&FrameTimings::write_thread_ms));
    }
    return 0;
}

namespace {

// Splits one CSV line into fields; returns false on a malformed number or a wrong field count
// (an empty field, trailing commas included, is malformed).
bool parse_csv_numbers(const std::string& line, double* values, int expected) {
    if (std::count(line.begin(), line.end(), ',') != expected - 1) return false;
    std::istringstream s(line);
    std::string field;
    int n = 0;
    while (std::getline(s, field, ',')) {
        if (n == expected) return false;
        char* end = nullptr;
        const char* begin = field.c_str();
        while (*begin == ' ') ++begin;
        values[n] = std::strtod(begin, &end);
        while (*end == ' ' || *end == '\r') ++end;
        if (end == begin || *end != '\0' || !std::isfinite(values[n])) return false;
        ++n;
    }
    return n == expected;
}

}  // namespace

int run_eval(const EvalOptions& o) {
    WetParams params;
    for (const std::string& a : o.set) {
        size_t eq = a.find('=');
        if (eq == std::string::npos) fail("--set " + a + ": expected NAME=VALUE");
        std::string problem = set_wet_param(params, a.substr(0, eq), a.substr(eq + 1));
        if (!problem.empty()) fail("--set " + a + ": " + problem);
    }
    bool use_double = o.precision == "double";
    std::string line;
    if (!std::getline(std::cin, line)) fail("stdin: empty input, expected the header u,v,x,y,z,t");
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line != "u,v,x,y,z,t") fail("stdin line 1: expected the header u,v,x,y,z,t, got '" + line + "'");
    std::vector<std::array<double, 6>> points;
    for (int number = 2; std::getline(std::cin, line); ++number) {
        if (line.empty() || line == "\r") continue;
        std::array<double, 6> p{};
        if (!parse_csv_numbers(line, p.data(), 6))
            fail("stdin line " + std::to_string(number) + ": expected 6 finite numbers u,v,x,y,z,t");
        if (p[5] < 0.0) fail("stdin line " + std::to_string(number) + ": time t must be >= 0");
        points.push_back(p);
    }
    std::string out = "u,v,x,y,z,t,noise3,D,moving,static,w,M\n";
    char buf[512];
    for (const auto& q : points) {
        double noise, D, moving, stat, w, M;
        if (use_double) {
            noise = noise3_double(q[2], q[3], q[4]);
            D = mask_D_double(params, q[0], q[1]);
            moving = moving_term_double(params, q[5], q[2], q[3], q[4]);
            stat = static_term_double(params, q[2], q[3], q[4]);
            w = (q[5] + moving) - stat;
            M = mask_M_double(D, w);
        } else {
            glm::vec3 p{float(q[2]), float(q[3]), float(q[4])};
            noise = noise3(p.x, p.y, p.z);
            float Df = mask_D(params, glm::vec2(float(q[0]), float(q[1])));
            WetFrame frame = make_wet_frame(params, q[5]);
            float mf = moving_term(params, frame, p), sf = static_term(params, p);
            float wf = mask_threshold(frame.time, mf, sf);
            D = Df, moving = mf, stat = sf, w = wf, M = mask_M(Df, wf);
        }
        std::snprintf(buf, sizeof buf, "%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g\n", q[0], q[1],
                      q[2], q[3], q[4], q[5], noise, D, moving, stat, w, M);
        out += buf;
    }
    std::fwrite(out.data(), 1, out.size(), stdout);
    return 0;
}

}  // namespace wc::app
