// The vertex kernel across vertices against its per-vertex reference, on every SIMD target this
// machine runs: the same bits in every output the pipeline reads.
#include "engine/raster/clip.h"
#include "engine/raster/vertex_kernels.h"
#include "tests/simd_targets.h"

#include <catch2/catch.hpp>

#include <glm/gtc/matrix_transform.hpp>

#include <cmath>
#include <cstring>
#include <limits>
#include <random>
#include <vector>

namespace {

template <class T>
bool same_bits(const T& a, const T& b) {
    return std::memcmp(&a, &b, sizeof a) == 0;
}

struct Vertices {
    std::vector<glm::vec3> positions, normals, object_positions;
    std::vector<glm::vec2> uvs;
};

// Vertices of every kind the stage meets: inside the view, beyond the guard band, behind the eye
// and on its plane, beyond far, huge, and with a NaN or Inf in one of the values it carries.
Vertices random_vertices(size_t n, unsigned seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> unit(-1.0f, 1.0f);
    const float inf = std::numeric_limits<float>::infinity(), nan = std::numeric_limits<float>::quiet_NaN();
    Vertices v;
    for (size_t k = 0; k < n; ++k) {
        const uint32_t kind = rng() % 8;
        const float spread = kind == 0 ? 1e4f : kind == 1 ? 60.0f : kind == 2 ? 1e30f : 3.0f;
        glm::vec3 p(unit(rng) * spread, unit(rng) * spread, unit(rng) * spread - (kind == 3 ? 0.0f : 4.0f));
        if (kind == 4) p = glm::vec3(unit(rng) * 1e-3f, unit(rng) * 1e-3f, 5.0f);  // at the eye's plane
        glm::vec3 n(unit(rng), unit(rng), unit(rng));
        glm::vec2 uv(unit(rng) * 4.0f, unit(rng) * 4.0f);
        glm::vec3 object = p * 0.5f;
        if (kind == 5) {  // one non-finite value somewhere
            const float bad = rng() % 2 ? nan : (rng() % 2 ? inf : -inf);
            switch (rng() % 4) {
                case 0: p[rng() % 3] = bad; break;
                case 1: n[rng() % 3] = bad; break;
                case 2: uv[rng() % 2] = bad; break;
                default: object[rng() % 3] = bad; break;
            }
        }
        v.positions.push_back(p);
        v.normals.push_back(n);
        v.uvs.push_back(uv);
        v.object_positions.push_back(object);
    }
    return v;
}

struct Outputs {
    std::vector<glm::vec4> clip;
    std::vector<wc::GatherVertex> gather;
    std::vector<wc::ScreenVertex> screen;
    std::vector<uint16_t> outcode;
    explicit Outputs(size_t n) : clip(n), gather(n), screen(n), outcode(n, 0xffff) {}
    wc::VertexStreams streams(const Vertices& v) {
        wc::VertexStreams s;
        s.positions = v.positions.data(), s.normals = v.normals.data(), s.uvs = v.uvs.data();
        s.object_positions = v.object_positions.data();
        s.clip = clip.data(), s.gather = gather.data(), s.screen = screen.data(), s.outcode = outcode.data();
        return s;
    }
};

}  // namespace

TEST_CASE("the vertex kernel gives its reference's bits on every target", "[raster][simd]") {
    const size_t n = 2000;
    const Vertices v = random_vertices(n, 29);
    wc::VertexTransform t;
    t.world =
        glm::rotate(glm::translate(glm::mat4(1.0f), glm::vec3(0.3f, -0.2f, 0.1f)), 0.7f, glm::vec3(0.2f, 1, 0.1f));
    t.world = glm::scale(t.world, glm::vec3(1.3f, 0.9f, 1.1f));
    const glm::mat4 view = glm::lookAt(glm::vec3(0.5f, 1.0f, 5.0f), glm::vec3(0.0f), glm::vec3(0, 1, 0));
    t.normal = glm::mat3(glm::transpose(glm::inverse(t.world)));
    t.guard_x = 4.0f, t.guard_y = 6.0f;
    for (auto [width, height, far] :
         {std::tuple{1280, 720, 100.0f}, std::tuple{1, 1, 10.0f}, std::tuple{8192, 4320, 1e4f}}) {
        INFO("viewport " << width << "x" << height);
        t.view_proj = glm::perspective(0.9f, float(width) / float(height), 0.1f, far) * view;
        t.width = width, t.height = height;
        // Every start and end offset against the vector width, so both the vector body and the
        // reference tail run at every alignment.
        for (size_t begin : {size_t(0), size_t(1), size_t(7)}) {
            const size_t end = n - begin;
            Outputs expected(n);
            wc::transform_vertices_reference(t, expected.streams(v), begin, end);
            size_t projected = 0, nonfinite = 0, clipped = 0;
            for (size_t k = begin; k < end; ++k) {
                projected += !(expected.outcode[k] & (wc::kClipBits | wc::kOutNonFinite));
                nonfinite += expected.outcode[k] == wc::kOutNonFinite;
                clipped += (expected.outcode[k] & wc::kClipBits) && expected.outcode[k] != wc::kOutNonFinite;
            }
            // Every outcome occurs in numbers.
            REQUIRE(projected > 100);
            REQUIRE(nonfinite > 50);
            REQUIRE(clipped > 100);
            wc::test::for_each_target([&](const char*) {
                Outputs got(n);
                wc::transform_vertices_simd(t, got.streams(v), begin, end);
                for (size_t k = 0; k < n; ++k) {
                    INFO("vertex " << k);
                    REQUIRE(got.outcode[k] == expected.outcode[k]);  // 0xffff outside [begin, end)
                    if (k < begin || k >= end) continue;
                    REQUIRE(same_bits(got.clip[k], expected.clip[k]));
                    REQUIRE(same_bits(got.gather[k], expected.gather[k]));
                    if (!(expected.outcode[k] & (wc::kClipBits | wc::kOutNonFinite)))
                        REQUIRE(same_bits(got.screen[k], expected.screen[k]));
                }
            });
        }
    }
}
