// Posing a scene: glTF animation samplers, node transforms down the hierarchy, rigid instances
// and skinned meshes (animation.h).
#include "engine/scene/animation.h"

#include "engine/core/error.h"
#include "engine/scene/scene.h"
#include "engine/scene/skinning.h"

#include <glm/gtc/matrix_transform.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>

namespace wc {

namespace {

// The sampler's key segment holding `t` (clamped): keys k and k + 1 and the fraction between.
struct Segment {
    size_t k0 = 0, k1 = 0;
    double u = 0.0, dt = 0.0;
};

Segment find_segment(const std::vector<float>& times, double t) {
    Segment s;
    const size_t n = times.size();
    if (n == 1 || !(t > times.front())) return s;  // before the first key (and NaN): the first
    if (t >= times.back()) {
        s.k0 = s.k1 = n - 1;
        return s;
    }
    s.k1 = size_t(std::upper_bound(times.begin(), times.end(), t) - times.begin());
    s.k0 = s.k1 - 1;
    s.dt = double(times[s.k1]) - double(times[s.k0]);
    s.u = (t - double(times[s.k0])) / s.dt;
    return s;
}

// Spherical linear interpolation along the shorter arc (Shoemake 1985); nlerp where the keys
// are so close that sin(theta) loses its precision.
void slerp(const double* a, const double* b_in, double u, double* out) {
    double b[4] = {b_in[0], b_in[1], b_in[2], b_in[3]};
    double d = a[0] * b[0] + a[1] * b[1] + a[2] * b[2] + a[3] * b[3];
    if (d < 0.0) {  // q and -q are the same rotation: take the nearer one
        for (double& x : b) x = -x;
        d = -d;
    }
    double wa = 1.0 - u, wb = u;
    if (d < 0.9995) {
        const double theta = std::acos(std::min(d, 1.0)), s = std::sin(theta);
        wa = std::sin((1.0 - u) * theta) / s;
        wb = std::sin(u * theta) / s;
    }
    for (int i = 0; i < 4; ++i) out[i] = wa * a[i] + wb * b[i];
}

void normalize4(double* q) {
    const double len = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
    if (len > 0.0 && std::isfinite(len)) {
        for (int i = 0; i < 4; ++i) q[i] /= len;
    } else {
        q[0] = q[1] = q[2] = 0.0, q[3] = 1.0;  // no rotation rather than NaN
    }
}

}  // namespace

void sample_animation(const AnimationSampler& sampler, double seconds, float* out) {
    const int c = sampler.components;
    const bool cubic = sampler.interpolation == Interpolation::CubicSpline;
    const size_t stride = size_t(c) * (cubic ? 3 : 1);
    const size_t value_at = cubic ? size_t(c) : 0;  // CUBICSPLINE keys: in-tangent, value, out-tangent
    const Segment s = find_segment(sampler.times, seconds);
    const auto key = [&](size_t k, int i) { return double(sampler.values[k * stride + value_at + size_t(i)]); };
    double v[4] = {0.0, 0.0, 0.0, 0.0};
    if (s.k0 == s.k1 || sampler.interpolation == Interpolation::Step) {
        for (int i = 0; i < c; ++i) v[i] = key(s.k0, i);
    } else if (cubic) {
        // glTF 2.0 Appendix C: the Hermite basis, tangents scaled by the key interval.
        const double u = s.u, u2 = u * u, u3 = u2 * u;
        const double h00 = 2 * u3 - 3 * u2 + 1, h10 = u3 - 2 * u2 + u, h01 = -2 * u3 + 3 * u2, h11 = u3 - u2;
        for (int i = 0; i < c; ++i) {
            const double b0 = sampler.values[s.k0 * stride + 2 * size_t(c) + size_t(i)];  // out-tangent of k0
            const double a1 = sampler.values[s.k1 * stride + size_t(i)];                  // in-tangent of k1
            v[i] = h00 * key(s.k0, i) + h10 * s.dt * b0 + h01 * key(s.k1, i) + h11 * s.dt * a1;
        }
    } else if (c == 4) {
        double a[4], b[4];
        for (int i = 0; i < 4; ++i) a[i] = key(s.k0, i), b[i] = key(s.k1, i);
        normalize4(a);
        normalize4(b);
        slerp(a, b, s.u, v);
    } else {
        for (int i = 0; i < c; ++i) v[i] = (1.0 - s.u) * key(s.k0, i) + s.u * key(s.k1, i);
    }
    if (c == 4) normalize4(v);
    for (int i = 0; i < c; ++i) out[i] = float(v[i]);
}

int find_animation(const Scene& scene, const std::string& name_or_index) {
    for (size_t i = 0; i < scene.animations.size(); ++i)
        if (scene.animations[i].name == name_or_index) return int(i);
    const bool digits =
        !name_or_index.empty() && name_or_index.size() < 10 &&
        std::all_of(name_or_index.begin(), name_or_index.end(), [](char ch) { return ch >= '0' && ch <= '9'; });
    if (digits && std::stoul(name_or_index) < scene.animations.size()) return int(std::stoul(name_or_index));
    std::string have;
    for (size_t i = 0; i < scene.animations.size(); ++i)
        have += (i ? ", " : "") + std::to_string(i) + " '" + scene.animations[i].name + "'";
    fail(scene.source + ": no animation " + "'" + name_or_index + "' (" +
         (have.empty() ? std::string("the file has none") : "it has " + have) + ")");
}

namespace {

// Every node's local transform at the animation's value at `seconds` (rest pose: animation -1).
std::vector<glm::dmat4> local_matrices(const Scene& scene, int animation, double seconds) {
    std::vector<SceneNode> nodes = scene.nodes;
    if (animation >= 0) {
        const Animation& a = scene.animations[size_t(animation)];
        for (const AnimationChannel& ch : a.channels) {
            float v[4];
            sample_animation(a.samplers[size_t(ch.sampler)], seconds, v);
            SceneNode& n = nodes[size_t(ch.node)];
            if (ch.path == AnimatedPath::Translation) n.translation = glm::dvec3(v[0], v[1], v[2]);
            if (ch.path == AnimatedPath::Rotation) n.rotation = glm::dquat(v[3], v[0], v[1], v[2]);
            if (ch.path == AnimatedPath::Scale) n.scale = glm::dvec3(v[0], v[1], v[2]);
        }
    }
    std::vector<glm::dmat4> local(nodes.size());
    for (size_t i = 0; i < nodes.size(); ++i) {
        const SceneNode& n = nodes[i];
        // glTF 2.0 "Transformations": T * R * S.
        local[i] =
            n.has_matrix
                ? n.matrix
                : glm::scale(glm::translate(glm::dmat4(1.0), n.translation) * glm::mat4_cast(n.rotation), n.scale);
    }
    return local;
}

// Global transforms: each node's parent's times its own (the loader checked the graph is a
// forest of bounded depth).
std::vector<glm::dmat4> global_matrices(const Scene& scene, const std::vector<glm::dmat4>& local) {
    const size_t n = local.size();
    std::vector<glm::dmat4> world(n);
    std::vector<char> done(n, 0);
    std::vector<size_t> chain;
    for (size_t i = 0; i < n; ++i) {
        for (size_t k = i; !done[k];) {
            chain.push_back(k);
            const int p = scene.nodes[k].parent;
            if (p < 0) break;
            k = size_t(p);
        }
        for (auto it = chain.rbegin(); it != chain.rend(); ++it) {
            const int p = scene.nodes[*it].parent;
            world[*it] = p >= 0 ? world[size_t(p)] * local[*it] : local[*it];
            done[*it] = 1;
        }
        chain.clear();
    }
    return world;
}

glm::vec3 face_normal(const glm::vec3& a, const glm::vec3& b, const glm::vec3& c) {
    const glm::vec3 n = glm::cross(b - a, c - a);
    const float len = glm::length(n);
    return len > 0.0f ? n / len : (len == 0.0f ? glm::vec3(0, 0, 1) : n);
}

// One skinned mesh posed by its skin's joint matrices (joint global x inverse bind, in double,
// then rounded to float rows for the kernel).
void skin_mesh(const Scene& scene, const std::vector<glm::dmat4>& world, Mesh& mesh, bool reference) {
    const Skin& skin = scene.skins[size_t(mesh.skin)];
    std::vector<float> rows(12 * skin.joints.size());
    for (size_t j = 0; j < skin.joints.size(); ++j) {
        const glm::dmat4 m = world[size_t(skin.joints[j])] * glm::dmat4(skin.inverse_bind[j]);
        for (int r = 0; r < 3; ++r)
            for (int c = 0; c < 4; ++c) rows[12 * j + 4 * size_t(r) + size_t(c)] = float(m[c][r]);
    }
    const size_t n = mesh.positions.size();
    mesh.posed_positions.resize(n);
    mesh.posed_normals.resize(n);
    SkinningInput in;
    in.positions = &mesh.positions[0].x;
    in.normals = &mesh.normals[0].x;
    in.joints = mesh.skin_joints.data();
    in.weights = mesh.skin_weights.data();
    in.influences = mesh.influences;
    in.joint_rows = rows.data();
    in.count = n;
    (reference ? skin_vertices_reference : skin_vertices_simd)(in, 0, n, &mesh.posed_positions[0].x,
                                                               &mesh.posed_normals[0].x);
    if (mesh.normals_computed) {  // flat shaded: the posed faces' normals (glTF rule)
        for (size_t t = 0; t + 2 < n; t += 3) {
            const glm::vec3 fn =
                face_normal(mesh.posed_positions[t], mesh.posed_positions[t + 1], mesh.posed_positions[t + 2]);
            mesh.posed_normals[t] = mesh.posed_normals[t + 1] = mesh.posed_normals[t + 2] = fn;
        }
    }
}

double ms_since(std::chrono::steady_clock::time_point start) {
    return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace

PoseTimings pose_scene(Scene& scene, int animation, double seconds, bool reference_kernels) {
    PoseTimings timings;
    if (scene.nodes.empty()) return timings;
    if (animation >= int(scene.animations.size())) fail(scene.source + ": no animation " + std::to_string(animation));
    auto start = std::chrono::steady_clock::now();
    const std::vector<glm::dmat4> world = global_matrices(scene, local_matrices(scene, animation, seconds));
    for (Instance& inst : scene.instances)
        if (inst.node >= 0) inst.world = glm::mat4(world[size_t(inst.node)]);
    if (scene.camera.node >= 0) scene.camera.world = glm::mat4(world[size_t(scene.camera.node)]);
    timings.nodes_ms = ms_since(start);
    start = std::chrono::steady_clock::now();
    for (Mesh& mesh : scene.meshes) {
        if (mesh.skin < 0) continue;
        skin_mesh(scene, world, mesh, reference_kernels);
        timings.skinned_vertices += mesh.positions.size();
    }
    timings.skinning_ms = ms_since(start);
    return timings;
}

}  // namespace wc
