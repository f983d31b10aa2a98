// Parameter names, text parsing and range validation of the wet-cloth material.
#include <catch2/catch.hpp>
#include <cmath>
#include <cstring>
#include <limits>
#include <string>
#include <vector>

#include "wetcloth/material/wet_params.h"

namespace {

bool same(const wc::WetParams& a, const wc::WetParams& b) { return std::memcmp(&a, &b, sizeof a) == 0; }

bool starts_with(const std::string& s, const std::string& prefix) { return s.rfind(prefix, 0) == 0; }

}  // namespace

TEST_CASE("wet_param_names are the glTF extras.wet_cloth fields in order", "[params]") {
    // shared/bench/drape.gltf, materials[cloth].extras.wet_cloth, less "time" (a scene value).
    const std::vector<std::string_view> expected = {
        "mask_frequency", "mask_octaves",  "mask_gain",     "anim_frequency", "drift",        "f",   "dark_color",
        "beta",           "roughness_dry", "roughness_wet", "specular_dry",   "specular_wet", "k_d", "k_s"};
    CHECK(wc::wet_param_names() == expected);
}

TEST_CASE("the defaults are valid", "[params]") { CHECK(wc::validate_wet_params(wc::WetParams{}) == ""); }

TEST_CASE("set_wet_param accepts valid numbers and vectors", "[params]") {
    wc::WetParams params;
    CHECK(wc::set_wet_param(params, "mask_frequency", "24") == "");
    CHECK(params.mask_frequency == 24.0f);
    CHECK(wc::set_wet_param(params, "mask_frequency", "10000") == "");
    CHECK(params.mask_frequency == 1.0e4f);
    CHECK(wc::set_wet_param(params, "anim_frequency", "1e-3") == "");
    CHECK(params.anim_frequency == 1e-3f);
    CHECK(wc::set_wet_param(params, "mask_octaves", "8") == "");
    CHECK(params.mask_octaves == 8);
    CHECK(wc::set_wet_param(params, "mask_octaves", "3.0") == "");  // an integral JSON number
    CHECK(params.mask_octaves == 3);
    CHECK(wc::set_wet_param(params, "mask_gain", "0") == "");
    CHECK(params.mask_gain == 0.0f);
    CHECK(wc::set_wet_param(params, "drift", "0.3,0.2,0.1") == "");
    CHECK(params.drift == glm::vec3(0.3f, 0.2f, 0.1f));
    CHECK(wc::set_wet_param(params, "drift", " -1e4 , 2.5,-0 ") == "");
    CHECK(params.drift == glm::vec3(-1e4f, 2.5f, 0.0f));
    CHECK(wc::set_wet_param(params, "dark_color", "1,0,0.5") == "");
    CHECK(params.dark_color == glm::vec3(1.0f, 0.0f, 0.5f));
    CHECK(wc::set_wet_param(params, "f", "64") == "");
    CHECK(params.f == 64.0f);
    CHECK(wc::set_wet_param(params, "beta", ".75") == "");
    CHECK(params.beta == 0.75f);
    CHECK(wc::set_wet_param(params, "k_s", "10") == "");
    CHECK(params.k_s == 10.0f);
    CHECK(wc::validate_wet_params(params) == "");
}

TEST_CASE("every parameter round-trips its default through set_wet_param", "[params]") {
    const wc::WetParams defaults;
    wc::WetParams params;
    const std::vector<std::string> texts = {"24",  "2",   "0.5",  "3",   "0.3,0.2,0.1", "2", "0.02,0.02,0.025",
                                            "0.6", "0.9", "0.15", "0.3", "1",           "1", "1"};
    REQUIRE(texts.size() == wc::wet_param_names().size());
    for (size_t i = 0; i < texts.size(); ++i) {
        const std::string_view name = wc::wet_param_names()[i];
        INFO(std::string(name));
        CHECK(wc::set_wet_param(params, name, texts[i]) == "");
    }
    CHECK(same(params, defaults));
}

TEST_CASE("set_wet_param refuses bad text and leaves the parameter unchanged", "[params]") {
    struct Bad {
        const char* name;
        const char* value;
    };
    const Bad bad[] = {
        {"mask_frequency", "nan"},
        {"mask_frequency", "NaN"},
        {"mask_frequency", "inf"},
        {"mask_frequency", "-inf"},
        {"mask_frequency", ""},
        {"mask_frequency", "  "},
        {"mask_frequency", "1x"},
        {"mask_frequency", "1 x"},
        {"mask_frequency", "0x10"},
        {"mask_frequency", "1e400"},
        {"mask_frequency", "0"},
        {"mask_frequency", "-3"},
        {"mask_frequency", "10000.5"},
        {"mask_frequency", "1e-50"},
        {"mask_frequency", "1,2"},
        {"mask_octaves", "0"},
        {"mask_octaves", "9"},
        {"mask_octaves", "2.5"},
        {"mask_octaves", "two"},
        {"mask_gain", "1.5"},
        {"mask_gain", "-0.1"},
        {"anim_frequency", "0"},
        {"drift", "0.3,0.2"},
        {"drift", "0.3,0.2,0.1,0"},
        {"drift", "0.3"},
        {"drift", "0.3,,0.1"},
        {"drift", "0.3,0.2,"},
        {"drift", "1e5,0,0"},
        {"drift", "0,nan,0"},
        {"f", "-1"},
        {"f", "65"},
        {"dark_color", "0.5,1.5,0"},
        {"dark_color", "-0.1,0,0"},
        {"beta", "2"},
        {"roughness_dry", "1.01"},
        {"roughness_wet", "-1"},
        {"specular_dry", "7"},
        {"specular_wet", "1.5"},
        {"k_d", "11"},
        {"k_s", "-1"},
    };
    for (const Bad& b : bad) {
        wc::WetParams params;
        const wc::WetParams before = params;
        const std::string message = wc::set_wet_param(params, b.name, b.value);
        INFO(b.name << " = '" << b.value << "': " << message);
        CHECK(starts_with(message, std::string(b.name) + ": expected "));
        CHECK(message.find('\n') == std::string::npos);
        CHECK(message.find(std::string("got '") + b.value + "'") != std::string::npos);
        CHECK(same(params, before));
    }
    wc::WetParams params;
    CHECK(wc::set_wet_param(params, "mask_octaves", "2.5") == "mask_octaves: expected an integer in [1, 8], got '2.5'");
    CHECK(wc::set_wet_param(params, "mask_frequency", "0") ==
          "mask_frequency: expected a number in (0, 10000], got '0'");
    CHECK(wc::set_wet_param(params, "drift", "1,2") ==
          "drift: expected 3 comma-separated numbers, each in [-10000, 10000], got '1,2'");
}

TEST_CASE("set_wet_param refuses unknown names", "[params]") {
    wc::WetParams params;
    for (const char* name : {"time", "roughness", "Mask_frequency", "", "k_d "}) {
        const std::string message = wc::set_wet_param(params, name, "1");
        INFO(message);
        CHECK(starts_with(message, std::string("unknown wet_cloth parameter '") + name + "'"));
        CHECK(message.find("mask_frequency") != std::string::npos);  // lists the known names
        CHECK(message.find('\n') == std::string::npos);
    }
    CHECK(same(params, wc::WetParams{}));
}

TEST_CASE("validate_wet_params names the first field out of range", "[params]") {
    const float nan = std::numeric_limits<float>::quiet_NaN();
    const auto check = [](void (*change)(wc::WetParams&), const std::string& name) {
        wc::WetParams params;
        change(params);
        const std::string message = wc::validate_wet_params(params);
        INFO(message);
        CHECK(starts_with(message, name + ": expected "));
        CHECK(message.find('\n') == std::string::npos);
    };
    check([](wc::WetParams& p) { p.mask_frequency = 0.0f; }, "mask_frequency");
    check([](wc::WetParams& p) { p.mask_frequency = 2e4f; }, "mask_frequency");
    check([](wc::WetParams& p) { p.mask_octaves = 0; }, "mask_octaves");
    check([](wc::WetParams& p) { p.mask_octaves = 9; }, "mask_octaves");
    check([](wc::WetParams& p) { p.mask_gain = 1.5f; }, "mask_gain");
    check([](wc::WetParams& p) { p.anim_frequency = -3.0f; }, "anim_frequency");
    check([](wc::WetParams& p) { p.drift.y = 2e4f; }, "drift");
    check([](wc::WetParams& p) { p.drift.z = INFINITY; }, "drift");
    check([](wc::WetParams& p) { p.f = -0.5f; }, "f");
    check([](wc::WetParams& p) { p.dark_color.y = 2.0f; }, "dark_color");
    check([](wc::WetParams& p) { p.beta = std::nanf(""); }, "beta");
    check([](wc::WetParams& p) { p.roughness_dry = 1.5f; }, "roughness_dry");
    check([](wc::WetParams& p) { p.roughness_wet = -0.1f; }, "roughness_wet");
    check([](wc::WetParams& p) { p.specular_dry = 3.0f; }, "specular_dry");
    check([](wc::WetParams& p) { p.specular_wet = -1.0f; }, "specular_wet");
    check([](wc::WetParams& p) { p.k_d = 10.5f; }, "k_d");
    check([](wc::WetParams& p) { p.k_s = -1.0f; }, "k_s");
    wc::WetParams params;
    params.dark_color = glm::vec3(0.5f, 2.0f, nan);
    CHECK(wc::validate_wet_params(params) ==
          "dark_color: expected 3 comma-separated numbers, each in [0, 1], got (0.5, 2, nan)");
    params = wc::WetParams{};
    params.mask_octaves = 12;
    CHECK(wc::validate_wet_params(params) == "mask_octaves: expected an integer in [1, 8], got 12");
}
