// Reflection probes, the baking half (engine/probe/probe.h): the sky capture, a closed box of known
// radiance, rays towards known objects and shadows, the probe folder round trip and its
// refusals, Embree errors, determinism, placement and the glTF probe nodes.
#include "engine/raytrace/embree_device.h"
#include "engine/core/error.h"
#include "engine/gltf/gltf_loader.h"
#include "engine/image/image_io.h"
#include "engine/pipeline/pipeline.h"
#include "engine/probe/probe.h"
#include "engine/scene/scene.h"
#include "wetcloth/material/brdf.h"
#include "tests/support.h"

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>
#include <OpenImageIO/imageio.h>

#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>

#include <cmath>
#include <cstring>
#include <functional>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

namespace {

using json = nlohmann::json;
namespace fs = std::filesystem;

// ---- scenes made in code ----

int add_material(wc::Scene& s, glm::vec3 base, bool wet, const std::string& name) {
    wc::Material m;
    m.name = name;
    m.base_color_factor = glm::vec4(base, 1.0f);
    m.wet = wet;
    s.materials.push_back(m);
    return int(s.materials.size()) - 1;
}

// A mesh with one instance; triangles (a, b, c) front-facing towards `front` (their winding is
// fixed to make it so), flat normals along the front.
void add_triangles(wc::Scene& s, const std::vector<glm::vec3>& corners, const std::vector<glm::vec3>& fronts,
                   int material, const std::string& name, glm::mat4 world = glm::mat4(1.0f)) {
    wc::Mesh mesh;
    mesh.name = name;
    mesh.material = material;
    for (size_t t = 0; t * 3 < corners.size(); ++t) {
        glm::vec3 a = corners[3 * t], b = corners[3 * t + 1], c = corners[3 * t + 2];
        if (glm::dot(glm::cross(b - a, c - a), fronts[t]) < 0.0f) std::swap(b, c);
        for (glm::vec3 p : {a, b, c}) {
            mesh.indices.push_back(uint32_t(mesh.positions.size()));
            mesh.positions.push_back(p);
            mesh.normals.push_back(glm::normalize(fronts[t]));
            mesh.uvs.push_back(glm::vec2(p.x, p.y));
        }
    }
    s.meshes.push_back(mesh);
    s.instances.push_back({int(s.meshes.size()) - 1, world, name});
}

// A square of side 2 h centred at c, perpendicular to axis `axis`, facing `front`.
void add_quad(std::vector<glm::vec3>& corners, std::vector<glm::vec3>& fronts, glm::vec3 c, int axis, float h,
              glm::vec3 front) {
    const int u = (axis + 1) % 3, v = (axis + 2) % 3;
    glm::vec3 p[4];
    for (int k = 0; k < 4; ++k) {
        p[k] = c;
        p[k][u] += (k == 1 || k == 2) ? h : -h;
        p[k][v] += (k >= 2) ? h : -h;
    }
    for (glm::vec3 q : {p[0], p[1], p[2], p[0], p[2], p[3]}) corners.push_back(q);
    fronts.push_back(front);
    fronts.push_back(front);
}

// A closed cube of half size h around c, its faces facing inwards.
void add_inward_cube(wc::Scene& s, glm::vec3 c, float h, int material, const std::string& name) {
    std::vector<glm::vec3> corners, fronts;
    for (int axis = 0; axis < 3; ++axis)
        for (float sign : {-1.0f, 1.0f}) {
            glm::vec3 centre = c, inward(0.0f);
            centre[axis] += sign * h;
            inward[axis] = -sign;
            add_quad(corners, fronts, centre, axis, h, inward);
        }
    add_triangles(s, corners, fronts, material, name);
}

bool same_bits(const wc::CubeMap& a, const wc::CubeMap& b) {
    if (a.levels.size() != b.levels.size()) return false;
    for (size_t l = 0; l < a.levels.size(); ++l) {
        if (a.levels[l].size != b.levels[l].size) return false;
        for (int f = 0; f < wc::kCubeFaces; ++f) {
            const auto& x = a.levels[l].face[size_t(f)];
            const auto& y = b.levels[l].face[size_t(f)];
            if (x.size() != y.size() || std::memcmp(x.data(), y.data(), x.size() * sizeof(float)) != 0) return false;
        }
    }
    return true;
}

bool same_sh(const wc::SH9& a, const wc::SH9& b) { return std::memcmp(&a, &b, sizeof(wc::SH9)) == 0; }

std::string error_of(const std::function<void()>& f) {
    try {
        f();
    } catch (const wc::Error& e) {
        return e.what();
    }
    return "(no error)";
}

void require_one_line(const std::string& message, std::initializer_list<std::string> needles) {
    INFO("message: " << message);
    REQUIRE(message != "(no error)");
    REQUIRE(message.find('\n') == std::string::npos);
    for (const std::string& n : needles) {
        INFO("expected: " << n);
        REQUIRE(message.find(n) != std::string::npos);
    }
}

glm::mat4 test_view_proj() {
    // Camera at (0, 0, 5) looking down -Z.
    return glm::perspective(0.8f, 1.0f, 0.1f, 100.0f) *
           glm::lookAt(glm::vec3(0, 0, 5), glm::vec3(0, 0, 0), glm::vec3(0, 1, 0));
}

}  // namespace

TEST_CASE("probe: an empty scene under the procedural sky captures the sky per texel", "[probe]") {
    wc::Scene scene;
    const wc::Environment sky = wc::Environment::procedural_sky();
    REQUIRE(sky.name() == "sky");
    wc::ProbeBaker baker(scene, sky);
    wc::ProbeSpec spec;
    spec.name = "empty";
    spec.box.position = glm::vec3(1.0f, 2.0f, 3.0f);
    wc::BakeSettings settings;
    settings.size = 16;
    settings.samples = 8;
    const wc::BakedProbe probe = baker.bake(spec, settings);
    REQUIRE(!probe.specular.levels.empty());
    const wc::CubeLevel& level0 = probe.specular.levels[0];
    REQUIRE(level0.size == 16);
    for (int f = 0; f < wc::kCubeFaces; ++f)
        for (int y = 0; y < 16; ++y)
            for (int x = 0; x < 16; ++x) {
                const glm::vec3 want = wc::procedural_sky_radiance(wc::cube_texel_direction(f, 16, x, y));
                const float* got = &level0.face[size_t(f)][size_t(y * 16 + x) * 3];
                INFO("face " << f << " texel " << x << ", " << y);
                REQUIRE(got[0] == want.x);
                REQUIRE(got[1] == want.y);
                REQUIRE(got[2] == want.z);
            }
    REQUIRE(probe.bytes() == probe.specular.bytes() + sizeof(wc::SH9));
    REQUIRE(probe.bake_ms >= 0.0);
    // The sky is continuous, brighter above than below.
    REQUIRE(wc::procedural_sky_radiance({0, 1, 0}).z > wc::procedural_sky_radiance({0, -1, 0}).z);
    const glm::vec3 a = wc::procedural_sky_radiance({1, 1e-6f, 0}), b = wc::procedural_sky_radiance({1, -1e-6f, 0});
    REQUIRE(glm::length(a - b) < 1e-3f);
}

TEST_CASE("probe: inside a closed ambient-lit white box every texel and the irradiance are the ambient radiance",
          "[probe]") {
    wc::Scene scene;
    scene.ambient_radiance = glm::vec3(0.25f, 0.5f, 1.0f);
    const int white = add_material(scene, glm::vec3(1.0f), false, "white");
    add_inward_cube(scene, glm::vec3(0.0f), 1.0f, white, "box");
    // No lights: the default sun is added and the box shadows it completely.
    wc::ProbeBaker baker(scene, wc::Environment::procedural_sky());
    wc::ProbeSpec spec;
    spec.name = "inside";
    spec.box.position = glm::vec3(0.1f, -0.2f, 0.05f);
    spec.box.box_min = glm::vec3(-1.0f);
    spec.box.box_max = glm::vec3(1.0f);
    wc::BakeSettings settings;
    settings.size = 16;
    settings.samples = 16;
    const wc::BakedProbe probe = baker.bake(spec, settings);
    const glm::vec3 L = scene.ambient_radiance;
    REQUIRE(probe.specular.levels.size() >= 2);
    for (size_t l = 0; l < probe.specular.levels.size(); ++l) {
        const wc::CubeLevel& level = probe.specular.levels[l];
        for (int f = 0; f < wc::kCubeFaces; ++f)
            for (size_t i = 0; i < level.face[size_t(f)].size(); ++i) {
                const float want = L[int(i % 3)];
                INFO("level " << l << " face " << f << " value " << i);
                if (l == 0)
                    REQUIRE(level.face[size_t(f)][i] == want);  // L_a C with C = 1, exactly
                else
                    REQUIRE(level.face[size_t(f)][i] == Approx(want).epsilon(1e-5));
            }
    }
    for (glm::vec3 n : {glm::vec3(1, 0, 0), glm::vec3(0, -1, 0), glm::normalize(glm::vec3(1, 2, -3))}) {
        const glm::vec3 e = wc::sh9_irradiance(probe.irradiance, n);
        for (int c = 0; c < 3; ++c) REQUIRE(e[c] == Approx(wc::kPi * L[c]).epsilon(1e-3));
    }
}

TEST_CASE("probe: a ray towards a known object hits it and shadow rays block the light", "[probe]") {
    wc::Scene scene;
    scene.ambient_radiance = glm::vec3(0.5f);
    wc::DirectionalLight light;
    light.to_light = glm::normalize(glm::vec3(1.0f, 0.0f, 1.0f));
    light.irradiance = glm::vec3(2.0f);
    scene.lights.push_back(light);
    const int red = add_material(scene, glm::vec3(0.8f, 0.1f, 0.1f), false, "red");
    std::vector<glm::vec3> corners, fronts;
    add_quad(corners, fronts, glm::vec3(0, 0, -2), 2, 0.25f, glm::vec3(0, 0, 1));
    add_triangles(scene, corners, fronts, red, "target");
    const glm::vec3 origin(0.0f), towards(0, 0, -1), away(0, 0, 1);

    wc::ProbeBaker unshadowed(scene, wc::Environment::procedural_sky());
    const glm::vec3 lit = unshadowed.trace(origin, towards, 0.3);
    REQUIRE(unshadowed.trace(origin, away, 0.3) == wc::procedural_sky_radiance(away));
    // Lit: ambient x base plus the light's diffuse and specular share.
    REQUIRE(lit.x > 0.5f * 0.8f + 0.1f);
    REQUIRE(lit.x > lit.y);

    // An occluder off the primary ray, across the shadow ray from the hit towards the light.
    std::vector<glm::vec3> c2, f2;
    add_quad(c2, f2, glm::vec3(0.5f, 0.0f, -1.5f), 2, 0.2f, glm::vec3(0, 0, 1));
    add_triangles(scene, c2, f2, red, "occluder");
    wc::ProbeBaker shadowed(scene, wc::Environment::procedural_sky());
    const glm::vec3 dark = shadowed.trace(origin, towards, 0.3);
    REQUIRE(dark.x == Approx(0.5f * 0.8f));
    REQUIRE(dark.y == Approx(0.5f * 0.1f));
    // Single-sided: from behind the target the ray passes through it to the sky.
    const glm::vec3 behind(0, 0, -4);
    REQUIRE(shadowed.trace(behind, glm::vec3(0, 0, 1), 0.3) == wc::procedural_sky_radiance(glm::vec3(0, 0, 1)));
}

TEST_CASE("probe: the wet material is evaluated at the hit and changes with time", "[probe]") {
    wc::Scene scene;
    scene.ambient_radiance = glm::vec3(1.0f);
    wc::DirectionalLight light;
    light.to_light = glm::vec3(0, 0, 1);
    light.irradiance = glm::vec3(0.0f);
    scene.lights.push_back(light);
    const int wet = add_material(scene, glm::vec3(0.6f), true, "wet");
    std::vector<glm::vec3> corners, fronts;
    add_quad(corners, fronts, glm::vec3(0, 0, -2), 2, 2.0f, glm::vec3(0, 0, 1));
    add_triangles(scene, corners, fronts, wet, "cloth");
    wc::ProbeBaker baker(scene, wc::Environment::procedural_sky());
    // Late (t = 5 > every threshold) M = 1 - D everywhere, never below its value at t = 0, so
    // the radiance (ambient x C, C from B = 0.6 towards T = 0.252) can only drop; prints darken some.
    int darker = 0;
    for (int k = 0; k < 64; ++k) {
        const glm::vec3 dir(-0.5f + float(k % 8) / 8.0f, -0.5f + float(k / 8) / 8.0f, -1.0f);
        const glm::vec3 early = baker.trace(glm::vec3(0.0f), dir, 0.0), late = baker.trace(glm::vec3(0.0f), dir, 5.0);
        REQUIRE(early.x <= 0.6f + 1e-6f);
        REQUIRE(early.x >= 0.252f - 1e-6f);
        REQUIRE(late.x <= early.x + 1e-6f);
        darker += late.x < early.x - 1e-3f;
    }
    REQUIRE(darker > 0);
}

TEST_CASE("probe: bake then save then load gives the same texels and SH9", "[probe]") {
    const wc::Scene scene = wc::make_default_scene(16);
    const wc::FrameSetup setup = wc::make_frame_setup(scene, 64, 36);
    const wc::ProbePlan plan = wc::plan_probes(scene, setup.view_proj);
    REQUIRE(plan.probes.size() == 1);
    wc::ProbeBaker baker(scene, wc::Environment::procedural_sky());
    wc::BakeSettings settings;
    settings.size = 16;
    settings.samples = 8;
    std::vector<wc::BakedProbe> baked;
    for (const wc::ProbeSpec& spec : plan.probes) baked.push_back(baker.bake(spec, settings));
    baked.push_back(baker.bake(plan.probes[0], settings));
    baked.back().spec.name = "second";
    baked.back().spec.box.parallax = false;
    const std::string dir = wc::test::temp_dir("probe-io");
    wc::save_probes(dir, baked);
    REQUIRE(fs::exists(fs::path(dir) / "probes.json"));
    REQUIRE(fs::exists(fs::path(dir) / "probe0" / "probe.json"));
    REQUIRE(fs::exists(fs::path(dir) / "probe1" / "level0_nz.exr"));
    const std::vector<wc::BakedProbe> loaded = wc::load_probes(dir);
    REQUIRE(loaded.size() == baked.size());
    for (size_t i = 0; i < baked.size(); ++i) {
        REQUIRE(loaded[i].spec.name == baked[i].spec.name);
        REQUIRE(loaded[i].spec.box.position == baked[i].spec.box.position);
        REQUIRE(loaded[i].spec.box.box_min == baked[i].spec.box.box_min);
        REQUIRE(loaded[i].spec.box.box_max == baked[i].spec.box.box_max);
        REQUIRE(loaded[i].spec.box.parallax == baked[i].spec.box.parallax);
        REQUIRE(same_bits(loaded[i].specular, baked[i].specular));
        REQUIRE(same_sh(loaded[i].irradiance, baked[i].irradiance));
        REQUIRE(loaded[i].bytes() == baked[i].bytes());
    }
    // The loaded probe renders the baked one's image, bit for bit.
    auto render_with = [&](const wc::BakedProbe& probe) {
        wc::Renderer renderer(scene);
        renderer.set_probes({probe.view(wc::EnvBrdfMode::SplitSum)}, plan.instance_probe);
        wc::RenderSettings rs;
        rs.width = 64;
        rs.height = 36;
        rs.mode = wc::ShadingMode::Probe;
        wc::Frame frame;
        renderer.render(rs, frame);
        REQUIRE(frame.counters.probe_pixels > 0);
        return frame.rgb;
    };
    const std::vector<float> from_bake = render_with(baked[0]), from_file = render_with(loaded[0]);
    REQUIRE(std::memcmp(from_bake.data(), from_file.data(), from_bake.size() * sizeof(float)) == 0);
    // A single probe's own folder loads too.
    REQUIRE(wc::load_probes((fs::path(dir) / "probe0").string()).size() == 1);
    // No temporary file is left behind.
    for (const auto& e : fs::recursive_directory_iterator(dir))
        REQUIRE(e.path().filename().string().find(".tmp") == std::string::npos);
}

TEST_CASE("probe: loading refuses a broken probe folder with one line naming the file", "[probe]") {
    const wc::Scene scene = wc::make_default_scene(8);
    wc::ProbeBaker baker(scene, wc::Environment::procedural_sky());
    wc::ProbeSpec spec;
    spec.name = "p";
    spec.box.position = glm::vec3(0.0f, 1.0f, 0.0f);
    spec.box.box_min = glm::vec3(-1.0f);
    spec.box.box_max = glm::vec3(1.0f);
    wc::BakeSettings settings;
    settings.size = 16;
    settings.samples = 4;
    const std::vector<wc::BakedProbe> probes = {baker.bake(spec, settings)};
    auto fresh = [&] {
        const std::string dir = wc::test::temp_dir("probe-bad");
        wc::save_probes(dir, probes);
        return dir;
    };
    auto load_error = [](const std::string& dir) { return error_of([&] { wc::load_probes(dir); }); };
    auto write = [](const fs::path& p, const std::string& text) {
        std::ofstream out(p, std::ios::binary);
        out << text;
    };
    auto write_exr = [](const fs::path& p, int size, float value) {
        auto out = OIIO::ImageOutput::create(p.string());
        REQUIRE(out);
        std::vector<float> px(size_t(size) * size_t(size) * 3, 0.5f);
        px[4] = value;
        OIIO::ImageSpec s(size, size, 3, OIIO::TypeDesc::FLOAT);
        REQUIRE(out->open(p.string(), s));
        REQUIRE(out->write_image(OIIO::TypeDesc::FLOAT, px.data()));
        REQUIRE(out->close());
    };

    require_one_line(load_error("/nonexistent/wetcloth-probes"), {"/nonexistent/wetcloth-probes", "no such folder"});
    {
        const std::string dir = wc::test::temp_dir("probe-empty");
        require_one_line(load_error(dir), {"probes.json", "no such file"});
    }
    {
        const std::string dir = fresh();
        fs::remove(fs::path(dir) / "probe0" / "level1_py.exr");
        require_one_line(load_error(dir), {"level1_py.exr", "no such file"});
    }
    {
        const std::string dir = fresh();
        write(fs::path(dir) / "probe0" / "probe.json", "{\"format\": \"wetcloth-probe\", ");
        require_one_line(load_error(dir), {"probe0/probe.json", "bad JSON"});
    }
    {
        const std::string dir = fresh();
        write(fs::path(dir) / "probes.json", "[1, 2");
        require_one_line(load_error(dir), {"probes.json", "bad JSON"});
    }
    {
        const std::string dir = fresh();
        write_exr(fs::path(dir) / "probe0" / "level0_nx.exr", 4, 0.5f);
        require_one_line(load_error(dir), {"level0_nx.exr", "size mismatch"});
    }
    {
        const std::string dir = fresh();
        write_exr(fs::path(dir) / "probe0" / "level0_pz.exr", 16, std::numeric_limits<float>::quiet_NaN());
        require_one_line(load_error(dir), {"level0_pz.exr", "NaN"});
    }
    for (int delta : {-1, +1}) {
        const std::string dir = fresh();
        const fs::path file = fs::path(dir) / "probe0" / "probe.json";
        std::ifstream in(file);
        json doc = json::parse(in);
        in.close();
        doc["levels"] = doc["levels"].get<int>() + delta;
        write(file, doc.dump());
        const std::string message = load_error(dir);
        INFO("levels " << delta);
        if (delta < 0)
            require_one_line(message, {"probe.json", "level count inconsistent"});
        else
            require_one_line(message, {".exr", "no such file"});
    }
    {
        const std::string dir = fresh();
        const fs::path file = fs::path(dir) / "probe0" / "probe.json";
        std::ifstream in(file);
        json doc = json::parse(in);
        in.close();
        doc["sh9"][3] = {1.0, "x", 2.0};
        write(file, doc.dump());
        require_one_line(load_error(dir), {"probe.json", "sh9"});
    }
}

TEST_CASE("probe: an invalid Embree operation becomes a wc::Error", "[probe]") {
    wc::EmbreeDevice device;
    REQUIRE_NOTHROW(device.check("nothing yet"));
    RTCGeometry g = rtcNewGeometry(device.get(), RTCGeometryType(9999));
    if (g) rtcReleaseGeometry(g);
    const std::string message = error_of([&] { device.check("creating a geometry"); });
    require_one_line(message, {"embree: ", "creating a geometry"});
    REQUIRE_NOTHROW(device.check("after the error was reported"));
    // Bad settings are refused before any ray.
    wc::Scene scene;
    wc::ProbeBaker baker(scene, wc::Environment::procedural_sky());
    wc::BakeSettings settings;
    settings.size = 3;
    require_one_line(error_of([&] { baker.bake(wc::ProbeSpec{}, settings); }), {"probe size 3"});
}

TEST_CASE("probe: one and two threads bake identical texels", "[probe]") {
    const wc::Scene scene = wc::make_default_scene(24);
    const wc::ProbePlan plan = wc::plan_probes(scene, wc::make_frame_setup(scene, 64, 36).view_proj);
    REQUIRE(!plan.probes.empty());
    wc::ProbeBaker baker(scene, wc::Environment::procedural_sky());
    wc::BakeSettings settings;
    settings.size = 32;
    settings.samples = 8;
    settings.threads = 1;
    const wc::BakedProbe one = baker.bake(plan.probes[0], settings);
    settings.threads = 2;
    const wc::BakedProbe two = baker.bake(plan.probes[0], settings);
    REQUIRE(same_bits(one.specular, two.specular));
    REQUIRE(same_sh(one.irradiance, two.irradiance));
}

TEST_CASE("probe: default placement puts one probe on each visible wet instance", "[probe]") {
    wc::Scene scene;
    const int wet = add_material(scene, glm::vec3(0.5f), true, "wet");
    const int dry = add_material(scene, glm::vec3(0.5f), false, "dry");
    auto quad_at = [&](glm::vec3 c, int material, const std::string& name) {
        std::vector<glm::vec3> corners, fronts;
        add_quad(corners, fronts, c, 2, 0.5f, glm::vec3(0, 0, 1));
        add_triangles(scene, corners, fronts, material, name);
    };
    quad_at(glm::vec3(1.0f, 0.0f, 0.0f), wet, "seen");
    quad_at(glm::vec3(0.0f, 0.0f, 10.0f), wet, "behind the camera");
    quad_at(glm::vec3(0.0f, 0.0f, 0.0f), dry, "dry");
    quad_at(glm::vec3(-1.0f, 0.5f, -1.0f), wet, "also seen");
    const wc::ProbePlan plan = wc::plan_probes(scene, test_view_proj());
    REQUIRE(plan.probes.size() == 2);
    REQUIRE(plan.instance_probe == std::vector<int>{0, -1, -1, 1});
    REQUIRE(plan.probes[0].name == "seen");
    REQUIRE(plan.probes[0].box.position == glm::vec3(1.0f, 0.0f, 0.0f));
    REQUIRE(plan.probes[0].box.box_min == glm::vec3(0.5f, -0.5f, 0.0f));
    REQUIRE(plan.probes[0].box.box_max == glm::vec3(1.5f, 0.5f, 0.0f));
    REQUIRE(plan.probes[1].name == "also seen");
    // Nothing wet: no probe.
    scene.materials[size_t(wet)].wet = false;
    REQUIRE(wc::plan_probes(scene, test_view_proj()).probes.empty());
}

TEST_CASE("probe: a default probe does not see its own object but sees the others", "[probe]") {
    // A wet closed box seen from its inside (double-sided, so visible from there), a dry one
    // beside it; the default probe sits at the wet box's centre.
    wc::Scene scene;
    const int wet = add_material(scene, glm::vec3(0.8f), true, "wet");
    scene.materials[size_t(wet)].double_sided = true;
    const int dry = add_material(scene, glm::vec3(0.8f), false, "dry");
    add_inward_cube(scene, glm::vec3(0.0f), 0.5f, wet, "own");
    add_inward_cube(scene, glm::vec3(0.0f, 0.0f, -3.0f), 0.5f, dry, "other");
    scene.materials[size_t(dry)].double_sided = true;
    const wc::ProbePlan plan = wc::plan_probes(scene, test_view_proj());
    REQUIRE(plan.probes.size() == 1);
    REQUIRE(plan.probes[0].exclude_instance == 0);
    wc::ProbeBaker baker(scene, wc::Environment::procedural_sky());
    wc::BakeSettings settings;
    settings.size = 8;
    settings.samples = 4;
    auto sky_texels = [](const wc::BakedProbe& probe) {
        const wc::CubeLevel& level0 = probe.specular.levels[0];
        int sky = 0;
        for (int f = 0; f < wc::kCubeFaces; ++f)
            for (int y = 0; y < 8; ++y)
                for (int x = 0; x < 8; ++x) {
                    const glm::vec3 want = wc::procedural_sky_radiance(wc::cube_texel_direction(f, 8, x, y));
                    const float* got = &level0.face[size_t(f)][size_t(y * 8 + x) * 3];
                    sky += got[0] == want.x && got[1] == want.y && got[2] == want.z;
                }
        return sky;
    };
    // Excluded: everything but the other box's direction (-z face, its centre texels) is sky.
    const int with_exclusion = sky_texels(baker.bake(plan.probes[0], settings));
    REQUIRE(with_exclusion < 6 * 64);
    REQUIRE(with_exclusion >= 5 * 64);
    // The whole scene: the own box surrounds the probe, so no texel sees the sky.
    wc::ProbeSpec whole = plan.probes[0];
    whole.exclude_instance = -1;
    REQUIRE(sky_texels(baker.bake(whole, settings)) == 0);
}

TEST_CASE("probe: glTF probe nodes are taken by containment then by nearness", "[probe]") {
    wc::Scene scene;
    const int wet = add_material(scene, glm::vec3(0.5f), true, "wet");
    auto quad_at = [&](glm::vec3 c, const std::string& name) {
        std::vector<glm::vec3> corners, fronts;
        add_quad(corners, fronts, c, 2, 0.1f, glm::vec3(0, 0, 1));
        add_triangles(scene, corners, fronts, wet, name);
    };
    quad_at(glm::vec3(0.2f, 0.0f, 0.0f), "inside big");   // held by "big" though "small" is nearer
    quad_at(glm::vec3(1.5f, 1.0f, 0.0f), "outside all");  // in no box: the nearest position, "far"
    quad_at(glm::vec3(0.0f, 0.0f, 20.0f), "unseen");
    scene.probes.push_back({"unused", glm::vec3(-30.0f, 0.0f, 0.0f), glm::vec3(1.0f)});
    scene.probes.push_back({"big", glm::vec3(-1.0f, 0.0f, 0.0f), glm::vec3(3.0f)});
    scene.probes.push_back({"small", glm::vec3(0.5f, 0.0f, 0.0f), glm::vec3(0.2f)});
    scene.probes.push_back({"far", glm::vec3(2.0f, 1.0f, 0.0f), glm::vec3(0.5f)});
    const wc::ProbePlan plan = wc::plan_probes(scene, test_view_proj());
    REQUIRE(plan.probes.size() == 2);
    REQUIRE(plan.probes[0].name == "big");
    REQUIRE(plan.probes[1].name == "far");
    REQUIRE(plan.instance_probe == std::vector<int>{0, 1, -1});
    REQUIRE(plan.probes[0].box.box_min == glm::vec3(-2.5f, -1.5f, -1.5f));
    REQUIRE(plan.probes[0].box.box_max == glm::vec3(0.5f, 1.5f, 1.5f));
    // The same rule against given boxes.
    std::vector<wc::ProbeBox> boxes = {plan.probes[1].box, plan.probes[0].box};
    REQUIRE(wc::assign_probes(scene, test_view_proj(), boxes) == std::vector<int>{1, 0, -1});
}

namespace {

// A one-triangle glTF with a probe node whose extras are `probe` (raw JSON text).
std::string probe_gltf(const std::string& dir, const std::string& probe) {
    const float pos[9] = {0, 0, 0, 1, 0, 0, 0, 1, 0};
    {
        std::ofstream bin(fs::path(dir) / "tri.bin", std::ios::binary);
        bin.write(reinterpret_cast<const char*>(pos), sizeof pos);
    }
    const std::string text = R"({"asset": {"version": "2.0"}, "scene": 0, "scenes": [{"nodes": [0, 1]}],
      "nodes": [{"mesh": 0, "name": "tri"},
                {"name": "room probe", "translation": [1, 2, 3], "extras": {"reflection_probe": )" +
                             probe + R"(}}],
      "meshes": [{"primitives": [{"attributes": {"POSITION": 0}}]}],
      "accessors": [{"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3",
                     "min": [0, 0, 0], "max": [1, 1, 0]}],
      "bufferViews": [{"buffer": 0, "byteLength": 36}],
      "buffers": [{"uri": "tri.bin", "byteLength": 36}]})";
    const fs::path path = fs::path(dir) / "probe.gltf";
    std::ofstream(path) << text;
    return path.string();
}

}  // namespace

TEST_CASE("probe: glTF extras.reflection_probe is read from its node", "[probe]") {
    const std::string dir = wc::test::temp_dir("probe-gltf");
    const wc::Scene scene = wc::load_gltf(probe_gltf(dir, R"({"extent": [4, 2.5, 6]})"));
    REQUIRE(scene.probes.size() == 1);
    REQUIRE(scene.probes[0].name == "room probe");
    REQUIRE(scene.probes[0].position == glm::vec3(1, 2, 3));
    REQUIRE(scene.probes[0].extent == glm::vec3(4, 2.5f, 6));
}

TEST_CASE("probe: a bad extras.reflection_probe is refused in one line", "[probe]") {
    const std::string dir = wc::test::temp_dir("probe-gltf-bad");
    for (const char* bad : {R"("big")", R"({})", R"({"extent": "x"})", R"({"extent": [1, 2]})",
                            R"({"extent": [1, 2, 3, 4]})", R"({"extent": [1, -1, 1]})", R"({"extent": [0, 1, 1]})",
                            R"({"extent": [1, "2", 1]})", R"({"extent": [1, null, 1]})"}) {
        INFO("extras.reflection_probe = " << bad);
        const std::string path = probe_gltf(dir, bad);
        const std::string message = error_of([&] { wc::load_gltf(path); });
        require_one_line(message, {"probe.gltf", "room probe", "reflection_probe"});
    }
    // JSON has no infinity: an overflowing number is refused by the parser, naming the file.
    const std::string path = probe_gltf(dir, R"({"extent": [1e400, 1, 1]})");
    require_one_line(error_of([&] { wc::load_gltf(path); }), {"probe.gltf", "1e400"});
}

TEST_CASE("probe: a missing or broken environment image is refused naming the file", "[probe]") {
    require_one_line(error_of([] { wc::Environment::load_equirect("/nonexistent/sky.hdr"); }),
                     {"/nonexistent/sky.hdr", "no such file"});
    const std::string dir = wc::test::temp_dir("probe-env");
    const std::string junk = (fs::path(dir) / "junk.hdr").string();
    std::ofstream(junk) << "not an image";
    require_one_line(error_of([&] { wc::Environment::load_equirect(junk); }), {junk});
    const wc::Environment env =
        wc::Environment::load_equirect(wc::test::shared_path("assets/hdri/studio_small_05_1k.hdr"));
    const glm::vec3 up = env.radiance({0, 1, 0});
    REQUIRE(std::isfinite(up.x));
    REQUIRE(up.x >= 0.0f);
}

TEST_CASE("probe: a mirror-smooth wet floor reflects the ceiling panel where geometry says", "[probe][mirror]") {
    // A closed black room (ambient-lit, no light reaches: irradiance 0), a white panel under its
    // ceiling, a wet floor with R = 0, S = 1 and no diffuse. The probe's box is the room, so its
    // parallax correction is exact for the ceiling: each floor pixel must show the panel exactly
    // where the camera ray, mirrored at the floor, meets the ceiling inside the panel.
    wc::Scene scene;
    const int black = add_material(scene, glm::vec3(0.0f), false, "walls");
    const int white = add_material(scene, glm::vec3(1.0f), false, "panel");
    scene.materials[size_t(white)].double_sided = true;
    const int wet = add_material(scene, glm::vec3(0.0f), true, "floor");
    wc::WetParams& p = scene.materials[size_t(wet)].wet_params;
    p.roughness_dry = p.roughness_wet = 0.0f;
    p.specular_dry = p.specular_wet = 1.0f;
    p.dark_color = glm::vec3(0.0f);
    p.k_d = 0.0f;
    add_inward_cube(scene, glm::vec3(0.0f, 1.0f, 0.0f), 1.0f, black, "room");
    std::vector<glm::vec3> corners, fronts;
    add_quad(corners, fronts, glm::vec3(0.0f, 1.999f, -0.3f), 1, 0.3f, glm::vec3(0, -1, 0));
    add_triangles(scene, corners, fronts, white, "panel");
    corners.clear(), fronts.clear();
    add_quad(corners, fronts, glm::vec3(0.0f, 0.001f, 0.0f), 1, 0.98f, glm::vec3(0, 1, 0));
    add_triangles(scene, corners, fronts, wet, "floor");
    scene.lights.push_back({glm::vec3(0, 1, 0), glm::vec3(0.0f)});  // a light, but no irradiance
    scene.ambient_radiance = glm::vec3(1.0f);
    scene.camera.present = true;
    scene.camera.yfov = 1.2f;
    scene.camera.world =
        glm::inverse(glm::lookAt(glm::vec3(0, 1.6f, 0.9f), glm::vec3(0, 0, -0.2f), glm::vec3(0, 1, 0)));

    wc::ProbeSpec spec;
    spec.name = "room";
    spec.box.position = glm::vec3(0.0f, 1.0f, 0.0f);
    spec.box.box_min = glm::vec3(-1.0f, 0.0f, -1.0f);
    spec.box.box_max = glm::vec3(1.0f, 2.0f, 1.0f);
    wc::ProbeBaker baker(scene, wc::Environment::procedural_sky());
    wc::BakeSettings bake;
    bake.size = 128;
    bake.samples = 4;
    const wc::BakedProbe probe = baker.bake(spec, bake);

    const int size = 96;
    wc::Renderer renderer(scene);
    renderer.set_probes({probe.view(wc::EnvBrdfMode::SplitSum)}, {-1, -1, 0});
    wc::RenderSettings settings;
    settings.width = settings.height = size;
    settings.mode = wc::ShadingMode::Probe;
    wc::Frame frame;
    renderer.render(settings, frame);
    REQUIRE(frame.counters.probe_pixels > 0);

    const wc::FrameSetup setup = wc::make_frame_setup(scene, size, size);
    const glm::mat4 inverse = glm::inverse(setup.view_proj);
    int bright = 0, dark = 0;
    for (int y = 0; y < size; ++y)
        for (int x = 0; x < size; ++x) {
            const float nx = (float(x) + 0.5f) / size * 2.0f - 1.0f, ny = 1.0f - (float(y) + 0.5f) / size * 2.0f;
            const glm::vec4 a = inverse * glm::vec4(nx, ny, -1.0f, 1.0f), b = inverse * glm::vec4(nx, ny, 0.0f, 1.0f);
            const glm::vec3 from = glm::vec3(a) / a.w, dir = glm::normalize(glm::vec3(b) / b.w - from);
            if (dir.y >= 0.0f) continue;
            const glm::vec3 hit = from + dir * ((0.001f - from.y) / dir.y);
            if (std::fabs(hit.x) > 0.9f || std::fabs(hit.z) > 0.9f) continue;  // not on the floor
            const glm::vec3 r(dir.x, -dir.y, dir.z);
            const glm::vec3 up = hit + r * ((1.999f - hit.y) / r.y);
            const float dx = std::fabs(up.x), dz = std::fabs(up.z + 0.3f);
            const float red = frame.rgb[(size_t(y) * size + x) * 3];
            INFO("pixel " << x << ", " << y << " mirrors to (" << up.x << ", " << up.z << "): " << red);
            if (dx < 0.25f && dz < 0.25f) {  // well inside the panel
                REQUIRE(red > 0.05f);
                ++bright;
            } else if ((dx > 0.4f || dz > 0.4f) && std::fabs(up.x) < 0.95f && std::fabs(up.z) < 0.95f) {
                REQUIRE(red < 0.01f);  // black ceiling, well away from the panel
                ++dark;
            }
        }
    INFO(bright << " panel pixels, " << dark << " ceiling pixels");
    REQUIRE(bright > 50);
    REQUIRE(dark > 50);
}
