// The llvm-mca device model (engine/profile/mca.h, budget.h): the checked-in table
// (devices/mca/cycles.json, perf/mca.py) parses and covers every stage the profile charges, a
// device whose core has rows uses them and one without falls back to core_factor, the stage
// cycles are the table's cycles per element x the frame's counts, and the report says which.
#include "engine/core/error.h"
#include "engine/profile/budget.h"
#include "engine/profile/device.h"
#include "engine/profile/mca.h"
#include "engine/profile/profile.h"
#include "engine/profile/report.h"
#include "tests/support.h"

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <utility>
#include <vector>

namespace {

namespace fs = std::filesystem;

std::string repo_path(const std::string& rel) {
    return (fs::path(WETCLOTH_TEST_DATA_DIR) / ".." / ".." / rel).lexically_normal().string();
}

std::string table_path() { return repo_path("devices/mca/cycles.json"); }

const wc::McaKernelCost& kernel(const wc::McaCosts& c, const std::string& name) {
    auto it =
        std::find_if(c.kernels.begin(), c.kernels.end(), [&](const wc::McaKernelCost& k) { return k.kernel == name; });
    REQUIRE(it != c.kernels.end());
    return *it;
}

// A frame at 320x180 with the default stages (split shading) and plausible counters.
wc::ProfileResult sample_run() {
    wc::ProfileResult run;
    run.width = 320;
    run.height = 180;
    run.threads = 2;
    run.frame_ms = 4.0;
    run.stages = {{"vertex", "", 0.2},         {"clip+setup+bin", "", 0.3},      {"bin merge", "", 0.1, 0.1},
                  {"raster+depth", "", 0.4},   {"interpolation", "", 0.5},       {"texture", "", 0.0},
                  {"mask noise", "", 0.6},     {"threshold noise", "", 0.7},     {"BRDF", "", 0.5},
                  {"probe sampling", "", 0.0}, {"resolve+output", "", 0.6, 0.4}, {"other", "", 0.1, 0.1}};
    wc::FrameCounters& c = run.counters;
    c.blocks_touched = 2000;
    c.shaded_pixels = 40000;
    c.helper_pixels = 9000;
    c.wet_material_pixels = 30000;
    c.noise_evaluations = 30000 * 4;         // O = 2 octaves + moving + static
    c.framebuffer_bytes = 320ull * 180 * 3;  // the profile's 8-bit frame
    return run;
}

}  // namespace

TEST_CASE("mca: the checked-in table parses and covers every stage the profile charges", "[profile][mca]") {
    for (const char* core : {"cortex-a53", "cortex-a55", "cortex-a76"}) {
        wc::McaCosts c;
        REQUIRE(wc::load_mca_costs(table_path(), core, 128, c));
        CHECK(c.build == "neon");
        CHECK(c.kernels.size() == 9);
        for (const wc::McaKernelCost& k : c.kernels) {
            CHECK(k.cycles_per_element > 0.0);
            CHECK(k.host_ratio > 0.0);  // every kernel was validated on the host
        }
        CHECK(c.ratio_low > 0.0);
        CHECK(c.ratio_low <= c.ratio_high);
    }
    // x86: SSE4 at 128 bits, AVX2 at 256 and wider; no ARM core below NEON's width.
    wc::McaCosts x;
    REQUIRE(wc::load_mca_costs(table_path(), "znver3", 128, x));
    CHECK(x.build == "sse4");
    REQUIRE(wc::load_mca_costs(table_path(), "znver3", 512, x));
    CHECK(x.build == "avx2");
    CHECK_FALSE(wc::load_mca_costs(table_path(), "cortex-a53", 64, x));
    CHECK_FALSE(wc::load_mca_costs(table_path(), "cortex-x925", 128, x));

    // Every stage frame_stages makes (split shading and unsplit) is named by the table, and
    // every kernel's stage is one the table charges by llvm-mca.
    const std::vector<std::string> named = wc::mca_table_stages(table_path());
    auto covers = [&](const std::string& stage) {
        return std::any_of(named.begin(), named.end(), [&](const std::string& n) {
            return n == "llvm-mca: " + stage || n.rfind("core_factor: " + stage, 0) == 0;
        });
    };
    wc::Frame split;
    split.profile.brdf_ms = 1.0;
    split.timings.shade_thread_ms = 5.0;  // a large rest: the "shading rest" row too
    split.timings.tiles_ms = 1.0;
    split.timings.profile_thread_ms = 0.5;  // the profiling row, which no device is charged
    wc::Frame unsplit;
    bool profiling = false;
    for (const wc::Frame* f : {&split, &unsplit})
        for (const wc::StageCost& s : wc::frame_stages(*f)) {
            profiling |= s.name == wc::kProfilingStage;
            CHECK((s.name == wc::kProfilingStage || covers(s.name)));
        }
    CHECK(profiling);
    wc::McaCosts a53;
    REQUIRE(wc::load_mca_costs(table_path(), "cortex-a53", 128, a53));
    for (const wc::McaKernelCost& k : a53.kernels)
        CHECK(std::find(named.begin(), named.end(), "llvm-mca: " + k.stage) != named.end());
}

TEST_CASE("mca: a device whose core has table rows uses them, others fall back to core_factor", "[profile][mca]") {
    const wc::DeviceProfile with = wc::load_device_profile(repo_path("tests/data/devices/a53-mca.json"));
    REQUIRE(with.mca.has_value());
    CHECK(with.mca->core == "cortex-a53");
    CHECK(with.mca->build == "neon");
    CHECK(fs::equivalent(with.mca_table, table_path()));
    const wc::DeviceProfile without = wc::load_device_profile(repo_path("tests/data/devices/unmodelled-core.json"));
    CHECK_FALSE(without.mca.has_value());
    // The checked-in devices: both phones are modelled, the host is not.
    CHECK(wc::load_device_profile(repo_path("devices/low-end-phone.json")).mca->core == "cortex-a53");
    CHECK(wc::load_device_profile(repo_path("devices/mid-range-phone.json")).mca->core == "cortex-a76");
    CHECK_FALSE(wc::load_device_profile(repo_path("devices/host.json")).mca.has_value());

    const wc::ProfileResult run = sample_run();
    const wc::DeviceVerdict m = wc::judge_device(with, run, 3.6, 2);
    const wc::DeviceVerdict f = wc::judge_device(without, run, 3.6, 2);
    CHECK(m.cost_source == "llvm-mca cortex-a53");
    CHECK(f.cost_source == "core_factor estimate");
    CHECK(m.has_mca);
    CHECK_FALSE(f.has_mca);
    // The fallback is the factor model throughout; the factor column is the same formula for both.
    CHECK(f.cycles_per_pixel == Approx(f.factor_cycles_per_pixel));
    CHECK(m.factor_cycles_per_pixel == Approx(f.factor_cycles_per_pixel * 3.0 / 0.9));
    CHECK(m.cycles_per_pixel != Approx(m.factor_cycles_per_pixel));

    // Bad device files: core without a table, a table that is not there.
    const std::string base = R"({"name": "t", "cores": 4, "clock_ghz": 1.3, "simd_bits": 128, "width": 0,
      "height": 0, "fps": 30, "core_factor": 3.0, )";
    CHECK_THROWS_WITH(wc::parse_device_profile(base + R"("core": "cortex-a53"})", "d.json"),
                      Catch::Contains("d.json") && Catch::Contains("mca_table"));
    CHECK_THROWS_WITH(
        wc::parse_device_profile(base + R"("core": "cortex-a53", "mca_table": "nowhere.json"})", "/tmp/d.json"),
        Catch::Contains("/tmp/nowhere.json") && Catch::Contains("cannot read"));
    CHECK_THROWS_WITH(wc::parse_device_profile(base + R"("memory_gb_s": -1})", "d.json"),
                      Catch::Contains("memory_gb_s"));
}

TEST_CASE("mca: a stage's device cycles are the table's cycles per element x the frame's counts", "[profile][mca]") {
    const wc::DeviceProfile d = wc::load_device_profile(repo_path("tests/data/devices/a53-mca.json"));
    const wc::ProfileResult run = sample_run();
    const wc::DeviceVerdict v = wc::judge_device(d, run, 3.6, 2);
    const double pixels = 320.0 * 180.0;
    wc::McaCosts t;
    REQUIRE(wc::load_mca_costs(table_path(), "cortex-a53", 128, t));
    auto stage = [&](const std::string& name) -> const wc::StageBudget& {
        auto it =
            std::find_if(v.stages.begin(), v.stages.end(), [&](const wc::StageBudget& b) { return b.name == name; });
        REQUIRE(it != v.stages.end());
        return *it;
    };
    // Mask noise: 2D samples = noise evaluations - 2 per wet pixel = 60000, x the A53's noise2.
    CHECK(stage("mask noise").device_cycles_per_pixel ==
          Approx(60000 * kernel(t, "noise2").cycles_per_element / pixels));
    CHECK(stage("mask noise").source == "llvm-mca");
    // Threshold noise: 2 x 30000 3D samples.
    CHECK(stage("threshold noise").device_cycles_per_pixel ==
          Approx(60000 * kernel(t, "noise3").cycles_per_element / pixels));
    // Interpolation: the pack per pixel of 2000 touched blocks plus the attributes per shaded pixel.
    CHECK(stage("interpolation").device_cycles_per_pixel ==
          Approx((128000 * kernel(t, "gather_pack").cycles_per_element +
                  40000 * kernel(t, "gather_interpolate").cycles_per_element) /
                 pixels));
    // Resolve: the 8-bit encoding per shaded pixel and the resolve per framebuffer pixel, plus the one-thread part
    // this run gives it (0.4 ms) by the factor model on every device core.
    const double srgb = 0.4 * 4 * 1e6 * 3.6 * 3.0 / pixels;
    CHECK(stage("resolve+output").device_cycles_per_pixel ==
          Approx(40000 * kernel(t, "encode").cycles_per_element / pixels + kernel(t, "resolve").cycles_per_element +
                 srgb));
    CHECK(stage("resolve+output").source == "llvm-mca + core_factor");
    // A stage without a kernel row: the factor model, as the fallback device has it.
    CHECK(stage("vertex").device_cycles_per_pixel == Approx(0.2 * 2 * 1e6 * 3.6 * 3.0 / pixels));
    CHECK(stage("vertex").source == "core_factor");
    // The memory term: the framebuffer's bytes at 5.3 GB/s, all 4 cores at 1.3 GHz waiting.
    CHECK(v.memory_cycles_per_pixel == Approx(320.0 * 180 * 3 / 5.3e9 * 1.3e9 * 4 / pixels));
    double sum = v.memory_cycles_per_pixel;
    for (const wc::StageBudget& b : v.stages) sum += b.device_cycles_per_pixel;
    CHECK(v.cycles_per_pixel == Approx(sum));
    // The range: each kernel's cycles scaled by its own validation ratios (no probe pixels here).
    const std::pair<const char*, double> counts[] = {{"noise2", 60000},       {"noise3", 60000},
                                                     {"shade", 40000},        {"raster", 128000},
                                                     {"gather_pack", 128000}, {"gather_interpolate", 40000},
                                                     {"encode", 40000},       {"resolve", 57600}};
    double low = v.cycles_per_pixel, high = v.cycles_per_pixel;
    for (const auto& [name, n] : counts) {
        const wc::McaKernelCost& k = kernel(t, name);
        low += n * k.cycles_per_element * (k.ratio_low - 1.0) / pixels;
        high += n * k.cycles_per_element * (k.ratio_high - 1.0) / pixels;
    }
    CHECK(v.low_cycles_per_pixel == Approx(low));
    CHECK(v.high_cycles_per_pixel == Approx(high));
    CHECK(v.low_cycles_per_pixel < v.high_cycles_per_pixel);
}

TEST_CASE("mca: report.json says each device's cost source, the text shows both models and the range",
          "[profile][mca]") {
    const wc::ProfileResult run = sample_run();
    const std::vector<wc::DeviceVerdict> verdicts = {
        wc::judge_device(wc::load_device_profile(repo_path("tests/data/devices/a53-mca.json")), run, 3.6, 2),
        wc::judge_device(wc::load_device_profile(repo_path("tests/data/devices/unmodelled-core.json")), run, 3.6, 2)};
    wc::HostInfo host{"test cpu", 2, 3.6, "AVX2", 256};
    const nlohmann::json j = nlohmann::json::parse(wc::report_json(run, host, verdicts, "time"));
    REQUIRE(j["devices"].size() == 2);
    CHECK(j["devices"][0]["cost_source"] == "llvm-mca cortex-a53");
    CHECK(j["devices"][1]["cost_source"] == "core_factor estimate");
    CHECK(j["devices"][0]["mca"]["low_cycles_per_px"].get<double>() == Approx(verdicts[0].low_cycles_per_pixel));
    CHECK(j["devices"][0]["core_factor_cycles_per_px"].get<double>() == Approx(verdicts[0].factor_cycles_per_pixel));
    CHECK_FALSE(j["devices"][1].contains("mca"));
    const std::string text = wc::format_report(run, host, verdicts);
    CHECK(text.find("mca cyc/px") != std::string::npos);
    CHECK(text.find("factor cyc/px") != std::string::npos);
    CHECK(text.find("verdict (llvm-mca cortex-a53): ") != std::string::npos);
    CHECK(text.find("core_factor estimate: ") != std::string::npos);
    char range[64];
    std::snprintf(range, sizeof range, "range %.0f%%-%.0f%%",
                  100.0 * verdicts[0].low_cycles_per_pixel / verdicts[0].budget_cycles_per_pixel,
                  100.0 * verdicts[0].high_cycles_per_pixel / verdicts[0].budget_cycles_per_pixel);
    CHECK(text.find(range) != std::string::npos);
    // The fallback device keeps the one-model block.
    CHECK(text.find("cost source: core_factor estimate") != std::string::npos);
}

TEST_CASE("mca: wetcloth profile judges a modelled and an unmodelled device as the files say", "[profile][mca]") {
    const std::string out = wc::test::temp_dir("mca-profile");
    std::string text;
    const int code = wc::test::run_app("profile --size 96x64 --grid 12 --frames 1 --threads 1 --out '" + out +
                                           "' --device '" + repo_path("tests/data/devices/a53-mca.json") +
                                           "' --device '" + repo_path("tests/data/devices/unmodelled-core.json") + "'",
                                       &text);
    INFO(text);
    REQUIRE(code == 0);
    CHECK(text.find("cost source: llvm-mca cortex-a53 (neon build") != std::string::npos);
    CHECK(text.find("cost source: core_factor estimate") != std::string::npos);
    CHECK(text.find("verdict (llvm-mca cortex-a53): ") != std::string::npos);
    std::ifstream in(out + "/report.json");
    const nlohmann::json j = nlohmann::json::parse(in);
    REQUIRE(j["devices"].size() == 2);
    CHECK(j["devices"][0]["cost_source"] == "llvm-mca cortex-a53");
    CHECK(j["devices"][1]["cost_source"] == "core_factor estimate");
    // The modelled device's mask noise is the table's noise2 cycles x the frame's 2D samples.
    wc::McaCosts t;
    REQUIRE(wc::load_mca_costs(table_path(), "cortex-a53", 128, t));
    const nlohmann::json& c = j["run"]["counters"];
    const double noise2 = c["noise_evaluations"].get<double>() - 2.0 * c["wet_material_pixels"].get<double>();
    REQUIRE(noise2 > 0.0);
    for (const auto& s : j["devices"][0]["stages"])
        if (s["name"] == "mask noise")
            CHECK(s["cycles_per_px"].get<double>() ==
                  Approx(noise2 * kernel(t, "noise2").cycles_per_element / (96.0 * 64.0)));
}
