// The reference renderer (engine/reference/reference.h): Embree 3 finds which triangle each primary ray
// sees; the hit is then redone in double (ray-plane intersection, barycentrics), attributes
// are interpolated in double and the material is evaluated in double
// (material/reference_shade.h). Nothing here shares code with the rasterizer except the
// frame's camera and lights (make_frame_setup), the world-space scene (raytrace/world_geometry.h,
// built in double) and the texture sampler.
#include "engine/reference/reference.h"

#include "engine/core/error.h"
#include "engine/core/parallel.h"
#include "engine/raster/raster.h"
#include "engine/raytrace/embree_device.h"
#include "engine/raytrace/world_geometry.h"
#include "engine/scene/texture.h"
#include "wetcloth/material/reference_shade.h"

#include <embree3/rtcore.h>
#include <glm/geometric.hpp>
#include <glm/mat3x3.hpp>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <limits>
#include <memory>
#include <string>
#include <vector>

namespace wc {

namespace {

// splitmix64: a fixed hash of (pixel, sample) for the jitter, so the image does not depend on
// scheduling.
inline uint64_t mix64(uint64_t z) {
    z += 0x9e3779b97f4a7c15ull;
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    return z ^ (z >> 31);
}
inline double unit_double(uint64_t bits) { return double(bits >> 11) * 0x1.0p-53; }

void validate(const ReferenceSettings& s) {
    if (s.width < 1 || s.height < 1 || s.width > kMaxImageSide || s.height > kMaxImageSide)
        fail("reference: image size " + std::to_string(s.width) + "x" + std::to_string(s.height) + " is outside 1x1.." +
             std::to_string(kMaxImageSide) + "x" + std::to_string(kMaxImageSide));
    if (!std::isfinite(s.time) || s.time < 0.0) fail("reference: time must be a finite number >= 0");
    if (s.threads < 0) fail("reference: threads must be >= 0 (0: all cores)");
    if (s.samples_per_side < 1 || s.samples_per_side > 64)
        fail("reference: samples per side must be 1..64, not " + std::to_string(s.samples_per_side));
    if (s.mode == ShadingMode::Probe)
        fail("reference: probe mode is not supported by the reference renderer (analytic and wetmask only)");
}

// The rasterizer's camera (make_frame_setup) as primary rays from its origin, with the near
// (and far) plane of the camera make_frame_setup used.
struct RayCamera {
    glm::dvec3 origin;
    glm::dmat3 axes;    // camera -> world rotation
    double p00, p11;    // the projection's x and y scale
    float tnear, tfar;  // tfar: infinity for an infinite projection
    int width, height;
};

RayCamera make_ray_camera(const Scene& scene, const FrameSetup& setup, int width, int height) {
    const Camera camera = scene.camera.present ? scene.camera : frame_scene_bounds(scene, float(width) / float(height));
    const double zfar = camera.zfar > camera.znear ? double(camera.zfar) : std::numeric_limits<double>::infinity();
    const glm::dmat4 camera_world(setup.camera_world);
    RayCamera c;
    c.origin = glm::dvec3(camera_world[3]);
    c.axes = glm::dmat3(camera_world);
    c.p00 = setup.proj[0][0], c.p11 = setup.proj[1][1];
    c.tnear = camera.znear;
    c.tfar = std::isfinite(zfar) ? float(zfar) : std::numeric_limits<float>::infinity();
    c.width = width, c.height = height;
    return c;
}

// The ray through image point (sx, sy) in pixels: pixel centres at (x + 0.5, y + 0.5), rows top
// to bottom, GL NDC. View space z = -1, so the ray parameter is the view depth.
glm::dvec3 ray_direction(const RayCamera& c, double sx, double sy) {
    const double ndc_x = 2.0 * sx / c.width - 1.0, ndc_y = 1.0 - 2.0 * sy / c.height;
    return c.axes * glm::dvec3(ndc_x / c.p00, ndc_y / c.p11, -1.0);
}

// Embree's float ray from the camera along dir, between the near and far planes.
RTCRayHit embree_ray(const RayCamera& c, const glm::dvec3& dir) {
    RTCRayHit rh;
    rh.ray.org_x = float(c.origin.x), rh.ray.org_y = float(c.origin.y), rh.ray.org_z = float(c.origin.z);
    rh.ray.dir_x = float(dir.x), rh.ray.dir_y = float(dir.y), rh.ray.dir_z = float(dir.z);
    rh.ray.tnear = c.tnear;
    rh.ray.tfar = c.tfar;
    rh.ray.time = 0.0f;
    rh.ray.mask = 0xffffffffu;
    rh.ray.id = 0;
    rh.ray.flags = 0;
    rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
    rh.hit.primID = RTC_INVALID_GEOMETRY_ID;
    rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
    return rh;
}

// A hit, redone and interpolated in double.
struct SurfacePoint {
    glm::dvec3 world;   // on the triangle
    glm::dvec3 normal;  // interpolated, not normalized; -n on a back face (glTF)
    double u, v;        // TEXCOORD_0
    glm::dvec3 p;       // object space: the noise domain (spec "Inputs")
};

// The barycentrics of the hit in double (Moller-Trumbore on the same ray), in Embree's u, v
// convention: hit = (1 - u - v) a + u b + v c. Embree's float u, v where the double test fails.
glm::dvec3 barycentrics(const glm::dvec3& a, const glm::dvec3& b, const glm::dvec3& c, const glm::dvec3& origin,
                        const glm::dvec3& dir, double embree_u, double embree_v) {
    const glm::dvec3 e1 = b - a, e2 = c - a;
    const glm::dvec3 pvec = glm::cross(dir, e2);
    const double det = glm::dot(e1, pvec);
    double b1 = embree_u, b2 = embree_v;
    if (std::fabs(det) > 0.0 && std::isfinite(det)) {
        const glm::dvec3 tvec = origin - a, qvec = glm::cross(tvec, e1);
        b1 = glm::dot(tvec, pvec) / det;
        b2 = glm::dot(dir, qvec) / det;
    }
    // Embree's float test put the point inside; keep the double one there.
    b1 = std::max(b1, 0.0), b2 = std::max(b2, 0.0);
    double b0 = 1.0 - b1 - b2;
    if (b0 < 0.0) {
        const double s = b1 + b2;
        b1 /= s, b2 /= s, b0 = 0.0;
    }
    return {b0, b1, b2};
}

SurfacePoint surface_point(const WorldInstance<double>& g, const RTCHit& hit, const glm::dvec3& origin,
                           const glm::dvec3& dir) {
    const Mesh& mesh = *g.mesh;
    const uint32_t* idx = g.corners(hit.primID);
    const glm::dvec3 a = g.position[idx[0]], b = g.position[idx[1]], c = g.position[idx[2]];
    const glm::dvec3 w = barycentrics(a, b, c, origin, dir, hit.u, hit.v);
    const double b0 = w.x, b1 = w.y, b2 = w.z;
    SurfacePoint s;
    s.world = b0 * a + b1 * b + b2 * c;
    const bool back_facing = glm::dot(glm::cross(b - a, c - a), dir) > 0.0;
    s.normal = b0 * g.normal[idx[0]] + b1 * g.normal[idx[1]] + b2 * g.normal[idx[2]];
    if (back_facing) s.normal = -s.normal;  // glTF: back faces use -n
    s.u = b0 * mesh.uvs[idx[0]].x + b1 * mesh.uvs[idx[1]].x + b2 * mesh.uvs[idx[2]].x;
    s.v = b0 * mesh.uvs[idx[0]].y + b1 * mesh.uvs[idx[1]].y + b2 * mesh.uvs[idx[2]].y;
    s.p = b0 * glm::dvec3(mesh.positions[idx[0]]) + b1 * glm::dvec3(mesh.positions[idx[1]]) +
          b2 * glm::dvec3(mesh.positions[idx[2]]);
    return s;
}

// Per-range counts, added to the totals once per range.
struct SampleCounts {
    uint64_t hits = 0, wet = 0, wet_material = 0;
};

// The per-pixel work: N x N samples, each a primary ray, its hit redone in double and shaded in
// double, averaged with a box filter.
struct ReferenceTracer {
    const Scene& scene;
    const ReferenceSettings& settings;
    const AnalyticLighting& lighting;
    const RayCamera& camera;
    const WorldGeometry<double>& world;
    RTCScene rtc;

    glm::dvec3 shade(const Material& mat, const SurfacePoint& s, SampleCounts& counts) const;
    glm::dvec3 sample(int x, int y, int i, int j, SampleCounts& counts) const;
    void render_pixel(int x, int y, float* out, SampleCounts& counts) const;
};

// The sample's offset inside its stratum: the centre, or a fixed hash of pixel and sample.
glm::dvec2 sample_offset(const ReferenceSettings& settings, int width, int x, int y, int i, int j) {
    if (!settings.jitter) return {0.5, 0.5};
    const int n = settings.samples_per_side;
    const uint64_t key = mix64((uint64_t(y) * uint64_t(width) + uint64_t(x)) * 4096u + uint64_t(j * n + i));
    return {unit_double(key), unit_double(mix64(key))};
}

// The base colour: the factor times the texture, bilinear at the exact uv on level 0 (the
// samples do the filtering).
glm::dvec3 base_color(const Scene& scene, const Material& mat, double u, double v) {
    glm::dvec3 base(mat.base_color_factor);
    if (mat.base_color.texture >= 0) {
        const glm::vec4 texel = sample_texture(scene.textures[mat.base_color.texture], mat.base_color,
                                               glm::vec2(float(u), float(v)), glm::vec2(0.0f), glm::vec2(0.0f));
        base *= glm::dvec3(texel);
    }
    return base;
}

// The radiance of one hit: the wet material's mask M and surface mix (spec 2.2, 2.3) in double,
// or the dry material; in wetmask mode (M > 0, M, 0) on wet materials and black on dry ones.
glm::dvec3 ReferenceTracer::shade(const Material& mat, const SurfacePoint& s, SampleCounts& counts) const {
    const bool wetmask = settings.mode == ShadingMode::WetMask;
    const glm::dvec3 base = base_color(scene, mat, s.u, s.v);
    const glm::dvec3 view = camera.origin - s.world;
    if (mat.wet) {
        ++counts.wet_material;
        const WetParams& params = mat.wet_params;
        const WetMaskDouble m = wet_mask_double(params, settings.time, s.u, s.v, s.p);
        counts.wet += m.M > 0.0;
        if (wetmask) return glm::dvec3(m.M > 0.0 ? 1.0 : 0.0, m.M, 0.0);
        const SurfaceMixDouble mix = wet_surface_mix_double(params, m.M, base);
        return analytic_radiance_double(lighting, s.normal, view, mix.color, mix.roughness, mix.specular, params.k_d,
                                        params.k_s);
    }
    if (wetmask) return glm::dvec3(0.0);
    return analytic_radiance_double(lighting, s.normal, view, base, mat.roughness, mat.specular, 1.0, 1.0);
}

// Sample (i, j) of pixel (x, y): the background on a miss.
glm::dvec3 ReferenceTracer::sample(int x, int y, int i, int j, SampleCounts& counts) const {
    const glm::dvec2 offset = sample_offset(settings, camera.width, x, y, i, j);
    const double inv_n = 1.0 / settings.samples_per_side;
    const glm::dvec3 dir = ray_direction(camera, x + (i + offset.x) * inv_n, y + (j + offset.y) * inv_n);
    RTCRayHit rh = embree_ray(camera, dir);
    RTCIntersectContext context;
    rtcInitIntersectContext(&context);
    rtcIntersect1(rtc, &context, &rh);
    if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) return glm::dvec3(lighting.ambient_radiance);
    ++counts.hits;
    const WorldInstance<double>& g = world[rh.hit.geomID];
    return shade(*g.material, surface_point(g, rh.hit, camera.origin, dir), counts);
}

void ReferenceTracer::render_pixel(int x, int y, float* out, SampleCounts& counts) const {
    const int n = settings.samples_per_side;
    const double inv_samples = 1.0 / (double(n) * n);
    glm::dvec3 sum(0.0);
    for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i) sum += sample(x, y, i, j, counts);
    out[0] = float(sum.x * inv_samples);
    out[1] = float(sum.y * inv_samples);
    out[2] = float(sum.z * inv_samples);
}

void reset_frame(const Scene& scene, int width, int height, Frame& frame) {
    frame.width = width;
    frame.height = height;
    frame.exposure = scene.exposure;
    frame.rgb.assign(size_t(width) * height * 3, 0.0f);
    frame.counters = FrameCounters{};
    frame.timings = FrameTimings{};
    frame.profile = FrameProfile{};
}

}  // namespace

ReferenceStats render_reference(const Scene& scene, const ReferenceSettings& settings, Frame& frame) {
    validate(settings);
    const auto start = std::chrono::steady_clock::now();
    const int width = settings.width, height = settings.height;
    const FrameSetup setup = make_frame_setup(scene, width, height);
    const RayCamera camera = make_ray_camera(scene, setup, width, height);

    ThreadArena arena(settings.threads);
    reset_frame(scene, width, height, frame);

    const WorldGeometry<double> world = build_world_geometry<double>(scene, VertexRule::Shading);
    EmbreeDevice device;
    EmbreeScene rtc;
    std::atomic<uint64_t> hits{0}, wet_samples{0}, wet_material_hits{0};
    arena.execute([&] {
        rtc = EmbreeScene(device, world);
        const ReferenceTracer tracer{scene, settings, setup.lighting, camera, world, rtc.get()};
        parallel_for_ranges(0, size_t(height), 1, [&](size_t begin, size_t end) {
            SampleCounts counts;
            for (int y = int(begin); y < int(end); ++y)
                for (int x = 0; x < width; ++x)
                    tracer.render_pixel(x, y, &frame.rgb[(size_t(y) * width + x) * 3], counts);
            hits += counts.hits;
            wet_samples += counts.wet;
            wet_material_hits += counts.wet_material;
        });
    });
    device.check("tracing rays");
    ReferenceStats stats;
    stats.samples = uint64_t(width) * height * uint64_t(settings.samples_per_side) * settings.samples_per_side;
    stats.hits = hits;
    stats.wet_samples = wet_samples;
    stats.wet_material_hits = wet_material_hits;
    stats.total_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    frame.timings.total_ms = stats.total_ms;
    return stats;
}

}  // namespace wc
