// The parallel-loop seam (engine/core/parallel.h) under whichever back end this build uses
// (oneTBB by default, std::thread in the tsan preset): every index once, nested loops,
// per-thread scratch, exceptions carried to the caller.
#include "engine/core/parallel.h"

#include <catch2/catch.hpp>

#include <atomic>
#include <cstdint>
#include <stdexcept>
#include <vector>

TEST_CASE("parallel: every index runs exactly once for 1 2 3 and 7 threads", "[parallel][threads]") {
    for (int threads : {1, 2, 3, 7}) {
        wc::ThreadArena arena(threads);
        REQUIRE(arena.threads() == threads);
        std::vector<std::atomic<int>> seen(1001);
        arena.execute([&] { wc::parallel_for(0, 1001, [&](int i) { seen[size_t(i)].fetch_add(1); }); });
        for (size_t i = 0; i < seen.size(); ++i) REQUIRE(seen[i].load() == 1);
    }
}

TEST_CASE("parallel: ranges cover the span once and are at most the grain long", "[parallel][threads]") {
    wc::ThreadArena arena(3);
    std::vector<std::atomic<int>> seen(1000);
    std::atomic<size_t> widest{0};
    arena.execute([&] {
        wc::parallel_for_ranges(5, 1000, 16, [&](size_t begin, size_t end) {
            size_t w = widest.load();
            while (end - begin > w && !widest.compare_exchange_weak(w, end - begin)) {
            }
            for (size_t i = begin; i < end; ++i) seen[i].fetch_add(1);
        });
    });
    for (size_t i = 0; i < seen.size(); ++i) REQUIRE(seen[i].load() == (i < 5 ? 0 : 1));
    REQUIRE(widest.load() >= 1);
    REQUIRE(widest.load() <= 16);
    wc::parallel_for_ranges(7, 7, 4, [&](size_t, size_t) { FAIL("an empty range runs no body"); });
}

TEST_CASE("parallel: nested loops run every inner index once", "[parallel][threads]") {
    wc::ThreadArena arena(2);
    std::vector<std::atomic<int>> seen(64 * 50);
    arena.execute([&] {
        wc::parallel_for(size_t(0), size_t(64), [&](size_t outer) {
            wc::parallel_for_ranges(0, 50, 8, [&](size_t b, size_t e) {
                for (size_t inner = b; inner < e; ++inner) seen[outer * 50 + inner].fetch_add(1);
            });
        });
    });
    for (size_t i = 0; i < seen.size(); ++i) REQUIRE(seen[i].load() == 1);
}

TEST_CASE("parallel: PerThread gives each thread its own item and visits them all", "[parallel][threads]") {
    wc::ThreadArena arena(4);
    wc::PerThread<uint64_t> sums;
    arena.execute([&] { wc::parallel_for(1, 10001, [&](int i) { sums.local() += uint64_t(i); }); });
    uint64_t total = 0;
    size_t items = 0;
    for (const uint64_t s : sums) total += s, ++items;
    REQUIRE(total == 10000ull * 10001ull / 2);
    REQUIRE(items >= 1);
    REQUIRE(items <= 4);
}

TEST_CASE("parallel: an exception thrown by a loop body reaches the caller", "[parallel][threads]") {
    wc::ThreadArena arena(3);
    REQUIRE_THROWS_AS(arena.execute([&] {
        wc::parallel_for(0, 100, [&](int i) {
            if (i == 37) throw std::runtime_error("body 37");
        });
    }),
                      std::runtime_error);
    // The arena still works afterwards.
    std::atomic<int> count{0};
    arena.execute([&] { wc::parallel_for(0, 10, [&](int) { ++count; }); });
    REQUIRE(count.load() == 10);
}
