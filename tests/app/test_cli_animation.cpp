// Posing and animating characters from the command line: wetcloth info, render --animation
// --anim-time, animate --anim-from/--anim-to, the same pose in bench and profile, and the
// refusals of bad animation options.
#include "cli_helpers.h"

#include "engine/image/image_io.h"
#include "tests/support.h"

#include <catch2/catch.hpp>

#include <string>
#include <vector>

using namespace wc::test::cli;
using wc::test::shared_path;

TEST_CASE("info lists a character's meshes, materials, skins and animations with their durations") {
    const Result r = app("info " + q(shared_path("assets/Fox/Fox.gltf")));
    INFO(r.out);
    CHECK(r.code == 0);
    for (const char* word : {"meshes: 1", "1728 vertices", "skinned by skin 0", "materials: 1", "dry", "skins: 1",
                             "24 joints", "animations: 3", "'Survey'", "'Walk'", "'Run'", "duration 0.708333 s",
                             "camera: none", "lights: 0", "probes: 0"})
        CHECK(contains(r.out, word));
    const Result bench = app("info " + q(shared_path("bench/drape.gltf")));
    CHECK(bench.code == 0);
    CHECK(contains(bench.out, "wet"));
    CHECK(contains(bench.out, "animations: 0"));
}

TEST_CASE("render --animation --anim-time draws the pose, animate plays the animation while t runs") {
    const std::string dir = scratch_dir("cli-animation");
    const std::string fox = q(shared_path("assets/Fox/Fox.gltf"));
    const std::string base = "render " + fox + " --size 96x64 --threads 2 --animation Walk";
    const std::vector<Result> r = app_batch({
        {base + " --anim-time 0.1 --out " + q(in_dir(dir, "a.png")), ""},
        {base + " --anim-time 0.4 --out " + q(in_dir(dir, "b.png")), ""},
        {"render " + fox + " --size 96x64 --threads 1 --animation 1 --anim-time 0.4 --out " + q(in_dir(dir, "c.png")),
         ""},
        {"animate " + fox +
             " --size 48x32 --animation Run --anim-from 0 --anim-to 3 --from 0 --to 1 --frames 3 "
             "--out-dir " +
             q(in_dir(dir, "seq")),
         ""},
        {"reference " + fox + " --size 48x32 --spp 1 --animation Walk --anim-time 0.1 --out " +
             q(in_dir(dir, "ra.png")),
         ""},
        {"reference " + fox + " --size 48x32 --spp 1 --animation Walk --anim-time 0.4 --out " +
             q(in_dir(dir, "rb.png")),
         ""},
    });
    for (const Result& x : r) {
        INFO(x.out);
        REQUIRE(x.code == 0);
    }
    // The reference renderer ray-casts the posed meshes too.
    CHECK(png_codes(wc::read_image_rgb(in_dir(dir, "ra.png"))) != png_codes(wc::read_image_rgb(in_dir(dir, "rb.png"))));
    const std::vector<int> a = png_codes(wc::read_image_rgb(in_dir(dir, "a.png")));
    const std::vector<int> b = png_codes(wc::read_image_rgb(in_dir(dir, "b.png")));
    const std::vector<int> c = png_codes(wc::read_image_rgb(in_dir(dir, "c.png")));
    CHECK(a != b);  // two poses of the walk
    CHECK(b == c);  // by name or index, any thread count: the same bits
    CHECK(entries(in_dir(dir, "seq")).size() == 3);
}

TEST_CASE("animation options refuse bad values with one line") {
    const std::string fox = q(shared_path("assets/Fox/Fox.gltf"));
    const std::vector<Result> r = app_batch({
        {"render " + fox + " --animation Jump", ""},
        {"render " + fox + " --animation 7", ""},
        {"render --anim-time 1", ""},
        {"render " + fox + " --animation Walk --anim-time nan", ""},
        {"animate " + fox + " --anim-from 0 --from 0 --to 1 --frames 2 --out-dir /tmp/x", ""},
        {"animate " + fox + " --animation Walk --anim-time 1 --from 0 --to 1 --frames 2 --out-dir /tmp/x", ""},
        {"bench --animation 0 --frames 1", ""},
    });
    check_one_line_failure(r[0], {"Fox.gltf", "no animation 'Jump'", "'Walk'"});
    check_one_line_failure(r[1], {"no animation '7'"});
    check_one_line_failure(r[2], {"--anim-time needs --animation"});
    check_one_line_failure(r[3], {"--anim-time"});
    check_one_line_failure(r[4], {"--anim-from/--anim-to need --animation"});
    check_one_line_failure(r[5], {"--anim-time", "--anim-from"});
    check_one_line_failure(r[6], {"<built-in>", "no animation '0'", "none"});
}

TEST_CASE("bench and profile draw the pose they are given, and the profile has a skinning stage") {
    const std::string dir = scratch_dir("cli-animation-profile");
    const std::string cesium = q(shared_path("assets/CesiumMan/CesiumMan.glb"));
    const std::vector<Result> r = app_batch({
        {"bench " + cesium + " --size 64x48 --threads 1 --frames 1 --warmup 0 --animation 0 --anim-time 0.5", ""},
        {"profile " + cesium + " --size 64x48 --threads 1 --frames 1 --animation 0 --anim-time 0.5 --out " +
             q(in_dir(dir, "p")),
         ""},
    });
    for (const Result& x : r) {
        INFO(x.out);
        REQUIRE(x.code == 0);
    }
    CHECK(contains(r[0].out, "triangles=4672"));
    CHECK(contains(r[1].out, "skinning"));
    CHECK(contains(read_bytes(in_dir(dir, "p/report.json")), "\"skinning\""));
    CHECK(contains(read_bytes(in_dir(dir, "p/report.json")), "3273 vertices"));
}
