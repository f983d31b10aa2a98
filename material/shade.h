// Batch shading kernels: the interface the pipeline calls with structure-of-arrays batches of
// visible pixels. Scalar references here; SIMD versions replace the insides, not the interface.
#pragma once

#include "wetcloth/material/wet_mask.h"
#include "wetcloth/material/wet_params.h"

#include <glm/vec3.hpp>

#include <cstddef>

namespace wc {

inline constexpr int kMaxDirectionalLights = 8;

// The spec's "analytic" lighting: directional lights (irradiance E, unit direction to the
// light) plus constant ambient radiance L_a applied to the diffuse term only.
struct AnalyticLighting {
    int light_count = 0;
    glm::vec3 to_light[kMaxDirectionalLights];
    glm::vec3 irradiance[kMaxDirectionalLights];
    glm::vec3 ambient_radiance{0.0f};
};

// Quality options of the material (speed against error), each measurable; default: neither, today's bits.
struct ShadeQuality {
    // V_SmithGGXCorrelated_Fast instead of the exact V (brdf.h: within [1/sqrt(2), 1] of it).
    bool fast_smith = false;
    // The print edge box-filtered over the pixel footprint (wet_mask.h mask_M_filtered), from
    // the screen derivatives of uv in ShadeInputs; without them the hard step. Wet only.
    bool mask_filter = false;
};

// Inputs for n points, structure of arrays. Normals and view vectors need not be unit length.
struct ShadeInputs {
    size_t count = 0;
    const float *u = nullptr, *v = nullptr;                   // TEXCOORD_0 (mask uv)
    const float *px = nullptr, *py = nullptr, *pz = nullptr;  // object-space p (noise domain)
    const float *nx = nullptr, *ny = nullptr, *nz = nullptr;  // world-space normal
    const float *vx = nullptr, *vy = nullptr, *vz = nullptr;  // world-space vector to the viewer
    const float *br = nullptr, *bg = nullptr, *bb = nullptr;  // base colour B, linear
    // Optional: M per point, already computed (the profiler times the mask kernels apart);
    // the wet kernels then skip D and w_P(t). Null: computed here.
    const float* mask = nullptr;
    ShadeQuality quality;
    // Optional: the screen derivatives of uv per point (d(u, v)/dx, d(u, v)/dy, one pixel
    // step), used only with quality.mask_filter and only when all four are set.
    const float *dudx = nullptr, *dvdx = nullptr, *dudy = nullptr, *dvdy = nullptr;
};

// Outputs: linear outgoing radiance L_o (before exposure); mask may be null (M per point).
struct ShadeOutputs {
    float *r = nullptr, *g = nullptr, *b = nullptr;
    float* mask = nullptr;
    // Optional: the surface per point (C, perceptual R, S), for a lighting pass that follows
    // (probe mode). Either all five are set or none.
    float *cr = nullptr, *cg = nullptr, *cb = nullptr;
    float *roughness = nullptr, *specular = nullptr;
};

// Material of a point that is not wet: the same BRDF with its glTF roughness and S = 0.5.
struct DryParams {
    float roughness = 1.0f;
    float specular = 0.5f;
    float k_d = 1.0f;
    float k_s = 1.0f;
};

// Wet cloth, analytic mode: D (2.1), w_P(t) (2.2), M, C, R, S and the BRDF (2.3):
// L_o = sum_lights f(l, v) E max(n.l, 0) + L_a C. Honours in.quality (both options).
void shade_wet_batch_reference(const WetParams& params, const WetFrame& frame, const AnalyticLighting& lighting,
                               const ShadeInputs& in, const ShadeOutputs& out);

// Dry material, analytic mode: same lighting with C = B, R = roughness, S = specular.
// Honours in.quality.fast_smith (mask_filter has nothing to filter here).
void shade_dry_batch_reference(const DryParams& params, const AnalyticLighting& lighting, const ShadeInputs& in,
                               const ShadeOutputs& out);

}  // namespace wc
