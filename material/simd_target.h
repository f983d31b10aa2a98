// The SIMD targets of the material's kernels (and the engine's tile kernels): which ones this
// build compiled and this CPU runs, and forcing one for tests and device models. Every kernel
// module is compiled once per target (Highway foreach_target) with the same target list:
// HWY_WANT_AVX3_DL is set once, by CMake, for every SIMD module.
#pragma once

#include <cstdint>
#include <string_view>
#include <vector>

namespace wc {

// One instruction-set target compiled into these kernels and runnable on this CPU.
struct SimdTarget {
    int64_t id = 0;         // Highway target bit (HWY_AVX3_DL, HWY_SSE4, ...)
    const char* name = "";  // "AVX3_DL", "AVX3", "AVX2", "SSE4", "SSSE3", "SCALAR", ...
    int vector_bits = 0;    // width of a float vector: 512, 256, 128; 32 for SCALAR
};

// The targets this build has and this CPU runs, best first (what dispatch would pick first).
// Not affected by an active ScopedSimdTarget.
const std::vector<SimdTarget>& supported_simd_targets();

// The target the kernels dispatch to now (the best one, or the one a ScopedSimdTarget forces).
SimdTarget active_simd_target();

// The supported target with this name (case-sensitive, as in SimdTarget::name), or null.
const SimdTarget* find_simd_target(std::string_view name);

// The best supported target whose vectors are at most max_bits wide (for a 128-bit device
// model: best_simd_target_up_to(128)); the SCALAR fallback if none is.
SimdTarget best_simd_target_up_to(int max_bits);

// Forces dispatch to one supported target for the object's lifetime, then restores what was
// in force before (scopes nest). It wraps hwy::SetSupportedTargetsForTest, which is
// process-wide: it redirects every Highway kernel of the process (engine's included; a module
// not compiled for the forced target, e.g. one without HWY_WANT_AVX3_DL under AVX3_DL, runs
// its SCALAR code meanwhile), and it must not run while another thread is inside a dispatched
// kernel. For tests, benchmarks and device models, not for production threads.
class ScopedSimdTarget {
public:
    explicit ScopedSimdTarget(const SimdTarget& target);
    ~ScopedSimdTarget();
    ScopedSimdTarget(const ScopedSimdTarget&) = delete;
    ScopedSimdTarget& operator=(const ScopedSimdTarget&) = delete;

private:
    int64_t previous_;
};

}  // namespace wc
