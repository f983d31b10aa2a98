#include "engine/raytrace/world_geometry.h"

#include "engine/core/error.h"

#include <glm/geometric.hpp>
#include <glm/mat3x3.hpp>
#include <glm/mat4x4.hpp>

#include <cmath>
#include <limits>
#include <string>

namespace wc {

namespace {

template <typename Real>
using Vec3 = glm::vec<3, Real, glm::defaultp>;

template <typename V>
bool finite3(const V& v) {
    return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

// Embree holds the positions in float: past float's range a vertex is unusable.
template <typename Real>
bool usable_position(const Vec3<Real>& p) {
    const Real big = Real(std::numeric_limits<float>::max());
    return finite3(p) && std::fabs(p.x) <= big && std::fabs(p.y) <= big && std::fabs(p.z) <= big;
}

template <typename Real>
bool usable_vertex(const WorldInstance<Real>& w, uint32_t k, VertexRule rule) {
    if (k >= w.position.size() || !usable_position(w.position[k])) return false;
    if (rule == VertexRule::Position) return true;
    const Mesh& mesh = *w.mesh;
    return finite3(w.normal[k]) && k < mesh.positions.size() && finite3(mesh.positions[k]) && k < mesh.uvs.size() &&
           std::isfinite(mesh.uvs[k].x) && std::isfinite(mesh.uvs[k].y);
}

// The rasterizer's vertex stage (engine/pipeline/front_end.cpp) in Real: world = the instance's matrix, or the
// identity for a posed skinned mesh; normals through scene.h's normal_matrix.
template <typename Real>
WorldInstance<Real> world_instance(const Scene& scene, size_t index, VertexRule rule) {
    using Vec4 = glm::vec<4, Real, glm::defaultp>;
    using Mat3 = glm::mat<3, 3, Real, glm::defaultp>;
    using Mat4 = glm::mat<4, 4, Real, glm::defaultp>;
    const Instance& instance = scene.instances[index];
    WorldInstance<Real> w;
    if (instance.mesh < 0 || size_t(instance.mesh) >= scene.meshes.size()) return w;
    const Mesh& mesh = scene.meshes[size_t(instance.mesh)];
    if (mesh.material < 0 || size_t(mesh.material) >= scene.materials.size())
        fail("instance " + std::to_string(index) + ": material " + std::to_string(mesh.material) + " does not exist");
    w.mesh = &mesh;
    w.material = &scene.materials[size_t(mesh.material)];
    const bool posed = !mesh.posed_positions.empty();
    const glm::mat4 world = posed ? glm::mat4(1.0f) : instance.world;
    const Mat4 to_world(world);
    const Mat3 to_world_normal(normal_matrix(world));
    const std::vector<glm::vec3>& pos = posed ? mesh.posed_positions : mesh.positions;
    const std::vector<glm::vec3>& nrm = posed ? mesh.posed_normals : mesh.normals;
    w.position.resize(pos.size());
    w.normal.resize(pos.size());
    for (size_t k = 0; k < pos.size(); ++k) {
        w.position[k] = Vec3<Real>(to_world * Vec4(Vec3<Real>(pos[k]), Real(1)));
        w.normal[k] = k < nrm.size() ? to_world_normal * Vec3<Real>(nrm[k]) : Vec3<Real>(0);
    }
    const size_t triangles = mesh.indices.size() / 3;
    for (size_t t = 0; t < triangles; ++t) {
        const uint32_t* idx = &mesh.indices[3 * t];
        if (usable_vertex(w, idx[0], rule) && usable_vertex(w, idx[1], rule) && usable_vertex(w, idx[2], rule))
            w.triangle.push_back(uint32_t(t));
    }
    return w;
}

// Culls back faces of single-sided materials: a face is front-facing when its geometric normal
// (counter-clockwise winding, glTF) points against the ray, as the rasterizer decides by the
// projected winding. Edge-on faces have no area on screen and are culled too.
template <typename Real>
void cull_back_faces(const RTCFilterFunctionNArguments* args) {
    const auto* w = static_cast<const WorldInstance<Real>*>(args->geometryUserPtr);
    for (unsigned i = 0; i < args->N; ++i) {
        if (args->valid[i] != -1) continue;
        const uint32_t* idx = w->corners(RTCHitN_primID(args->hit, args->N, i));
        const Vec3<Real> p0 = w->position[idx[0]], p1 = w->position[idx[1]], p2 = w->position[idx[2]];
        const Vec3<Real> face = glm::cross(p1 - p0, p2 - p0);
        const Vec3<Real> dir(RTCRayN_dir_x(args->ray, args->N, i), RTCRayN_dir_y(args->ray, args->N, i),
                             RTCRayN_dir_z(args->ray, args->N, i));
        if (!(glm::dot(face, dir) < Real(0))) args->valid[i] = 0;
    }
}

struct GeometryHandle {
    RTCGeometry geometry;
    ~GeometryHandle() {
        if (geometry) rtcReleaseGeometry(geometry);
    }
};

// One triangle geometry with id `id`: float vertices (unusable ones at the origin: no triangle
// names them) and the kept triangles' indices.
template <typename Real>
void attach_instance(EmbreeDevice& device, RTCScene scene, const WorldInstance<Real>& w, unsigned id) {
    GeometryHandle handle{rtcNewGeometry(device.get(), RTC_GEOMETRY_TYPE_TRIANGLE)};
    device.check("creating a triangle geometry");
    const RTCGeometry geom = handle.geometry;
    auto* vb = static_cast<float*>(rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                                                           3 * sizeof(float), w.position.size()));
    auto* ib = static_cast<uint32_t*>(rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                                                              3 * sizeof(uint32_t), w.triangle.size()));
    device.check("allocating geometry buffers");
    if (!vb || !ib) fail("embree: cannot allocate the geometry buffers of instance " + std::to_string(id));
    for (size_t k = 0; k < w.position.size(); ++k) {
        const Vec3<Real> p = usable_position(w.position[k]) ? w.position[k] : Vec3<Real>(0);
        vb[3 * k] = float(p.x), vb[3 * k + 1] = float(p.y), vb[3 * k + 2] = float(p.z);
    }
    for (size_t k = 0; k < w.triangle.size(); ++k)
        for (size_t c = 0; c < 3; ++c) ib[3 * k + c] = w.corners(unsigned(k))[c];
    rtcSetGeometryUserData(geom, const_cast<WorldInstance<Real>*>(&w));
    if (!w.material->double_sided) rtcSetGeometryIntersectFilterFunction(geom, &cull_back_faces<Real>);
    rtcCommitGeometry(geom);
    rtcAttachGeometryByID(scene, geom, id);
    device.check("adding instance " + std::to_string(id));
}

}  // namespace

template <typename Real>
WorldGeometry<Real> build_world_geometry(const Scene& scene, VertexRule rule) {
    WorldGeometry<Real> world(scene.instances.size());
    for (size_t i = 0; i < scene.instances.size(); ++i) world[i] = world_instance<Real>(scene, i, rule);
    return world;
}

// Delegates to the default constructor so that a throw below still runs the destructor.
template <typename Real>
EmbreeScene::EmbreeScene(EmbreeDevice& device, const WorldGeometry<Real>& world) : EmbreeScene() {
    scene_ = rtcNewScene(device.get());
    device.check("creating the scene");
    rtcSetSceneFlags(scene_, RTC_SCENE_FLAG_ROBUST);
    rtcSetSceneBuildQuality(scene_, RTC_BUILD_QUALITY_HIGH);
    for (size_t i = 0; i < world.size(); ++i)
        if (!world[i].triangle.empty()) attach_instance(device, scene_, world[i], unsigned(i));
    rtcCommitScene(scene_);
    device.check("building the scene");
}

EmbreeScene::~EmbreeScene() {
    if (scene_) rtcReleaseScene(scene_);
}

EmbreeScene& EmbreeScene::operator=(EmbreeScene&& other) noexcept {
    if (this != &other) {
        if (scene_) rtcReleaseScene(scene_);
        scene_ = other.scene_;
        other.scene_ = nullptr;
    }
    return *this;
}

template WorldGeometry<float> build_world_geometry<float>(const Scene&, VertexRule);
template WorldGeometry<double> build_world_geometry<double>(const Scene&, VertexRule);
template EmbreeScene::EmbreeScene(EmbreeDevice&, const WorldGeometry<float>&);
template EmbreeScene::EmbreeScene(EmbreeDevice&, const WorldGeometry<double>&);

}  // namespace wc
