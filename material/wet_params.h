// The wet-cloth material's parameters, named as in the paper and the spec
// (../shared/spec/wet-material.md) and as in glTF `material.extras.wet_cloth`.
#pragma once

#include <glm/vec3.hpp>

#include <string>
#include <string_view>
#include <vector>

namespace wc {

struct WetParams {
    float mask_frequency = 24.0f;                // F_m (spec 2.1)
    int mask_octaves = 2;                        // O (spec 2.1)
    float mask_gain = 0.5f;                      // g (spec 2.1)
    float anim_frequency = 3.0f;                 // F_a, per metre (spec 2.2)
    glm::vec3 drift{0.3f, 0.2f, 0.1f};           // s = (s0, s1, s2) (paper 2.2)
    float f = 2.0f;                              // start-time spread exponent (paper 2.2)
    glm::vec3 dark_color{0.02f, 0.02f, 0.025f};  // A (paper 2.3.1)
    float beta = 0.6f;                           // mixing ratio of A (paper 2.3.1)
    float roughness_dry = 0.9f;                  // J (paper 2.3.2)
    float roughness_wet = 0.15f;                 // K (paper 2.3.2)
    float specular_dry = 0.3f;                   // Y (paper 2.3.2)
    float specular_wet = 1.0f;                   // Z (paper 2.3.2)
    float k_d = 1.0f;                            // Lambert weight (spec 2.3)
    float k_s = 1.0f;                            // Cook-Torrance weight (spec 2.3)
};

// Documented limits of each parameter (README "Material parameters"). Values outside them
// are refused, not clamped, so a typo never renders silently wrong.
inline constexpr int kMaxMaskOctaves = 8;
inline constexpr float kMaxFrequency = 1.0e4f;

// Names accepted by set_wet_param, in the order of the glTF extras (plus "time", which is a
// per-scene value and handled by the caller).
const std::vector<std::string_view>& wet_param_names();

// Sets one parameter from text ("24", "0.3,0.2,0.1"). Returns an empty string on success or a
// one-line description of the problem (unknown name, not a number, NaN, out of range).
std::string set_wet_param(WetParams& params, std::string_view name, std::string_view value);

// Checks every field of `params` against its range; empty string when valid.
std::string validate_wet_params(const WetParams& params);

}  // namespace wc
