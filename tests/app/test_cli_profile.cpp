// wetcloth profile, run as a user would: the files it writes, a verdict per device, and the
// refusal of a bad device file.
#include "cli_helpers.h"

#include "engine/image/image_io.h"

#include <catch2/catch.hpp>

#include <nlohmann/json.hpp>

#include <string>

using namespace wc::test::cli;

namespace {

// A small device so the run stays short: 96x64 at 30 fps.
std::string small_device(const std::string& dir, const std::string& name, int cores) {
    std::string path = in_dir(dir, name + ".json");
    write_file(path, "{\"name\": \"" + name + "\", \"cores\": " + std::to_string(cores) +
                         ", \"clock_ghz\": 1.3, \"simd_bits\": 128, \"width\": 96, \"height\": 64, \"fps\": 30, "
                         "\"core_factor\": 3, \"source\": \"test\"}");
    return path;
}

}  // namespace

TEST_CASE("cli profile: the built-in scene writes report.json heatmap.png and blocks.csv", "[cli][profile]") {
    const std::string dir = scratch_dir("profile"), out = in_dir(dir, "out");
    const std::string a = small_device(dir, "tiny-a", 64), b = small_device(dir, "tiny-b", 1);
    std::vector<Result> r = app_batch({
        {"profile --size 160x96 --grid 24 --frames 2 --threads 2 --out " + q(out) + " --device " + q(a) + " --device " +
             q(b),
         ""},
        {"profile --size 64x48 --grid 8 --frames 1 --out " + q(in_dir(dir, "bad")) + " --device " +
             q(in_dir(dir, "missing.json")),
         ""},
        {"profile --mode probe --probe-size 8 --size 96x64 --grid 16 --frames 1 --out " + q(in_dir(dir, "probe")) +
             " --device " + q(b),
         ""},
    });
    {
        INFO(r[0].out);
        REQUIRE(r[0].code == 0);
        // The terminal report: the stage table, the counters, one verdict per device.
        CHECK(contains(r[0].out, "raster+depth"));
        CHECK(contains(r[0].out, "interpolation"));
        CHECK(contains(r[0].out, "resolve+output"));
        CHECK(contains(r[0].out, "shaded_pixels"));
        CHECK(contains(r[0].out, "Device tiny-a"));
        CHECK(contains(r[0].out, "Device tiny-b"));
        CHECK(contains(r[0].out, "fewer than the device's 64"));
        CHECK(contains(r[0].out, "model"));
        size_t verdicts = 0;
        for (size_t at = 0; (at = r[0].out.find("verdict: ", at)) != std::string::npos; ++at) ++verdicts;
        CHECK(verdicts == 2);
    }
    nlohmann::json report = nlohmann::json::parse(read_bytes(in_dir(out, "report.json")));
    CHECK(report["run"]["width"] == 160);
    CHECK(report["run"]["height"] == 96);
    CHECK(report["run"]["counters"]["shaded_pixels"].get<uint64_t>() > 0);
    REQUIRE(report["devices"].size() == 2);
    for (const auto& d : report["devices"]) {
        CHECK(d["width"] == 96);
        CHECK(d["budget_cycles_per_px"].get<double>() > 0.0);
        CHECK(d.contains("verdict"));
        CHECK(d.contains("cut_first"));
    }
    CHECK(report["devices"][0]["threads_used"] == report["host"]["cores"]);
    CHECK(report["devices"][1]["threads_used"] == 1);
    CHECK(report["devices"][1]["simd_target"] != "AVX3_DL");  // limited to 128 bits
    wc::ImageRGB heat = wc::read_image_rgb(in_dir(out, "heatmap.png"));
    CHECK(heat.width == 192);       // 160 px of blocks, widened for the legend
    CHECK(heat.height == 96 + 40);  // 12 block rows and the legend
    Csv csv = parse_csv(read_bytes(in_dir(out, "blocks.csv")));
    CHECK(join(csv.header) == "bx by x y time_ns triangles covered shaded helper wet");
    CHECK(csv.rows.size() == size_t(20 * 12));

    check_one_line_failure(r[1], {"missing.json"});
    CHECK(r[1].code == 1);

    // Probe mode: the probe pass is a timed stage and its pixels are counted.
    INFO(r[2].out);
    REQUIRE(r[2].code == 0);
    nlohmann::json probe = nlohmann::json::parse(read_bytes(in_dir(in_dir(dir, "probe"), "report.json")));
    CHECK(probe["run"]["counters"]["probe_pixels"].get<uint64_t>() > 0);
    bool probe_stage = false;
    for (const auto& stage : probe["run"]["stages"])
        if (stage["name"] == "probe sampling") probe_stage = stage["wall_ms"].get<double>() > 0.0;
    CHECK(probe_stage);
}

TEST_CASE("cli profile: bad device files and options are refused in one line", "[cli][profile]") {
    const std::string dir = scratch_dir("profile-bad");
    const std::string zero = in_dir(dir, "zero-cores.json"), broken = in_dir(dir, "broken.json"),
                      fps = in_dir(dir, "fps.json");
    write_file(zero, "{\"name\": \"z\", \"cores\": 0, \"clock_ghz\": 1, \"simd_bits\": 128, \"width\": 64, "
                     "\"height\": 48, \"fps\": 30, \"core_factor\": 1}");
    write_file(broken, "{\"name\": \"z\", \"cores\": 4,");
    write_file(fps, "{\"name\": \"z\", \"cores\": 4, \"clock_ghz\": 1, \"simd_bits\": 128, \"width\": 64, "
                    "\"height\": 48, \"fps\": -1, \"core_factor\": 1}");
    std::vector<Result> r = app_batch({
        {"profile --size 64x48 --out " + q(in_dir(dir, "o1")) + " --device " + q(zero), ""},
        {"profile --size 64x48 --out " + q(in_dir(dir, "o2")) + " --device " + q(broken), ""},
        {"profile --size 64x48 --out " + q(in_dir(dir, "o3")) + " --device " + q(fps), ""},
        {"profile --size 64x48 --frames 0 --out " + q(in_dir(dir, "o4")), ""},
        {"profile --size 64x48 --heatmap colour --out " + q(in_dir(dir, "o5")), ""},
        {"profile --size 64x48 --core-factor -2 --out " + q(in_dir(dir, "o6")), ""},
    });
    check_one_line_failure(r[0], {"zero-cores.json", "cores"});
    check_one_line_failure(r[1], {"broken.json", "JSON"});
    check_one_line_failure(r[2], {"fps.json", "fps"});
    check_one_line_failure(r[3], {"--frames"});
    check_one_line_failure(r[4], {"--heatmap", "colour"});
    check_one_line_failure(r[5], {"--core-factor"});
    for (int i = 0; i < 3; ++i) CHECK(r[i].code == 1);
    // Nothing was written for a refused device.
    CHECK(entries(in_dir(dir, "o1")).empty());
}
