// SIMD noise kernels (noise_simd.h) against the scalar float reference (noise.h), on every
// target this CPU runs: bit-exact (== , so -0 and +0 count as equal, see noise_simd.h) on
// random points, lattice points, points 1e-3 from lattice planes, |x| up to 1e4, huge and
// non-finite coordinates, odd batch lengths and misaligned pointers; within 2e-6 of the
// double path.
#include <catch2/catch.hpp>

#include <string_view>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "wetcloth/material/noise.h"
#include "wetcloth/material/noise_simd.h"

namespace {

// Points as structure of arrays.
struct Points {
    std::vector<float> x, y, z;
    void add(float a, float b, float c) {
        x.push_back(a);
        y.push_back(b);
        z.push_back(c);
    }
    size_t size() const { return x.size(); }
};

Points random_points(uint32_t seed, size_t n, float lo, float hi) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> coord(lo, hi);
    Points p;
    for (size_t k = 0; k < n; ++k) {
        const float a = coord(rng), b = coord(rng), c = coord(rng);
        p.add(a, b, c);
    }
    return p;
}

// Lattice points, points 1e-3 (and 1 ulp) either side of lattice planes, huge and special values.
Points edge_points() {
    Points p;
    std::mt19937 rng(17);
    std::uniform_int_distribution<int> lattice(-300, 300);
    std::uniform_real_distribution<float> frac(0.0f, 1.0f);
    for (int k = 0; k < 3000; ++k) {
        const float a = float(lattice(rng)), b = float(lattice(rng)), c = float(lattice(rng));
        p.add(a, b, c);                              // lattice point
        p.add(a + 1e-3f, b - 1e-3f, c + frac(rng));  // near planes
        p.add(a - 1e-3f, b + frac(rng), c + 1e-3f);
        p.add(std::nextafter(a, -1e9f), std::nextafter(b, 1e9f), c);
        p.add(a + frac(rng), b + 1e-3f, c - 1e-3f);
    }
    const float nan = std::numeric_limits<float>::quiet_NaN();
    const float inf = std::numeric_limits<float>::infinity();
    const float specials[] = {0.0f,         -0.0f,   1e-40f,   -1e-40f,       1e-30f, -1e-7f,  0x1p24f, 0x1p24f + 2,
                              -0x1p24f - 6, 0x1p31f, -0x1p31f, 0x1p31f - 128, 3.0e9f, -3.0e9f, 1.0e30f, -3.0e38f,
                              255.999f,     256.0f,  -256.0f,  nan,           inf,    -inf};
    for (float s : specials)
        for (float t : {0.5f, -7.25f, 123.456f}) {
            p.add(s, t, 0.3f);
            p.add(t, s, -0.7f);
            p.add(0.9f, t, s);
            p.add(s, s, s);
        }
    return p;
}

// Runs fn once with each supported target forced.
template <class Fn>
void for_each_target(Fn&& fn) {
    for (const wc::SimdTarget& t : wc::supported_simd_targets()) {
        const wc::ScopedSimdTarget scope(t);
        INFO("target " << t.name);
        fn(t);
    }
}

// Index of the first k where simd[k] != ref[k] (== comparison), or -1.
long first_mismatch(const std::vector<float>& simd, const std::vector<float>& ref) {
    for (size_t k = 0; k < ref.size(); ++k)
        if (!(simd[k] == ref[k])) return long(k);
    return -1;
}

}  // namespace

TEST_CASE("simd targets list the best first and ScopedSimdTarget forces and restores", "[noise_simd]") {
    const auto& targets = wc::supported_simd_targets();
    REQUIRE(!targets.empty());
    CHECK(std::string(targets.back().name) == "SCALAR");
    for (const auto& t : targets) {
        INFO(t.name << " " << t.vector_bits << " bits");
        CHECK(t.vector_bits >= 32);
        // The list's description (from the target id) is what the target's own code reports.
        const wc::ScopedSimdTarget scope(t);
        const wc::SimdTarget active = wc::active_simd_target();
        CHECK(active.id == t.id);
        CHECK(active.vector_bits == t.vector_bits);
        // The noise module is compiled for the same targets: its code runs on the forced one.
        const std::string lookup = wc::noise_lookup_name();
        INFO("noise lookup: " << lookup);
        if (std::string(t.name) == "AVX3_DL")
            CHECK(lookup == "byte permutes in registers (vpermi2b)");
        else if (std::string(t.name) == "AVX3")
            CHECK(lookup == "word permutes in registers (vpermi2w)");
        else if (std::string(t.name) == "SCALAR")
            CHECK(lookup == "scalar hash from pair tables, scalar floats");
        else
            CHECK(lookup == "scalar hash from pair tables, vector floats");
    }
    CHECK(wc::active_simd_target().id == targets.front().id);
    {
        const wc::ScopedSimdTarget outer(targets.back());
        CHECK(wc::active_simd_target().id == targets.back().id);
        {
            const wc::ScopedSimdTarget inner(targets.front());
            CHECK(wc::active_simd_target().id == targets.front().id);
        }
        CHECK(wc::active_simd_target().id == targets.back().id);
    }
    CHECK(wc::active_simd_target().id == targets.front().id);
    CHECK(wc::find_simd_target("SCALAR") != nullptr);
    CHECK(wc::find_simd_target("no such target") == nullptr);
    const wc::SimdTarget narrow = wc::best_simd_target_up_to(128);
    CHECK(narrow.vector_bits <= 128);
    for (const auto& t : targets)
        if (t.vector_bits <= 128) {
            CHECK(narrow.id == t.id);  // the first (best) one that fits
            break;
        }
}

TEST_CASE("noise3_batch_simd is bit-exact to noise3 on random points on every target", "[noise_simd]") {
    const Points small = random_points(1, 20000, -256.0f, 256.0f);
    const Points large = random_points(2, 20000, -1.0e4f, 1.0e4f);
    const Points unit = random_points(3, 5000, 0.0f, 1.0f);
    for_each_target([&](const wc::SimdTarget&) {
        for (const Points* p : {&small, &large, &unit}) {
            std::vector<float> out(p->size(), -9.0f), ref(p->size());
            wc::noise3_batch_simd(p->x.data(), p->y.data(), p->z.data(), out.data(), p->size());
            for (size_t k = 0; k < p->size(); ++k) ref[k] = wc::noise3(p->x[k], p->y[k], p->z[k]);
            const long bad = first_mismatch(out, ref);
            INFO("first mismatch " << bad);
            if (bad >= 0)
                INFO("at (" << p->x[bad] << ", " << p->y[bad] << ", " << p->z[bad] << "): simd " << out[bad]
                            << " scalar " << ref[bad]);
            CHECK(bad == -1);
        }
    });
}

TEST_CASE("noise3_batch_simd is bit-exact at lattice points and near planes and huge or non-finite input",
          "[noise_simd]") {
    const Points p = edge_points();
    std::vector<float> ref(p.size());
    for (size_t k = 0; k < p.size(); ++k) ref[k] = wc::noise3(p.x[k], p.y[k], p.z[k]);
    for_each_target([&](const wc::SimdTarget&) {
        std::vector<float> out(p.size(), -9.0f);
        wc::noise3_batch_simd(p.x.data(), p.y.data(), p.z.data(), out.data(), p.size());
        const long bad = first_mismatch(out, ref);
        if (bad >= 0)
            INFO("at (" << p.x[bad] << ", " << p.y[bad] << ", " << p.z[bad] << "): simd " << out[bad] << " scalar "
                        << ref[bad]);
        CHECK(bad == -1);
    });
}

TEST_CASE("noise3_batch_simd handles odd batch lengths and misaligned pointers", "[noise_simd]") {
    const Points p = random_points(4, 1100, -300.0f, 300.0f);
    for_each_target([&](const wc::SimdTarget&) {
        for (size_t n : {0, 1, 3, 7, 15, 17, 31, 33, 1000})
            for (size_t shift : {0, 1, 3}) {
                INFO("n " << n << " shift " << shift);
                // Inputs and output start `shift` floats into their buffers; guards around out.
                const size_t guard = 5;
                std::vector<float> out(n + shift + 2 * guard, 777.0f);
                float* o = out.data() + guard + shift;
                wc::noise3_batch_simd(p.x.data() + shift, p.y.data() + shift, p.z.data() + shift, o, n);
                bool ok = true;
                for (size_t k = 0; k < n; ++k) ok &= o[k] == wc::noise3(p.x[k + shift], p.y[k + shift], p.z[k + shift]);
                CHECK(ok);
                for (size_t k = 0; k < guard + shift; ++k) CHECK(out[k] == 777.0f);
                for (size_t k = guard + shift + n; k < out.size(); ++k) CHECK(out[k] == 777.0f);
            }
    });
}

TEST_CASE("noise3_lattice_batch_simd is bit-exact to noise3_lattice for any offset", "[noise_simd]") {
    const Points p = random_points(5, 3001, -4.0f, 4.0f);
    const int32_t offsets[] = {0, 1, -1, 255, 256, -256, 1 << 30, 2147483647, -2147483647 - 1, 123456789};
    for_each_target([&](const wc::SimdTarget&) {
        for (int32_t i : offsets) {
            const int32_t iy = i ^ 0x5a5a, iz = -(i / 3);
            INFO("offset " << i << " " << iy << " " << iz);
            std::vector<float> out(p.size()), ref(p.size());
            wc::noise3_lattice_batch_simd(i, iy, iz, p.x.data(), p.y.data(), p.z.data(), out.data(), p.size());
            for (size_t k = 0; k < p.size(); ++k) ref[k] = wc::noise3_lattice(i, iy, iz, p.x[k], p.y[k], p.z[k]);
            CHECK(first_mismatch(out, ref) == -1);
        }
    });
}

TEST_CASE("noise2_slice_simd is bit-exact to noise3 at z = 0", "[noise_simd]") {
    Points p = random_points(6, 20000, -1.0e4f, 1.0e4f);
    const Points e = edge_points();
    p.x.insert(p.x.end(), e.x.begin(), e.x.end());
    p.y.insert(p.y.end(), e.y.begin(), e.y.end());
    std::vector<float> ref(p.size());
    for (size_t k = 0; k < p.size(); ++k) ref[k] = wc::noise3(p.x[k], p.y[k], 0.0f);
    for_each_target([&](const wc::SimdTarget&) {
        for (size_t n : {size_t(0), size_t(1), size_t(17), size_t(33), p.size() - 1}) {
            INFO("n " << n);
            std::vector<float> out(n + 1, 555.0f);
            wc::noise2_slice_simd(p.x.data() + 1, p.y.data() + 1, out.data(), n);
            std::vector<float> expect(ref.begin() + 1, ref.begin() + 1 + n);
            expect.push_back(555.0f);
            CHECK(first_mismatch(out, expect) == -1);
        }
    });
}

TEST_CASE("noise3_batch_simd in float stays within 2e-6 of noise3_double", "[noise_simd]") {
    Points p = random_points(7, 20000, -256.0f, 256.0f);
    const Points large = random_points(8, 20000, -1.0e4f, 1.0e4f);
    std::mt19937 rng(9);
    std::uniform_int_distribution<int> lattice(-256, 255);
    for (int k = 0; k < 20000; ++k) {
        const float o = (k % 2) ? 1e-3f : -1e-3f;
        p.add(float(lattice(rng)) + o, float(lattice(rng)) - o, float(lattice(rng)) + o);
    }
    for_each_target([&](const wc::SimdTarget&) {
        for (const Points* q : {static_cast<const Points*>(&p), &large}) {
            std::vector<float> out(q->size());
            wc::noise3_batch_simd(q->x.data(), q->y.data(), q->z.data(), out.data(), q->size());
            double worst = 0.0;
            for (size_t k = 0; k < q->size(); ++k)
                worst = std::max(worst, std::fabs(double(out[k]) - wc::noise3_double(q->x[k], q->y[k], q->z[k])));
            INFO("max |simd - double| " << worst);
            CHECK(worst < 2e-6);
        }
    });
}

TEST_CASE("every target gives the same bits", "[noise_simd]") {
    const Points p = random_points(10, 4096, -1000.0f, 1000.0f);
    std::vector<uint32_t> first;
    for_each_target([&](const wc::SimdTarget&) {
        std::vector<float> out(p.size());
        wc::noise3_batch_simd(p.x.data(), p.y.data(), p.z.data(), out.data(), p.size());
        std::vector<uint32_t> bits(p.size());
        for (size_t k = 0; k < p.size(); ++k) {
            const float v = out[k] == 0.0f ? 0.0f : out[k];  // -0 and +0 alike
            std::memcpy(&bits[k], &v, 4);
        }
        if (first.empty()) first = bits;
        CHECK(bits == first);
    });
}

TEST_CASE("on AVX-512 targets noise3_batch_simd gives the reference's bits even for zeros", "[noise_simd]") {
    // The AVX-512 kernels compute the reference's gx x + gy y + gz z (as exact fused steps), so
    // even the sign of a zero result agrees; the other targets add only the two nonzero terms
    // and may give -0 for +0 (equal under ==, which the other tests use).
    const Points p = edge_points();
    std::vector<float> ref(p.size());
    for (size_t k = 0; k < p.size(); ++k) ref[k] = wc::noise3(p.x[k], p.y[k], p.z[k]);
    size_t zeros = 0;
    for (float v : ref) zeros += v == 0.0f;
    CHECK(zeros > 1000);  // lattice points and planes: many zero results to compare signs on
    for (const wc::SimdTarget& t : wc::supported_simd_targets()) {
        // AVX3 and AVX3_DL only: 512-bit SVE vectors run the generic path, with no such promise.
        if (std::string_view(t.name).rfind("AVX3", 0) != 0) continue;
        const wc::ScopedSimdTarget scope(t);
        INFO("target " << t.name);
        std::vector<float> out(p.size());
        wc::noise3_batch_simd(p.x.data(), p.y.data(), p.z.data(), out.data(), p.size());
        CHECK(std::memcmp(out.data(), ref.data(), ref.size() * sizeof(float)) == 0);
    }
}
