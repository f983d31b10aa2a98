// Posing: the skinning kernel against its scalar reference on every SIMD target, the animation
// samplers' edge cases, a hand-computed two-joint mesh, CesiumMan and Fox against an
// independent double-precision implementation of the glTF 2.0 formulas written here, and the
// wet mask staying on the cloth while it moves.
#include "engine/gltf/gltf_loader.h"
#include "engine/scene/animation.h"
#include "engine/scene/scene.h"
#include "engine/scene/skinning.h"
#include "tests/hard/corpus.h"
#include "tests/simd_targets.h"
#include "tests/support.h"

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/quaternion.hpp>
#include <glm/gtc/type_ptr.hpp>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>
#include <vector>

namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;

using wc::test::for_each_target;

// Random skinning input: `joints` joint matrices (some mirrored, one singular, one with a huge
// entry), `influences` per vertex with weights summing to about 1, unit-ish normals (some zero).
struct RandomSkin {
    std::vector<float> positions, normals, weights, rows;
    std::vector<int32_t> joints;
    wc::SkinningInput input(int influences, size_t count) const {
        wc::SkinningInput in;
        in.positions = positions.data();
        in.normals = normals.data();
        in.joints = joints.data();
        in.weights = weights.data();
        in.influences = influences;
        in.joint_rows = rows.data();
        in.count = count;
        return in;
    }
};

RandomSkin random_skin(size_t count, int influences, int joint_count, uint32_t seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> u(-2.0f, 2.0f);
    RandomSkin s;
    for (size_t i = 0; i < 3 * count; ++i) s.positions.push_back(u(rng)), s.normals.push_back(u(rng));
    for (size_t i = 0; i + 2 < 3 * count; i += 29) s.normals[i] = s.normals[i + 1] = s.normals[i + 2] = 0.0f;
    for (int j = 0; j < joint_count; ++j)
        for (int c = 0; c < 12; ++c) s.rows.push_back(u(rng));
    for (int c = 0; c < 12; ++c) s.rows[12 + size_t(c)] = 0.0f;  // joint 1: singular (zero normals come out +Z)
    if (joint_count > 2) s.rows[24] = 3e30f;                     // joint 2: an overflowing normal
    s.joints.resize(size_t(influences) * count);
    s.weights.resize(size_t(influences) * count);
    for (size_t v = 0; v < count; ++v) {
        float sum = 0.0f;
        for (int k = 0; k < influences; ++k) {
            s.joints[size_t(k) * count + v] = int32_t(rng() % uint32_t(joint_count));
            const float w = k > 0 && rng() % 3 == 0 ? 0.0f : std::abs(u(rng)) + 0.01f;
            s.weights[size_t(k) * count + v] = w;
            sum += w;
        }
        for (int k = 0; k < influences; ++k) s.weights[size_t(k) * count + v] /= sum;
    }
    return s;
}

}  // namespace

TEST_CASE("skinning: the SIMD kernel equals its scalar reference bit for bit on every target", "[scene][skinning]") {
    for (int influences : {1, 4, 8}) {
        for (size_t count : {size_t(0), size_t(1), size_t(7), size_t(17), size_t(100), size_t(1003)}) {
            const RandomSkin s = random_skin(count, influences, 5, uint32_t(count * 31 + size_t(influences)));
            const wc::SkinningInput in = s.input(influences, count);
            std::vector<float> ref_p(3 * count + 1), ref_n(3 * count + 1);
            wc::skin_vertices_reference(in, 0, count, ref_p.data(), ref_n.data());
            for_each_target([&](const char*) {
                INFO("influences " << influences << " count " << count);
                for (size_t begin : {size_t(0), size_t(count > 3 ? 3 : 0)}) {
                    std::vector<float> p(3 * count + 1, -7.0f), n(3 * count + 1, -7.0f);
                    wc::skin_vertices_simd(in, begin, count, p.data(), n.data());
                    REQUIRE(std::memcmp(p.data() + 3 * begin, ref_p.data() + 3 * begin, 4 * 3 * (count - begin)) == 0);
                    REQUIRE(std::memcmp(n.data() + 3 * begin, ref_n.data() + 3 * begin, 4 * 3 * (count - begin)) == 0);
                    REQUIRE(p[3 * count] == -7.0f);  // nothing written past the range
                    for (size_t i = 0; i < 3 * begin; ++i) REQUIRE(p[i] == -7.0f);
                }
            });
        }
    }
}

TEST_CASE("skinning: the reference is the glTF blend, its normal the inverse transpose's", "[scene][skinning]") {
    // Two joints: a translation by (1, 2, 3), and a mirror in x scaled by 2 in y.
    const float rows[24] = {1, 0, 0, 1, 0, 1, 0, 2, 0, 0, 1, 3, -1, 0, 0, 0, 0, 2, 0, 0, 0, 0, 1, 0};
    const float positions[6] = {1, 1, 1, 1, 1, 1}, normals[6] = {0, 1, 0, 0.6f, 0.8f, 0};
    const int32_t joints[4] = {0, 1, 1, 0};
    const float weights[4] = {1, 1, 0, 0};  // vertex 0: joint 0; vertex 1: joint 1
    wc::SkinningInput in;
    in.positions = positions, in.normals = normals, in.joints = joints, in.weights = weights;
    in.influences = 2, in.joint_rows = rows, in.count = 2;
    float p[6], n[6];
    wc::skin_vertices_reference(in, 0, 2, p, n);
    CHECK(p[0] == 2.0f);
    CHECK(p[1] == 3.0f);
    CHECK(p[2] == 4.0f);
    CHECK(n[1] == 1.0f);
    // Mirror: (1,1,1) -> (-1, 2, 1); normal (0.6, 0.8, 0) by the inverse transpose diag(-1, 1/2, 1):
    // (-0.6, 0.4, 0) normalized (the mirror's negative determinant does not flip it).
    CHECK(p[3] == -1.0f);
    CHECK(p[4] == 2.0f);
    CHECK(n[3] == Approx(-0.6 / std::sqrt(0.52)).epsilon(1e-6));
    CHECK(n[4] == Approx(0.4 / std::sqrt(0.52)).epsilon(1e-6));
    CHECK(n[5] == 0.0f);
}

namespace {

wc::AnimationSampler sampler(wc::Interpolation interpolation, int components, std::vector<float> times,
                             std::vector<float> values) {
    wc::AnimationSampler s;
    s.interpolation = interpolation;
    s.components = components;
    s.times = std::move(times);
    s.values = std::move(values);
    return s;
}

}  // namespace

TEST_CASE("animation samplers: clamping, single keys, STEP, CUBICSPLINE tangents", "[scene][animation]") {
    using wc::Interpolation;
    float out[4];
    const wc::AnimationSampler lin = sampler(Interpolation::Linear, 3, {1, 3}, {0, 0, 0, 4, 8, -2});
    wc::sample_animation(lin, 0.0, out);  // before the first key: the first key
    CHECK((out[0] == 0.0f && out[1] == 0.0f));
    wc::sample_animation(lin, 9.0, out);  // after the last: the last
    CHECK((out[0] == 4.0f && out[1] == 8.0f && out[2] == -2.0f));
    wc::sample_animation(lin, 1.5, out);
    CHECK(out[0] == Approx(1.0f));
    CHECK(out[1] == Approx(2.0f));
    wc::sample_animation(lin, std::numeric_limits<double>::quiet_NaN(), out);  // NaN time: the first key
    CHECK(out[0] == 0.0f);

    const wc::AnimationSampler single = sampler(Interpolation::Linear, 3, {2}, {5, 6, 7});
    for (double t : {-1.0, 2.0, 10.0}) {
        wc::sample_animation(single, t, out);
        CHECK((out[0] == 5.0f && out[1] == 6.0f && out[2] == 7.0f));
    }
    const wc::AnimationSampler step = sampler(Interpolation::Step, 3, {0, 1, 2}, {0, 0, 0, 1, 1, 1, 2, 2, 2});
    wc::sample_animation(step, 0.999, out);
    CHECK(out[0] == 0.0f);
    wc::sample_animation(step, 1.0, out);
    CHECK(out[0] == 1.0f);
    wc::sample_animation(step, 1.7, out);
    CHECK(out[0] == 1.0f);

    // CUBICSPLINE, keys (in-tangent, value, out-tangent): values 1 and 2 at times 0 and 2, out
    // tangent 1 at the first, in tangent -3 at the second. Hermite at u = 1/2 with dt = 2:
    // 0.5 * 1 + 0.125 * 2 * 1 + 0.5 * 2 - 0.125 * 2 * (-3) = 2.5.
    const wc::AnimationSampler cubic =
        sampler(Interpolation::CubicSpline, 3, {0, 2}, {9, 9, 9, 1, 1, 1, 1, 0, 0, -3, 0, 0, 2, 2, 2, 9, 9, 9});
    wc::sample_animation(cubic, 1.0, out);
    CHECK(out[0] == Approx(2.5f));
    CHECK(out[1] == Approx(1.5f));
    wc::sample_animation(cubic, 0.0, out);  // at a key: its value, not a tangent
    CHECK(out[0] == 1.0f);
    wc::sample_animation(cubic, 5.0, out);
    CHECK(out[0] == 2.0f);
}

TEST_CASE("animation samplers: rotations slerp along the shorter arc, whatever the keys' length or sign",
          "[scene][animation]") {
    using wc::Interpolation;
    const float s = std::sqrt(0.5f);
    // Identity to 90 degrees about Z: 45 degrees halfway.
    const wc::AnimationSampler r = sampler(Interpolation::Linear, 4, {0, 1}, {0, 0, 0, 1, 0, 0, s, s});
    float q[4];
    wc::sample_animation(r, 0.5, q);
    CHECK(q[2] == Approx(std::sin(glm::radians(22.5))).margin(1e-6));
    CHECK(q[3] == Approx(std::cos(glm::radians(22.5))).margin(1e-6));
    // A quarter of the way: slerp (22.5 degrees), not nlerp.
    wc::sample_animation(r, 0.25, q);
    CHECK(q[2] == Approx(std::sin(glm::radians(11.25))).margin(1e-6));
    // Non-normalized keys (lengths 2 and 0.5): the same rotation, unit.
    const wc::AnimationSampler scaled =
        sampler(Interpolation::Linear, 4, {0, 1}, {0, 0, 0, 2, 0, 0, 0.5f * s, 0.5f * s});
    float q2[4];
    wc::sample_animation(scaled, 0.25, q2);
    for (int i = 0; i < 4; ++i) CHECK(q2[i] == Approx(q[i]).margin(1e-6));
    // Antipodal second key (-q is the same rotation): halfway is still 45 degrees, never 135.
    const wc::AnimationSampler flipped = sampler(Interpolation::Linear, 4, {0, 1}, {0, 0, 0, 1, 0, 0, -s, -s});
    wc::sample_animation(flipped, 0.5, q2);
    const double angle = 2.0 * std::acos(std::abs(double(q2[3])));
    CHECK(angle == Approx(glm::radians(45.0)).margin(1e-6));
    // The exact antipode of the first key: no rotation at all in between.
    const wc::AnimationSampler same = sampler(Interpolation::Linear, 4, {0, 1}, {0, 0, 0, 1, 0, 0, 0, -1});
    wc::sample_animation(same, 0.5, q2);
    CHECK(std::abs(q2[3]) == Approx(1.0f));
    // CUBICSPLINE rotations come out unit.
    const wc::AnimationSampler cubic =
        sampler(Interpolation::CubicSpline, 4, {0, 1},
                {0, 0, 0, 0, 0, 0, 0, 1, 0, 0, 1, 0, 0, 0, 0, 0, 0, 0, s, s, 0, 0, 0, 0});
    wc::sample_animation(cubic, 0.3, q2);
    CHECK(std::sqrt(q2[0] * q2[0] + q2[1] * q2[1] + q2[2] * q2[2] + q2[3] * q2[3]) == Approx(1.0f));
}

namespace {

wc::Scene load_seed(const std::string& name) {
    for (const wc::hard::Case& c : wc::hard::valid_cases("")) {
        if (c.name != name) continue;
        const fs::path scene = wc::hard::write_case(c, fs::path(wc::test::temp_dir("pose")) / c.name);
        return wc::load_gltf(scene.string());
    }
    FAIL("no corpus seed " << name);
    return {};
}

void require_near(const glm::vec3& a, const glm::dvec3& b, double eps = 1e-6) {
    INFO("(" << a.x << ", " << a.y << ", " << a.z << ") against (" << b.x << ", " << b.y << ", " << b.z << ")");
    REQUIRE(std::abs(a.x - b.x) <= eps);
    REQUIRE(std::abs(a.y - b.y) <= eps);
    REQUIRE(std::abs(a.z - b.z) <= eps);
}

}  // namespace

TEST_CASE("posing: a two-joint triangle of eight influences, worked by hand", "[scene][animation]") {
    // tests/hard/corpus.cpp seed_animated: vertices (0,0,0), (1,0,0), (0,1,0); joint 0 = node 1
    // (STEP translation (0,0,0) then (0,0.5,0) at 1 s), joint 1 = node 2, its child at (0,1,0)
    // (LINEAR rotation about Z, 0 to 90 degrees over 1 s). Weights: vertex 0 2:1 (WEIGHTS_0
    // float 2, WEIGHTS_1 unsigned short 65535), vertex 1 joint 0 alone, vertex 2 1 : 30000/65535.
    wc::Scene s = load_seed("seed_animated");
    REQUIRE(s.animations.size() == 1);
    REQUIRE(s.animations[0].name == "wave");
    REQUIRE(s.animations[0].duration() == 1.0);
    const wc::Mesh& m = s.meshes[0];
    REQUIRE(m.influences == 8);
    const double w1 = (30000.0 / 65535.0) / (1.0 + 30000.0 / 65535.0), w0 = 1.0 - w1;
    const double r = std::sqrt(0.5);
    for (bool reference : {false, true}) {
        wc::pose_scene(s, 0, 0.5, reference);  // translation still (0,0,0); rotation 45 degrees
        require_near(m.posed_positions[0], {0, 1.0 / 3.0, 0});
        require_near(m.posed_positions[1], {1, 0, 0});
        require_near(m.posed_positions[2], {-w1 * r, w0 + w1 * (1 + r), 0});
        for (const glm::vec3& n : m.posed_normals) require_near(n, {0, 0, 1});
        wc::pose_scene(s, 0, 1.0, reference);  // translation (0, 0.5, 0); rotation 90 degrees
        require_near(m.posed_positions[0], {0, 0.5 + 1.0 / 3.0, 0});
        require_near(m.posed_positions[1], {1, 0.5, 0});
        require_near(m.posed_positions[2], {-w1, 1.5, 0});
        wc::pose_scene(s, 0, 7.0, reference);  // after the last key: as at 1 s
        require_near(m.posed_positions[2], {-w1, 1.5, 0});
    }
    // The rigid node 3 at (2,0,0): CUBICSPLINE scale from 1 to 2, out tangent (1,0,0) at the
    // first key; at 0.5 s x = 0.5 + 0.125 + 1 = 1.625, y = z = 1.5.
    wc::pose_scene(s, 0, 0.5);
    const wc::Instance* rigid = nullptr;
    for (const wc::Instance& i : s.instances)
        if (i.node == 3) rigid = &i;
    REQUIRE(rigid);
    require_near(glm::vec3(rigid->world * glm::vec4(1, 1, 1, 1)), {3.625, 1.5, 1.5});
    // The rest pose again: the bind positions (the noise domain) never moved.
    wc::pose_scene(s, -1, 0.0);
    require_near(m.posed_positions[2], {0, w0 + 2 * w1, 0});
    require_near(m.positions[2], {0, 1, 0}, 0.0);
}

namespace {

// An independent reading of a .gltf with one external buffer, in double: accessors, node TRS,
// LINEAR animation samplers (slerp for rotations), skins and linear blend skinning, straight
// from glTF 2.0 (no code shared with engine/).
struct DoubleGltf {
    json doc;
    std::vector<unsigned char> bin;

    explicit DoubleGltf(const std::string& path) {
        std::ifstream in(path);
        REQUIRE(in);
        in >> doc;
        std::ifstream b(fs::path(path).parent_path() / doc["buffers"][0]["uri"].get<std::string>(), std::ios::binary);
        REQUIRE(b);
        bin.assign(std::istreambuf_iterator<char>(b), {});
    }

    // Accessor `index` as count x components doubles.
    std::vector<double> read(int index, int* components = nullptr) const {
        const json& a = doc["accessors"][size_t(index)];
        const json& v = doc["bufferViews"][a["bufferView"].get<size_t>()];
        const std::string type = a["type"];
        const int n = type == "SCALAR" ? 1 : type == "VEC2" ? 2 : type == "VEC3" ? 3 : type == "VEC4" ? 4 : 16;
        const int ct = a["componentType"];
        const size_t size = ct == 5126 ? 4 : ct == 5123 ? 2 : 1;
        const size_t stride = v.value("byteStride", size_t(n) * size);
        const size_t base = v.value("byteOffset", size_t(0)) + a.value("byteOffset", size_t(0));
        const bool normalized = a.value("normalized", false);
        std::vector<double> out;
        for (size_t i = 0; i < a["count"].get<size_t>(); ++i) {
            for (int k = 0; k < n; ++k) {
                const unsigned char* p = bin.data() + base + i * stride + size_t(k) * size;
                if (ct == 5126) {
                    float f;
                    std::memcpy(&f, p, 4);
                    out.push_back(f);
                } else if (ct == 5123) {
                    uint16_t u;
                    std::memcpy(&u, p, 2);
                    out.push_back(normalized ? u / 65535.0 : u);
                } else {
                    out.push_back(normalized ? p[0] / 255.0 : p[0]);
                }
            }
        }
        if (components) *components = n;
        return out;
    }

    static glm::dquat slerp_shortest(glm::dquat a, glm::dquat b, double u) {
        if (glm::dot(a, b) < 0.0) b = -b;
        const double d = glm::dot(a, b);
        if (d > 0.9999999) return glm::normalize(a * (1 - u) + b * u);
        const double th = std::acos(d);
        return glm::normalize(a * (std::sin((1 - u) * th) / std::sin(th)) + b * (std::sin(u * th) / std::sin(th)));
    }

    // Every node's global transform with animation `anim` at `t` seconds.
    std::vector<glm::dmat4> globals(int anim, double t) const {
        const json& nodes = doc["nodes"];
        std::vector<glm::dvec3> T(nodes.size(), glm::dvec3(0)), S(nodes.size(), glm::dvec3(1));
        std::vector<glm::dquat> R(nodes.size(), glm::dquat(1, 0, 0, 0));
        for (size_t i = 0; i < nodes.size(); ++i) {
            const json& n = nodes[i];
            if (n.contains("translation")) T[i] = {n["translation"][0], n["translation"][1], n["translation"][2]};
            if (n.contains("scale")) S[i] = {n["scale"][0], n["scale"][1], n["scale"][2]};
            if (n.contains("rotation"))
                R[i] =
                    glm::normalize(glm::dquat(n["rotation"][3], n["rotation"][0], n["rotation"][1], n["rotation"][2]));
        }
        const json& a = doc["animations"][size_t(anim)];
        for (const json& ch : a["channels"]) {
            const json& smp = a["samplers"][ch["sampler"].get<size_t>()];
            REQUIRE(smp.value("interpolation", std::string("LINEAR")) == "LINEAR");
            int c = 0;
            const std::vector<double> times = read(smp["input"]), values = read(smp["output"], &c);
            size_t k = 0;
            while (k + 1 < times.size() && times[k + 1] <= t) ++k;
            const size_t k1 = std::min(k + 1, times.size() - 1);
            const double u = t <= times[0] || k1 == k ? 0.0 : (t - times[k]) / (times[k1] - times[k]);
            const size_t node = ch["target"]["node"];
            const std::string path = ch["target"]["path"];
            const double* v0 = &values[k * size_t(c)];
            const double* v1 = &values[k1 * size_t(c)];
            if (path == "rotation") {
                R[node] = slerp_shortest(glm::normalize(glm::dquat(v0[3], v0[0], v0[1], v0[2])),
                                         glm::normalize(glm::dquat(v1[3], v1[0], v1[1], v1[2])), u);
            } else {
                const glm::dvec3 x = glm::dvec3(v0[0], v0[1], v0[2]) * (1 - u) + glm::dvec3(v1[0], v1[1], v1[2]) * u;
                (path == "translation" ? T[node] : S[node]) = x;
            }
        }
        std::vector<glm::dmat4> local(nodes.size());
        std::vector<int> parent(nodes.size(), -1);
        for (size_t i = 0; i < nodes.size(); ++i) {
            const json& n = nodes[i];
            if (n.contains("matrix")) {
                std::vector<double> m = n["matrix"];
                local[i] = glm::make_mat4(m.data());
            } else {
                local[i] = glm::translate(glm::dmat4(1), T[i]) * glm::mat4_cast(R[i]) * glm::scale(glm::dmat4(1), S[i]);
            }
            for (const json& c : n.value("children", json::array())) parent[c.get<size_t>()] = int(i);
        }
        std::vector<glm::dmat4> world(nodes.size());
        for (size_t i = 0; i < nodes.size(); ++i) {
            glm::dmat4 m = local[i];
            for (int p = parent[i]; p >= 0; p = parent[size_t(p)]) m = local[size_t(p)] * m;
            world[i] = m;
        }
        return world;
    }

    // Mesh 0 primitive 0 skinned by skin 0 at the pose: positions, and normals where it has them.
    void skin(int anim, double t, std::vector<glm::dvec3>& positions, std::vector<glm::dvec3>& normals) const {
        const std::vector<glm::dmat4> world = globals(anim, t);
        const json& skin = doc["skins"][0];
        const std::vector<double> ibm = read(skin["inverseBindMatrices"]);
        std::vector<glm::dmat4> joint;
        for (size_t j = 0; j < skin["joints"].size(); ++j)
            joint.push_back(world[skin["joints"][j].get<size_t>()] * glm::make_mat4(&ibm[16 * j]));
        const json& attr = doc["meshes"][0]["primitives"][0]["attributes"];
        const std::vector<double> p = read(attr["POSITION"]), jn = read(attr["JOINTS_0"]), w = read(attr["WEIGHTS_0"]);
        const std::vector<double> n = attr.contains("NORMAL") ? read(attr["NORMAL"]) : std::vector<double>();
        positions.clear();
        normals.clear();
        for (size_t v = 0; v < p.size() / 3; ++v) {
            glm::dmat4 m(0.0);
            const double sum = w[4 * v] + w[4 * v + 1] + w[4 * v + 2] + w[4 * v + 3];
            for (size_t k = 0; k < 4; ++k) m += (w[4 * v + k] / sum) * joint[size_t(jn[4 * v + k])];
            positions.push_back(glm::dvec3(m * glm::dvec4(p[3 * v], p[3 * v + 1], p[3 * v + 2], 1.0)));
            if (!n.empty())
                normals.push_back(glm::normalize(glm::transpose(glm::inverse(glm::dmat3(m))) *
                                                 glm::dvec3(n[3 * v], n[3 * v + 1], n[3 * v + 2])));
        }
    }
};

// The largest distance between the posed vertices and the double implementation's, over the
// animation's duration at `steps` + 1 times; `extent` gets the largest coordinate magnitude.
double pose_error(const std::string& relative, int anim, int steps, double* extent, double* normal_error) {
    const std::string path = wc::test::shared_path(relative);
    wc::Scene scene = wc::load_gltf(path);
    const DoubleGltf ref(path);
    const json& prim = ref.doc["meshes"][0]["primitives"][0];
    const std::vector<double> idx = prim.contains("indices") ? ref.read(prim["indices"]) : std::vector<double>();
    const wc::Mesh& mesh = scene.meshes[0];
    REQUIRE(mesh.skin == 0);
    double err = 0.0;
    *extent = 0.0;
    *normal_error = 0.0;
    for (int i = 0; i <= steps; ++i) {
        const double t = scene.animations[size_t(anim)].duration() * double(i) / double(steps);
        wc::pose_scene(scene, anim, t);
        std::vector<glm::dvec3> p, n;
        ref.skin(anim, t, p, n);
        for (size_t v = 0; v < mesh.posed_positions.size(); ++v) {
            // Flat-shaded meshes were unwelded: corner v is file vertex indices[v] (v without indices).
            const size_t f = mesh.normals_computed && !idx.empty() ? size_t(idx[v]) : v;
            err = std::max(err, glm::length(glm::dvec3(mesh.posed_positions[v]) - p[f]));
            *extent = std::max({*extent, std::abs(p[f].x), std::abs(p[f].y), std::abs(p[f].z)});
            if (!n.empty())
                *normal_error = std::max(*normal_error, glm::length(glm::dvec3(mesh.posed_normals[v]) - n[f]));
        }
    }
    return err;
}

}  // namespace

TEST_CASE("posing: CesiumMan and Fox against a double-precision glTF skinning over their animations",
          "[scene][animation][assets]") {
    double extent = 0.0, normal_error = 0.0;
    const double cesium = pose_error("assets/CesiumMan/CesiumMan.gltf", 0, 8, &extent, &normal_error);
    WARN("CesiumMan: largest position error " << cesium << " (extent " << extent << "), normal " << normal_error);
    CHECK(cesium <= 1e-5);
    CHECK(normal_error <= 1e-5);
    for (int anim : {0, 1, 2}) {
        const double fox = pose_error("assets/Fox/Fox.gltf", anim, 6, &extent, &normal_error);
        WARN("Fox animation " << anim << ": largest position error " << fox << " (extent " << extent << ")");
        // Fox is modelled in centimetres (coordinates up to ~100): 1e-5 of a unit is below one
        // float ulp there, so the bound is 1e-5 relative to its extent.
        CHECK(fox <= 1e-5 * std::max(1.0, extent));
    }
}

namespace {

// A wet quad skinned to one joint that an animation moves by (0.5, 0, 0) over a second, with
// the camera a child of that joint: both move together, so every pixel sees the same point of
// the cloth at every pose.
std::string write_moving_quad(const fs::path& dir) {
    const std::vector<float> floats = {-1, -1, 0, 1,    -1, 0, 1, 1, 0, -1, 1, 0,              // POSITION
                                       0,  0,  1, 0,    0,  1, 0, 0, 1, 0,  0, 1,              // NORMAL
                                       0,  0,  1, 0,    1,  1, 0, 1,                           // TEXCOORD_0
                                       1,  0,  0, 0,    1,  0, 0, 0, 1, 0,  0, 0, 1, 0, 0, 0,  // WEIGHTS_0
                                       0,  1,                                                  // times
                                       0,  0,  0, 0.5f, 0,  0};                                // translations
    const std::vector<uint8_t> joints(16, 0);
    const std::vector<uint16_t> indices = {0, 1, 2, 0, 2, 3};
    std::vector<unsigned char> bin(floats.size() * 4 + 16 + 12);
    std::memcpy(bin.data(), floats.data(), floats.size() * 4);
    std::memcpy(bin.data() + floats.size() * 4, joints.data(), 16);
    std::memcpy(bin.data() + floats.size() * 4 + 16, indices.data(), 12);
    const auto view = [](size_t offset, size_t length) {
        return json{{"buffer", 0}, {"byteOffset", offset}, {"byteLength", length}};
    };
    const auto acc = [](int v, int ct, int count, const char* type) {
        return json{{"bufferView", v}, {"componentType", ct}, {"count", count}, {"type", type}};
    };
    json doc = {
        {"asset", {{"version", "2.0"}}},
        {"buffers", {{{"uri", "quad.bin"}, {"byteLength", bin.size()}}}},
        {"bufferViews",
         {view(0, 48), view(48, 48), view(96, 32), view(128, 64), view(192, 8), view(200, 24), view(224, 16),
          view(240, 12)}},
        {"accessors",
         {acc(0, 5126, 4, "VEC3"), acc(1, 5126, 4, "VEC3"), acc(2, 5126, 4, "VEC2"), acc(3, 5126, 4, "VEC4"),
          acc(4, 5126, 2, "SCALAR"), acc(5, 5126, 2, "VEC3"), acc(6, 5121, 4, "VEC4"), acc(7, 5123, 6, "SCALAR")}},
        {"meshes",
         {{{"primitives",
            {{{"attributes", {{"POSITION", 0}, {"NORMAL", 1}, {"TEXCOORD_0", 2}, {"WEIGHTS_0", 3}, {"JOINTS_0", 6}}},
              {"indices", 7},
              {"material", 0}}}}}}},
        {"materials", {{{"name", "cloth"}, {"extras", {{"wet_cloth", json::object()}}}}}},
        {"skins", {{{"joints", {1}}}}},
        {"cameras", {{{"type", "perspective"}, {"perspective", {{"yfov", 0.6}, {"znear", 0.1}}}}}},
        {"nodes", {{{"mesh", 0}, {"skin", 0}}, {{"children", {2}}}, {{"camera", 0}, {"translation", {0, 0, 2.5}}}}},
        {"animations",
         {{{"channels", {{{"sampler", 0}, {"target", {{"node", 1}, {"path", "translation"}}}}}},
           {"samplers", {{{"input", 4}, {"output", 5}}}}}}},
        {"scenes", {{{"nodes", {0, 1}}}}},
        {"scene", 0}};
    std::ofstream(dir / "quad.bin", std::ios::binary)
        .write(reinterpret_cast<const char*>(bin.data()), std::streamsize(bin.size()));
    std::ofstream(dir / "quad.gltf") << doc.dump();
    return (dir / "quad.gltf").string();
}

}  // namespace

TEST_CASE("posing: the wet mask stays on the cloth (bind-pose noise domain) at two animation times",
          "[scene][animation]") {
    wc::Scene s = wc::load_gltf(write_moving_quad(wc::test::temp_dir("moving-quad")));
    REQUIRE(s.camera.node == 2);
    wc::pose_scene(s, 0, 0.0);
    const wc::Frame a = wc::test::render(s, 96, 64, 0.4, 2, wc::ShadingMode::WetMask);
    const glm::vec3 at0 = s.meshes[0].posed_positions[0];
    wc::pose_scene(s, 0, 1.0);
    const wc::Frame b = wc::test::render(s, 96, 64, 0.4, 2, wc::ShadingMode::WetMask);
    REQUIRE(s.meshes[0].posed_positions[0].x == Approx(at0.x + 0.5f));  // the cloth did move
    // The mask has prints (wet and dry pixels), and they sit at the same pixels at both times;
    // a noise domain that moved with the world positions would shift them by 0.5 units.
    size_t wet = 0, dry = 0, differ = 0;
    REQUIRE(a.rgb.size() == b.rgb.size());
    for (size_t i = 0; i < a.rgb.size(); i += 3) {
        (a.rgb[i] > 0.0f ? wet : dry) += 1;
        if (std::abs(a.rgb[i + 1] - b.rgb[i + 1]) > 1e-4f || (a.rgb[i] > 0.0f) != (b.rgb[i] > 0.0f)) ++differ;
    }
    INFO("wet " << wet << " dry " << dry << " differing " << differ);
    REQUIRE(wet > 200);
    REQUIRE(dry > 200);
    REQUIRE(differ <= a.rgb.size() / 3 / 200);  // at most 0.5% (pixels on print edges may round differently)
}
