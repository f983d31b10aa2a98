// The per-target loop of the engine's SIMD-against-reference tests.
#pragma once

#include <catch2/catch.hpp>
#include <hwy/targets.h>

#include <cstdint>
#include <vector>

namespace wc::test {

// Runs body(target name) once per SIMD target the CPU supports and this build compiled, with
// dispatch restricted to that target, then restores the normal dispatch.
template <class Body>
void for_each_target(Body body) {
    const std::vector<int64_t> targets = hwy::SupportedAndGeneratedTargets();
    REQUIRE(!targets.empty());
    for (int64_t target : targets) {
        hwy::SetSupportedTargetsForTest(target);
        INFO("target " << hwy::TargetName(target));
        body(hwy::TargetName(target));
    }
    hwy::SetSupportedTargetsForTest(0);
}

}  // namespace wc::test
