// wetcloth info: what a scene file holds, as the renderer reads it (meshes, materials and which
// are wet, skins, animations with their durations, the camera, lights and probes).
#include "apps/commands.h"

#include "engine/gltf/gltf_loader.h"
#include "engine/scene/scene.h"

#include <CLI/CLI.hpp>

#include <cstdio>

namespace wc::app {

void add_info_options(CLI::App& command, InfoOptions& o) {
    command.add_option("scene", o.path, "glTF 2.0 scene (.gltf or .glb); none: the built-in scene");
}

namespace {

void print_meshes(const Scene& s) {
    std::printf("meshes: %zu\n", s.meshes.size());
    for (size_t i = 0; i < s.meshes.size(); ++i) {
        const Mesh& m = s.meshes[i];
        std::printf("  %zu '%s': %zu vertices, %zu triangles, material %d '%s'", i, m.name.c_str(), m.positions.size(),
                    m.indices.size() / 3, m.material, s.materials[size_t(m.material)].name.c_str());
        if (m.skin >= 0) std::printf(", skinned by skin %d (%d influences)", m.skin, m.influences);
        std::printf("\n");
    }
    std::printf("instances: %zu\n", s.instances.size());
}

void print_materials(const Scene& s) {
    std::printf("materials: %zu\n", s.materials.size());
    for (size_t i = 0; i < s.materials.size(); ++i) {
        const Material& m = s.materials[i];
        std::printf("  %zu '%s': %s%s\n", i, m.name.c_str(), m.wet ? "wet" : "dry",
                    m.base_color.texture >= 0 ? ", base colour texture" : "");
    }
}

void print_animation(const Scene& s) {
    std::printf("skins: %zu\n", s.skins.size());
    for (size_t i = 0; i < s.skins.size(); ++i)
        std::printf("  %zu '%s': %zu joints\n", i, s.skins[i].name.c_str(), s.skins[i].joints.size());
    std::printf("animations: %zu\n", s.animations.size());
    for (size_t i = 0; i < s.animations.size(); ++i) {
        const Animation& a = s.animations[i];
        std::printf("  %zu '%s': %zu channels, keys %g..%g s, duration %g s\n", i, a.name.c_str(), a.channels.size(),
                    a.start, a.end, a.duration());
    }
}

void print_view(const Scene& s) {
    if (s.camera.present) {
        const glm::vec3 at(s.camera.world[3]);
        std::printf("camera: perspective, yfov %g rad, at (%g, %g, %g)%s\n", double(s.camera.yfov), double(at.x),
                    double(at.y), double(at.z), s.camera.node >= 0 ? ", follows its node" : "");
    } else {
        std::printf("camera: none (the view frames the scene)\n");
    }
    std::printf("lights: %zu directional%s\n", s.lights.size(), s.lights.empty() ? " (a default sun is used)" : "");
    for (const DirectionalLight& l : s.lights)
        std::printf("  towards (%g, %g, %g), irradiance (%g, %g, %g)\n", double(l.to_light.x), double(l.to_light.y),
                    double(l.to_light.z), double(l.irradiance.x), double(l.irradiance.y), double(l.irradiance.z));
    std::printf("probes: %zu\n", s.probes.size());
    for (const ProbeNode& p : s.probes)
        std::printf("  '%s' at (%g, %g, %g), extent (%g, %g, %g)\n", p.name.c_str(), double(p.position.x),
                    double(p.position.y), double(p.position.z), double(p.extent.x), double(p.extent.y),
                    double(p.extent.z));
}

}  // namespace

int run_info(const InfoOptions& o) {
    const Scene s = o.path.empty() ? make_default_scene() : load_gltf(o.path);
    std::printf("%s\n", s.source.c_str());
    print_meshes(s);
    print_materials(s);
    print_animation(s);
    print_view(s);
    return 0;
}

}  // namespace wc::app
