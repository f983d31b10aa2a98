// Standalone runner of the noise benchmark: wetcloth_bench_noise [--points N]
#include <cstdio>
#include <cstdlib>
#include <cstring>

#include "perf/noise_bench.h"

int main(int argc, char** argv) {
    size_t points = 1000000;
    for (int i = 1; i < argc; ++i) {
        if (std::strcmp(argv[i], "--points") == 0 && i + 1 < argc) {
            char* end = nullptr;
            const unsigned long long n = std::strtoull(argv[++i], &end, 10);
            if (!end || *end != '\0' || n == 0) {
                std::fprintf(stderr, "--points needs a positive integer\n");
                return 2;
            }
            points = static_cast<size_t>(n);
        } else {
            std::fprintf(stderr, "usage: %s [--points N]\n", argv[0]);
            return 2;
        }
    }
    return wc::run_bench_noise(points, stdout);
}
