// The batch setup across triangles against the per-triangle setup, on every SIMD target this
// machine runs: the same triangles kept, and the same bits in every field.
#include "engine/raster/setup_kernels.h"
#include "tests/simd_targets.h"

#include <catch2/catch.hpp>

#include <cstring>
#include <random>
#include <vector>

namespace {

// Random screen vertices of every kind setup meets: a few pixels (the bench's cloth), large,
// at the guard band's reach, collinear or repeated (zero area), between pixel centres, off
// screen, both windings.
std::vector<wc::ScreenVertex> random_vertices(size_t triangles, unsigned seed) {
    std::mt19937 rng(seed);
    std::vector<wc::ScreenVertex> v(3 * triangles);
    auto coord = [&](int64_t centre, int64_t spread) {
        return centre + int64_t(rng() % uint32_t(2 * spread + 1)) - spread;
    };
    for (size_t t = 0; t < triangles; ++t) {
        const uint32_t kind = rng() % 6;
        const int64_t spread = kind == 0 ? 3 * 256 : kind == 1 ? 200 * 256 : kind == 2 ? (int64_t(1) << 23) : 100;
        const int64_t cx = coord(320 * 256, 400 * 256), cy = coord(180 * 256, 250 * 256);
        for (int i = 0; i < 3; ++i) {
            wc::ScreenVertex& s = v[3 * t + i];
            s.x = coord(cx, spread), s.y = coord(cy, spread);
            s.z = std::uniform_real_distribution<float>(-1.2f, 1.2f)(rng);
            s.inv_w = std::uniform_real_distribution<float>(0.01f, 3.0f)(rng);
        }
        if (kind == 4) v[3 * t + 2] = v[3 * t + (rng() % 2)];  // a repeated vertex
        if (kind == 5) {                                       // collinear
            v[3 * t + 2].x = 2 * v[3 * t + 1].x - v[3 * t].x;
            v[3 * t + 2].y = 2 * v[3 * t + 1].y - v[3 * t].y;
        }
    }
    return v;
}

bool same_setup(const wc::SetupTriangle& a, const wc::SetupTriangle& b) {
    auto same = [](const auto& x, const auto& y) { return std::memcmp(&x, &y, sizeof x) == 0; };
    return same(a.a, b.a) && same(a.b, b.b) && same(a.c, b.c) && a.min_x == b.min_x && a.min_y == b.min_y &&
           a.max_x == b.max_x && a.max_y == b.max_y && same(a.l1_0, b.l1_0) && same(a.l1_dx, b.l1_dx) &&
           same(a.l1_dy, b.l1_dy) && same(a.l2_0, b.l2_0) && same(a.l2_dx, b.l2_dx) && same(a.l2_dy, b.l2_dy) &&
           same(a.z0, b.z0) && same(a.z_dx, b.z_dx) && same(a.z_dy, b.z_dy) && same(a.inv_w, b.inv_w) &&
           same(a.source_bary, b.source_bary) && a.source == b.source && a.back_facing == b.back_facing &&
           a.clipped == b.clipped;
}

}  // namespace

TEST_CASE("batch setup keeps and sets up triangles as the per-triangle setup, on every target", "[raster][simd]") {
    const size_t triangles = 3000;
    const std::vector<wc::ScreenVertex> v = random_vertices(triangles, 17);
    for (auto [width, height] : {std::pair{640, 360}, std::pair{1, 1}, std::pair{8192, 8192}}) {
        INFO("viewport " << width << "x" << height);
        size_t kept_total = 0, culled_total = 0;
        for (size_t first = 0; first < triangles;) {
            wc::SetupBatch batch;
            batch.count = uint32_t(std::min<size_t>(1 + first % wc::kSetupBatch, triangles - first));  // 1..64
            for (uint32_t k = 0; k < batch.count; ++k) {
                for (int i = 0; i < 3; ++i) batch.v[k][i] = &v[3 * (first + k) + i];
                batch.cull_back[k] = (first + k) % 3 != 0;
                batch.source[k] = uint32_t(first + k);
            }
            std::vector<wc::SetupTriangle> expected(batch.count);
            std::vector<uint8_t> expected_kept(batch.count);
            wc::setup_projected_batch_reference(batch, width, height, expected.data(), expected_kept.data());
            wc::test::for_each_target([&](const char*) {
                INFO("triangles " << first << "..");
                std::vector<wc::SetupTriangle> got(batch.count);
                std::vector<uint8_t> got_kept(batch.count, 7);
                wc::setup_projected_batch_simd(batch, width, height, got.data(), got_kept.data());
                for (uint32_t k = 0; k < batch.count; ++k) {
                    REQUIRE(got_kept[k] == expected_kept[k]);
                    if (expected_kept[k]) REQUIRE(same_setup(got[k], expected[k]));
                }
            });
            for (uint32_t k = 0; k < batch.count; ++k) (expected_kept[k] ? kept_total : culled_total) += 1;
            first += batch.count;
        }
        // Both outcomes occur in numbers (back faces, zero areas, no pixel centre, off screen).
        REQUIRE(kept_total > 100);
        REQUIRE(culled_total > 100);
    }
}

TEST_CASE("streamed records equal memcpy's bytes on every target", "[raster][simd]") {
    constexpr size_t kMax = 4 * 192 + 100;
    alignas(wc::kRecordAlign) unsigned char src[kMax], expected[kMax + 64], got[kMax + 64];
    std::mt19937 rng(5);
    for (unsigned char& c : src) c = static_cast<unsigned char>(rng());
    // Whole records, one record, the tail of a vector (odd sizes), nothing; the byte past the
    // copy stays untouched.
    // Nothing to copy, to and from null pointers (an empty vector's data()): no access.
    wc::stream_records_reference(nullptr, nullptr, 0);
    wc::test::for_each_target([&](const char*) { wc::stream_records_simd(nullptr, nullptr, 0); });
    for (size_t bytes : {size_t(0), size_t(1), size_t(63), size_t(64), size_t(100), size_t(192), size_t(577), kMax}) {
        INFO("bytes " << bytes);
        std::memset(expected, 0xa5, sizeof expected);
        wc::stream_records_reference(expected, src, bytes);
        REQUIRE(std::memcmp(expected, src, bytes) == 0);
        REQUIRE(expected[bytes] == 0xa5);
        wc::test::for_each_target([&](const char*) {
            std::memset(got, 0xa5, sizeof got);
            wc::stream_records_simd(got, src, bytes);
            REQUIRE(std::memcmp(got, expected, bytes + 1) == 0);
        });
    }
}
