// wetcloth_embree_pose SCENE ANIMATION [FRAMES]: what it costs to give Embree a new pose every
// frame (issue 16, "Everything that sees geometry sees the pose"), measured two ways on the
// same posed world geometry (engine/raytrace/world_geometry):
//   rebuild  a new scene per frame, as EmbreeScene builds it (robust, high build quality)
//   refit    one scene kept across frames, its geometries of build quality REFIT and the scene
//            flagged dynamic: the posed vertices copied into the vertex buffers, then
//            rtcUpdateGeometryBuffer, rtcCommitGeometry, rtcCommitScene (Embree 3 API docs,
//            rtcSetGeometryBuildQuality)
// and the cost of one 320x180 grid of primary rays from the frame's camera through each (a
// refitted BVH keeps the first pose's topology, so its rays may cost more), with the hits
// compared (against a rebuilt scene without EmbreeScene's back-face filter, so both see the
// same faces). One line per measure: medians over the frames (poses spread over the animation).
#include "engine/core/error.h"
#include "engine/gltf/gltf_loader.h"
#include "engine/raytrace/embree_device.h"
#include "engine/raytrace/world_geometry.h"
#include "engine/scene/animation.h"
#include "engine/scene/scene.h"

#include <embree3/rtcore.h>
#include <glm/glm.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

namespace {

using Clock = std::chrono::steady_clock;

double ms_since(Clock::time_point start) {
    return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

double median(std::vector<double> v) {
    std::sort(v.begin(), v.end());
    return v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
}

// The refit scene: one geometry per instance with triangles, vertices updated in place.
struct RefitScene {
    RTCScene scene = nullptr;
    std::vector<RTCGeometry> geometry;  // by instance (nullptr: no triangles)
    std::vector<float*> vertices;

    // refit false: a static scene of high build quality, as EmbreeScene's (without its back-face
    // filter, as this one has none: the two see the same faces).
    RefitScene(wc::EmbreeDevice& device, const wc::WorldGeometry<float>& world, bool refit) {
        scene = rtcNewScene(device.get());
        rtcSetSceneFlags(scene,
                         refit ? RTCSceneFlags(RTC_SCENE_FLAG_ROBUST | RTC_SCENE_FLAG_DYNAMIC) : RTC_SCENE_FLAG_ROBUST);
        rtcSetSceneBuildQuality(scene, refit ? RTC_BUILD_QUALITY_LOW : RTC_BUILD_QUALITY_HIGH);
        geometry.assign(world.size(), nullptr);
        vertices.assign(world.size(), nullptr);
        for (size_t i = 0; i < world.size(); ++i) {
            const wc::WorldInstance<float>& w = world[i];
            if (w.triangle.empty()) continue;
            RTCGeometry g = rtcNewGeometry(device.get(), RTC_GEOMETRY_TYPE_TRIANGLE);
            if (refit) rtcSetGeometryBuildQuality(g, RTC_BUILD_QUALITY_REFIT);
            vertices[i] = static_cast<float*>(rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                                                                      3 * sizeof(float), w.position.size()));
            auto* ib = static_cast<uint32_t*>(rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                                                                      3 * sizeof(uint32_t), w.triangle.size()));
            for (size_t k = 0; k < w.triangle.size(); ++k)
                for (size_t c = 0; c < 3; ++c) ib[3 * k + c] = w.corners(unsigned(k))[c];
            copy(w, i);
            rtcCommitGeometry(g);
            rtcAttachGeometryByID(scene, g, unsigned(i));
            geometry[i] = g;
        }
        rtcCommitScene(scene);
        device.check("building the refit scene");
    }
    ~RefitScene() {
        for (RTCGeometry g : geometry)
            if (g) rtcReleaseGeometry(g);
        if (scene) rtcReleaseScene(scene);
    }
    RefitScene(const RefitScene&) = delete;
    RefitScene& operator=(const RefitScene&) = delete;

    void copy(const wc::WorldInstance<float>& w, size_t i) {
        for (size_t k = 0; k < w.position.size(); ++k) {
            const glm::vec3 p = std::isfinite(w.position[k].x) ? w.position[k] : glm::vec3(0.0f);
            vertices[i][3 * k] = p.x, vertices[i][3 * k + 1] = p.y, vertices[i][3 * k + 2] = p.z;
        }
    }

    // Every geometry gets its new world positions (skinned meshes and rigidly animated nodes).
    void update(const wc::WorldGeometry<float>& world) {
        for (size_t i = 0; i < world.size(); ++i) {
            if (!geometry[i]) continue;
            copy(world[i], i);
            rtcUpdateGeometryBuffer(geometry[i], RTC_BUFFER_TYPE_VERTEX, 0);
            rtcCommitGeometry(geometry[i]);
        }
        rtcCommitScene(scene);
    }
};

struct RayStats {
    double ms = 0.0;
    std::vector<unsigned> prim;  // per ray: hit primitive (RTC_INVALID_GEOMETRY_ID: none)
};

RayStats cast(RTCScene scene, const wc::Camera& camera, int width, int height) {
    RayStats out;
    out.prim.resize(size_t(width) * size_t(height));
    const glm::vec3 origin(camera.world[3]);
    const float tan_half = std::tan(0.5f * camera.yfov), aspect = float(width) / float(height);
    RTCIntersectContext context;
    rtcInitIntersectContext(&context);
    const auto start = Clock::now();
    for (int y = 0; y < height; ++y)
        for (int x = 0; x < width; ++x) {
            const float u = (2.0f * (float(x) + 0.5f) / float(width) - 1.0f) * tan_half * aspect;
            const float v = (1.0f - 2.0f * (float(y) + 0.5f) / float(height)) * tan_half;
            const glm::vec3 d = glm::normalize(glm::mat3(camera.world) * glm::vec3(u, v, -1.0f));
            RTCRayHit rh{};
            rh.ray.org_x = origin.x, rh.ray.org_y = origin.y, rh.ray.org_z = origin.z;
            rh.ray.dir_x = d.x, rh.ray.dir_y = d.y, rh.ray.dir_z = d.z;
            rh.ray.tnear = 0.0f, rh.ray.tfar = 1e30f, rh.ray.mask = ~0u;
            rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
            rtcIntersect1(scene, &context, &rh);
            out.prim[size_t(y) * size_t(width) + size_t(x)] = rh.hit.geomID == RTC_INVALID_GEOMETRY_ID
                                                                  ? RTC_INVALID_GEOMETRY_ID
                                                                  : rh.hit.geomID * 100000 + rh.hit.primID;
        }
    out.ms = ms_since(start);
    return out;
}

}  // namespace

int main(int argc, char** argv) {
    if (argc < 3) {
        std::fprintf(stderr, "usage: wetcloth_embree_pose SCENE ANIMATION [FRAMES]\n");
        return 2;
    }
    try {
        wc::Scene scene = wc::load_gltf(argv[1]);
        const int animation = wc::find_animation(scene, argv[2]);
        const int frames = argc > 3 ? std::atoi(argv[3]) : 24;
        if (frames < 2) wc::fail("FRAMES must be >= 2");
        const wc::Animation& a = scene.animations[size_t(animation)];
        if (!scene.camera.present) {
            scene.camera = wc::frame_scene_bounds(scene, 16.0f / 9.0f);
            scene.camera.present = true;
        }
        wc::EmbreeDevice device;
        wc::pose_scene(scene, animation, a.start);
        RefitScene refit(device, wc::build_world_geometry<float>(scene, wc::VertexRule::Position), true);
        std::vector<double> world_ms, rebuild_ms, refit_ms, rays_rebuilt_ms, rays_refit_ms, differ;
        size_t triangles = 0;
        for (int i = 0; i < frames; ++i) {
            // Poses spread over the animation, not the rest pose the refit scene was built at.
            wc::pose_scene(scene, animation, a.start + a.duration() * double(i + 1) / double(frames + 1));
            auto start = Clock::now();
            const wc::WorldGeometry<float> world = wc::build_world_geometry<float>(scene, wc::VertexRule::Position);
            world_ms.push_back(ms_since(start));
            start = Clock::now();
            const wc::EmbreeScene rebuilt(device, world);
            rebuild_ms.push_back(ms_since(start));
            start = Clock::now();
            refit.update(world);
            device.check("refitting");
            refit_ms.push_back(ms_since(start));
            const RefitScene same_faces(device, world, false);
            const RayStats r1 = cast(same_faces.scene, scene.camera, 320, 180);
            const RayStats r2 = cast(refit.scene, scene.camera, 320, 180);
            rays_rebuilt_ms.push_back(r1.ms);
            rays_refit_ms.push_back(r2.ms);
            size_t n = 0;
            for (size_t k = 0; k < r1.prim.size(); ++k) n += r1.prim[k] != r2.prim[k];
            differ.push_back(double(n));
            triangles = 0;
            for (const auto& w : world) triangles += w.triangle.size();
        }
        std::printf("scene=%s animation=%s frames=%d triangles=%zu\n", argv[1], argv[2], frames, triangles);
        std::printf("world_geometry_ms=%.3f rebuild_ms=%.3f refit_ms=%.3f (medians; Embree's own threads)\n",
                    median(world_ms), median(rebuild_ms), median(refit_ms));
        std::printf("rays_320x180_rebuilt_ms=%.3f (min %.3f) rays_320x180_refit_ms=%.3f (min %.3f) "
                    "rays_that_differ_max=%.0f (one thread)\n",
                    median(rays_rebuilt_ms), *std::min_element(rays_rebuilt_ms.begin(), rays_rebuilt_ms.end()),
                    median(rays_refit_ms), *std::min_element(rays_refit_ms.begin(), rays_refit_ms.end()),
                    *std::max_element(differ.begin(), differ.end()));
    } catch (const wc::Error& e) {
        std::fprintf(stderr, "%s\n", e.what());
        return 1;
    }
    return 0;
}
