// Reflection probes, the baking half (engine/probe/probe.h): environment, placement, the Embree
// scene, ray-cast capture with the wet material evaluated at each hit, and the probe folder.
#include "engine/probe/probe.h"

#include "engine/raytrace/embree_device.h"
#include "engine/raytrace/world_geometry.h"
#include "engine/core/error.h"
#include "engine/core/json_fields.h"
#include "engine/core/parallel.h"
#include "engine/core/text.h"
#include "engine/image/image_io.h"
#include "engine/pipeline/pipeline.h"
#include "engine/core/staged_file.h"
#include "engine/scene/texture.h"
#include "wetcloth/material/brdf.h"
#include "wetcloth/material/shade.h"
#include "wetcloth/material/wet_mask.h"

#include <OpenImageIO/imageio.h>
#include <embree3/rtcore.h>
#include <nlohmann/json.hpp>

#include <glm/geometric.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>

namespace wc {

namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;

constexpr float kInf = std::numeric_limits<float>::infinity();

bool finite3(glm::vec3 v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

glm::vec3 unit_or(glm::vec3 d, glm::vec3 fallback) {
    const float len = glm::length(d);
    if (!(len > 0.0f) || !std::isfinite(len)) return fallback;
    return d / len;
}

}  // namespace

// ---- environment ------------------------------------------------------------------------

glm::vec3 procedural_sky_radiance(glm::vec3 dir) {
    const glm::vec3 d = unit_or(dir, glm::vec3(0.0f, 1.0f, 0.0f));
    const glm::vec3 zenith(0.16f, 0.30f, 0.72f), horizon(0.72f, 0.80f, 0.95f), ground(0.11f, 0.10f, 0.09f);
    glm::vec3 base;
    if (d.y >= 0.0f) {
        const float k = std::sqrt(d.y);
        base = horizon + (zenith - horizon) * k;
    } else {
        const float k = 1.0f - std::exp(-12.0f * -d.y);
        base = horizon + (ground - horizon) * k;
    }
    // A soft glow around the sun (no disc: the direct sun is the scene's light).
    const glm::vec3 sun = glm::normalize(glm::vec3(0.35f, 0.8f, 0.5f));
    const float c = std::max(glm::dot(d, sun), 0.0f);
    const float c2 = c * c, c4 = c2 * c2, c8 = c4 * c4, c16 = c8 * c8, c32 = c16 * c16, c64 = c32 * c32;
    const float glow = 0.35f * c8 + 3.0f * c64 * c64;
    return base + glm::vec3(1.0f, 0.9f, 0.75f) * glow;
}

Environment Environment::procedural_sky() { return Environment(); }

Environment Environment::load_equirect(const std::string& path) {
    std::error_code ec;
    if (!fs::exists(path, ec)) fail(path + ": no such file");
    if (fs::is_directory(path, ec)) fail(path + ": is a folder, not an image file");
    auto in = OIIO::ImageInput::open(path);
    if (!in) {
        std::string why = OIIO::geterror();
        std::replace(why.begin(), why.end(), '\n', ' ');
        fail(path + ": cannot read the environment image (" + why + ")");
    }
    const OIIO::ImageSpec& spec = in->spec();
    if (spec.width < 1 || spec.height < 1 || spec.nchannels < 1) fail(path + ": the environment image is empty");
    if (spec.width > 32768 || spec.height > 16384) fail(path + ": the environment image is larger than 32768x16384");
    std::vector<float> all(size_t(spec.width) * size_t(spec.height) * size_t(spec.nchannels));
    if (!in->read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::FLOAT, all.data())) {
        std::string why = in->geterror();
        std::replace(why.begin(), why.end(), '\n', ' ');
        fail(path + ": cannot read the environment image (" + why + ")");
    }
    Environment env;
    env.name_ = path;
    env.width_ = spec.width;
    env.height_ = spec.height;
    const size_t texels = size_t(spec.width) * size_t(spec.height);
    env.rgb_.resize(texels * 3);
    for (size_t p = 0; p < texels; ++p) {
        for (int c = 0; c < 3; ++c) {
            const float v = all[p * size_t(spec.nchannels) + size_t(std::min(c, spec.nchannels - 1))];
            if (!std::isfinite(v) || v < 0.0f)
                fail(path + ": texel (" + std::to_string(p % size_t(spec.width)) + ", " +
                     std::to_string(p / size_t(spec.width)) + ") is not a finite radiance >= 0");
            env.rgb_[p * 3 + size_t(c)] = v;
        }
    }
    return env;
}

glm::vec3 Environment::radiance(glm::vec3 dir) const {
    if (rgb_.empty()) return procedural_sky_radiance(dir);
    const glm::vec3 d = unit_or(dir, glm::vec3(0.0f, 1.0f, 0.0f));
    const float u = 0.5f + std::atan2(d.x, -d.z) / (2.0f * kPi);
    const float v = std::acos(std::clamp(d.y, -1.0f, 1.0f)) / kPi;
    const float fx = u * float(width_) - 0.5f, fy = v * float(height_) - 0.5f;
    const float x0f = std::floor(fx), y0f = std::floor(fy);
    const float ax = fx - x0f, ay = fy - y0f;
    auto wrap_x = [&](long x) { return int(((x % width_) + width_) % width_); };
    auto clamp_y = [&](long y) { return int(std::clamp<long>(y, 0, height_ - 1)); };
    const int x0 = wrap_x(long(x0f)), x1 = wrap_x(long(x0f) + 1);
    const int y0 = clamp_y(long(y0f)), y1 = clamp_y(long(y0f) + 1);
    auto at = [&](int x, int y) {
        const size_t i = (size_t(y) * size_t(width_) + size_t(x)) * 3;
        return glm::vec3(rgb_[i], rgb_[i + 1], rgb_[i + 2]);
    };
    const glm::vec3 top = at(x0, y0) * (1.0f - ax) + at(x1, y0) * ax;
    const glm::vec3 bottom = at(x0, y1) * (1.0f - ax) + at(x1, y1) * ax;
    return top * (1.0f - ay) + bottom * ay;
}

// ---- placement ----------------------------------------------------------------------------

namespace {

Bounds instance_bounds(const Scene& scene, const Instance& instance) {
    Bounds b;
    if (instance.mesh < 0 || size_t(instance.mesh) >= scene.meshes.size()) return b;
    const Mesh& mesh = scene.meshes[size_t(instance.mesh)];
    auto grow = [&](glm::vec3 p) {
        if (!finite3(p)) return;
        b.min = glm::min(b.min, p);
        b.max = glm::max(b.max, p);
    };
    if (!mesh.posed_positions.empty()) {
        for (const glm::vec3& p : mesh.posed_positions) grow(p);
    } else {
        for (const glm::vec3& p : mesh.positions) grow(glm::vec3(instance.world * glm::vec4(p, 1.0f)));
    }
    return b;
}

// Conservative: false only when all eight corners lie outside one clip plane.
bool bounds_visible(const Bounds& b, const glm::mat4& view_proj) {
    if (b.empty()) return false;
    glm::vec4 c[8];
    for (int k = 0; k < 8; ++k) {
        const glm::vec3 p((k & 1) ? b.max.x : b.min.x, (k & 2) ? b.max.y : b.min.y, (k & 4) ? b.max.z : b.min.z);
        c[k] = view_proj * glm::vec4(p, 1.0f);
    }
    for (int plane = 0; plane < 6; ++plane) {
        const int axis = plane / 2;
        const float sign = (plane % 2) ? -1.0f : 1.0f;
        bool all_out = true;
        for (int k = 0; k < 8 && all_out; ++k) all_out = c[k].w + sign * c[k][axis] < 0.0f;
        if (all_out) return false;
    }
    return true;
}

bool is_wet_instance(const Scene& scene, const Instance& instance) {
    if (instance.mesh < 0 || size_t(instance.mesh) >= scene.meshes.size()) return false;
    const int m = scene.meshes[size_t(instance.mesh)].material;
    return m >= 0 && size_t(m) < scene.materials.size() && scene.materials[size_t(m)].wet;
}

bool box_holds(const ProbeBox& box, glm::vec3 p) {
    return p.x >= box.box_min.x && p.x <= box.box_max.x && p.y >= box.box_min.y && p.y <= box.box_max.y &&
           p.z >= box.box_min.z && p.z <= box.box_max.z;
}

}  // namespace

std::vector<int> assign_probes(const Scene& scene, const glm::mat4& view_proj, const std::vector<ProbeBox>& boxes) {
    std::vector<int> out(scene.instances.size(), -1);
    if (boxes.empty()) return out;
    for (size_t i = 0; i < scene.instances.size(); ++i) {
        const Instance& instance = scene.instances[i];
        if (!is_wet_instance(scene, instance)) continue;
        const Bounds b = instance_bounds(scene, instance);
        if (!bounds_visible(b, view_proj)) continue;
        const glm::vec3 centre = 0.5f * (b.min + b.max);
        int best = -1, best_holding = -1;
        float best_d = kInf, best_holding_d = kInf;
        for (size_t k = 0; k < boxes.size(); ++k) {
            const glm::vec3 e = boxes[k].position - centre;
            const float d = glm::dot(e, e);
            if (d < best_d) best_d = d, best = int(k);
            if (box_holds(boxes[k], centre) && d < best_holding_d) best_holding_d = d, best_holding = int(k);
        }
        out[i] = best_holding >= 0 ? best_holding : best;
        if (out[i] < 0) out[i] = 0;  // every distance non-finite: the first probe
    }
    return out;
}

ProbePlan plan_probes(const Scene& scene, const glm::mat4& view_proj) {
    ProbePlan plan;
    plan.instance_probe.assign(scene.instances.size(), -1);
    if (scene.probes.empty()) {
        for (size_t i = 0; i < scene.instances.size(); ++i) {
            const Instance& instance = scene.instances[i];
            if (!is_wet_instance(scene, instance)) continue;
            const Bounds b = instance_bounds(scene, instance);
            if (!bounds_visible(b, view_proj)) continue;
            ProbeSpec spec;
            spec.name = instance.node_name.empty() ? "instance " + std::to_string(i) : instance.node_name;
            spec.box.position = 0.5f * (b.min + b.max);
            spec.box.box_min = b.min;
            spec.box.box_max = b.max;
            spec.box.parallax = true;
            spec.exclude_instance = int(i);
            plan.instance_probe[i] = int(plan.probes.size());
            plan.probes.push_back(spec);
        }
        return plan;
    }
    std::vector<ProbeSpec> all;
    std::vector<ProbeBox> boxes;
    for (const ProbeNode& node : scene.probes) {
        ProbeSpec spec;
        spec.name = node.name;
        spec.box.position = node.position;
        spec.box.box_min = node.position - 0.5f * node.extent;
        spec.box.box_max = node.position + 0.5f * node.extent;
        spec.box.parallax = true;
        boxes.push_back(spec.box);
        all.push_back(spec);
    }
    const std::vector<int> assigned = assign_probes(scene, view_proj, boxes);
    // Keep only probes some instance samples, in the file's order.
    std::vector<int> remap(all.size(), -1);
    for (int a : assigned)
        if (a >= 0) remap[size_t(a)] = 0;
    for (size_t k = 0; k < all.size(); ++k) {
        if (remap[k] < 0) continue;
        remap[k] = int(plan.probes.size());
        plan.probes.push_back(all[k]);
    }
    for (size_t i = 0; i < assigned.size(); ++i)
        plan.instance_probe[i] = assigned[i] >= 0 ? remap[size_t(assigned[i])] : -1;
    return plan;
}

ProbeView BakedProbe::view(EnvBrdfMode mode) const {
    ProbeView v;
    v.specular = &specular;
    v.irradiance = &irradiance;
    v.box = spec.box;
    v.env_brdf = mode;
    v.lut = mode == EnvBrdfMode::SplitSum ? &env_brdf_lut() : nullptr;
    return v;
}

// ---- the Embree scene and the capture --------------------------------------------------------

namespace {

// The texture density of each Embree primitive, sqrt(uv area / world area): uv units per metre,
// for the ray-cone texture LOD.
std::vector<float> uv_per_metre(const WorldInstance<float>& w) {
    std::vector<float> density(w.triangle.size(), 0.0f);
    const Mesh& mesh = *w.mesh;
    for (size_t prim = 0; prim < w.triangle.size(); ++prim) {
        const uint32_t* idx = w.corners(unsigned(prim));
        const glm::vec3 p0 = w.position[idx[0]], p1 = w.position[idx[1]], p2 = w.position[idx[2]];
        const float world_area = glm::length(glm::cross(p1 - p0, p2 - p0));
        float uv_area = 0.0f;
        if (idx[2] < mesh.uvs.size() && idx[1] < mesh.uvs.size() && idx[0] < mesh.uvs.size()) {
            const glm::vec2 a = mesh.uvs[idx[1]] - mesh.uvs[idx[0]], b = mesh.uvs[idx[2]] - mesh.uvs[idx[0]];
            uv_area = std::fabs(a.x * b.y - a.y * b.x);
        }
        const float d = world_area > 0.0f ? std::sqrt(uv_area / world_area) : 0.0f;
        density[prim] = std::isfinite(d) ? d : 0.0f;
    }
    return density;
}

// Shadow rays start this far off the surface: 1e-5 of the scene's diagonal (1e-4 when it has
// no finite extent).
float shadow_offset_for(const Bounds& all) {
    if (all.empty()) return 1e-4f;
    const float extent = glm::length(all.max - all.min);
    return std::isfinite(extent) && extent > 0.0f ? 1e-5f * extent : 1e-4f;
}

}  // namespace

struct ProbeBaker::Impl {
    const Scene& scene;
    Environment environment;
    EmbreeDevice device;
    // Rays from the probe see single-sided triangles only from their front (the rasterizer culls
    // back faces unless doubleSided); shadow rays see every triangle. Only finite positions are
    // required: a hit whose shading is not finite is black (trace).
    WorldGeometry<float> world;               // by instance = Embree geometry id
    std::vector<std::vector<float>> density;  // by instance, per Embree primitive: uv_per_metre
    EmbreeScene rtc;
    AnalyticLighting lighting;
    float shadow_offset = 1e-4f;

    Impl(const Scene& s, const Environment& env) : scene(s), environment(env) {}

    void build();
    glm::vec3 trace(glm::vec3 origin, glm::vec3 dir, const std::vector<WetFrame>& frames, float cone_angle,
                    int exclude_instance = -1) const;
    AnalyticLighting lights_reaching(glm::vec3 x, glm::vec3 face, glm::vec3 n) const;
    glm::vec3 shade(unsigned instance, unsigned prim, float bu, float bv, glm::vec3 origin, glm::vec3 dir, float t,
                    const std::vector<WetFrame>& frames, float cone_angle) const;
    std::vector<WetFrame> wet_frames(double time) const {
        std::vector<WetFrame> frames(scene.materials.size());
        for (size_t m = 0; m < scene.materials.size(); ++m)
            if (scene.materials[m].wet) frames[m] = make_wet_frame(scene.materials[m].wet_params, time);
        return frames;
    }
};

void ProbeBaker::Impl::build() {
    lighting = make_frame_setup(scene, 16, 9).lighting;
    shadow_offset = shadow_offset_for(scene.world_bounds());
    world = build_world_geometry<float>(scene, VertexRule::Position);
    density.resize(world.size());
    for (size_t i = 0; i < world.size(); ++i)
        if (!world[i].triangle.empty()) density[i] = uv_per_metre(world[i]);
    rtc = EmbreeScene(device, world);
}

// The frame's lights a shadow ray from hit point x (geometric normal face, shading normal n)
// reaches, plus the ambient: the direct light of the probe's shading.
AnalyticLighting ProbeBaker::Impl::lights_reaching(glm::vec3 x, glm::vec3 face, glm::vec3 n) const {
    AnalyticLighting lit;
    lit.ambient_radiance = lighting.ambient_radiance;
    const float lift = shadow_offset + 1e-6f * std::max({std::fabs(x.x), std::fabs(x.y), std::fabs(x.z)});
    const glm::vec3 shadow_origin = x + face * lift;
    for (int l = 0; l < lighting.light_count; ++l) {
        const glm::vec3 to_light = lighting.to_light[l];
        if (glm::dot(face, to_light) <= 0.0f && glm::dot(n, to_light) <= 0.0f) continue;  // no light reaches
        RTCRay ray{};
        ray.org_x = shadow_origin.x, ray.org_y = shadow_origin.y, ray.org_z = shadow_origin.z;
        ray.dir_x = to_light.x, ray.dir_y = to_light.y, ray.dir_z = to_light.z;
        ray.tnear = 0.0f;
        ray.tfar = kInf;
        ray.mask = 0xffffffffu;
        ray.flags = 0;
        RTCIntersectContext context;
        rtcInitIntersectContext(&context);
        rtcOccluded1(rtc.get(), &context, &ray);
        if (ray.tfar >= 0.0f) {
            lit.to_light[lit.light_count] = to_light;
            lit.irradiance[lit.light_count] = lighting.irradiance[l];
            ++lit.light_count;
        }
    }
    return lit;
}

glm::vec3 ProbeBaker::Impl::shade(unsigned instance, unsigned prim, float bu, float bv, glm::vec3 origin, glm::vec3 dir,
                                  float t, const std::vector<WetFrame>& frames, float cone_angle) const {
    const WorldInstance<float>& g = world[instance];
    const Mesh& mesh = *g.mesh;
    const Material& material = *g.material;
    const uint32_t* corners = g.corners(prim);
    const uint32_t i0 = corners[0], i1 = corners[1], i2 = corners[2];
    const float w0 = 1.0f - bu - bv;
    auto lerp3 = [&](const std::vector<glm::vec3>& a) {
        if (a.size() <= std::max(i0, std::max(i1, i2))) return glm::vec3(0.0f);
        return a[i0] * w0 + a[i1] * bu + a[i2] * bv;
    };
    const glm::vec2 uv = mesh.uvs.size() > std::max(i0, std::max(i1, i2))
                             ? mesh.uvs[i0] * w0 + mesh.uvs[i1] * bu + mesh.uvs[i2] * bv
                             : glm::vec2(0.0f);
    const glm::vec3 p_object = lerp3(mesh.positions);  // the noise domain (bind pose for skinned meshes)
    const glm::vec3 x = lerp3(g.position);
    glm::vec3 n = lerp3(g.normal);
    const glm::vec3 p0 = g.position[i0], p1 = g.position[i1], p2 = g.position[i2];
    glm::vec3 face = unit_or(glm::cross(p1 - p0, p2 - p0), -dir);
    const bool back = glm::dot(face, dir) > 0.0f;
    if (back) {
        face = -face;
        n = -n;  // a double-sided triangle seen from behind: its normal faces the viewer (glTF)
    }

    glm::vec3 base(material.base_color_factor);
    if (material.base_color.texture >= 0 && size_t(material.base_color.texture) < scene.textures.size()) {
        // Texture LOD from a ray cone: the footprint of one probe texel at the hit, in uv units.
        const float cos_in = std::max(std::fabs(glm::dot(face, dir)), 0.05f);
        const float footprint = t * cone_angle / cos_in * density[instance][prim];
        const float duv = std::isfinite(footprint) ? footprint : 0.0f;
        const glm::vec4 c = sample_texture(scene.textures[size_t(material.base_color.texture)], material.base_color, uv,
                                           glm::vec2(duv, 0.0f), glm::vec2(0.0f, duv));
        base *= glm::vec3(c);
    }

    const AnalyticLighting lit = lights_reaching(x, face, n);
    const glm::vec3 view = origin - x;
    const float u_[1] = {uv.x}, v_[1] = {uv.y};
    const float px[1] = {p_object.x}, py[1] = {p_object.y}, pz[1] = {p_object.z};
    const float nx[1] = {n.x}, ny[1] = {n.y}, nz[1] = {n.z};
    const float vx[1] = {view.x}, vy[1] = {view.y}, vz[1] = {view.z};
    const float br[1] = {base.x}, bg[1] = {base.y}, bb[1] = {base.z};
    ShadeInputs in;
    in.count = 1;
    in.u = u_, in.v = v_, in.px = px, in.py = py, in.pz = pz, in.nx = nx, in.ny = ny, in.nz = nz;
    in.vx = vx, in.vy = vy, in.vz = vz, in.br = br, in.bg = bg, in.bb = bb;
    float r[1], gch[1], b[1];
    ShadeOutputs out;
    out.r = r, out.g = gch, out.b = b;
    if (material.wet) {
        const size_t m = size_t(mesh.material);
        shade_wet_batch_reference(material.wet_params, frames[m], lit, in, out);
    } else {
        const DryParams dry{material.roughness, material.specular, 1.0f, 1.0f};
        shade_dry_batch_reference(dry, lit, in, out);
    }
    return {r[0], gch[0], b[0]};
}

glm::vec3 ProbeBaker::Impl::trace(glm::vec3 origin, glm::vec3 dir, const std::vector<WetFrame>& frames,
                                  float cone_angle, int exclude_instance) const {
    const glm::vec3 d = unit_or(dir, glm::vec3(0.0f, 1.0f, 0.0f));
    RTCRayHit rh{};
    rh.ray.org_x = origin.x, rh.ray.org_y = origin.y, rh.ray.org_z = origin.z;
    rh.ray.dir_x = d.x, rh.ray.dir_y = d.y, rh.ray.dir_z = d.z;
    rh.ray.tnear = 0.0f;
    rh.ray.tfar = kInf;
    rh.ray.mask = 0xffffffffu;
    rh.ray.flags = 0;
    rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
    rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
    RTCIntersectContext context;
    rtcInitIntersectContext(&context);
    rtcIntersect1(rtc.get(), &context, &rh);
    // Hits on the excluded instance: go on along the same ray past them (the same ray gives the
    // same t, so the next float after it skips exactly that hit); a few layers at most.
    for (int skipped = 0; exclude_instance >= 0 && rh.hit.geomID == unsigned(exclude_instance); ++skipped) {
        if (skipped == 64) return environment.radiance(dir);
        rh.ray.tnear = std::nextafter(rh.ray.tfar, kInf);
        rh.ray.tfar = kInf;
        rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
        rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
        rtcIntersect1(rtc.get(), &context, &rh);
    }
    if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID || rh.hit.geomID >= world.size()) return environment.radiance(dir);
    const glm::vec3 c =
        shade(rh.hit.geomID, rh.hit.primID, rh.hit.u, rh.hit.v, origin, d, rh.ray.tfar, frames, cone_angle);
    return glm::vec3(std::isfinite(c.x) ? c.x : 0.0f, std::isfinite(c.y) ? c.y : 0.0f, std::isfinite(c.z) ? c.z : 0.0f);
}

ProbeBaker::ProbeBaker(const Scene& scene, const Environment& environment)
    : impl_(std::make_unique<Impl>(scene, environment)) {
    impl_->build();
}

ProbeBaker::~ProbeBaker() = default;

glm::vec3 ProbeBaker::trace(glm::vec3 origin, glm::vec3 dir, double time) const {
    if (!std::isfinite(time) || time < 0.0) fail("probe trace: time must be a finite number >= 0");
    const std::vector<WetFrame> frames = impl_->wet_frames(time);
    const glm::vec3 c = impl_->trace(origin, dir, frames, 0.0f);
    impl_->device.check("tracing a ray");
    return c;
}

BakedProbe ProbeBaker::bake(const ProbeSpec& spec, const BakeSettings& settings) const {
    if (settings.size < 4 || settings.size > 2048)
        fail("probe size " + std::to_string(settings.size) + ": must be 4..2048 texels per face edge");
    if (settings.samples < 1 || settings.samples > 65536)
        fail("probe samples " + std::to_string(settings.samples) + ": must be 1..65536");
    if (!std::isfinite(settings.time) || settings.time < 0.0) fail("probe bake: time must be a finite number >= 0");
    if (settings.threads < 0) fail("probe bake: threads must be >= 0 (0: all cores)");
    if (!finite3(spec.box.position)) fail("probe " + spec.name + ": position is not finite");

    const auto start = std::chrono::steady_clock::now();
    const int size = settings.size;
    const std::vector<WetFrame> frames = impl_->wet_frames(settings.time);
    // One ray through each texel centre (level 0 is the point-sampled radiance; the prefilter
    // and SH projection integrate it). Texture LOD from the texel's angular size.
    const float cone_angle = 0.5f * kPi / float(size);
    CubeLevel base;
    base.size = size;
    for (auto& f : base.face) f.assign(size_t(size) * size_t(size) * 3, 0.0f);
    BakedProbe probe;
    probe.spec = spec;
    ThreadArena arena(settings.threads);
    arena.execute([&] {
        parallel_for_ranges(0, size_t(kCubeFaces) * size_t(size), 1, [&](size_t begin, size_t end) {
            for (int row = int(begin); row < int(end); ++row) {
                const int face = row / size, y = row % size;
                float* out = base.face[size_t(face)].data() + size_t(y) * size_t(size) * 3;
                for (int x = 0; x < size; ++x) {
                    const glm::vec3 dir = cube_texel_direction(face, size, x, y);
                    const glm::vec3 c = impl_->trace(spec.box.position, dir, frames, cone_angle, spec.exclude_instance);
                    out[3 * x] = c.x, out[3 * x + 1] = c.y, out[3 * x + 2] = c.z;
                }
            }
        });
    });
    impl_->device.check("casting the rays of probe " + spec.name);
    probe.specular = prefilter_ggx(base, prefilter_levels_for_size(size), settings.samples);
    probe.irradiance = project_sh9(base);
    probe.bake_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    return probe;
}

// ---- the probe folder -------------------------------------------------------------------------

namespace {

const char* const kFaceNames[kCubeFaces] = {"px", "nx", "py", "ny", "pz", "nz"};
constexpr int kFormatVersion = 1;

std::string level_file(int level, int face) {
    return "level" + std::to_string(level) + "_" + kFaceNames[face] + ".exr";
}

json vec3_json(glm::vec3 v) { return json::array({v.x, v.y, v.z}); }

void save_one(const fs::path& dir, const BakedProbe& probe) {
    std::error_code ec;
    fs::create_directories(dir, ec);
    if (ec) fail(dir.string() + ": cannot create folder (" + ec.message() + ")");
    const CubeMap& map = probe.specular;
    if (map.levels.empty()) fail(dir.string() + ": probe " + probe.spec.name + " has no levels to save");
    for (size_t l = 0; l < map.levels.size(); ++l) {
        const CubeLevel& level = map.levels[l];
        if (level.size != map.levels[0].size >> l)
            fail(dir.string() + ": probe " + probe.spec.name + " level " + std::to_string(l) + " is " +
                 std::to_string(level.size) + " texels, expected half of the level above");
        for (int f = 0; f < kCubeFaces; ++f) {
            Frame frame;
            frame.width = frame.height = level.size;
            frame.exposure = 1.0f;  // written exactly: x * 1.0f == x
            frame.rgb = level.face[size_t(f)];
            if (frame.rgb.size() != size_t(level.size) * size_t(level.size) * 3)
                fail(dir.string() + ": probe " + probe.spec.name + " level " + std::to_string(l) + " has a bad face");
            write_linear_image((dir / level_file(int(l), f)).string(), frame);
        }
    }
    json sh = json::array();
    for (const glm::vec3& c : probe.irradiance.c) sh.push_back(vec3_json(c));
    json doc = {{"format", "wetcloth-probe"},
                {"version", kFormatVersion},
                {"name", probe.spec.name},
                {"position", vec3_json(probe.spec.box.position)},
                {"box_min", vec3_json(probe.spec.box.box_min)},
                {"box_max", vec3_json(probe.spec.box.box_max)},
                {"parallax", probe.spec.box.parallax},
                {"size", map.levels[0].size},
                {"levels", int(map.levels.size())},
                {"faces", json::array({"px", "nx", "py", "ny", "pz", "nz"})},
                {"sh9", sh},
                {"bake_ms", probe.bake_ms}};
    write_text_file((dir / "probe.json").string(), doc.dump(2) + "\n");
}

// ---- loading: every value checked, errors name the file ----

[[noreturn]] void bad(const fs::path& file, const std::string& problem) { fail(file.string() + ": " + problem); }

json read_json(const fs::path& file) {
    std::error_code ec;
    if (!fs::exists(file, ec)) bad(file, "no such file");
    if (!fs::is_regular_file(file, ec)) bad(file, "is not a regular file");
    if (fs::file_size(file, ec) > (64u << 20)) bad(file, "is larger than 64 MiB");
    std::ifstream in(file, std::ios::binary);
    if (!in) bad(file, "cannot read the file");
    std::ostringstream text;
    text << in.rdbuf();
    try {
        return json::parse(text.str());
    } catch (const json::exception& e) {
        bad(file, "bad JSON (" + one_line(e.what()) + ")");
    }
}

glm::vec3 vec3_field(const fs::path& file, const json& doc, const char* key) {
    const json& v = require_field(doc, file.string(), key);
    if (!v.is_array() || v.size() != 3) bad(file, std::string("\"") + key + "\" must be 3 numbers");
    return {finite_float(v[0], file.string(), key), finite_float(v[1], file.string(), key),
            finite_float(v[2], file.string(), key)};
}

std::vector<float> read_face(const fs::path& file, int size) {
    std::error_code ec;
    if (!fs::exists(file, ec)) bad(file, "no such file");
    auto in = OIIO::ImageInput::open(file.string());
    if (!in) bad(file, "cannot read image (" + one_line(OIIO::geterror()) + ")");
    const OIIO::ImageSpec& spec = in->spec();
    if (spec.width != size || spec.height != size)
        bad(file, "size mismatch: " + std::to_string(spec.width) + "x" + std::to_string(spec.height) + ", expected " +
                      std::to_string(size) + "x" + std::to_string(size));
    if (spec.nchannels < 3) bad(file, "has " + std::to_string(spec.nchannels) + " channels, expected RGB");
    std::vector<float> all(size_t(size) * size_t(size) * size_t(spec.nchannels));
    if (!in->read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::FLOAT, all.data()))
        bad(file, "cannot read image (" + one_line(in->geterror()) + ")");
    std::vector<float> rgb(size_t(size) * size_t(size) * 3);
    for (size_t p = 0; p < size_t(size) * size_t(size); ++p) {
        for (size_t c = 0; c < 3; ++c) {
            const float v = all[p * size_t(spec.nchannels) + c];
            if (!std::isfinite(v) || v < 0.0f)
                bad(file, "texel (" + std::to_string(p % size_t(size)) + ", " + std::to_string(p / size_t(size)) +
                              ") is " +
                              (std::isnan(v)      ? "NaN"
                               : std::isfinite(v) ? "negative"
                                                  : "infinite"));
            rgb[p * 3 + c] = v;
        }
    }
    return rgb;
}

BakedProbe load_one(const fs::path& dir) {
    const fs::path file = dir / "probe.json";
    const json doc = read_json(file);
    const json& format = require_field(doc, file.string(), "format");
    if (!format.is_string() || format.get<std::string>() != "wetcloth-probe")
        bad(file, "\"format\" is not \"wetcloth-probe\"");
    int_field(doc, file.string(), "version", kFormatVersion, kFormatVersion);
    BakedProbe probe;
    const json& name = require_field(doc, file.string(), "name");
    if (!name.is_string()) bad(file, "\"name\" is not a string");
    probe.spec.name = name.get<std::string>();
    probe.spec.box.position = vec3_field(file, doc, "position");
    probe.spec.box.box_min = vec3_field(file, doc, "box_min");
    probe.spec.box.box_max = vec3_field(file, doc, "box_max");
    const glm::vec3 lo = probe.spec.box.box_min, hi = probe.spec.box.box_max;
    if (lo.x > hi.x || lo.y > hi.y || lo.z > hi.z) bad(file, "\"box_min\" exceeds \"box_max\"");
    const json& parallax = require_field(doc, file.string(), "parallax");
    if (!parallax.is_boolean()) bad(file, "\"parallax\" is not true or false");
    probe.spec.box.parallax = parallax.get<bool>();
    const int size = int_field(doc, file.string(), "size", 1, 2048);
    int max_levels = 1;
    while ((size >> max_levels) >= 1) ++max_levels;
    const int levels = int_field(doc, file.string(), "levels", 1, max_levels);
    std::error_code ec;
    if (fs::exists(dir / level_file(levels, 0), ec))
        bad(file, "level count inconsistent: \"levels\" = " + std::to_string(levels) + " but " + level_file(levels, 0) +
                      " exists");
    const json& sh = require_field(doc, file.string(), "sh9");
    if (!sh.is_array() || sh.size() != 9) bad(file, "\"sh9\" must be 9 RGB triples");
    for (size_t k = 0; k < 9; ++k) {
        if (!sh[k].is_array() || sh[k].size() != 3) bad(file, "\"sh9\" must be 9 RGB triples");
        for (int c = 0; c < 3; ++c) probe.irradiance.c[k][c] = finite_float(sh[k][size_t(c)], file.string(), "sh9");
    }
    if (doc.contains("bake_ms")) {
        const float ms = finite_float(doc["bake_ms"], file.string(), "bake_ms");
        if (ms < 0.0f) bad(file, "\"bake_ms\" is negative");
    }
    probe.bake_ms = 0.0;  // a loaded probe cost no baking
    probe.specular.levels.resize(size_t(levels));
    for (int l = 0; l < levels; ++l) {
        CubeLevel& level = probe.specular.levels[size_t(l)];
        level.size = size >> l;
        for (int f = 0; f < kCubeFaces; ++f) level.face[size_t(f)] = read_face(dir / level_file(l, f), level.size);
    }
    return probe;
}

}  // namespace

void save_probes(const std::string& dir, const std::vector<BakedProbe>& probes) {
    const fs::path root(dir);
    std::error_code ec;
    if (fs::exists(root, ec) && !fs::is_directory(root, ec)) fail(dir + ": is a file, not a folder");
    fs::create_directories(root, ec);
    if (ec) fail(dir + ": cannot create folder (" + ec.message() + ")");
    json list = json::array();
    for (size_t i = 0; i < probes.size(); ++i) {
        const std::string sub = "probe" + std::to_string(i);
        save_one(root / sub, probes[i]);
        list.push_back({{"folder", sub}, {"name", probes[i].spec.name}});
    }
    // The listing goes last: a failure before it leaves no probes.json naming half-written probes.
    json doc = {{"format", "wetcloth-probes"}, {"version", kFormatVersion}, {"probes", list}};
    write_text_file((root / "probes.json").string(), doc.dump(2) + "\n");
}

std::vector<BakedProbe> load_probes(const std::string& dir) {
    const fs::path root(dir);
    std::error_code ec;
    if (!fs::exists(root, ec)) fail(dir + ": no such folder");
    if (!fs::is_directory(root, ec)) fail(dir + ": is not a folder");
    std::vector<BakedProbe> probes;
    const fs::path list_file = root / "probes.json";
    if (!fs::exists(list_file, ec)) {
        // A single probe's own folder is accepted too.
        if (fs::exists(root / "probe.json", ec)) {
            probes.push_back(load_one(root));
            return probes;
        }
        fail(list_file.string() + ": no such file (not a probe folder: run wetcloth bake-probe --out " + dir + ")");
    }
    const json doc = read_json(list_file);
    const json& format = require_field(doc, list_file.string(), "format");
    if (!format.is_string() || format.get<std::string>() != "wetcloth-probes")
        bad(list_file, "\"format\" is not \"wetcloth-probes\"");
    int_field(doc, list_file.string(), "version", kFormatVersion, kFormatVersion);
    const json& list = require_field(doc, list_file.string(), "probes");
    if (!list.is_array()) bad(list_file, "\"probes\" is not an array");
    for (const json& entry : list) {
        const json& folder = require_field(entry, list_file.string(), "folder");
        if (!folder.is_string()) bad(list_file, "a probe's \"folder\" is not a string");
        const std::string sub = folder.get<std::string>();
        // Only plain names below the folder itself.
        if (sub.empty() || sub.find('/') != std::string::npos || sub.find('\\') != std::string::npos || sub == "." ||
            sub == "..")
            bad(list_file, "probe folder \"" + one_line(sub) + "\" is not a plain name");
        probes.push_back(load_one(root / sub));
    }
    return probes;
}

}  // namespace wc
