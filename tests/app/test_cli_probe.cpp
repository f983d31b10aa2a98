// wetcloth bake-probe and probe mode from the command line: the probe folder it writes, render /
// animate / bench with baked (--probe DIR) or freshly baked probes, and the one-line refusals.
#include "cli_helpers.h"

#include "tests/support.h"

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

using namespace wc::test::cli;

TEST_CASE("bake-probe writes probe.json and EXRs that render --mode probe --probe loads", "[probe]") {
    const std::string dir = scratch_dir("cli-probe");
    const std::string probes = in_dir(dir, "probes");
    const std::string hdr = wc::test::shared_path("assets/hdri/studio_small_05_1k.hdr");
    const std::vector<Result> baked = app_batch({
        {"bake-probe --out " + q(probes) + " --probe-size 16 --size 64x36 --grid 16 --time 0.5", ""},
        {"bake-probe --out " + q(in_dir(dir, "hdr")) + " --probe-size 8 --size 64x36 --grid 16 --env " + q(hdr), ""},
    });
    for (const Result& r : baked) {
        INFO("output: " << r.out);
        REQUIRE(r.code == 0);
        const std::vector<std::string> lines = nonempty_lines(r.out);
        REQUIRE(lines.size() == 2);  // one per probe (the built-in scene has one wet cloth), then the summary
        CHECK(contains(lines[0], "probe 'cloth' at ("));
        CHECK(contains(lines[0], " levels, bake "));
        CHECK(contains(lines[0], " MiB"));
        CHECK(contains(lines[1], "wrote 1 probe(s)"));
    }
    CHECK(contains(baked[0].out, "16x16 x 6 faces"));
    CHECK(contains(baked[1].out, hdr));

    // The folder: the listing, the probe's description, every face of every level.
    REQUIRE(fs::exists(in_dir(probes, "probes.json")));
    const std::string probe0 = in_dir(probes, "probe0");
    std::ifstream in(in_dir(probe0, "probe.json"));
    const nlohmann::json doc = nlohmann::json::parse(in);
    CHECK(doc["size"] == 16);
    CHECK(doc["name"] == "cloth");
    const int levels = doc["levels"].get<int>();
    REQUIRE(levels >= 2);
    for (int l = 0; l < levels; ++l)
        for (const char* face : {"px", "nx", "py", "ny", "pz", "nz"}) {
            const std::string file = in_dir(probe0, "level" + std::to_string(l) + "_" + face + ".exr");
            INFO(file);
            REQUIRE(fs::exists(file));
        }
    const wc::ImageRGB face = wc::read_image_rgb(in_dir(probe0, "level1_py.exr"));
    CHECK(face.width == 8);

    const std::string png = in_dir(dir, "probe.png"), baked_png = in_dir(dir, "baked.png");
    const std::vector<Result> used = app_batch({
        {"render --mode probe --probe " + q(probes) + " --size 64x36 --grid 16 --out " + q(png), ""},
        {"render --mode probe --probe-size 8 --size 64x36 --grid 16 --out " + q(baked_png), ""},
        {"bench --mode probe --probe " + q(probes) + " --size 32x18 --grid 16 --frames 1 --warmup 0", ""},
    });
    for (const Result& r : used) {
        INFO("output: " << r.out);
        CHECK(r.code == 0);
    }
    CHECK(fs::exists(png));
    CHECK(fs::exists(baked_png));
    CHECK(contains(used[1].out, "probe 'cloth'"));  // render bakes and reports its probes
    CHECK(contains(used[2].out, "mode=probe"));
}

TEST_CASE("bake-probe and probe mode refuse bad input with one line naming the file", "[probe]") {
    const std::string dir = scratch_dir("cli-probe-bad");
    const std::string missing = in_dir(dir, "no-such-sky.hdr");
    const std::string empty = in_dir(dir, "empty");
    fs::create_directories(empty);
    const std::string out = q(in_dir(dir, "out"));
    const std::vector<Result> r = app_batch({
        {"bake-probe --out " + out + " --env " + q(missing), ""},
        {"render --mode probe --size 32x18 --env " + q(missing) + " --out " + q(in_dir(dir, "x.png")), ""},
        {"render --mode probe --size 32x18 --probe " + q(in_dir(dir, "no-such-dir")), ""},
        {"render --mode probe --size 32x18 --grid 8 --probe " + q(empty), ""},
        {"bake-probe --out " + out + " --probe-size 3", ""},
        {"render --size 32x18 --env " + q(missing), ""},
        {"render --mode probe --size 32x18 --probe " + q(empty) + " --probe-size 8", ""},
    });
    // (The engine tests cover unreadable images and every broken-folder case.)
    const std::vector<std::vector<std::string>> needles = {
        {missing},
        {missing},
        {"no-such-dir", "no such folder"},
        {"probes.json"},
        {"--probe-size 3"},
        {"--env", "--mode probe"},
        {"--probe", "--probe-size"},
    };
    for (size_t i = 0; i < r.size(); ++i) {
        INFO("command " << i);
        CHECK(r[i].code == 1);
        const auto& n = needles[i];
        if (n.size() == 1)
            check_one_line_failure(r[i], {n[0]});
        else
            check_one_line_failure(r[i], {n[0], n[1]});
    }
    CHECK(!fs::exists(in_dir(dir, "out")));
    CHECK(!fs::exists(in_dir(dir, "x.png")));
}
