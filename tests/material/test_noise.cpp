// Perlin Improved Noise (spec "Noise"): reference values, the branch-free gradient, float
// against double, the integer lattice offset and the large-coordinate and non-finite guards.
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <set>
#include <vector>

#include "wetcloth/material/noise.h"

namespace {

// Perlin's published grad() (ImprovedNoise.java, 2002), branches and all: the reference the
// branch-free table must reproduce.
template <class Real>
Real published_grad(int hash, Real x, Real y, Real z) {
    const int h = hash & 15;
    const Real u = h < 8 ? x : y;
    const Real v = h < 4 ? y : (h == 12 || h == 14 ? x : z);
    return ((h & 1) == 0 ? u : -u) + ((h & 2) == 0 ? v : -v);
}

// Perlin's published noise() with his doubled 512-entry table, transcribed line by line.
template <class Real>
Real published_noise(Real x, Real y, Real z) {
    static const std::vector<int> p = [] {
        std::vector<int> table(512);
        for (int i = 0; i < 512; ++i) table[i] = wc::kPerlinPermutation[i & 255];
        return table;
    }();
    const auto fade = [](Real t) { return t * t * t * (t * (t * 6 - 15) + 10); };
    const auto lerp = [](Real t, Real a, Real b) { return a + t * (b - a); };
    const int X = static_cast<int>(std::floor(x)) & 255;
    const int Y = static_cast<int>(std::floor(y)) & 255;
    const int Z = static_cast<int>(std::floor(z)) & 255;
    x -= std::floor(x);
    y -= std::floor(y);
    z -= std::floor(z);
    const Real u = fade(x), v = fade(y), w = fade(z);
    const int A = p[X] + Y, AA = p[A] + Z, AB = p[A + 1] + Z;
    const int B = p[X + 1] + Y, BA = p[B] + Z, BB = p[B + 1] + Z;
    const auto g = [](int h, Real a, Real b, Real c) { return published_grad<Real>(h, a, b, c); };
    return lerp(w,
                lerp(v, lerp(u, g(p[AA], x, y, z), g(p[BA], x - 1, y, z)),
                     lerp(u, g(p[AB], x, y - 1, z), g(p[BB], x - 1, y - 1, z))),
                lerp(v, lerp(u, g(p[AA + 1], x, y, z - 1), g(p[BA + 1], x - 1, y, z - 1)),
                     lerp(u, g(p[AB + 1], x, y - 1, z - 1), g(p[BB + 1], x - 1, y - 1, z - 1))));
}

int corner_hash(int X, int Y, int Z) {
    const auto P = [](int i) { return static_cast<int>(wc::kPerlinPermutation[i & 255]); };
    return P(P(P(X) + Y) + Z);
}

}  // namespace

TEST_CASE("noise3 gives Perlin's published value at x=3.14 y=42 z=7", "[noise]") {
    const double reference = 0.13691995878400012;
    CHECK(std::fabs(wc::noise3_double(3.14, 42.0, 7.0) - reference) <= 1e-15);
    CHECK(std::fabs(wc::noise3(3.14f, 42.0f, 7.0f) - reference) <= 1e-6);
}

TEST_CASE("the permutation table is Perlin's", "[noise]") {
    std::set<int> seen(wc::kPerlinPermutation, wc::kPerlinPermutation + 256);
    CHECK(seen.size() == 256);
    CHECK(wc::kPerlinPermutation[0] == 151);
    CHECK(wc::kPerlinPermutation[1] == 160);
    CHECK(wc::kPerlinPermutation[2] == 137);
    CHECK(wc::kPerlinPermutation[255] == 180);
}

TEST_CASE("the branch-free gradient equals Perlin's grad for each of the 16 hashes", "[noise]") {
    // Near a lattice corner the noise is that corner's gradient term: the other corners enter
    // with weight fade(e) ~ 10 e^3. At (X + e, Y + 3e, Z + 9e), noise / e = grad(h, 1, 3, 9),
    // which tells the 12 gradients apart. e = 2^-14 keeps the points exact in float.
    std::set<int> hashes_done;
    const double e = 0x1p-14;
    for (int X = 0; X < 256 && hashes_done.size() < 16; ++X)
        for (int Y = 0; Y < 4; ++Y) {
            const int h = corner_hash(X, Y, 0) & 15;
            if (!hashes_done.insert(h).second) continue;
            INFO("hash " << h << " at corner (" << X << ", " << Y << ", 0)");
            const double expected = published_grad<double>(h, 1.0, 3.0, 9.0);
            CHECK(std::fabs(wc::noise3_double(X + e, Y + 3 * e, 9 * e) / e - expected) < 1e-3);
            CHECK(std::fabs(wc::noise3(float(X + e), float(Y + 3 * e), float(9 * e)) / e - expected) < 1e-3);
        }
    CHECK(hashes_done.size() == 16);
}

TEST_CASE("noise3 equals Perlin's published code exactly in float and double", "[noise]") {
    std::mt19937 rng(1234);
    std::uniform_real_distribution<double> coord(-256.0, 256.0);
    std::set<int> hashes;
    for (int k = 0; k < 20000; ++k) {
        const double x = coord(rng), y = coord(rng), z = coord(rng);
        hashes.insert(corner_hash(int(std::floor(x)) & 255, int(std::floor(y)) & 255, int(std::floor(z)) & 255) & 15);
        INFO("at (" << x << ", " << y << ", " << z << ")");
        REQUIRE(wc::noise3_double(x, y, z) == published_noise<double>(x, y, z));
        const float fx = float(x), fy = float(y), fz = float(z);
        REQUIRE(wc::noise3(fx, fy, fz) == published_noise<float>(fx, fy, fz));
    }
    CHECK(hashes.size() == 16);
}

TEST_CASE("noise3 is exactly 0 at lattice points", "[noise]") {
    for (int x = -300; x <= 300; x += 7)
        for (int y = -20; y <= 20; y += 3)
            for (int z : {-257, -1, 0, 1, 42, 256}) {
                INFO(x << ", " << y << ", " << z);
                REQUIRE(wc::noise3(float(x), float(y), float(z)) == 0.0f);
                REQUIRE(wc::noise3_double(x, y, z) == 0.0);
            }
}

TEST_CASE("float noise3 agrees with double noise3 within 2e-6", "[noise]") {
    std::mt19937 rng(99);
    const auto max_difference = [](const std::vector<float>& points) {
        double worst = 0.0;
        for (size_t k = 0; k + 2 < points.size(); k += 3) {
            const float x = points[k], y = points[k + 1], z = points[k + 2];
            worst = std::max(worst, std::fabs(double(wc::noise3(x, y, z)) - wc::noise3_double(x, y, z)));
        }
        return worst;
    };
    std::vector<float> random_points, near_planes, large;
    std::uniform_real_distribution<float> box(-256.0f, 256.0f);
    std::uniform_int_distribution<int> lattice(-256, 255);
    std::uniform_real_distribution<float> big(-1.0e4f, 1.0e4f);
    const float offsets[] = {-1e-3f, 1e-3f};
    for (int k = 0; k < 30000; ++k) random_points.push_back(box(rng));
    for (int k = 0; k < 30000; ++k) near_planes.push_back(float(lattice(rng)) + offsets[k % 2]);
    for (int k = 0; k < 30000; ++k) large.push_back(big(rng));
    const double worst_random = max_difference(random_points);
    const double worst_planes = max_difference(near_planes);
    const double worst_large = max_difference(large);
    INFO("max |float - double|: random " << worst_random << ", near planes " << worst_planes << ", |x| <= 1e4 "
                                         << worst_large);
    CHECK(worst_random < 2e-6);
    CHECK(worst_planes < 2e-6);
    CHECK(worst_large < 2e-6);
}

TEST_CASE("noise3 has period 256 on every axis", "[noise]") {
    std::mt19937 rng(7);
    // Multiples of 1/1024 keep x + 256 k exact in float, so the periodicity is exact too.
    std::uniform_int_distribution<int> steps(-256 * 1024, 256 * 1024 - 1);
    for (int k = 0; k < 2000; ++k) {
        const float x = steps(rng) / 1024.0f, y = steps(rng) / 1024.0f, z = steps(rng) / 1024.0f;
        const float n = wc::noise3(x, y, z);
        for (float shift : {256.0f, -256.0f, 512.0f, 4096.0f}) {
            REQUIRE(wc::noise3(x + shift, y, z) == n);
            REQUIRE(wc::noise3(x, y + shift, z) == n);
            REQUIRE(wc::noise3(x, y, z + shift) == n);
        }
        const double nd = wc::noise3_double(x, y, z);
        REQUIRE(wc::noise3_double(x + 256.0 * 1000, y - 256.0 * 3, z + 256.0 * 1e6) == nd);
    }
}

TEST_CASE("noise3_lattice with offset i and fraction f equals noise3_double at i + f", "[noise]") {
    std::mt19937 rng(5);
    std::uniform_real_distribution<float> frac(-4.0f, 4.0f);
    const int32_t bases[] = {
        0, 1, -1, 255, -256, 1 << 30, (1 << 30) + 77, -(1 << 30) - 5, 2147483647, -2147483647 - 1, 123456789, -98765};
    double worst = 0.0;
    for (int32_t i : bases)
        for (int k = 0; k < 500; ++k) {
            const float fx = frac(rng), fy = frac(rng), fz = frac(rng);
            const int32_t iy = i ^ 0x5a5a, iz = -(i / 2);
            const double expected = wc::noise3_double(double(i) + fx, double(iy) + fy, double(iz) + fz);
            worst = std::max(worst, std::fabs(double(wc::noise3_lattice(i, iy, iz, fx, fy, fz)) - expected));
        }
    INFO("max difference " << worst);
    CHECK(worst < 2e-6);
    // With a zero offset it is noise3 itself.
    CHECK(wc::noise3_lattice(0, 0, 0, 3.14f, 42.0f, 7.0f) == wc::noise3(3.14f, 42.0f, 7.0f));
    // An offset of 256 is a full period.
    CHECK(wc::noise3_lattice(256, -512, 1 << 20, 0.3f, 0.6f, 0.9f) == wc::noise3(0.3f, 0.6f, 0.9f));
}

TEST_CASE("split_lattice gives floor mod 256 and a float fraction below 1", "[noise]") {
    const auto check = [](double x, int32_t i, float frac) {
        const wc::LatticeSplit s = wc::split_lattice(x);
        INFO("x = " << x);
        CHECK(s.i == i);
        CHECK(s.frac == frac);
    };
    check(0.0, 0, 0.0f);
    check(1e6, 64, 0.0f);    // 1e6 = 3906 * 256 + 64
    check(-1e6, 192, 0.0f);  // -1e6 = -3907 * 256 + 192
    check(1e12, 0, 0.0f);    // 1e12 = 2^12 * 5^12
    check(1e12 + 0.5, 0, 0.5f);
    check(1e6 + 0.25, 64, 0.25f);
    check(-0.25, 255, 0.75f);
    check(257.5, 1, 0.5f);
    // Just below an integer the fraction rounds to 1.0f: it becomes the next lattice plane.
    check(std::nextafter(5.0, 0.0), 5, 0.0f);
    check(5.0 - 1e-9, 5, 0.0f);
    check(-1e-20, 0, 0.0f);
    check(std::nextafter(256.0, 0.0), 0, 0.0f);
    check(5.0 - 1e-6, 4, float((5.0 - 1e-6) - 4.0));
    // Beyond 2^63 no integer type holds floor(x); the split is still defined.
    check(0x1p70, 0, 0.0f);
    check(0x1p70 + 0x1p20 * 3, 0, 0.0f);
    check(-1e300, 0, 0.0f);
    check(std::numeric_limits<double>::quiet_NaN(), 0, 0.0f);
    check(std::numeric_limits<double>::infinity(), 0, 0.0f);

    std::mt19937 rng(11);
    std::uniform_real_distribution<double> coord(-1e9, 1e9);
    for (int k = 0; k < 10000; ++k) {
        const double x = coord(rng);
        const wc::LatticeSplit s = wc::split_lattice(x);
        REQUIRE(s.i >= 0);
        REQUIRE(s.i < 256);
        REQUIRE(s.frac >= 0.0f);
        REQUIRE(s.frac < 1.0f);
        double wrapped = std::fmod(x, 256.0);
        if (wrapped < 0) wrapped += 256.0;
        double d = std::fabs(s.i + double(s.frac) - wrapped);
        d = std::min(d, 256.0 - d);
        REQUIRE(d < 1e-6);
    }
}

TEST_CASE("noise3 of NaN or infinite or huge coordinates is defined", "[noise]") {
    const float nan = std::numeric_limits<float>::quiet_NaN();
    const float inf = std::numeric_limits<float>::infinity();
    CHECK(wc::noise3(nan, 0.5f, 0.5f) == 0.0f);
    CHECK(wc::noise3(0.5f, -inf, 0.5f) == 0.0f);
    CHECK(wc::noise3(0.5f, 0.5f, inf) == 0.0f);
    CHECK(wc::noise3_lattice(3, 4, 5, 0.5f, nan, 0.5f) == 0.0f);
    CHECK(wc::noise3_double(std::nan(""), 0.5, 0.5) == 0.0);
    CHECK(wc::noise3_double(0.5, 0.5, -HUGE_VAL) == 0.0);
    // Floats this large are integers: only floor(x) mod 256 counts, exactly as in double.
    for (float big : {3.0e9f, -3.0e9f, 0x1p24f + 2.0f, 1.0e30f, -3.0e38f}) {
        INFO("x = " << big);
        const float n = wc::noise3(big, 0.3f, 0.7f);
        CHECK(std::fabs(double(n) - wc::noise3_double(big, 0.3f, 0.7f)) < 2e-6);
        CHECK(n == wc::noise3(std::fmod(big, 256.0f), 0.3f, 0.7f));
    }
    CHECK(wc::noise3_double(1e300, 0.25, 0.5) == wc::noise3_double(0.0, 0.25, 0.5));
}

TEST_CASE("n01 clamps to the unit interval and noise3_batch_reference is noise3 per point", "[noise]") {
    CHECK(wc::n01(0.0f) == 0.5f);
    CHECK(wc::n01(1.0f) == 1.0f);
    CHECK(wc::n01(-1.0f) == 0.0f);
    CHECK(wc::n01(1.5f) == 1.0f);
    CHECK(wc::n01(-2.0f) == 0.0f);
    CHECK(wc::n01(0.5f) == 0.75f);
    CHECK(wc::n01_double(-0.5) == 0.25);
    CHECK(wc::n01_double(3.0) == 1.0);

    std::mt19937 rng(3);
    std::uniform_real_distribution<float> coord(-300.0f, 300.0f);
    for (size_t n : {size_t(0), size_t(1), size_t(5), size_t(64), size_t(1001)}) {
        std::vector<float> x(n), y(n), z(n), out(n, -7.0f);
        for (size_t k = 0; k < n; ++k) x[k] = coord(rng), y[k] = coord(rng), z[k] = coord(rng);
        wc::noise3_batch_reference(x.data(), y.data(), z.data(), out.data(), n);
        for (size_t k = 0; k < n; ++k) REQUIRE(out[k] == wc::noise3(x[k], y[k], z[k]));
    }
}
