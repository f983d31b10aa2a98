// wetcloth view, run as a user would, under Xvfb (tests/CMakeLists.txt runs this executable
// through xvfb-run with SDL's software renderer): the presented frame equals `wetcloth render` of
// the same camera, time and size byte for byte, scripted keys and mouse move the time and the
// camera as README "wetcloth view" says, and without a display it says so in one line.
#include "cli_helpers.h"

#include <catch2/catch.hpp>

#include <cstdlib>
#include <regex>
#include <string>

using namespace wc::test::cli;

namespace {

// A small, quick frame of the built-in scene.
const std::string kFrame = "--size 96x64 --grid 16";

// One field of view's exit line ("view: frames=... t=... orbit=..."), as text.
std::string field(const std::string& out, const std::string& name) {
    std::smatch m;
    const std::regex re("view: .*\\b" + name + "=([^ \\n]+)");
    INFO(out);
    REQUIRE(std::regex_search(out, m, re));
    return m[1].str();
}

std::vector<double> orbit(const std::string& out) {
    std::vector<double> v;
    for (const std::string& f : split_commas(field(out, "orbit"))) v.push_back(num(f));
    REQUIRE(v.size() == 6);
    return v;
}

std::string script(const std::string& dir, const std::string& name, const std::string& text) {
    const std::string path = in_dir(dir, name);
    write_file(path, text);
    return path;
}

void require_ok(const Result& r) {
    INFO(r.out);
    REQUIRE(r.code == 0);
}

void require_same_image(const std::string& a, const std::string& b) {
    INFO(a << " against " << b);
    CHECK(png_codes(wc::read_image_rgb(a)) == png_codes(wc::read_image_rgb(b)));
    CHECK(read_bytes(a) == read_bytes(b));
}

}  // namespace

TEST_CASE("cli view: the presented frame is render's, byte for byte; the HUD draws over its corner",
          "[view][screenshot]") {
    const std::string dir = scratch_dir("view-shot");
    auto at = [&](const char* name) { return q(in_dir(dir, name)); };
    std::vector<Result> r = app_batch({
        {"view " + kFrame + " --no-hud --frames 2 --screenshot " + at("view.png"), ""},
        {"render " + kFrame + " --out " + at("render.png"), ""},
        {"view " + kFrame + " --no-hud --frames 1 --time 0.6 --mode wetmask --screenshot " + at("view6.png"), ""},
        {"render " + kFrame + " --time 0.6 --mode wetmask --out " + at("render6.png"), ""},
        {"view --size 320x180 --grid 16 --frames 1 --screenshot " + at("hud.png"), ""},
        {"render --size 320x180 --grid 16 --out " + at("plain.png"), ""},
    });
    for (const Result& x : r) require_ok(x);
    CHECK(field(r[0].out, "frames") == "2");
    CHECK(field(r[0].out, "camera") == "scene");
    require_same_image(in_dir(dir, "view.png"), in_dir(dir, "render.png"));
    require_same_image(in_dir(dir, "view6.png"), in_dir(dir, "render6.png"));
    // The HUD (on by default) darkens the top-left panel and draws text on it; the rows below
    // the panel are the frame's.
    const wc::ImageRGB hud = wc::read_image_rgb(in_dir(dir, "hud.png")),
                       plain = wc::read_image_rgb(in_dir(dir, "plain.png"));
    REQUIRE(hud.width == 320);
    REQUIRE(hud.height == 180);
    CHECK(hud.rgb[0] < plain.rgb[0]);
    const size_t below = size_t(130) * 320 * 3;
    CHECK(std::vector<float>(hud.rgb.begin(), hud.rgb.begin() + below) !=
          std::vector<float>(plain.rgb.begin(), plain.rgb.begin() + below));
    CHECK(std::vector<float>(hud.rgb.begin() + below, hud.rgb.end()) ==
          std::vector<float>(plain.rgb.begin() + below, plain.rgb.end()));
}

TEST_CASE("cli view: the frame follows a resized window; with --size it keeps its size, scaled to fit",
          "[view][screenshot]") {
    const std::string dir = scratch_dir("view-resize");
    auto at = [&](const char* name) { return q(in_dir(dir, name)); };
    const std::string resize = script(dir, "resize.txt", "frame 0 resize 128 80\n");
    std::vector<Result> r = app_batch({
        {"view --grid 16 --no-hud --frames 4 --script " + q(resize) + " --screenshot " + at("follow.png"), ""},
        {"render --size 128x80 --grid 16 --out " + at("render.png"), ""},
        {"view " + kFrame + " --no-hud --frames 4 --script " + q(resize) + " --screenshot " + at("fixed.png"), ""},
    });
    for (const Result& x : r) require_ok(x);
    CHECK(field(r[0].out, "size") == "128x80");
    require_same_image(in_dir(dir, "follow.png"), in_dir(dir, "render.png"));
    CHECK(field(r[2].out, "size") == "96x64");
    // 96x64 scaled by 1.25 to 120x80, centred in the 128x80 window: black bars 4 px wide.
    const wc::ImageRGB fixed = wc::read_image_rgb(in_dir(dir, "fixed.png"));
    REQUIRE(fixed.width == 128);
    REQUIRE(fixed.height == 80);
    for (int y = 0; y < 80; y += 7) {
        CHECK(fixed.rgb[(size_t(y) * 128 + 0) * 3] == 0.0f);
        CHECK(fixed.rgb[(size_t(y) * 128 + 127) * 3] == 0.0f);
        CHECK(fixed.rgb[(size_t(y) * 128 + 64) * 3 + 2] > 0.0f);
    }
}

TEST_CASE("cli view: scripted keys step, reset and play the time; mode and quality keys draw what render draws",
          "[view][script]") {
    const std::string dir = scratch_dir("view-script");
    auto at = [&](const char* name) { return q(in_dir(dir, name)); };
    const std::string steps = script(dir, "steps.txt",
                                     "# three steps forward, one back\nframe 1 key period\nframe 1 key .\n"
                                     "frame 1 key period\nframe 2 key comma\n");
    const std::string reset = script(dir, "reset.txt", "frame 1 key period\nframe 2 key r\nframe 2 key ]\n");
    const std::string play = script(dir, "play.txt", "frame 0 key space\n");
    const std::string keys = script(dir, "keys.txt", "frame 0 key 3\nframe 0 key f\n");
    std::vector<Result> r = app_batch({
        {"view " + kFrame + " --no-hud --frames 3 --script " + q(steps) + " --screenshot " + at("steps.png"), ""},
        {"view " + kFrame + " --no-hud --frames 3 --script " + q(reset), ""},
        {"view " + kFrame + " --no-hud --frames 4 --fps 20 --script " + q(play), ""},
        {"view " + kFrame + " --no-hud --frames 1 --script " + q(keys) + " --screenshot " + at("keys.png"), ""},
        {"render " + kFrame + " --mode wetmask --mask-filter --out " + at("keys-render.png"), ""},
    });
    for (const Result& x : r) require_ok(x);
    // 0.3 + 3 x 0.05 - 0.05; the frame is render's at that t.
    const std::string t = field(r[0].out, "t");
    CHECK(num(t) == Approx(0.4).margin(1e-12));
    Result at_t = app("render " + kFrame + " --time " + t + " --out " + at("steps-render.png"));
    require_ok(at_t);
    require_same_image(in_dir(dir, "steps.png"), in_dir(dir, "steps-render.png"));
    CHECK(num(field(r[1].out, "t")) == 0.3);      // r: back to the start time
    CHECK(num(field(r[1].out, "speed")) == 0.2);  // ]: twice as fast
    CHECK(field(r[2].out, "playing") == "yes");
    CHECK(num(field(r[2].out, "t")) > 0.3 + 0.1 * 0.1);  // 3 intervals of at least 50 ms at 0.1 per second
    CHECK(field(r[3].out, "mode") == "wetmask");
    require_same_image(in_dir(dir, "keys.png"), in_dir(dir, "keys-render.png"));
}

TEST_CASE("cli view: a scripted drag orbits and the wheel zooms as documented; --orbit redraws that view",
          "[view][script]") {
    const std::string dir = scratch_dir("view-orbit");
    auto at = [&](const char* name) { return q(in_dir(dir, name)); };
    const std::string drag = script(dir, "drag.txt", "frame 1 drag 40 -20\nframe 1 wheel 2\n");
    std::vector<Result> r = app_batch({
        {"view " + kFrame + " --no-hud --frames 1 --screenshot " + at("still.png"), ""},
        {"view " + kFrame + " --no-hud --frames 2 --script " + q(drag) + " --screenshot " + at("drag.png"), ""},
    });
    for (const Result& x : r) require_ok(x);
    const std::vector<double> still = orbit(r[0].out), dragged = orbit(r[1].out);
    CHECK(field(r[1].out, "camera") == "moved");
    // Dragging 40 px right turns the eye 10 degrees the other way; 20 px up raises it 5 degrees;
    // two wheel notches make the distance x 0.9 x 0.9; the pivot stays.
    CHECK(dragged[0] == Approx(still[0] - 10.0).margin(1e-4));
    CHECK(dragged[1] == Approx(still[1] + 5.0).margin(1e-4));
    CHECK(dragged[2] == Approx(still[2] * 0.81).epsilon(1e-5));
    for (int i = 3; i < 6; ++i) CHECK(dragged[i] == Approx(still[i]).margin(1e-6));
    CHECK(read_bytes(in_dir(dir, "drag.png")) != read_bytes(in_dir(dir, "still.png")));
    Result again = app("view " + kFrame + " --no-hud --frames 1 --orbit " + field(r[1].out, "orbit") +
                       " --screenshot " + at("again.png"));
    require_ok(again);
    require_same_image(in_dir(dir, "again.png"), in_dir(dir, "drag.png"));
}

TEST_CASE("cli view: a close request in the middle of a frame ends the loop cleanly; the live device verdict",
          "[view][close]") {
    const std::string dir = scratch_dir("view-close");
    const std::string close = script(dir, "close.txt", "at 300 close\n");
    const std::string bad = script(dir, "bad.txt", "frame 0 key space\nframe 1 jump 3\n");
    std::vector<Result> r = app_batch({
        {"view --size 320x180 --frames 100000 --script " + q(close) + " --screenshot " + q(in_dir(dir, "last.png")),
         ""},
        {"view " + kFrame + " --frames 2 --device " +
             q(std::string(WETCLOTH_TEST_DATA_DIR) + "/../../devices/low-end-phone.json"),
         ""},
        {"view " + kFrame + " --frames 2 --script " + q(bad), ""},
    });
    require_ok(r[0]);
    const double frames = num(field(r[0].out, "frames"));
    CHECK(frames >= 1);
    CHECK(frames < 100000);
    CHECK(wc::read_image_rgb(in_dir(dir, "last.png")).width == 320);
    require_ok(r[1]);
    CHECK(contains(r[1].out, "view device low-end phone"));
    CHECK(std::regex_search(r[1].out, std::regex("cycles/px, (FITS|OVER BUDGET), cut first: ")));
    check_one_line_failure(r[2], {"bad.txt line 2", "jump"});
    CHECK(r[2].code == 1);
}

TEST_CASE("cli view: without a display it says so in one line and exits 1; --help lists the keys",
          "[view][nodisplay]") {
    ::unsetenv("DISPLAY");
    ::unsetenv("WAYLAND_DISPLAY");
    ::unsetenv("SDL_VIDEODRIVER");
    const std::string dir = scratch_dir("view-nodisplay");
    std::vector<Result> r = app_batch({
        {"view " + kFrame + " --frames 1 --screenshot " + q(in_dir(dir, "none.png")), ""},
        {"view --help", ""},
        {"view --fps -1", ""},
    });
    check_one_line_failure(r[0], {"no display", "xvfb-run"});
    CHECK(r[0].code == 1);
    CHECK(entries(dir).empty());
    REQUIRE(r[1].code == 0);
    for (const char* word : {"--screenshot", "--script", "--frames", "--fps", "--device", "--orbit", "space",
                             "cost overlay", "wetmask", "escape"})
        CHECK(contains(r[1].out, word));
    check_one_line_failure(r[2], {"--fps"});
}
