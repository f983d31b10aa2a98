// The SIMD target list and forced dispatch (simd_target.h), asked of a module compiled for
// every target exactly as the kernel modules are.
#include "wetcloth/material/simd_target.h"

#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "wetcloth/material/simd_target.cpp"
#include <hwy/foreach_target.h>  // IWYU pragma: keep
#include <hwy/highway.h>

HWY_BEFORE_NAMESPACE();
namespace wc {
namespace HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

int64_t ActiveTarget() { return HWY_TARGET; }

int VectorBits() {
#if HWY_TARGET == HWY_SCALAR
    return 32;
#else
    return static_cast<int>(hn::Lanes(hn::ScalableTag<float>()) * 32);
#endif
}

}  // namespace HWY_NAMESPACE
}  // namespace wc
HWY_AFTER_NAMESPACE();

#if HWY_ONCE

namespace wc {

HWY_EXPORT(ActiveTarget);
HWY_EXPORT(VectorBits);

// --- Targets -------------------------------------------------------------------------------

namespace {

// The mask in force through hwy::SetSupportedTargetsForTest (0: none). Highway offers no
// getter, so ScopedSimdTarget keeps it here to restore nested scopes.
int64_t g_forced_targets = 0;

// What the dispatched code says about the target it runs on.
SimdTarget describe_active(int64_t id) {
    SimdTarget t;
    t.id = id;
    t.name = hwy::TargetName(id);
    t.vector_bits = HWY_DYNAMIC_DISPATCH(VectorBits)();
    return t;
}

// The same from the target's id alone, so that listing the targets never redirects the
// process's dispatch (the test "simd targets list ..." checks it against describe_active).
// Scalable targets (SVE, RVV) have no fixed width: those ask their code under a mock.
SimdTarget describe(int64_t id) {
    SimdTarget t;
    t.id = id;
    t.name = hwy::TargetName(id);
    switch (id) {
#if HWY_ARCH_X86
        case HWY_AVX3_DL: t.vector_bits = 512; return t;
        case HWY_AVX3: t.vector_bits = 512; return t;
        case HWY_AVX2: t.vector_bits = 256; return t;
        case HWY_SSE4:
        case HWY_SSSE3: t.vector_bits = 128; return t;
#endif
#if HWY_ARCH_ARM
        case HWY_NEON: t.vector_bits = 128; return t;
#endif
        case HWY_EMU128: t.vector_bits = 128; return t;
        case HWY_SCALAR: t.vector_bits = 32; return t;
        default: {
            hwy::SetSupportedTargetsForTest(id);
            const SimdTarget d = describe_active(id);
            hwy::SetSupportedTargetsForTest(g_forced_targets);
            return d;
        }
    }
}

}  // namespace

const std::vector<SimdTarget>& supported_simd_targets() {
    static const std::vector<SimdTarget> targets = [] {
        std::vector<SimdTarget> list;
        // hwy::SupportedTargets() honours a mock: ask with none in force, then put it back.
        const bool mocked = g_forced_targets != 0;
        if (mocked) hwy::SetSupportedTargetsForTest(0);
        const int64_t mask = hwy::SupportedTargets() & HWY_TARGETS;
        if (mocked) hwy::SetSupportedTargetsForTest(g_forced_targets);
        for (int64_t rest = mask; rest != 0; rest &= rest - 1)
            list.push_back(describe(rest & -rest));  // lowest bit first: the best target first
        return list;
    }();
    return targets;
}

SimdTarget active_simd_target() { return describe_active(HWY_DYNAMIC_DISPATCH(ActiveTarget)()); }

const SimdTarget* find_simd_target(std::string_view name) {
    for (const SimdTarget& t : supported_simd_targets())
        if (name == t.name) return &t;
    return nullptr;
}

SimdTarget best_simd_target_up_to(int max_bits) {
    const std::vector<SimdTarget>& all = supported_simd_targets();
    for (const SimdTarget& t : all)
        if (t.vector_bits <= max_bits) return t;
    return all.back();
}

ScopedSimdTarget::ScopedSimdTarget(const SimdTarget& target) : previous_(g_forced_targets) {
    supported_simd_targets();  // list the targets before any mock narrows them
    g_forced_targets = target.id;
    hwy::SetSupportedTargetsForTest(target.id);
}

ScopedSimdTarget::~ScopedSimdTarget() {
    g_forced_targets = previous_;
    hwy::SetSupportedTargetsForTest(previous_);
}

}  // namespace wc

#endif  // HWY_ONCE
