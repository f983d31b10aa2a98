// The showcase composer (examples/showcase/compose.py, README "Showcase"): the scene it writes
// from the shared Cesium Man and bench is one wetcloth reads, with the walk, the wet bodysuit,
// the bench's sun, the rain extras (or none with --no-rain), and a frame renders from it.
#include "cli_helpers.h"

#include "tests/support.h"

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include <fstream>
#include <string>

using namespace wc::test::cli;
using wc::test::shared_path;

namespace {

// Runs the composer through the shell, as ./run showcase does; stdout and stderr together.
Result compose(const std::string& args) {
    INFO("python3 found at configure time: '" << WETCLOTH_PYTHON3 << "'");
    REQUIRE(std::string(WETCLOTH_PYTHON3) != "");  // python3 is in ./run's packages: never skipped
    const std::string cmd = q(WETCLOTH_PYTHON3) + " " +
                            q(std::string(WETCLOTH_SOURCE_DIR) + "/examples/showcase/compose.py") + " " + args +
                            " 2>&1";
    Result r;
    FILE* pipe = ::popen(cmd.c_str(), "r");
    REQUIRE(pipe != nullptr);
    char buf[4096];
    size_t got = 0;
    while ((got = std::fread(buf, 1, sizeof buf, pipe)) > 0) r.out.append(buf, got);
    const int status = ::pclose(pipe);
    r.code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    return r;
}

nlohmann::json read_json(const std::string& path) {
    std::ifstream in(path);
    REQUIRE(in.good());
    return nlohmann::json::parse(in);
}

}  // namespace

TEST_CASE("the showcase composer writes a scene with the walk, the wet suit, the sun, a probe and the rain") {
    const std::string shared = fs::path(shared_path("assets/CesiumMan")).parent_path().parent_path().string();
    shared_path("bench/drape.gltf");
    const std::string dir = scratch_dir("cli-showcase");
    const Result rain = compose("--shared " + q(shared) + " --out " + q(in_dir(dir, "rain")));
    const Result dry = compose("--shared " + q(shared) + " --out " + q(in_dir(dir, "dry")) + " --no-rain");
    INFO(rain.out << dry.out);
    REQUIRE(rain.code == 0);
    REQUIRE(dry.code == 0);
    CHECK(entries(in_dir(dir, "rain")) ==
          std::vector<std::string>{"CesiumMan.jpg", "CesiumMan0.bin", "ground.bin", "showcase.gltf"});

    const std::string scene = in_dir(dir, "rain/showcase.gltf");
    const std::vector<Result> r = app_batch({
        {"info " + q(scene), ""},
        {"render " + q(scene) + " --size 64x36 --threads 2 --animation Walk --anim-time 0.5 --time 0.6 --out " +
             q(in_dir(dir, "a.png")),
         ""},
        {"render " + q(in_dir(dir, "dry/showcase.gltf")) +
             " --size 64x36 --threads 2 --animation Walk --anim-time 0.5 --time 0.6 --out " + q(in_dir(dir, "b.png")),
         ""},
    });
    for (const Result& x : r) {
        INFO(x.out);
        REQUIRE(x.code == 0);
    }
    for (const char* word : {"skinned by skin 0", "'Cesium_Man-effect': wet, base colour texture", "'ground': dry",
                             "19 joints", "animations: 1", "0 'Walk'", "duration 2 s", "camera: perspective",
                             "lights: 1 directional", "irradiance (3, 2.91, 2.76)", "probes: 1"}) {
        INFO(r[0].out << "\nexpected: " << word);
        CHECK(contains(r[0].out, word));
    }
    CHECK(contains(r[1].out, "shaded px, wet"));  // the wet suit is in view

    // Root extras.rain in the rain helper's schema; none with --no-rain.
    const nlohmann::json doc = read_json(scene);
    REQUIRE(doc["extras"].contains("rain"));
    const nlohmann::json& rain_extras = doc["extras"]["rain"];
    for (const char* key : {"density", "speed", "width", "brightness"}) {
        INFO(key);
        CHECK(rain_extras[key].is_number());
        CHECK(rain_extras[key].get<double>() > 0.0);
    }
    CHECK(rain_extras["wind"].is_array());
    CHECK(rain_extras["wind"].size() == 3);
    CHECK(rain_extras["seed"].is_number_integer());
    CHECK(rain_extras.size() == 6);
    CHECK_FALSE(read_json(in_dir(dir, "dry/showcase.gltf"))["extras"].contains("rain"));
    CHECK(doc["materials"][0]["extras"]["wet_cloth"]["mask_frequency"].get<double>() > 0.0);
}

TEST_CASE("the showcase composer names a missing shared folder in one line") {
    const std::string dir = scratch_dir("cli-showcase-missing");
    const Result r = compose("--shared " + q(in_dir(dir, "nowhere")) + " --out " + q(in_dir(dir, "out")));
    check_one_line_failure(r, {"nowhere", "CesiumMan.gltf", "--shared"});
    CHECK(entries(dir).empty());
}
