// Reflection probes, the baking half: where probes go, what the environment is, an Embree 3
// scene of the loaded scene, cube maps baked by ray casting with the wet material evaluated at
// each hit, and probes saved to and loaded from a folder (faces and mips as EXR + probe.json)
// so a device build ships baked probes without Embree. Sampling is material/probe.h.
#pragma once

#include "engine/scene/scene.h"
#include "wetcloth/material/probe.h"

#include <glm/mat4x4.hpp>

#include <memory>
#include <string>
#include <vector>

namespace wc {

// Radiance arriving from infinitely far away, per direction: an equirectangular HDR image
// (`--env FILE.hdr`, read with OpenImageIO, bilinear, +Y up, u = 0.5 + atan2(x, -z) / (2 pi))
// or, when none is given, the built-in procedural sky.
class Environment {
public:
    static Environment procedural_sky();
    // Throws wc::Error("<path>: <problem>") for a missing, unreadable, empty or non-finite image.
    static Environment load_equirect(const std::string& path);
    glm::vec3 radiance(glm::vec3 dir) const;           // dir need not be unit
    const std::string& name() const { return name_; }  // "sky" or the file path

private:
    std::string name_ = "sky";
    int width_ = 0, height_ = 0;
    std::vector<float> rgb_;  // empty: the procedural sky
};

// The built-in sky (no files): a zenith-to-horizon gradient, a darker ground below the
// horizon and a soft sun glow, continuous in dir. Exposed so tests compare against it.
glm::vec3 procedural_sky_radiance(glm::vec3 dir);

// One probe to bake or load: capture position and the box used for parallax correction.
struct ProbeSpec {
    std::string name;  // the glTF node, or the wet instance's node for a default probe
    ProbeBox box;
    // The instance the capture does not see (a default probe's own object): a surface does not
    // reflect itself through its probe, and a capture point at the centre of a draped cloth's
    // bounds would otherwise see mostly the cloth's own underside. -1: the whole scene.
    int exclude_instance = -1;
};

// Which probes a frame needs: only probes that some visible wet instance samples. From the
// glTF's probe nodes (Scene::probes) when it has any, each visible wet instance taking the probe
// whose box holds its bounds' centre (else the nearest); otherwise one default probe per
// visible wet instance at the centre of its world bounds with those bounds as its box.
// "Visible" = the instance's world bounds intersect the view frustum of view_proj.
struct ProbePlan {
    std::vector<ProbeSpec> probes;
    std::vector<int> instance_probe;  // per Scene::instances entry: index into probes, or -1
};
ProbePlan plan_probes(const Scene& scene, const glm::mat4& view_proj);

// The assignment rule of plan_probes against given boxes (e.g. loaded probes): per
// Scene::instances entry, the index of the box that holds the visible wet instance's bounds'
// centre (several: the one whose position is nearest that centre), else of the nearest
// position; -1 for invisible or dry instances, or when there is no box.
std::vector<int> assign_probes(const Scene& scene, const glm::mat4& view_proj, const std::vector<ProbeBox>& boxes);

struct BakeSettings {
    int size = 128;     // texels per face edge of level 0 (4..2048, else wc::Error)
    int samples = 64;   // GGX samples per texel for the prefiltered levels
    double time = 0.3;  // wet animation time at which the wet material is evaluated
    int threads = 0;    // 0: every core
};

// A baked (or loaded) probe: the prefiltered chain, the irradiance and what it cost.
struct BakedProbe {
    ProbeSpec spec;
    CubeMap specular;  // level 0 = the unfiltered capture
    SH9 irradiance;
    double bake_ms = 0.0;  // ray casting + filtering (0 for a loaded probe)
    size_t bytes() const { return specular.bytes() + sizeof(SH9); }
    ProbeView view(EnvBrdfMode mode) const;  // for probe_lighting_batch_reference
};

// Ray casts probes of one scene. The Embree device and scene are built once, with an error
// callback that turns Embree errors into wc::Error("embree: <message>"). Hits are shaded
// with the scene's directional lights (shadow rays) plus ambient, wet materials evaluated at
// the hit at settings.time with the spec's float model; misses take the environment.
class ProbeBaker {
public:
    ProbeBaker(const Scene& scene, const Environment& environment);
    ~ProbeBaker();
    ProbeBaker(const ProbeBaker&) = delete;
    ProbeBaker& operator=(const ProbeBaker&) = delete;

    BakedProbe bake(const ProbeSpec& spec, const BakeSettings& settings) const;
    // Radiance the bake sees along one ray (for tests): the hit's shading or the environment.
    glm::vec3 trace(glm::vec3 origin, glm::vec3 dir, double time) const;

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

// Folder layout: probe.json (format version, name, position, box, parallax, size, levels,
// SH9, bake_ms) and face images level<L>_<face>.exr (face = px nx py ny pz nz), linear float.
// Several probes: DIR/probe<i>/ each, and DIR/probes.json listing them.
void save_probes(const std::string& dir, const std::vector<BakedProbe>& probes);
// Throws wc::Error("<file>: <problem>") for anything missing, malformed or inconsistent.
std::vector<BakedProbe> load_probes(const std::string& dir);

}  // namespace wc
