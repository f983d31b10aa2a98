// The profiler and the device budget model (engine/profile/): the budget formula, device files,
// the counters' identities, stage times adding up to the frame, counters independent of the
// thread count, and the heatmap / CSV outputs.
#include "engine/core/error.h"
#include "engine/image/image_io.h"
#include "engine/pipeline/pipeline.h"
#include "engine/profile/budget.h"
#include "engine/profile/device.h"
#include "engine/profile/heatmap.h"
#include "engine/profile/host.h"
#include "engine/profile/profile.h"
#include "engine/profile/report.h"
#include "engine/raster/raster.h"
#include "engine/scene/scene.h"
#include "tests/support.h"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;

std::string devices_dir() {
    return (fs::path(WETCLOTH_TEST_DATA_DIR) / ".." / ".." / "devices").lexically_normal().string();
}

std::string device_path(const std::string& name) { return (fs::path(devices_dir()) / name).string(); }

const wc::Scene& default_scene() {
    static const wc::Scene scene = wc::make_default_scene(48);
    return scene;
}

wc::Frame render_profiled(int width, int height, int threads, bool mask_filter = false) {
    wc::Renderer renderer(default_scene());
    wc::RenderSettings s;
    s.width = width;
    s.height = height;
    s.threads = threads;
    s.profile = true;
    s.quality.mask_filter = mask_filter;
    wc::Frame frame;
    renderer.render(s, frame);
    return frame;
}

const char* kGoodDevice = R"({"name": "test", "cores": 4, "clock_ghz": 1.3, "simd_bits": 128, "width": 1280,
  "height": 720, "fps": 30, "core_factor": 3.0, "source": "a test"})";

// kGoodDevice with one field's value replaced (or the field removed when value is empty).
std::string with_field(const std::string& field, const std::string& value) {
    std::string s = kGoodDevice;
    size_t key = s.find("\"" + field + "\"");
    REQUIRE(key != std::string::npos);
    size_t colon = s.find(':', key), end = s.find_first_of(",}", colon);
    if (value.empty()) {
        size_t stop = s[end] == ',' ? end + 1 : end;
        size_t start = key;
        if (s[end] == '}') start = s.rfind(',', key);
        return s.substr(0, start) + s.substr(stop);
    }
    return s.substr(0, colon + 1) + " " + value + s.substr(end);
}

void check_refused(const std::string& text, const std::string& needle) {
    INFO("json: " << text);
    try {
        wc::parse_device_profile(text, "dev.json");
        FAIL("accepted");
    } catch (const wc::Error& e) {
        std::string m = e.what();
        INFO("message: " << m);
        CHECK(m.rfind("dev.json: ", 0) == 0);
        CHECK(m.find(needle) != std::string::npos);
        CHECK(m.find('\n') == std::string::npos);
    }
}

}  // namespace

TEST_CASE("profile: the budget per pixel is cores x clock / (pixels x fps)", "[profile]") {
    wc::DeviceProfile low = wc::load_device_profile(device_path("low-end-phone.json"));
    CHECK(low.cores == 4);
    CHECK(low.clock_ghz == 1.3);
    CHECK(low.simd_bits == 128);
    // 4 x 1.3e9 / (1280 x 720 x 30) = 188.08 cycles per pixel (the issue's "~188").
    CHECK(wc::budget_cycles_per_pixel(low, 1280, 720) == Approx(188.078).epsilon(1e-5));
    CHECK(wc::budget_cycles_per_frame(low) == Approx(4 * 1.3e9 / 30));
    wc::DeviceProfile mid = wc::load_device_profile(device_path("mid-range-phone.json"));
    CHECK(wc::budget_cycles_per_pixel(mid, mid.width, mid.height) == Approx(4 * 2.4e9 / (2400.0 * 1080 * 60)));
    wc::DeviceProfile host = wc::load_device_profile(device_path("host.json"));
    CHECK(host.width == 0);
    CHECK(host.height == 0);
    CHECK(host.cores == 2);
    // Every file of devices/ parses.
    std::vector<std::string> files = wc::device_files_in(devices_dir());
    CHECK(files.size() >= 3);
    for (const std::string& f : files) CHECK_NOTHROW(wc::load_device_profile(f));
}

TEST_CASE("profile: device files that are malformed or absurd are refused naming the field", "[profile]") {
    CHECK_NOTHROW(wc::parse_device_profile(kGoodDevice, "dev.json"));
    check_refused("{\"name\": ", "not valid JSON");
    check_refused("[1, 2]", "JSON object");
    check_refused(with_field("cores", ""), "'cores': missing");
    check_refused(with_field("cores", "0"), "'cores'");
    check_refused(with_field("cores", "2.5"), "'cores'");
    check_refused(with_field("cores", "\"four\""), "'cores'");
    check_refused(with_field("clock_ghz", "-1"), "'clock_ghz'");
    check_refused(with_field("clock_ghz", "1e400"), "out of range");  // overflows double
    check_refused(with_field("clock_ghz", "null"), "'clock_ghz'");
    check_refused(with_field("fps", "0"), "'fps'");
    check_refused(with_field("fps", "-30"), "'fps'");
    check_refused(with_field("width", "100000"), "'width'");
    check_refused(with_field("width", "0"), "'width'");  // 0 only with height 0
    check_refused(with_field("simd_bits", "16"), "'simd_bits'");
    check_refused(with_field("core_factor", "0"), "'core_factor'");
    check_refused(with_field("name", "\"\""), "'name'");
    check_refused(with_field("source", "3"), "'source'");
    check_refused(std::string(kGoodDevice).replace(1, 0, "\"corse\": 4, "), "'corse': unknown field");
    // A missing file, a folder.
    CHECK_THROWS_WITH(wc::load_device_profile("/nonexistent/phone.json"),
                      Catch::Contains("/nonexistent/phone.json: cannot read"));
    CHECK_THROWS_WITH(wc::load_device_profile(devices_dir()), Catch::Contains("is a folder"));
    CHECK_THROWS_WITH(wc::device_files_in("/nonexistent/devices"), Catch::Contains("/nonexistent/devices"));
}

TEST_CASE("profile: the counters keep the pipeline's identities and the blocks add up to the frame", "[profile]") {
    const int w = 203, h = 121;  // partial tiles and blocks at the right and bottom
    // The mask filter reads derivatives on the wet cloth (the built-in scene has no texture), so
    // its triangles have helper lanes and the ground's have none.
    wc::Frame f = render_profiled(w, h, 2, true);
    const wc::FrameCounters& c = f.counters;
    REQUIRE(c.shaded_pixels > 1000);
    REQUIRE(c.helper_pixels > 0);
    CHECK(render_profiled(w, h, 2).counters.helper_pixels == 0);  // nothing reads a derivative
    // Each visible pixel was covered by at least one fragment before the depth test; a pixel
    // is shaded once at most.
    CHECK(c.shaded_pixels <= c.covered_pixels);
    CHECK(c.shaded_pixels <= uint64_t(w) * h);
    // Every (wet triangle, 2x2 quad) pair has four lanes: owned (shaded) or helpers.
    CHECK((c.wet_material_pixels + c.helper_pixels) % 4 == 0);
    CHECK(c.helper_pixels <= 3 * c.wet_material_pixels);
    CHECK(c.wet_pixels <= c.wet_material_pixels);
    CHECK(c.wet_material_pixels <= c.shaded_pixels);
    CHECK(c.triangles_culled + c.triangles_nonfinite + c.triangles_out_of_range <= c.triangles_in);
    // Per-block counters sum to the frame's.
    const wc::FrameProfile& p = f.profile;
    REQUIRE(p.blocks_x == (w + 7) / 8);
    REQUIRE(p.blocks_y == (h + 7) / 8);
    REQUIRE(p.blocks.size() == size_t(p.blocks_x) * p.blocks_y);
    uint64_t covered = 0, shaded = 0, helper = 0, wet = 0;
    for (int by = 0; by < p.blocks_y; ++by)
        for (int bx = 0; bx < p.blocks_x; ++bx) {
            const wc::BlockCost& b = p.blocks[size_t(by) * p.blocks_x + bx];
            covered += b.covered, shaded += b.shaded, helper += b.helper, wet += b.wet;
            const int pixels = std::min(8, w - 8 * bx) * std::min(8, h - 8 * by);
            CHECK(b.shaded <= uint32_t(pixels));
            CHECK(b.helper <= 3 * b.shaded);  // quads never straddle blocks: each has an owned lane here
            CHECK(b.time_ns >= 0.0f);
            if (b.shaded > 0) CHECK(b.triangles > 0);
        }
    CHECK(covered == c.covered_pixels);
    CHECK(shaded == c.shaded_pixels);
    CHECK(helper == c.helper_pixels);
    CHECK(wet == c.wet_pixels);
}

TEST_CASE("profile: the stage times add up to the frame", "[profile]") {
    wc::Frame f = render_profiled(320, 240, 2);
    // One frame: the stages (with "other") are exactly its total.
    std::vector<wc::StageCost> one = wc::frame_stages(f);
    double sum = 0.0;
    for (const wc::StageCost& s : one) sum += s.wall_ms;
    CHECK(sum == Approx(f.timings.total_ms).epsilon(1e-9));
    CHECK(one.front().name == "vertex");
    CHECK(one.back().name == "other");
    // The per-block charges are timed apart from every stage: their own row, just before "other".
    REQUIRE(one.size() >= 2);
    CHECK(one[one.size() - 2].name == wc::kProfilingStage);
    CHECK(f.timings.profile_thread_ms > 0.0);

    wc::ProfileRequest request;
    request.settings.width = 320;
    request.settings.height = 240;
    request.settings.threads = 2;
    request.frames = 5;
    wc::ProfileResult run = wc::profile_scene(default_scene(), request);
    CHECK(run.width == 320);
    CHECK(run.threads == 2);
    CHECK(run.frames == 5);
    double timed = 0.0;  // every named stage, without the "other" remainder
    for (const wc::StageCost& s : run.stages) {
        INFO(s.name << " " << s.wall_ms);
        CHECK(s.wall_ms >= -1e-3);
        if (s.name != "other") timed += s.wall_ms;
    }
    INFO("timed stages " << timed << " ms, frame " << run.frame_ms << " ms");
    CHECK(std::fabs(timed - run.frame_ms) <= 0.05 * run.frame_ms);
    // The shading stage is split into its parts once the pipeline fills FrameProfile.
    CHECK(run.shade_split);
    bool has_mask = false;
    for (const wc::StageCost& s : run.stages) has_mask |= s.name == "mask noise";
    CHECK(has_mask);
}

TEST_CASE("profile: counters are the same for 1 2 and 3 threads", "[profile]") {
    wc::Frame a = render_profiled(256, 160, 1), b = render_profiled(256, 160, 2), c = render_profiled(256, 160, 3);
    for (const wc::Frame* f : {&b, &c}) {
        const wc::FrameCounters &x = a.counters, &y = f->counters;
        CHECK(x.triangles_in == y.triangles_in);
        CHECK(x.triangles_culled == y.triangles_culled);
        CHECK(x.triangles_clipped == y.triangles_clipped);
        CHECK(x.triangles_setup == y.triangles_setup);
        CHECK(x.bin_entries == y.bin_entries);
        CHECK(x.tiles_touched == y.tiles_touched);
        CHECK(x.blocks_touched == y.blocks_touched);
        CHECK(x.covered_pixels == y.covered_pixels);
        CHECK(x.shaded_pixels == y.shaded_pixels);
        CHECK(x.helper_pixels == y.helper_pixels);
        CHECK(x.wet_material_pixels == y.wet_material_pixels);
        CHECK(x.wet_pixels == y.wet_pixels);
        CHECK(x.noise_evaluations == y.noise_evaluations);
        CHECK(x.texel_fetches == y.texel_fetches);
        CHECK(x.framebuffer_bytes == y.framebuffer_bytes);
        REQUIRE(a.profile.blocks.size() == f->profile.blocks.size());
        size_t differing = 0;
        for (size_t i = 0; i < a.profile.blocks.size(); ++i) {
            const wc::BlockCost &p = a.profile.blocks[i], &q = f->profile.blocks[i];
            differing += p.triangles != q.triangles || p.covered != q.covered || p.shaded != q.shaded ||
                         p.helper != q.helper || p.wet != q.wet;
        }
        CHECK(differing == 0);
    }
}

TEST_CASE("profile: the device verdict converts host time to device cycles", "[profile]") {
    wc::DeviceProfile d = wc::parse_device_profile(kGoodDevice, "dev.json");
    wc::ProfileResult run;
    run.width = 1280;
    run.height = 720;
    run.threads = 2;
    run.frame_ms = 10.0;
    run.stages = {{"vertex", "", 1.0}, {"mask noise", "", 6.0}, {"BRDF", "", 3.0}, {"other", "", 0.0}};
    wc::DeviceVerdict v = wc::judge_device(d, run, 3.6, 2);
    // 10 ms x 1e6 x 3.6 GHz x 2 threads x core factor 3 / 921600 px = 234.375 cycles/px.
    CHECK(v.cycles_per_pixel == Approx(234.375));
    CHECK(v.budget_cycles_per_pixel == Approx(188.078).epsilon(1e-5));
    CHECK_FALSE(v.fits);
    CHECK(v.headroom_cycles_per_pixel == Approx(188.078 - 234.375).epsilon(1e-4));
    CHECK(v.cut_first == "mask noise");
    CHECK(v.host_has_fewer_cores);
    // The device frame: all cycles over 4 cores at 1.3 GHz.
    CHECK(v.device_frame_ms == Approx(234.375 * 921600 / (4 * 1.3e6)));
    CHECK(v.budget_frame_ms == Approx(1000.0 / 30));
    REQUIRE(v.stages.size() == 4);
    CHECK(v.stages[1].device_cycles_per_pixel == Approx(234.375 * 0.6));
    // A one-thread part holds all 4 device cores for its time: 1 ms of it counts 4 core-ms,
    // 1 ms on the run's 2 threads counts 2.
    run.stages[0].serial_ms = 1.0;
    wc::DeviceVerdict serial = wc::judge_device(d, run, 3.6, 2);
    CHECK(serial.stages[0].device_cycles_per_pixel == Approx(2.0 * v.stages[0].device_cycles_per_pixel));
    CHECK(serial.cycles_per_pixel == Approx(234.375 * 1.1));
    run.stages[0].serial_ms = 0.0;
    // The profile's own bookkeeping is shown with the stages but charged to no device.
    run.stages.insert(run.stages.end() - 1, wc::StageCost{wc::kProfilingStage, "", 4.0});
    const wc::DeviceVerdict booked = wc::judge_device(d, run, 3.6, 2);
    CHECK(booked.cycles_per_pixel == Approx(234.375));
    REQUIRE(booked.stages.size() == 4);
    for (const wc::StageBudget& b : booked.stages) CHECK(b.name != wc::kProfilingStage);
    run.stages.erase(run.stages.end() - 2);
    run.frame_ms = 5.0;
    for (wc::StageCost& s : run.stages) s.wall_ms *= 0.5;
    CHECK(wc::judge_device(d, run, 3.6, 4).fits);
    CHECK_FALSE(wc::judge_device(d, run, 3.6, 4).host_has_fewer_cores);
}

TEST_CASE("profile: heatmap and blocks.csv have the frame's block dimensions", "[profile]") {
    const int w = 300, h = 100;
    wc::FrameProfile p;
    p.blocks_x = (w + 7) / 8;  // 38
    p.blocks_y = (h + 7) / 8;  // 13
    p.blocks.resize(size_t(p.blocks_x) * p.blocks_y);
    for (size_t i = 0; i < p.blocks.size(); ++i) {
        p.blocks[i].time_ns = float(64 * i);  // full blocks: i ns per pixel
        p.blocks[i].shaded = uint32_t(i % 65);
        p.blocks[i].triangles = uint32_t(i % 7);
    }
    wc::HeatmapImage img = wc::make_heatmap(p, w, h, wc::HeatmapField::Time);
    CHECK(img.width == 304);
    CHECK(img.map_height == 104);
    CHECK(img.height == 104 + wc::kHeatmapLegendHeight);
    CHECK(img.min_value == 0.0);
    uint8_t lo[3], hi[3];
    wc::viridis(0.0, lo);
    wc::viridis(1.0, hi);
    CHECK(int(lo[0]) == 0x44);
    CHECK(int(hi[0]) == 0xfd);
    CHECK(int(img.rgb[0]) == lo[0]);  // block 0 is the minimum
    const std::string dir = wc::test::temp_dir("profile-out");
    const std::string png = (fs::path(dir) / "heatmap.png").string(), csv = (fs::path(dir) / "blocks.csv").string();
    wc::write_heatmap_png(png, img);
    wc::ImageRGB back = wc::read_image_rgb(png);
    CHECK(back.width == 304);
    CHECK(back.height == 144);
    // A small frame still gets a legend wide enough for its labels.
    wc::FrameProfile small;
    small.blocks_x = 8, small.blocks_y = 6;
    small.blocks.resize(48);
    wc::HeatmapImage s = wc::make_heatmap(small, 64, 48, wc::HeatmapField::Covered);
    CHECK(s.width == wc::kHeatmapMinWidth);
    CHECK(s.height == 48 + wc::kHeatmapLegendHeight);

    wc::write_blocks_csv(csv, p);
    std::ifstream in(csv);
    std::string line;
    REQUIRE(std::getline(in, line));
    CHECK(line == "bx,by,x,y,time_ns,triangles,covered,shaded,helper,wet");
    size_t rows = 0;
    std::string last;
    while (std::getline(in, line)) {
        CHECK(std::count(line.begin(), line.end(), ',') == 9);
        ++rows;
        last = line;
    }
    CHECK(rows == size_t(38 * 13));
    CHECK(last.rfind("37,12,296,96,", 0) == 0);
    fs::remove_all(dir);
}

// The report's host line reads /proc/cpuinfo, whose lines differ per architecture: x86 has
// "model name", aarch64 "CPU implementer" / "CPU part" per core and no model name.
TEST_CASE("profile: the CPU is named from x86 and aarch64 /proc/cpuinfo and unknown otherwise", "[profile]") {
    CHECK(wc::cpu_name_from_cpuinfo("processor\t: 0\nvendor_id\t: AuthenticAMD\nmodel name\t: AMD EPYC 7B13\n"
                                    "processor\t: 1\nmodel name\t: AMD EPYC 7B13\n") == "AMD EPYC 7B13");
    const std::string neoverse = "processor\t: 0\nBogoMIPS\t: 50.00\nFeatures\t: fp asimd\nCPU implementer\t: 0x41\n"
                                 "CPU architecture: 8\nCPU variant\t: 0x3\nCPU part\t: 0xd0c\nCPU revision\t: 1\n\n";
    CHECK(wc::cpu_name_from_cpuinfo(neoverse + neoverse) == "Arm Neoverse-N1");
    // big.LITTLE: each core type once, in the order the cores are listed.
    CHECK(wc::cpu_name_from_cpuinfo("CPU implementer\t: 0x41\nCPU part\t: 0xd05\n\nCPU implementer\t: 0x41\n"
                                    "CPU part\t: 0xd0b\n\nCPU implementer\t: 0x41\nCPU part\t: 0xd05\n") ==
          "Arm Cortex-A55 + Arm Cortex-A76");
    // Parts and implementers the tables do not name keep their numbers.
    CHECK(wc::cpu_name_from_cpuinfo("CPU implementer\t: 0x61\nCPU part\t: 0x22\n") == "Apple part 0x022");
    CHECK(wc::cpu_name_from_cpuinfo("CPU implementer\t: 0x99\nCPU part\t: 0x001\n") == "implementer 0x99 part 0x001");
    CHECK(wc::cpu_name_from_cpuinfo("processor\t: 0\ncpu\t\t: POWER9 (raw), altivec supported\n") ==
          "POWER9 (raw), altivec supported");
    CHECK(wc::cpu_name_from_cpuinfo("") == "unknown");
    CHECK(wc::cpu_name_from_cpuinfo("processor : 0\nmodel name :\n") == "unknown");
    CHECK(!wc::describe_host(3.0).cpu.empty());
}
