#include "perf/core_scaling.h"

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <functional>
#include <thread>
#include <vector>

namespace wc {
namespace {

using Clock = std::chrono::steady_clock;

// Results land here so the compiler cannot drop the kernels.
volatile uint64_t g_sink;

void latency_kernel() {
    double x = 1.0;
    for (int i = 0; i < 8000000; ++i) x = 1.0 / (x + 1.0);
    g_sink = uint64_t(x * 1e9);
}

void throughput_kernel() {
    uint64_t a = 1, b = 2, c = 3, d = 4, e = 5, f = 6;
    for (int i = 0; i < 200000000; ++i) {
        a += b, b += c, c += d, d += e, e += f, f += a;
        // Keeps the six values scalar and in registers: their adds fill the integer ports,
        // which a vectorized loop would not.
        __asm__ volatile("" : "+r"(a), "+r"(b), "+r"(c), "+r"(d), "+r"(e), "+r"(f));
    }
    g_sink = a ^ b ^ c ^ d ^ e ^ f;
}

void memory_kernel(std::vector<float>& buffer) {
    for (int pass = 0; pass < 40; ++pass) std::fill(buffer.begin(), buffer.end(), float(pass));
    g_sink = uint64_t(buffer[buffer.size() / 2]);
}

double ms_of(Clock::time_point start) {
    return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

double median(std::vector<double> v) {
    std::sort(v.begin(), v.end());
    return v[v.size() / 2];
}

}  // namespace

int run_bench_cores(int reps, FILE* out) {
    if (reps <= 0) {
        std::fprintf(out, "bench-cores: --reps must be positive\n");
        return 1;
    }
    // 12 MiB per thread, touched once before timing.
    std::vector<float> buffers[2] = {std::vector<float>(3u << 20, 0.0f), std::vector<float>(3u << 20, 0.0f)};
    struct Kernel {
        const char* name;
        void (*run)(std::vector<float>&);
    };
    const Kernel kernels[] = {{"latency", [](std::vector<float>&) { latency_kernel(); }},
                              {"throughput", [](std::vector<float>&) { throughput_kernel(); }},
                              {"memory", memory_kernel}};
    for (const Kernel& k : kernels) {
        std::vector<double> one, two;
        for (int r = 0; r < reps; ++r) {
            auto start = Clock::now();
            k.run(buffers[0]);
            one.push_back(ms_of(start));
            start = Clock::now();
            std::thread other(k.run, std::ref(buffers[1]));
            k.run(buffers[0]);
            other.join();
            two.push_back(ms_of(start));
        }
        const double a = median(one), b = median(two);
        std::fprintf(out, "kernel=%s one_thread_ms=%.2f two_threads_ms=%.2f scaling=%.2f\n", k.name, a, b, 2.0 * a / b);
    }
    return 0;
}

}  // namespace wc
