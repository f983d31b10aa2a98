// Rain from the command line: --rain DENSITY and --no-rain on render, animate, bench and
// profile (the profile's stage "rain" and its counters), the reference's rain-free note, and the
// refusals of bad rain options.
#include "cli_helpers.h"

#include "engine/image/image_io.h"
#include "tests/support.h"

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include <string>
#include <vector>

using namespace wc::test::cli;
using wc::test::shared_path;

TEST_CASE("rain: --rain draws streaks on render, animate, bench and profile; --no-rain and no rain are the same image",
          "[rain]") {
    const std::string dir = scratch_dir("cli-rain");
    const std::string size = " --size 160x96 --threads 2";
    const std::string bench = q(shared_path("bench/drape.gltf"));
    const std::vector<Result> r = app_batch({
        {"render" + size + " --rain 150 --out " + q(in_dir(dir, "rain.png")), ""},
        {"render" + size + " --out " + q(in_dir(dir, "dry.png")), ""},
        {"render" + size + " --no-rain --out " + q(in_dir(dir, "norain.png")), ""},
        {"render --size 160x96 --threads 1 --rain 150 --out " + q(in_dir(dir, "rain1.png")), ""},
        {"animate" + size + " --rain 150 --from 0 --to 0.1 --frames 2 --out-dir " + q(in_dir(dir, "seq")), ""},
        {"bench " + bench + size + " --rain 80 --frames 2 --warmup 0", ""},
        {"profile " + bench + size + " --rain 80 --frames 1 --out " + q(in_dir(dir, "prof")), ""},
        {"reference" + std::string(" --size 48x32 --spp 1 --rain 80 --out ") + q(in_dir(dir, "ref.png")), ""},
    });
    for (const Result& x : r) {
        INFO(x.out);
        REQUIRE(x.code == 0);
    }
    const std::vector<int> rain = png_codes(wc::read_image_rgb(in_dir(dir, "rain.png")));
    const std::vector<int> dry = png_codes(wc::read_image_rgb(in_dir(dir, "dry.png")));
    CHECK(rain != dry);
    CHECK(png_codes(wc::read_image_rgb(in_dir(dir, "norain.png"))) == dry);
    CHECK(png_codes(wc::read_image_rgb(in_dir(dir, "rain1.png"))) == rain);
    // The rain falls between the frames (the clock is t here: no animation).
    CHECK(png_codes(wc::read_image_rgb(in_dir(dir, "seq/frame_0000.png"))) !=
          png_codes(wc::read_image_rgb(in_dir(dir, "seq/frame_0001.png"))));
    CHECK(contains(r[5].out, "rain_streaks_generated="));
    CHECK(contains(r[5].out, "rain_pixels="));
    // The profile's stage "rain" and its counters.
    const nlohmann::json report = nlohmann::json::parse(read_bytes(in_dir(dir, "prof/report.json")));
    const nlohmann::json& run = report.at("run");
    bool has_stage = false;
    for (const nlohmann::json& s : run.at("stages")) has_stage |= s.at("name") == "rain";
    CHECK(has_stage);
    CHECK(run.at("rain").at("streaks_generated").get<uint64_t>() > 0);
    CHECK(run.at("rain").at("streaks_drawn").get<uint64_t>() > 0);
    CHECK(run.at("rain").at("pixels_blended").get<uint64_t>() > 0);
    CHECK(contains(r[6].out, "rain"));
    // The reference is rain-free and says so.
    CHECK(contains(r[7].out, "rain-free"));
}

TEST_CASE("rain: bad rain options are one line naming the option", "[rain]") {
    const std::string dir = scratch_dir("cli-rain-bad");
    const std::string out = " --size 32x16 --out " + q(in_dir(dir, "x.png"));
    const std::vector<Result> r = app_batch({
        {"render --rain -1" + out, ""},
        {"render --rain nan" + out, ""},
        {"render --rain 1e9" + out, ""},
        {"render --rain 5 --no-rain" + out, ""},
        {"render --rain heavy" + out, ""},
        {"bench --rain -2 --frames 1", ""},
        // Legal density, absurd view: the per-frame cap, named, before any file is written.
        {"render " + q(shared_path("bench/drape.gltf")) + " --rain 2000" + out, ""},
    });
    check_one_line_failure(r[0], {"--rain", "density"});
    check_one_line_failure(r[1], {"--rain", "density"});
    check_one_line_failure(r[2], {"--rain", "2000"});
    check_one_line_failure(r[3], {"--rain", "--no-rain"});
    check_one_line_failure(r[4], {"--rain"});
    check_one_line_failure(r[5], {"--rain", "density"});
    check_one_line_failure(r[6], {"drape.gltf: rain:", "cap of 4194304", "--rain"});
    CHECK(entries(dir).empty());
}
