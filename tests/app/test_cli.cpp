// The wetcloth command line, run as a user would: help, render, animate, eval, and the refusals
// of bad input (one line that names the problem, a non-zero exit, no output file left behind).
#include "cli_helpers.h"

#include "engine/image/image_io.h"
#include "engine/pipeline/pipeline.h"
#include "tests/support.h"

#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <random>
#include <string>
#include <vector>

using namespace wc::test::cli;
using wc::test::shared_path;

namespace {

std::string bench() { return shared_path("bench/drape.gltf"); }

// Pixels (of width*height) where any channel's code differs, and the largest code difference.
struct Diff {
    int pixels = 0, max_code = 0;
};
Diff diff_codes(const std::vector<int>& a, const std::vector<int>& b) {
    Diff d;
    REQUIRE(a.size() == b.size());
    for (size_t p = 0; p + 2 < a.size(); p += 3) {
        int m = 0;
        for (int c = 0; c < 3; ++c) m = std::max(m, std::abs(a[p + c] - b[p + c]));
        if (m > 0) ++d.pixels;
        d.max_code = std::max(d.max_code, m);
    }
    return d;
}

// Pixels whose red code is > 0 (in --mode wetmask: red = M > 0, i.e. wet).
int red_pixels(const std::vector<int>& codes) {
    int n = 0;
    for (size_t p = 0; p + 2 < codes.size(); p += 3) n += codes[p] > 0 ? 1 : 0;
    return n;
}

std::string csv_file(const std::string& dir, const std::string& name, const std::string& content) {
    std::string path = in_dir(dir, name);
    write_file(path, content);
    return path;
}

constexpr int kNoise = 6, kD = 7, kMoving = 8, kStatic = 9, kW = 10, kM = 11;

}  // namespace

// ---------------------------------------------------------------------------------------------
// Help

TEST_CASE("help of the app and of each command exits 0 and names the options") {
    struct Case {
        const char* args;
        std::vector<const char*> words;
    };
    std::vector<Case> cases = {
        {"--help", {"render", "animate", "eval", "--help"}},
        {"render --help",
         {"--time", "--size", "--threads", "--set", "--out", "--linear-out", "--mode", "--wet", "scene"}},
        {"animate --help",
         {"--from", "--to", "--frames", "--out-dir", "--first", "--last", "--size", "--threads", "--set", "--mode",
          "--wet"}},
        {"eval --help", {"--set", "--precision", "float", "double"}},
    };
    std::vector<Command> commands;
    for (const Case& c : cases) commands.push_back({c.args, ""});
    std::vector<Result> results = app_batch(commands);
    for (size_t i = 0; i < cases.size(); ++i) {
        INFO("wetcloth " << cases[i].args << ": " << results[i].out);
        CHECK(results[i].code == 0);
        for (const char* word : cases[i].words) {
            INFO(word);
            CHECK(contains(results[i].out, word));
        }
    }
    // Each command's help is its own, not the app's.
    CHECK(!contains(results[3].out, "--linear-out"));
    CHECK(!contains(results[1].out, "--frames"));
}

// ---------------------------------------------------------------------------------------------
// render

TEST_CASE("render of the built-in scene writes a PNG and a linear EXR of the requested size") {
    std::string dir = scratch_dir("cli-builtin"), odd = scratch_dir("cli-odd");
    std::string png = in_dir(dir, "a.png"), exr = in_dir(dir, "a.exr"), odd_png = in_dir(odd, "odd.png");
    std::vector<Result> runs = app_batch({{"render --size 64x36 --out " + q(png) + " --linear-out " + q(exr), ""},
                                          {"render --size 3x17 --out " + q(odd_png), ""}});
    const Result& r = runs[0];
    INFO(r.out);
    REQUIRE(r.code == 0);
    std::vector<std::string> lines = nonempty_lines(r.out);
    REQUIRE(lines.size() == 1);
    CHECK(contains(lines[0], "wrote " + png));
    CHECK(contains(lines[0], "64x36"));
    CHECK(entries(dir) == std::vector<std::string>{"a.exr", "a.png"});  // and no temporary file

    wc::ImageRGB srgb = wc::read_image_rgb(png);
    CHECK(srgb.width == 64);
    CHECK(srgb.height == 36);
    wc::ImageRGB linear = wc::read_image_rgb(exr);
    REQUIRE(linear.width == 64);
    REQUIRE(linear.height == 36);
    REQUIRE(linear.rgb.size() == srgb.rgb.size());

    int bad = 0;
    for (float v : linear.rgb) bad += (std::isfinite(v) && v >= 0.0f) ? 0 : 1;
    CHECK(bad == 0);

    // The PNG is the sRGB encoding of the EXR's linear values (exposure already applied).
    wc::Frame frame;
    frame.width = linear.width;
    frame.height = linear.height;
    frame.exposure = 1.0f;
    frame.rgb = linear.rgb;
    std::vector<unsigned char> expected = frame_to_srgb8(frame);
    std::vector<int> codes = png_codes(srgb);
    std::vector<int> expected_codes(expected.begin(), expected.end());
    Diff d = diff_codes(codes, expected_codes);
    INFO("pixels differing " << d.pixels << ", largest difference " << d.max_code << " codes");
    CHECK(d.max_code <= 1);

    // Not a blank frame (else the comparison above proves little), and per channel the EXR's
    // brightest pixel is the PNG's brightest.
    int lo = 255, hi = 0;
    for (int c : codes) lo = std::min(lo, c), hi = std::max(hi, c);
    CHECK(hi - lo > 32);
    for (int c = 0; c < 3; ++c) {
        size_t best = c;
        int png_max = 0;
        for (size_t i = c; i < linear.rgb.size(); i += 3) {
            if (linear.rgb[i] > linear.rgb[best]) best = i;
            png_max = std::max(png_max, codes[i]);
        }
        CHECK(codes[best] == png_max);
    }

    // An odd, portrait size comes out exactly as asked.
    INFO(runs[1].out);
    REQUIRE(runs[1].code == 0);
    wc::ImageRGB small = wc::read_image_rgb(odd_png);
    CHECK(small.width == 3);
    CHECK(small.height == 17);
}

TEST_CASE("render of the bench scene takes --set overrides") {
    std::string dir = scratch_dir("cli-set");
    std::string base = in_dir(dir, "base.png"), set = in_dir(dir, "set.png");
    std::vector<Result> runs = app_batch(
        {{"render " + q(bench()) + " --size 64x36 --out " + q(base), ""},
         {"render " + q(bench()) + " --size 64x36 --set roughness_wet=0.5 --set drift=0.1,0.1,0.1 --out " + q(set),
          ""}});
    INFO(runs[0].out << runs[1].out);
    REQUIRE(runs[0].code == 0);
    REQUIRE(runs[1].code == 0);
    CHECK(nonempty_lines(runs[1].out).size() == 1);
    wc::ImageRGB image = wc::read_image_rgb(set);
    CHECK(image.width == 64);
    CHECK(image.height == 36);
    // The overrides reach the renderer: the frame is not the default one.
    CHECK(read_bytes(set) != read_bytes(base));
}

TEST_CASE("render refuses bad --set overrides with one line naming the parameter") {
    struct Case {
        const char* set;
        const char* name;
    };
    std::vector<Case> cases = {{"beta=2", "beta"},
                               {"nope=1", "nope"},
                               {"drift=1,2", "drift"},
                               {"mask_octaves=nan", "mask_octaves"}};
    std::vector<std::string> dirs;
    std::vector<Command> commands;
    for (const Case& c : cases) {
        dirs.push_back(scratch_dir("cli-badset"));
        commands.push_back(
            {"render " + q(bench()) + " --size 32x18 --set " + q(c.set) + " --out " + q(in_dir(dirs.back(), "o.png")),
             ""});
    }
    std::vector<Result> results = app_batch(commands);
    for (size_t i = 0; i < cases.size(); ++i) {
        INFO("--set " << cases[i].set);
        check_one_line_failure(results[i], {"--set", cases[i].name});
        CHECK(entries(dirs[i]).empty());
    }
}

TEST_CASE("render --wet all makes the bench ground wet too") {
    std::string dir = scratch_dir("cli-wet"), bad_dir = scratch_dir("cli-wetbad");
    std::string cloth = in_dir(dir, "cloth.png"), all = in_dir(dir, "all.png"), ground = in_dir(dir, "ground.png");
    std::string common = "render " + q(bench()) + " --size 96x54 --mode wetmask --out ";
    std::vector<Result> runs = app_batch({{common + q(cloth), ""},
                                          {common + q(all) + " --wet all", ""},
                                          {common + q(ground) + " --wet ground", ""},
                                          {common + q(in_dir(bad_dir, "o.png")) + " --wet nosuchmaterial", ""}});
    INFO(runs[0].out << runs[1].out << runs[2].out);
    REQUIRE(runs[0].code == 0);
    REQUIRE(runs[1].code == 0);
    REQUIRE(runs[2].code == 0);

    // More pixels are wet (red in the wetmask view) once the ground is wet as well.
    std::vector<int> cloth_codes = png_codes(wc::read_image_rgb(cloth));
    int wet_cloth = red_pixels(cloth_codes);
    int wet_all = red_pixels(png_codes(wc::read_image_rgb(all)));
    INFO("wet pixels: cloth only " << wet_cloth << ", all " << wet_all);
    CHECK(wet_cloth > 0);
    CHECK(wet_all > wet_cloth);
    int blue = 0;  // the wetmask view draws red = M > 0, green = M, no blue
    for (size_t i = 2; i < cloth_codes.size(); i += 3) blue = std::max(blue, cloth_codes[i]);
    CHECK(blue == 0);

    // The printed share is of a different set of pixels.
    double s0 = wet_share(runs[0].out), s1 = wet_share(runs[1].out);
    CHECK(s0 > 0.0);
    CHECK(s1 > 0.0);
    CHECK(s0 != s1);

    // The bench has two materials (wet_cotton, ground): "--wet ground" is "--wet all".
    CHECK(read_bytes(ground) == read_bytes(all));

    // An unknown material name is refused.
    check_one_line_failure(runs[3], {"--wet", "nosuchmaterial"});
    CHECK(entries(bad_dir).empty());
}

TEST_CASE("render is byte-identical for any thread count and deterministic in --time") {
    std::string dir = scratch_dir("cli-threads");
    std::vector<std::string> extra = {"--time 0.45 --threads 1", "--time 0.45 --threads 2", "--time 1.5 --threads 2"};
    std::vector<Command> commands;
    for (size_t i = 0; i < extra.size(); ++i)
        commands.push_back({"render " + q(bench()) + " --size 160x90 " + extra[i] + " --out " +
                                q(in_dir(dir, "t" + std::to_string(i) + ".png")),
                            ""});
    std::vector<Result> runs = app_batch(commands);
    std::vector<std::string> images;
    for (size_t i = 0; i < extra.size(); ++i) {
        INFO(extra[i] << ": " << runs[i].out);
        REQUIRE(runs[i].code == 0);
        images.push_back(read_bytes(in_dir(dir, "t" + std::to_string(i) + ".png")));
    }
    CHECK(images[0] == images[1]);
    CHECK(contains(runs[0].out, "t=0.45"));
    // The same work counters whatever the threads.
    CHECK(wet_share(runs[0].out) == wet_share(runs[1].out));
    // Another time is another frame.
    CHECK(contains(runs[2].out, "t=1.5"));
    CHECK(images[2] != images[1]);
}

// ---------------------------------------------------------------------------------------------
// Bad input

TEST_CASE("render refuses bad input with one line naming the problem and writes nothing") {
    std::string fixtures = scratch_dir("cli-fixtures");
    std::string garbage = in_dir(fixtures, "x.gltf"), empty = in_dir(fixtures, "x.glb");
    std::string folder = in_dir(fixtures, "scene_folder.gltf"), missing = in_dir(fixtures, "missing.gltf");
    std::string bytes;
    uint32_t state = 12345;
    for (int i = 0; i < 600; ++i) {
        state = state * 1664525u + 1013904223u;
        bytes += char(state >> 24);
    }
    bytes[0] = char(0x89);  // never valid JSON
    write_file(garbage, bytes);
    write_file(empty, "");
    fs::create_directories(folder);

    struct Case {
        std::string args;
        std::vector<std::string> names;
    };
    std::vector<Case> cases = {
        {q(missing), {"missing.gltf"}},
        {q(folder), {"scene_folder.gltf"}},
        {q(garbage), {"x.gltf"}},
        {q(empty), {"x.glb"}},
        {"--size 0x10", {"--size", "0x10"}},
        {"--size -5x5", {"--size", "-5x5"}},
        {"--size 100000x100", {"--size", "100000x100"}},
        {"--size abc", {"--size", "abc"}},
        {"--threads -1", {"--threads"}},
        {"--threads abc", {"--threads"}},
        {"--time nan", {"--time"}},
        {"--time -1", {"--time"}},
        {"--time inf", {"--time"}},
        {"--mode nosuch", {"--mode"}},
        {"--frobnicate", {"--frobnicate"}},
    };
    std::vector<std::string> dirs;
    std::vector<Command> commands;
    for (const Case& c : cases) {
        dirs.push_back(scratch_dir("cli-bad"));
        // A size of the case's own, else a small one (a second --size would be refused anyway).
        std::string size = c.args.rfind("--size", 0) == 0 ? "" : "--size 16x16 ";
        commands.push_back({"render " + size + c.args + " --out " + q(in_dir(dirs.back(), "o.png")) + " --linear-out " +
                                q(in_dir(dirs.back(), "o.exr")),
                            ""});
    }
    std::vector<Result> results = app_batch(commands);
    for (size_t i = 0; i < cases.size(); ++i) {
        INFO("wetcloth " << commands[i].args);
        check_one_line_failure(results[i], {});
        for (const std::string& name : cases[i].names) {
            INFO("expected the message to name: " << name);
            CHECK(contains(results[i].out, name));
        }
        INFO("left behind: " << join(entries(dirs[i])));
        CHECK(entries(dirs[i]).empty());
    }
    // The fixtures are untouched.
    CHECK(entries(fixtures) == std::vector<std::string>{"scene_folder.gltf", "x.glb", "x.gltf"});
}

TEST_CASE("render --out into a folder that cannot be created fails naming it and writes nothing") {
    std::string dir = scratch_dir("cli-outdir");
    std::string blocker = in_dir(dir, "blocker");
    write_file(blocker, "");
    std::vector<Result> runs = app_batch({
        {"render --size 16x16 --out " + q(in_dir(dir, "blocker/sub/o.png")), ""},
        // Only an EXR asked for (no PNG), into an impossible folder.
        {"render --size 16x16 --out '' --linear-out " + q(in_dir(dir, "blocker/sub/o.exr")), ""},
        // A format OpenImageIO cannot write.
        {"render --size 16x16 --out " + q(in_dir(dir, "o.txt")), ""},
        // No command at all (CLI11's own refusal).
        {"", ""},
    });
    check_one_line_failure(runs[0], {"blocker/sub"});
    check_one_line_failure(runs[1], {"blocker/sub"});
    check_one_line_failure(runs[2], {"o.txt"});
    check_one_line_failure(runs[3], {});
    INFO("left behind: " << join(entries(dir)));
    CHECK(entries(dir) == std::vector<std::string>{"blocker"});
    CHECK(fs::is_regular_file(blocker));
    CHECK(fs::file_size(blocker) == 0);
}

TEST_CASE("animate refuses bad input with one line naming the problem and writes no frame") {
    struct Case {
        std::string args;
        std::string name;
    };
    std::vector<Case> cases = {
        {"--from 0 --to 1 --frames 0", "--frames"},
        {"--from 0 --to 1 --frames 3 --first 5 --last 2", "--first"},
        {"--from 0 --to 1 --frames 3 --last 3", "--last"},
        {"--from nan --to 1 --frames 3", "--from"},
    };
    std::vector<std::string> dirs;
    std::vector<Command> commands;
    for (const Case& c : cases) {
        dirs.push_back(scratch_dir("cli-animbad"));
        commands.push_back({"animate --size 16x16 " + c.args + " --out-dir " + q(in_dir(dirs.back(), "frames")), ""});
    }
    std::string dir = scratch_dir("cli-animout");
    write_file(in_dir(dir, "blocker"), "");
    commands.push_back(
        {"animate --size 16x16 --from 0 --to 1 --frames 2 --out-dir " + q(in_dir(dir, "blocker/sub")), ""});
    std::vector<Result> results = app_batch(commands);
    for (size_t i = 0; i < cases.size(); ++i) {
        INFO("wetcloth " << commands[i].args);
        check_one_line_failure(results[i], {cases[i].name});
        std::string frames = in_dir(dirs[i], "frames");
        INFO("left behind: " << join(entries(frames)));
        CHECK(entries(frames).empty());
        CHECK(entries(dirs[i]).size() <= 1);  // at most the (empty) frames folder
    }
    check_one_line_failure(results.back(), {"blocker/sub"});
    CHECK(entries(dir) == std::vector<std::string>{"blocker"});
}

// ---------------------------------------------------------------------------------------------
// animate

TEST_CASE("animate writes frame_NNNN.png for the range and sharding gives the same frames") {
    std::string full = scratch_dir("cli-anim-full"), shard = scratch_dir("cli-anim-shard"),
                ref = scratch_dir("cli-anim-ref");
    std::string common = "animate --size 48x27 --from 0 --to 0.6 --frames 4 --out-dir ";
    std::string single = in_dir(ref, "render_t0.png");
    std::vector<Result> runs = app_batch({{common + q(full), ""},
                                          {common + q(shard) + " --first 1 --last 2", ""},
                                          {"render --size 48x27 --time 0 --out " + q(single), ""}});
    const Result &r = runs[0], &s = runs[1];
    INFO(r.out << s.out << runs[2].out);
    REQUIRE(r.code == 0);
    REQUIRE(s.code == 0);
    REQUIRE(runs[2].code == 0);
    CHECK(nonempty_lines(r.out).size() == 1);
    CHECK(contains(r.out, "4 frames"));
    CHECK(entries(full) ==
          std::vector<std::string>{"frame_0000.png", "frame_0001.png", "frame_0002.png", "frame_0003.png"});

    CHECK(nonempty_lines(s.out).size() == 1);
    CHECK(contains(s.out, "2 frames"));
    CHECK(entries(shard) == std::vector<std::string>{"frame_0001.png", "frame_0002.png"});
    for (const char* name : {"frame_0001.png", "frame_0002.png"}) {
        INFO(name);
        CHECK(read_bytes(in_dir(shard, name)) == read_bytes(in_dir(full, name)));
    }

    // Each frame has the requested size, and the wet pattern moves over the range.
    wc::ImageRGB f0 = wc::read_image_rgb(in_dir(full, "frame_0000.png"));
    wc::ImageRGB f3 = wc::read_image_rgb(in_dir(full, "frame_0003.png"));
    CHECK(f0.width == 48);
    CHECK(f0.height == 27);
    CHECK(f3.width == 48);
    CHECK(f3.height == 27);
    Diff d = diff_codes(png_codes(f0), png_codes(f3));
    INFO("frame 0 vs 3: " << d.pixels << " of " << 48 * 27 << " pixels differ, by up to " << d.max_code << " codes");
    CHECK(d.pixels > 48 * 27 / 100);
    CHECK(d.max_code > 8);
    CHECK(read_bytes(in_dir(full, "frame_0001.png")) != read_bytes(in_dir(full, "frame_0002.png")));

    // Frame 0 is at exactly --from: the same image as a render at that time.
    CHECK(read_bytes(single) == read_bytes(in_dir(full, "frame_0000.png")));
}

// ---------------------------------------------------------------------------------------------
// eval
//
// One input file serves the good-path eval tests: the reference point, rows for the %.9g
// formatting, rows with t = 2, and random rows with dyadic inputs (exact in float and double, so
// both paths see the same point; scene-scale positions, since float's own quantisation of F_a p
// grows with |p|). It is run once per precision and the results shared.

namespace {

constexpr size_t kRowReference = 0, kRowFormat = 1, kRowT2 = 3, kCountT2 = 48, kRowRandom = kRowT2 + kCountT2,
                 kCountRandom = 300, kRows = kRowRandom + kCountRandom;

struct EvalRuns {
    std::string input;
    Result by_default, single, twice;  // (no --precision), float, double
};

const EvalRuns& eval_runs() {
    static EvalRuns runs = [] {
        EvalRuns e;
        std::string text = "u,v,x,y,z,t\n";
        text += "0,0,3.14,42,7,0.3\n";
        text += "0.33333333333333331,0.1,123456789.123,-2.5,1e-10,0.125\n";
        text += "0.7,0.2,1.5,2.25,3.75,2\n";
        std::mt19937 rng(2024);
        std::uniform_real_distribution<double> uv(-3.0, 3.0), xyz(-5.0, 5.0);
        char line[256];
        std::snprintf(line, sizeof line, "0.3,0.6,1,2,3,2\n");
        text += line;
        for (size_t i = 1; i < kCountT2; ++i) {
            std::snprintf(line, sizeof line, "%.6f,%.6f,%.6f,%.6f,%.6f,2\n", uv(rng), uv(rng), xyz(rng), xyz(rng),
                          xyz(rng));
            text += line;
        }
        std::uniform_int_distribution<int> uvi(-4 * 1024, 4 * 1024), xyzi(-4 * 256, 4 * 256), ti(0, 1000 * 256);
        for (size_t i = 0; i < kCountRandom; ++i) {
            std::snprintf(line, sizeof line, "%.17g,%.17g,%.17g,%.17g,%.17g,%.17g\n", uvi(rng) / 1024.0,
                          uvi(rng) / 1024.0, xyzi(rng) / 256.0, xyzi(rng) / 256.0, xyzi(rng) / 256.0, ti(rng) / 256.0);
            text += line;
        }
        e.input = csv_file(scratch_dir("cli-eval"), "points.csv", text);
        std::vector<Result> r =
            app_batch({{"eval", e.input}, {"eval --precision float", e.input}, {"eval --precision double", e.input}});
        e.by_default = r[0];
        e.single = r[1];
        e.twice = r[2];
        return e;
    }();
    return runs;
}

// The parsed output of one precision's run, checked for shape.
Csv eval_csv(const Result& r) {
    INFO(r.out.substr(0, 400));
    REQUIRE(r.code == 0);
    Csv csv = parse_csv(r.out);
    REQUIRE(csv.rows.size() == kRows);
    for (const auto& row : csv.rows) REQUIRE(row.size() == 12);
    return csv;
}

}  // namespace

TEST_CASE("eval prints the exact header and the reference noise value") {
    const EvalRuns& e = eval_runs();
    for (const Result* r : {&e.single, &e.twice}) {
        INFO(r->out.substr(0, 400));
        REQUIRE(r->code == 0);
        CHECK(r->out.rfind("u,v,x,y,z,t,noise3,D,moving,static,w,M\n", 0) == 0);
        CHECK(nonempty_lines(r->out).size() == kRows + 1);
    }
    Csv f = eval_csv(e.single), d = eval_csv(e.twice);
    CHECK(f.header ==
          std::vector<std::string>{"u", "v", "x", "y", "z", "t", "noise3", "D", "moving", "static", "w", "M"});
    CHECK(d.header == f.header);
    for (const Csv* csv : {&f, &d}) {
        const auto& row = csv->rows[kRowReference];
        // The inputs are echoed.
        CHECK(row[0] == "0");
        CHECK(row[1] == "0");
        CHECK(row[2] == "3.14");
        CHECK(row[3] == "42");
        CHECK(row[4] == "7");
        CHECK(row[5] == "0.3");
        CHECK(num(row[kD]) == 0.5);  // uv = 0,0
    }
    CHECK(std::abs(num(f.rows[kRowReference][kNoise]) - 0.136919959) <= 1e-6);
    CHECK(std::abs(num(d.rows[kRowReference][kNoise]) - 0.13691995878400012) <= 1e-9);
    CHECK(d.rows[kRowReference][kNoise] == "0.136919959");  // %.9g: nine significant digits
    // The default precision is the float path.
    CHECK(e.by_default.code == 0);
    CHECK(e.by_default.out == e.single.out);
    CHECK(e.single.out != e.twice.out);
}

TEST_CASE("eval formats every value with nine significant digits") {
    const EvalRuns& e = eval_runs();
    for (const Result* r : {&e.single, &e.twice}) {
        Csv csv = eval_csv(*r);
        const auto& row = csv.rows[kRowFormat];
        CHECK(row[0] == "0.333333333");
        CHECK(row[1] == "0.1");
        CHECK(row[2] == "123456789");
        CHECK(row[3] == "-2.5");
        CHECK(row[4] == "1e-10");
        CHECK(row[5] == "0.125");
        int mismatched = 0;
        for (const auto& fields : csv.rows)
            for (const std::string& field : fields) {
                char again[64];
                std::snprintf(again, sizeof again, "%.9g", num(field));
                if (field != again) {
                    UNSCOPED_INFO("not %.9g: " << field);
                    ++mismatched;
                }
            }
        CHECK(mismatched == 0);
    }
}

TEST_CASE("eval rows with t = 2 have w > 1 and M = 1 - D") {
    const EvalRuns& e = eval_runs();
    for (const Result* r : {&e.single, &e.twice}) {
        Csv csv = eval_csv(*r);
        int varied = 0;
        for (size_t i = kRowT2; i < kRowT2 + kCountT2; ++i) {
            const auto& row = csv.rows[i];
            REQUIRE(row[5] == "2");
            double D = num(row[kD]), w = num(row[kW]), M = num(row[kM]);
            INFO(join(row));
            CHECK(w > 1.0);
            CHECK(std::abs(M - (1.0 - D)) <= 1e-6);
            varied += D != 0.5 ? 1 : 0;
        }
        CHECK(varied > int(kCountT2) / 2);  // the rows are not all one trivial point
    }
}

TEST_CASE("eval float and double agree on random rows") {
    const EvalRuns& e = eval_runs();
    Csv f = eval_csv(e.single), d = eval_csv(e.twice);
    double worst[12] = {};
    for (size_t i = kRowRandom; i < kRows; ++i) {
        for (int k = 0; k < 6; ++k) CHECK(f.rows[i][k] == d.rows[i][k]);
        for (int k : {kNoise, kD, kMoving, kStatic})
            worst[k] = std::max(worst[k], std::abs(num(f.rows[i][k]) - num(d.rows[i][k])));
    }
    INFO("largest |float - double|: noise3 " << worst[kNoise] << ", D " << worst[kD] << ", moving " << worst[kMoving]
                                             << ", static " << worst[kStatic]);
    CHECK(worst[kNoise] <= 2e-6);
    CHECK(worst[kD] <= 2e-6);
    CHECK(worst[kMoving] <= 2e-6);
    CHECK(worst[kStatic] <= 2e-6);
    CHECK(worst[kNoise] > 0.0);  // the two paths really are two
}

TEST_CASE("eval --set reaches the mask") {
    const EvalRuns& e = eval_runs();
    std::vector<Result> runs = app_batch({{"eval --set mask_frequency=1", e.input}, {"eval --set beta=3", e.input}});
    Csv a = eval_csv(e.single), b = eval_csv(runs[0]);
    size_t row = kRowT2;  // 0.3,0.6,1,2,3,2
    CHECK(a.rows[row][0] == "0.3");
    CHECK(num(a.rows[row][kD]) != num(b.rows[row][kD]));
    int changed = 0;
    for (size_t i = kRowT2; i < kRows; ++i) changed += a.rows[i][kD] != b.rows[i][kD] ? 1 : 0;
    CHECK(changed > int(kRows - kRowT2) / 2);
    // mask_frequency is a D parameter: the noise of p is not touched.
    for (size_t i = 0; i < kRows; ++i) CHECK(a.rows[i][kNoise] == b.rows[i][kNoise]);
    check_one_line_failure(runs[1], {"beta"});
}

TEST_CASE("eval accepts CRLF lines and a last line without newline") {
    std::string dir = scratch_dir("cli-eval-crlf");
    std::string unix_in = csv_file(dir, "unix.csv", "u,v,x,y,z,t\n0.5,0.25,1,2,3,4\n0,0,-1,-2,-3,0\n");
    std::string dos_in = csv_file(dir, "dos.csv", "u,v,x,y,z,t\r\n0.5,0.25,1,2,3,4\r\n\r\n0,0,-1,-2,-3,0");
    std::vector<Result> runs = app_batch({{"eval", unix_in}, {"eval", dos_in}});
    INFO(runs[0].out << runs[1].out);
    REQUIRE(runs[0].code == 0);
    REQUIRE(runs[1].code == 0);
    CHECK(runs[0].out == runs[1].out);
    CHECK(parse_csv(runs[0].out).rows.size() == 2);
}

TEST_CASE("eval refuses bad input with one line naming the line number") {
    std::string dir = scratch_dir("cli-eval-bad");
    struct Case {
        const char* name;
        const char* text;
        const char* where;
    };
    std::vector<Case> cases = {
        {"missing header", "0,0,3.14,42,7,0.3\n", "line 1"},
        {"wrong header", "u,v,x,y,z\n0,0,3.14,42,7\n", "line 1"},
        {"five fields", "u,v,x,y,z,t\n0,0,1,2,3\n", "line 2"},
        {"seven fields", "u,v,x,y,z,t\n0,0,1,2,3,4,5\n", "line 2"},
        {"abc", "u,v,x,y,z,t\n0,0,1,2,3,4\nabc,0,1,2,3,4\n", "line 3"},
        {"nan after a blank line", "u,v,x,y,z,t\n0,0,1,2,3,4\n\n0,0,nan,2,3,4\n", "line 4"},
        {"negative t", "u,v,x,y,z,t\n0,0,1,2,3,-1\n", "line 2"},
    };
    std::vector<Command> commands;
    for (size_t i = 0; i < cases.size(); ++i)
        commands.push_back({"eval", csv_file(dir, "bad" + std::to_string(i) + ".csv", cases[i].text)});
    commands.push_back({"eval", csv_file(dir, "empty.csv", "")});
    std::vector<Result> results = app_batch(commands);
    for (size_t i = 0; i < cases.size(); ++i) {
        INFO(cases[i].name);
        check_one_line_failure(results[i], {"stdin", cases[i].where});
        CHECK(!contains(results[i].out, "noise3"));  // no partial CSV on stdout
    }
    INFO("empty stdin");
    check_one_line_failure(results[cases.size()], {"stdin"});
    CHECK(contains(results[cases.size()].out, "empty"));
}

// ---------------------------------------------------------------------------------------------
// bench, bench-cores (timings themselves are checked by perf/, never here)

namespace {
// key=value fields of one output line, as perf/compare_peer.py and perf/scaling.py read them.
double field(const std::string& line, const std::string& key) {
    std::smatch m;
    if (!std::regex_search(line, m, std::regex("(^| )" + key + "=([0-9.eE+-]+)"))) return -1.0;
    return std::stod(m[2].str());
}
}  // namespace

TEST_CASE("bench prints median, min, counts and the stage medians on the lines the scripts read") {
    Result r = app("bench --grid 8 --size 64x36 --frames 3 --warmup 1 --threads 2 --stages");
    INFO(r.out);
    REQUIRE(r.code == 0);
    std::istringstream lines(r.out);
    std::string first, second;
    std::getline(lines, first);
    std::getline(lines, second);
    CHECK(field(first, "median_ms") > 0.0);
    CHECK(field(first, "min_ms") > 0.0);
    CHECK(field(first, "min_ms") <= field(first, "median_ms"));
    CHECK(field(first, "threads") == 2.0);
    CHECK(contains(first, "size=64x36"));
    CHECK(field(first, "triangles") > 2.0 * 8 * 8);  // the cloth's 128 and the ground's
    CHECK(field(first, "shaded_px") > 0.0);
    CHECK(field(first, "shaded_px") <= 64.0 * 36.0);
    CHECK(contains(second, "stages_ms"));
    for (const char* stage : {"vertex", "setup_bin", "merge", "tiles", "raster", "gather", "shade", "write"}) {
        INFO(stage);
        CHECK(field(second, stage) >= 0.0);
    }
}

TEST_CASE("bench-cores prints one line per kernel with both timings and their ratio") {
    Result r = app("bench-cores --reps 1");
    INFO(r.out);
    REQUIRE(r.code == 0);
    std::istringstream lines(r.out);
    std::string line;
    std::vector<std::string> kernels;
    while (std::getline(lines, line)) {
        std::smatch m;
        REQUIRE(std::regex_search(line, m, std::regex("^kernel=(\\w+) ")));
        kernels.push_back(m[1].str());
        const double one = field(line, "one_thread_ms"), two = field(line, "two_threads_ms");
        CHECK(one > 0.0);
        CHECK(two > 0.0);
        CHECK(field(line, "scaling") == Approx(2.0 * one / two).epsilon(0.01));
    }
    CHECK(kernels == std::vector<std::string>{"latency", "throughput", "memory"});
    CHECK(app("bench-cores --reps 0").code != 0);
}
