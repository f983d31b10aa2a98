// The reference renderer (engine/reference.h): Embree 3 finds which triangle each primary ray
// sees; the hit is then redone in double (ray-plane intersection, barycentrics), attributes
// are interpolated in double and the material is evaluated in double
// (material/reference_shade.h). Nothing here shares code with the rasterizer except the
// frame's camera and lights (make_frame_setup) and the texture sampler.
#include "engine/reference/reference.h"

#include "engine/core/error.h"
#include "engine/raster/raster.h"
#include "engine/scene/texture.h"
#include "wetcloth/material/reference_shade.h"

#include <embree3/rtcore.h>
#include <glm/geometric.hpp>
#include <glm/gtc/matrix_inverse.hpp>
#include <glm/mat3x3.hpp>
#include <tbb/blocked_range.h>
#include <tbb/global_control.h>
#include <tbb/info.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <limits>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

namespace wc {

namespace {

// Embree reports errors through one callback; the first message is kept and thrown as
// wc::Error by the next check (an exception must not cross Embree's C frames).
struct RayDevice {
    RTCDevice device = nullptr;
    std::mutex mutex;
    std::string first_error;

    RayDevice() {
        device = rtcNewDevice(nullptr);
        if (!device) fail("reference: cannot create the Embree device (error " +
                          std::to_string(int(rtcGetDeviceError(nullptr))) + ")");
        rtcSetDeviceErrorFunction(device, &RayDevice::on_error, this);
    }
    ~RayDevice() {
        if (device) rtcReleaseDevice(device);
    }
    RayDevice(const RayDevice&) = delete;
    RayDevice& operator=(const RayDevice&) = delete;

    static void on_error(void* user, RTCError code, const char* message) {
        auto* self = static_cast<RayDevice*>(user);
        std::lock_guard<std::mutex> lock(self->mutex);
        if (self->first_error.empty())
            self->first_error = std::string(message ? message : "unknown") + " (code " + std::to_string(int(code)) + ")";
    }
    void check(const char* what) {
        std::lock_guard<std::mutex> lock(mutex);
        if (!first_error.empty()) fail(std::string("reference: Embree error while ") + what + ": " + first_error);
    }
};

struct SceneHolder {
    RTCScene scene = nullptr;
    ~SceneHolder() {
        if (scene) rtcReleaseScene(scene);
    }
};

// One instance in world space, in double, with the map from Embree's primitive ids to the
// mesh's triangles (triangles with a non-finite attribute are left out, as the rasterizer
// drops them).
struct InstanceGeometry {
    const Mesh* mesh = nullptr;
    const Material* material = nullptr;
    int material_index = 0;
    std::vector<glm::dvec3> world_position;
    std::vector<glm::dvec3> world_normal;  // normal matrix applied, not normalized
    std::vector<uint32_t> triangle;        // primID -> mesh triangle
};

inline bool finite3(const glm::dvec3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

// Culls back faces of single-sided materials: a face is front-facing when its geometric
// normal (counter-clockwise winding, glTF) points against the ray, as the rasterizer decides
// by the projected winding. Edge-on faces have no area on screen and are culled too.
void cull_back_faces(const RTCFilterFunctionNArguments* args) {
    const auto* geometry = static_cast<const InstanceGeometry*>(args->geometryUserPtr);
    for (unsigned i = 0; i < args->N; ++i) {
        if (args->valid[i] == 0) continue;
        const uint32_t t = geometry->triangle[RTCHitN_primID(args->hit, args->N, i)];
        const uint32_t* idx = &geometry->mesh->indices[3 * size_t(t)];
        const glm::dvec3 a = geometry->world_position[idx[0]], b = geometry->world_position[idx[1]],
                         c = geometry->world_position[idx[2]];
        const glm::dvec3 ng = glm::cross(b - a, c - a);
        const glm::dvec3 dir(RTCRayN_dir_x(args->ray, args->N, i), RTCRayN_dir_y(args->ray, args->N, i),
                             RTCRayN_dir_z(args->ray, args->N, i));
        if (!(glm::dot(ng, dir) < 0.0)) args->valid[i] = 0;
    }
}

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
        fail("reference: image size " + std::to_string(s.width) + "x" + std::to_string(s.height) +
             " is outside 1x1.." + std::to_string(kMaxImageSide) + "x" + std::to_string(kMaxImageSide));
    if (!std::isfinite(s.time) || s.time < 0.0) fail("reference: time must be a finite number >= 0");
    if (s.threads < 0) fail("reference: threads must be >= 0 (0: all cores)");
    if (s.samples_per_side < 1 || s.samples_per_side > 64)
        fail("reference: samples per side must be 1..64, not " + std::to_string(s.samples_per_side));
    if (s.mode == ShadingMode::Probe)
        fail("reference: probe mode is not supported by the reference renderer (analytic and wetmask only)");
}

}  // namespace

ReferenceStats render_reference(const Scene& scene, const ReferenceSettings& settings, Frame& frame) {
    validate(settings);
    const auto start = std::chrono::steady_clock::now();
    const int width = settings.width, height = settings.height;
    const FrameSetup setup = make_frame_setup(scene, width, height);
    // The same camera make_frame_setup used, for its near and far planes.
    const Camera camera = scene.camera.present ? scene.camera : frame_scene_bounds(scene, float(width) / float(height));
    const double znear = camera.znear;
    const double zfar = camera.zfar > camera.znear ? double(camera.zfar) : std::numeric_limits<double>::infinity();

    const int threads = settings.threads > 0 ? settings.threads : tbb::info::default_concurrency();
    std::unique_ptr<tbb::global_control> allow;
    if (threads > tbb::info::default_concurrency())
        allow = std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism, size_t(threads));
    tbb::task_arena arena(threads);

    frame.width = width;
    frame.height = height;
    frame.exposure = scene.exposure;
    frame.rgb.assign(size_t(width) * height * 3, 0.0f);
    frame.counters = FrameCounters{};
    frame.timings = FrameTimings{};
    frame.profile = FrameProfile{};

    // World-space geometry in double.
    std::vector<InstanceGeometry> geometry(scene.instances.size());
    for (size_t i = 0; i < scene.instances.size(); ++i) {
        const Instance& inst = scene.instances[i];
        const Mesh& mesh = scene.meshes[inst.mesh];
        InstanceGeometry& g = geometry[i];
        g.mesh = &mesh;
        g.material_index = mesh.material;
        g.material = &scene.materials[mesh.material];
        const bool posed = !mesh.posed_positions.empty();
        const glm::dmat4 world = posed ? glm::dmat4(1.0) : glm::dmat4(inst.world);
        const glm::dmat3 world_normal_matrix = normal_matrix(glm::mat4(world));
        const std::vector<glm::vec3>& pos = posed ? mesh.posed_positions : mesh.positions;
        const std::vector<glm::vec3>& nrm = posed ? mesh.posed_normals : mesh.normals;
        g.world_position.resize(pos.size());
        g.world_normal.resize(pos.size());
        for (size_t k = 0; k < pos.size(); ++k) {
            g.world_position[k] = glm::dvec3(world * glm::dvec4(glm::dvec3(pos[k]), 1.0));
            g.world_normal[k] = world_normal_matrix * glm::dvec3(nrm[k]);
        }
        auto vertex_ok = [&](uint32_t k) {
            const glm::dvec3 wp = g.world_position[k];
            // Embree holds the positions in float: past float's range a vertex is unusable.
            const double big = double(std::numeric_limits<float>::max());
            return finite3(wp) && std::fabs(wp.x) < big && std::fabs(wp.y) < big && std::fabs(wp.z) < big &&
                   finite3(g.world_normal[k]) && finite3(glm::dvec3(mesh.positions[k])) &&
                   std::isfinite(mesh.uvs[k].x) && std::isfinite(mesh.uvs[k].y);
        };
        const size_t triangles = mesh.indices.size() / 3;
        for (size_t t = 0; t < triangles; ++t)
            if (vertex_ok(mesh.indices[3 * t]) && vertex_ok(mesh.indices[3 * t + 1]) &&
                vertex_ok(mesh.indices[3 * t + 2]))
                g.triangle.push_back(uint32_t(t));
    }

    RayDevice device;
    SceneHolder holder;
    ReferenceStats stats;
    std::atomic<uint64_t> hits{0}, wet_samples{0}, wet_material_hits{0};
    arena.execute([&] {
        holder.scene = rtcNewScene(device.device);
        device.check("creating the scene");
        rtcSetSceneFlags(holder.scene, RTC_SCENE_FLAG_ROBUST);
        rtcSetSceneBuildQuality(holder.scene, RTC_BUILD_QUALITY_HIGH);
        for (size_t i = 0; i < geometry.size(); ++i) {
            InstanceGeometry& g = geometry[i];
            if (g.triangle.empty()) continue;
            RTCGeometry geom = rtcNewGeometry(device.device, RTC_GEOMETRY_TYPE_TRIANGLE);
            device.check("creating a geometry");
            float* vb = static_cast<float*>(rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                                                                    3 * sizeof(float), g.world_position.size()));
            unsigned* ib = static_cast<unsigned*>(rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_INDEX, 0,
                                                                          RTC_FORMAT_UINT3, 3 * sizeof(unsigned),
                                                                          g.triangle.size()));
            device.check("allocating geometry buffers");
            for (size_t k = 0; k < g.world_position.size(); ++k) {
                const glm::dvec3 wp = g.world_position[k];
                const bool ok = finite3(wp) && std::fabs(wp.x) < 3e38 && std::fabs(wp.y) < 3e38 && std::fabs(wp.z) < 3e38;
                vb[3 * k + 0] = ok ? float(wp.x) : 0.0f;
                vb[3 * k + 1] = ok ? float(wp.y) : 0.0f;
                vb[3 * k + 2] = ok ? float(wp.z) : 0.0f;
            }
            for (size_t p = 0; p < g.triangle.size(); ++p)
                for (int c = 0; c < 3; ++c) ib[3 * p + c] = g.mesh->indices[3 * size_t(g.triangle[p]) + c];
            rtcSetGeometryUserData(geom, &g);
            if (!g.material->double_sided) rtcSetGeometryIntersectFilterFunction(geom, cull_back_faces);
            rtcCommitGeometry(geom);
            rtcAttachGeometryByID(holder.scene, geom, unsigned(i));
            rtcReleaseGeometry(geom);
            device.check("building a geometry");
        }
        rtcCommitScene(holder.scene);
        device.check("building the scene");

        const glm::dmat4 camera_world(setup.camera_world);
        const glm::dmat3 camera_axes(camera_world);
        const glm::dvec3 origin(camera_world[3]);
        const double p00 = setup.proj[0][0], p11 = setup.proj[1][1];
        const int n = settings.samples_per_side;
        const double inv_n = 1.0 / n, inv_samples = 1.0 / (double(n) * n);
        const glm::dvec3 background(setup.lighting.ambient_radiance);
        const bool wetmask = settings.mode == ShadingMode::WetMask;

        tbb::parallel_for(tbb::blocked_range<int>(0, height, 1), [&](const tbb::blocked_range<int>& rows) {
            RTCIntersectContext context;
            uint64_t row_hits = 0, row_wet = 0, row_wet_material = 0;
            for (int y = rows.begin(); y < rows.end(); ++y) {
                for (int x = 0; x < width; ++x) {
                    glm::dvec3 sum(0.0);
                    for (int j = 0; j < n; ++j)
                        for (int i = 0; i < n; ++i) {
                            double jx = 0.5, jy = 0.5;
                            if (settings.jitter) {
                                const uint64_t key = mix64((uint64_t(y) * uint64_t(width) + uint64_t(x)) * 4096u +
                                                           uint64_t(j * n + i));
                                jx = unit_double(key);
                                jy = unit_double(mix64(key));
                            }
                            // Pixel centres at (x + 0.5, y + 0.5), rows top to bottom, GL NDC.
                            const double sx = x + (i + jx) * inv_n, sy = y + (j + jy) * inv_n;
                            const double ndc_x = 2.0 * sx / width - 1.0, ndc_y = 1.0 - 2.0 * sy / height;
                            // View space z = -1, so the ray parameter is the view depth.
                            const glm::dvec3 dir = camera_axes * glm::dvec3(ndc_x / p00, ndc_y / p11, -1.0);
                            RTCRayHit rh;
                            rh.ray.org_x = float(origin.x), rh.ray.org_y = float(origin.y), rh.ray.org_z = float(origin.z);
                            rh.ray.dir_x = float(dir.x), rh.ray.dir_y = float(dir.y), rh.ray.dir_z = float(dir.z);
                            rh.ray.tnear = float(znear);
                            rh.ray.tfar = std::isfinite(zfar) ? float(zfar) : std::numeric_limits<float>::infinity();
                            rh.ray.time = 0.0f;
                            rh.ray.mask = 0xffffffffu;
                            rh.ray.id = 0;
                            rh.ray.flags = 0;
                            rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
                            rh.hit.primID = RTC_INVALID_GEOMETRY_ID;
                            rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
                            rtcInitIntersectContext(&context);
                            rtcIntersect1(holder.scene, &context, &rh);
                            if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) {
                                sum += background;
                                continue;
                            }
                            ++row_hits;
                            const InstanceGeometry& g = geometry[rh.hit.geomID];
                            const Mesh& mesh = *g.mesh;
                            const uint32_t* idx = &mesh.indices[3 * size_t(g.triangle[rh.hit.primID])];
                            const glm::dvec3 a = g.world_position[idx[0]], b = g.world_position[idx[1]],
                                             c = g.world_position[idx[2]];
                            // The hit in double (Moller-Trumbore on the same ray): b1, b2 are
                            // Embree's u, v convention, hit = (1 - u - v) a + u b + v c.
                            const glm::dvec3 e1 = b - a, e2 = c - a;
                            const glm::dvec3 pvec = glm::cross(dir, e2);
                            const double det = glm::dot(e1, pvec);
                            double b1 = rh.hit.u, b2 = rh.hit.v;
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
                            const glm::dvec3 world = b0 * a + b1 * b + b2 * c;
                            const bool back_facing = glm::dot(glm::cross(e1, e2), dir) > 0.0;
                            glm::dvec3 normal = b0 * g.world_normal[idx[0]] + b1 * g.world_normal[idx[1]] +
                                                b2 * g.world_normal[idx[2]];
                            if (back_facing) normal = -normal;  // glTF: back faces use -n
                            const double u = b0 * mesh.uvs[idx[0]].x + b1 * mesh.uvs[idx[1]].x + b2 * mesh.uvs[idx[2]].x;
                            const double v = b0 * mesh.uvs[idx[0]].y + b1 * mesh.uvs[idx[1]].y + b2 * mesh.uvs[idx[2]].y;
                            const glm::dvec3 p = b0 * glm::dvec3(mesh.positions[idx[0]]) +
                                                 b1 * glm::dvec3(mesh.positions[idx[1]]) +
                                                 b2 * glm::dvec3(mesh.positions[idx[2]]);
                            const Material& mat = *g.material;
                            glm::dvec3 base(mat.base_color_factor);
                            if (mat.base_color.texture >= 0) {
                                // Bilinear at the exact uv, level 0: the samples do the filtering.
                                const glm::vec4 texel =
                                    sample_texture(scene.textures[mat.base_color.texture], mat.base_color,
                                                   glm::vec2(float(u), float(v)), glm::vec2(0.0f), glm::vec2(0.0f));
                                base *= glm::dvec3(texel);
                            }
                            const glm::dvec3 view = origin - world;
                            if (mat.wet) {
                                ++row_wet_material;
                                const WetParams& params = mat.wet_params;
                                const WetMaskDouble m = wet_mask_double(params, settings.time, u, v, p);
                                row_wet += m.M > 0.0;
                                if (wetmask) {
                                    sum += glm::dvec3(m.M > 0.0 ? 1.0 : 0.0, m.M, 0.0);
                                } else {
                                    const SurfaceMixDouble mix = wet_surface_mix_double(params, m.M, base);
                                    sum += analytic_radiance_double(setup.lighting, normal, view, mix.color,
                                                                    mix.roughness, mix.specular, params.k_d,
                                                                    params.k_s);
                                }
                            } else if (!wetmask) {
                                sum += analytic_radiance_double(setup.lighting, normal, view, base, mat.roughness,
                                                                mat.specular, 1.0, 1.0);
                            }
                        }
                    float* out = &frame.rgb[(size_t(y) * width + x) * 3];
                    out[0] = float(sum.x * inv_samples);
                    out[1] = float(sum.y * inv_samples);
                    out[2] = float(sum.z * inv_samples);
                }
            }
            hits += row_hits;
            wet_samples += row_wet;
            wet_material_hits += row_wet_material;
        });
    });
    device.check("tracing rays");
    stats.samples = uint64_t(width) * height * uint64_t(settings.samples_per_side) * settings.samples_per_side;
    stats.hits = hits;
    stats.wet_samples = wet_samples;
    stats.wet_material_hits = wet_material_hits;
    stats.total_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    frame.timings.total_ms = stats.total_ms;
    return stats;
}

}  // namespace wc
