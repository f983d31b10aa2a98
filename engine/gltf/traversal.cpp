// The glTF loader's scene traversal section: the scene's nodes walked from its roots into
// instances of the built primitives, the camera, the lights, reflection probes and the scene
// extras.
#include "engine/gltf/loader_internal.h"

#include <algorithm>
#include <cmath>
#include <iterator>
#include <limits>

namespace wc::gltf {

// The default scene's root nodes (each once, each parentless), or every parentless node when
// the file has no scenes.
std::vector<int> Loader::scene_roots() {
    std::vector<int> roots;
    if (model_.scenes.empty()) {
        for (size_t i = 0; i < model_.nodes.size(); ++i)
            if (parent_[i] < 0) roots.push_back(static_cast<int>(i));
        return roots;
    }
    scene_index_ = model_.defaultScene >= 0 ? model_.defaultScene : 0;
    if (static_cast<size_t>(scene_index_) >= model_.scenes.size())
        fail("scene " + std::to_string(scene_index_) + " does not exist");
    std::set<int> unique;
    for (int r : model_.scenes[static_cast<size_t>(scene_index_)].nodes) {
        if (r < 0 || static_cast<size_t>(r) >= model_.nodes.size())
            fail("scene " + std::to_string(scene_index_) + " lists node " + std::to_string(r) +
                 ", which does not exist");
        if (parent_[static_cast<size_t>(r)] >= 0)
            fail("scene " + std::to_string(scene_index_) + " lists node " + std::to_string(r) +
                 ", which is not a root");
        if (!unique.insert(r).second)
            fail("scene " + std::to_string(scene_index_) + " lists node " + std::to_string(r) + " twice");
        roots.push_back(r);
    }
    return roots;
}

// Visits the scene's nodes depth first, parents before children, in file order.
void Loader::traverse() {
    std::vector<int> stack;
    const std::vector<int> roots = scene_roots();
    for (auto it = roots.rbegin(); it != roots.rend(); ++it) stack.push_back(*it);
    while (!stack.empty()) {
        const int index = stack.back();
        stack.pop_back();
        visit(index);
        const std::vector<int>& children = model_.nodes[static_cast<size_t>(index)].children;
        for (auto it = children.rbegin(); it != children.rend(); ++it) stack.push_back(*it);
    }
}

// One node's instances (one per drawn primitive), camera, probe and light.
void Loader::visit(int index) {
    const tinygltf::Node& node = model_.nodes[static_cast<size_t>(index)];
    const glm::mat4 world(world_[static_cast<size_t>(index)]);
    const std::string name = node.name.empty() ? "node " + std::to_string(index) : node.name;
    if (node.mesh >= 0) {
        const tinygltf::Mesh& mesh = model_.meshes[static_cast<size_t>(node.mesh)];
        for (size_t p = 0; p < mesh.primitives.size(); ++p) {
            const int built = build_primitive(node.mesh, static_cast<int>(p), node.skin);
            if (built < 0) continue;
            Instance instance;
            instance.mesh = built;
            instance.world = node.skin >= 0 ? glm::mat4(1.0f) : world;  // glTF: a skinned node's transform is ignored
            instance.node_name = name;
            instance.node = node.skin >= 0 ? -1 : index;
            scene_.instances.push_back(std::move(instance));
        }
    }
    if (node.camera >= 0 && !scene_.camera.present) {
        read_camera(node.camera, world);
        if (scene_.camera.present) scene_.camera.node = index;
    }
    read_probe_node(index, name, world);
    auto light = node.extensions.find("KHR_lights_punctual");
    if (light != node.extensions.end()) read_light(index, light->second, world);
}

// extras.reflection_probe = {"extent": [x, y, z]}: a probe at the node's world position whose
// parallax box is the axis-aligned box of that full size (world units) centred there.
void Loader::read_probe_node(int index, const std::string& name, const glm::mat4& world) {
    const json* nodes = member(doc_, "nodes");
    if (!nodes || !nodes->is_array() || static_cast<size_t>(index) >= nodes->size()) return;
    const json* extras = member((*nodes)[static_cast<size_t>(index)], "extras");
    const json* probe = extras ? member(*extras, "reflection_probe") : nullptr;
    if (!probe) return;
    const std::string where = name + ": extras.reflection_probe";
    if (!probe->is_object()) fail(where + " must be an object {\"extent\": [x, y, z]}, got " + quoted(probe->dump()));
    const json* extent = member(*probe, "extent");
    if (!extent) fail(where + " has no \"extent\" (expected [x, y, z], each > 0)");
    bool ok = extent->is_array() && extent->size() == 3;
    glm::vec3 e(0.0f);
    for (size_t k = 0; ok && k < 3; ++k) {
        const json& c = (*extent)[k];
        ok = c.is_number() && std::isfinite(c.get<double>()) && c.get<double>() > 0.0 &&
             c.get<double>() <= std::numeric_limits<float>::max();
        if (ok) e[static_cast<int>(k)] = c.get<float>();
    }
    if (!ok || !(e.x > 0.0f && e.y > 0.0f && e.z > 0.0f))
        fail(where + ".extent must be 3 finite numbers > 0, got " + quoted(extent->dump()));
    const glm::vec3 position(world[3]);
    if (!(std::isfinite(position.x) && std::isfinite(position.y) && std::isfinite(position.z)))
        fail(where + ": the node's world position is not finite");
    ProbeNode node;
    node.name = name;
    node.position = position;
    node.extent = e;
    scene_.probes.push_back(node);
}

// The first perspective camera reached (glTF 2.0, cameras); orthographic ones are noted only.
void Loader::read_camera(int index, const glm::mat4& world) {
    const tinygltf::Camera& c = model_.cameras[static_cast<size_t>(index)];
    const std::string name = "camera " + std::to_string(index);
    if (c.type != "perspective") {
        saw_orthographic_ = true;
        return;
    }
    const tinygltf::PerspectiveCamera& p = c.perspective;
    if (!(std::isfinite(p.yfov) && p.yfov > 0.0 && p.yfov < 3.14159)) fail(name + " yfov must be in (0, pi)");
    if (!(std::isfinite(p.znear) && p.znear > 0.0)) fail(name + " znear must be > 0");
    if (!(std::isfinite(p.zfar) && (p.zfar == 0.0 || p.zfar > p.znear)))
        fail(name + " zfar must be 0 (infinite) or above znear");
    if (!(std::isfinite(p.aspectRatio) && p.aspectRatio >= 0.0)) fail(name + " aspectRatio must be >= 0");
    scene_.camera.present = true;
    scene_.camera.world = world;
    scene_.camera.yfov = static_cast<float>(p.yfov);
    scene_.camera.znear = static_cast<float>(p.znear);
    scene_.camera.zfar = static_cast<float>(p.zfar);
    scene_.camera.aspect = static_cast<float>(p.aspectRatio);
}

// A KHR_lights_punctual directional light: it shines along the node's -Z, irradiance color *
// intensity.
void Loader::read_light(int node_index, const tinygltf::Value& ext, const glm::mat4& world) {
    const std::string name = "node " + std::to_string(node_index);
    if (!ext.IsObject() || !ext.Has("light") || !ext.Get("light").IsInt())
        fail(name + ": KHR_lights_punctual.light is not an index");
    const int index = ext.Get("light").GetNumberAsInt();
    if (index < 0 || static_cast<size_t>(index) >= model_.lights.size())
        fail(name + " refers to light " + std::to_string(index) + ", which does not exist");
    const tinygltf::Light& light = model_.lights[static_cast<size_t>(index)];
    if (light.type != "directional") {
        warn("point and spot lights are not drawn; only directional lights are");
        return;
    }
    glm::dvec3 color(1.0);
    if (!light.color.empty()) {
        if (light.color.size() != 3 || !finite_all(light.color) ||
            std::any_of(light.color.begin(), light.color.end(), [](double x) { return x < 0.0; })) {
            fail("light " + std::to_string(index) + " color must be 3 numbers >= 0");
        }
        color = glm::dvec3(light.color[0], light.color[1], light.color[2]);
    }
    if (!(std::isfinite(light.intensity) && light.intensity >= 0.0))
        fail("light " + std::to_string(index) + " intensity must be a finite number >= 0");
    const glm::vec3 travel = glm::mat3(world) * glm::vec3(0.0f, 0.0f, -1.0f);
    const float len = glm::length(travel);
    if (!(len > 0.0f) || !std::isfinite(len)) fail(name + ": the light direction is degenerate");
    DirectionalLight out;
    out.to_light = -travel / len;
    out.irradiance = glm::vec3(color * light.intensity);
    scene_.lights.push_back(out);
}

// extras.ambient_radiance and extras.exposure; `where` prefixes the field names in messages.
void Loader::read_extras(const json* extras, const std::string& where) {
    if (!extras || !extras->is_object()) return;
    if (const json* ambient = member(*extras, "ambient_radiance"); ambient) {
        bool ok = ambient->is_array() && ambient->size() == 3;
        for (size_t k = 0; ok && k < 3; ++k) {
            const json& c = (*ambient)[k];
            ok = c.is_number() && std::isfinite(c.get<double>()) && c.get<double>() >= 0.0 &&
                 c.get<double>() <= std::numeric_limits<float>::max();
            if (ok) scene_.ambient_radiance[static_cast<int>(k)] = c.get<float>();
        }
        if (!ok) fail(where + "ambient_radiance must be 3 finite numbers >= 0, got " + quoted(ambient->dump()));
    }
    if (const json* exposure = member(*extras, "exposure"); exposure) {
        const double x = exposure->is_number() ? exposure->get<double>() : -1.0;
        if (!(std::isfinite(x) && x > 0.0 && x <= std::numeric_limits<float>::max())) {
            fail(where + "exposure must be a finite number > 0, got " + quoted(exposure->dump()));
        }
        scene_.exposure = static_cast<float>(x);
    }
}

// The root's extras.rain (README "Rain"): every key optional but at least an object; unknown
// keys are refused, so a misspelt one is not silently dropped.
void Loader::read_rain(const json& rain) {
    if (!rain.is_object()) fail("extras.rain must be an object, got " + quoted(rain.dump()));
    RainParams& r = scene_.rain;
    r = RainParams{};
    r.enabled = true;
    const auto number = [&](const char* key, double& out) {
        const json* v = member(rain, key);
        if (!v) return;
        if (!v->is_number()) fail(std::string("extras.rain.") + key + " must be a number, got " + quoted(v->dump()));
        out = v->get<double>();
    };
    static const char* const kKeys[] = {"density",    "speed", "wind",     "width",
                                        "brightness", "seed",  "exposure", "extent"};
    for (auto it = rain.begin(); it != rain.end(); ++it) {
        const std::string& key = it.key();
        if (std::none_of(std::begin(kKeys), std::end(kKeys), [&key](const char* k) { return key == k; }))
            fail("extras.rain." + key +
                 ": unknown key (density, speed, wind, width, brightness, seed, exposure, extent)");
    }
    number("density", r.density);
    number("speed", r.speed);
    number("width", r.width);
    number("brightness", r.brightness);
    number("exposure", r.exposure);
    number("extent", r.extent);
    if (const json* wind = member(rain, "wind"); wind) {
        bool ok = wind->is_array() && wind->size() == 3;
        for (size_t k = 0; ok && k < 3; ++k) {
            ok = (*wind)[k].is_number();
            if (ok) r.wind[static_cast<int>(k)] = (*wind)[k].get<double>();
        }
        if (!ok) fail("extras.rain.wind must be 3 numbers [x, y, z] in m/s, got " + quoted(wind->dump()));
    }
    if (const json* seed = member(rain, "seed"); seed) {
        // 2.0 counts as an integer; 2.5, -1, strings and integers past 2^31 - 1 do not.
        const double x = seed->is_number() ? seed->get<double>() : -1.0;
        if (!(seed->is_number() && std::isfinite(x) && x >= 0.0 && x <= double(kMaxRainSeed) && std::floor(x) == x))
            fail("extras.rain.seed must be an integer in [0, 2^31 - 1], got " + quoted(seed->dump()));
        r.seed = seed->is_number_unsigned() ? seed->get<uint64_t>() : static_cast<uint64_t>(x);
    }
    if (const std::string problem = rain_params_problem(r); !problem.empty()) fail("extras.rain." + problem);
}

// The file's extras, then the chosen scene's (which override them).
void Loader::read_scene_extras() {
    read_extras(member(doc_, "extras"), "extras.");
    if (const json* extras = member(doc_, "extras"); extras && extras->is_object())
        if (const json* rain = member(*extras, "rain"); rain) read_rain(*rain);
    if (scene_index_ >= 0) {
        read_extras(member(doc_.at("scenes").at(static_cast<size_t>(scene_index_)), "extras"),
                    "scene " + std::to_string(scene_index_) + " extras.");
    }
}

// The once-per-file warnings, and the refusal of a scene that draws nothing.
void Loader::finish() {
    if (skipped_primitives_ > 0) {
        warn("skipped " + std::to_string(skipped_primitives_) +
             " primitive(s) of mode POINTS or LINES (or with no triangle); only triangles are drawn");
    }
    if (!scene_.camera.present && saw_orthographic_)
        warn("orthographic cameras are not supported; the view frames the scene instead");
    if (scene_.instances.empty()) {
        fail("nothing to draw: no triangle primitive is reachable from the scene's nodes" +
             (skipped_primitives_ ? " (" + std::to_string(skipped_primitives_) + " point/line primitive(s) skipped)"
                                  : std::string()));
    }
}

}  // namespace wc::gltf
