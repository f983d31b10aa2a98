// Helpers shared by the material tests that compare SIMD kernels with their scalar references.
#pragma once

#include "wetcloth/material/noise_simd.h"
#include "wetcloth/material/shade.h"

#include <catch2/catch.hpp>

#include <cmath>
#include <random>

namespace wc::test {

// Runs fn once per SIMD target this build has and this CPU runs, dispatch forced to it.
template <class Fn>
void for_each_target(Fn&& fn) {
    for (const wc::SimdTarget& t : wc::supported_simd_targets()) {
        const wc::ScopedSimdTarget scope(t);
        INFO("target " << t.name);
        fn();
    }
}

// `count` directional lights with fixed pseudo-random directions (mostly from above) and
// irradiances, plus a sky-like ambient: the same lights for every call.
inline wc::AnalyticLighting random_lights(int count) {
    wc::AnalyticLighting lighting;
    lighting.light_count = count;
    std::mt19937 rng(99);
    std::uniform_real_distribution<float> d(-1.0f, 1.0f), e(0.0f, 3.0f);
    for (int i = 0; i < wc::kMaxDirectionalLights; ++i) {
        glm::vec3 l(d(rng), d(rng) + 0.7f, d(rng));
        l /= std::sqrt(l.x * l.x + l.y * l.y + l.z * l.z);
        lighting.to_light[i] = l;
        lighting.irradiance[i] = glm::vec3(e(rng), e(rng), e(rng));
    }
    lighting.ambient_radiance = glm::vec3(0.18f, 0.20f, 0.24f);
    return lighting;
}

}  // namespace wc::test
