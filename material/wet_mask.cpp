// The rainprint mask D and M (paper 2.1, spec 2.1) and the threshold w_P(t) (paper 2.2,
// spec 2.2), float references and double twins for tests.
#include "wetcloth/material/wet_mask.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "wetcloth/material/noise.h"

namespace wc {

WetFrame make_wet_frame(const WetParams& params, double t) {
    WetFrame frame;
    // t beyond float's range (eval accepts any finite t) saturates: w = (t + moving) - static
    // stays finite and above 1, so M = 1 - D as for every t > 1.
    frame.time = static_cast<float>(std::min(t, static_cast<double>(std::numeric_limits<float>::max())));
    const double drift[3] = {params.drift.x, params.drift.y, params.drift.z};
    for (int i = 0; i < 3; ++i) {
        // F_a s_i t in double: in float it would keep only ~7 digits, and t is unbounded.
        const LatticeSplit split = split_lattice(static_cast<double>(params.anim_frequency) * drift[i] * t);
        frame.offset_i[i] = split.i;
        frame.offset_f[i] = split.frac;
    }
    return frame;
}

// Spec 2.1: D = clamp(0.5 + 0.5 sum_{o<O} g^o noise3(F_m 2^o u, F_m 2^o v, 0), 0, 1).
float mask_D(const WetParams& params, glm::vec2 uv) {
    float sum = 0.0f;
    float amplitude = 1.0f;
    for (int o = 0; o < params.mask_octaves; ++o) {
        // F_m 2^o is exact in float (a power-of-two scale).
        const float frequency = params.mask_frequency * std::ldexp(1.0f, o);
        sum += amplitude * noise3(frequency * uv.x, frequency * uv.y, 0.0f);
        amplitude *= params.mask_gain;
    }
    return std::clamp(0.5f + 0.5f * sum, 0.0f, 1.0f);
}

double mask_D_double(const WetParams& params, double u, double v) {
    double sum = 0.0;
    double amplitude = 1.0;
    for (int o = 0; o < params.mask_octaves; ++o) {
        const double frequency = static_cast<double>(params.mask_frequency) * std::ldexp(1.0, o);
        sum += amplitude * noise3_double(frequency * u, frequency * v, 0.0);
        amplitude *= static_cast<double>(params.mask_gain);
    }
    return std::clamp(0.5 + 0.5 * sum, 0.0, 1.0);
}

// Paper 2.2 first bracket: n01(F_a p + F_a s t), the time offset F_a s t taken from the frame
// as lattice part + fraction, so F_a p + fraction stays small and accurate in float.
float moving_term(const WetParams& params, const WetFrame& frame, glm::vec3 p) {
    const float fa = params.anim_frequency;
    return n01(noise3_lattice(frame.offset_i[0], frame.offset_i[1], frame.offset_i[2], fa * p.x + frame.offset_f[0],
                              fa * p.y + frame.offset_f[1], fa * p.z + frame.offset_f[2]));
}

double moving_term_double(const WetParams& params, double t, double px, double py, double pz) {
    const double fa = params.anim_frequency;
    return n01_double(noise3_double(fa * px + fa * static_cast<double>(params.drift.x) * t,
                                    fa * py + fa * static_cast<double>(params.drift.y) * t,
                                    fa * pz + fa * static_cast<double>(params.drift.z) * t));
}

// Paper 2.2 second bracket: n01(F_a p)^f. n01 is never negative, so any f >= 0 (the range
// validate_wet_params enforces) is defined; pow(0, 0) = 1 as in C.
float static_term(const WetParams& params, glm::vec3 p) {
    const float fa = params.anim_frequency;
    return std::pow(n01(noise3(fa * p.x, fa * p.y, fa * p.z)), params.f);
}

double static_term_double(const WetParams& params, double px, double py, double pz) {
    const double fa = params.anim_frequency;
    return std::pow(n01_double(noise3_double(fa * px, fa * py, fa * pz)), static_cast<double>(params.f));
}

// Paper 2.2: w_P(t) = (t + moving) - static.
float mask_threshold(float t, float moving, float static_value) { return (t + moving) - static_value; }

// Paper 2.1: M = 1 - D where 0 <= D <= w, else 0.
float mask_M(float D, float w) { return (D >= 0.0f && D <= w) ? 1.0f - D : 0.0f; }

double mask_M_double(double D, double w) { return (D >= 0.0 && D <= w) ? 1.0 - D : 0.0; }

// Box filter of the step D <= w over a footprint of width fw in D (the linearized D over the
// pixel), the fraction of it that is wet: clamp((w - D) / fw + 0.5, 0, 1).
float mask_M_filtered(float D, float fw, float w) {
    if (!(fw > 0.0f && fw <= std::numeric_limits<float>::max())) return mask_M(D, w);
    const float x = (w - D) / fw + 0.5f;
    const float coverage = x >= 1.0f ? 1.0f : (x > 0.0f ? x : 0.0f);  // NaN gives 0
    return D >= 0.0f ? (1.0f - D) * coverage : 0.0f;
}

// fw from forward differences of D along the pixel's uv derivatives; w's gradient left out.
float mask_M_filtered(const WetParams& params, glm::vec2 uv, glm::vec2 duv_dx, glm::vec2 duv_dy, float w) {
    const float D = mask_D(params, uv);
    const float ux = uv.x + duv_dx.x, vx = uv.y + duv_dx.y;
    const float uy = uv.x + duv_dy.x, vy = uv.y + duv_dy.y;
    float fw = 0.0f;
    if (std::isfinite(ux) && std::isfinite(vx) && std::isfinite(uy) && std::isfinite(vy)) {
        const float d_x = mask_D(params, glm::vec2(ux, vx));
        const float d_y = mask_D(params, glm::vec2(uy, vy));
        fw = std::fabs(d_x - D) + std::fabs(d_y - D);
    }
    return mask_M_filtered(D, fw, w);
}

// --- Batch references ------------------------------------------------------------------------

void mask_D_batch_reference(const WetParams& params, const float* u, const float* v, float* out, size_t n) {
    for (size_t k = 0; k < n; ++k) out[k] = mask_D(params, glm::vec2(u[k], v[k]));
}

void moving_term_batch_reference(const WetParams& params, const WetFrame& wf, const float* px, const float* py,
                                 const float* pz, float* out, size_t n) {
    for (size_t k = 0; k < n; ++k) out[k] = moving_term(params, wf, glm::vec3(px[k], py[k], pz[k]));
}

// w_P(t) = (t + moving) - static  (paper 2.2)
void mask_threshold_batch_reference(const WetParams& params, const WetFrame& wf, const float* px, const float* py,
                                    const float* pz, float* out, size_t n) {
    for (size_t k = 0; k < n; ++k) {
        const glm::vec3 p(px[k], py[k], pz[k]);
        out[k] = mask_threshold(wf.time, moving_term(params, wf, p), static_term(params, p));
    }
}

// M = mask_M(D(uv), w_P(t))  (paper 2.1-2.2)
void mask_M_batch_reference(const WetParams& params, const WetFrame& wf, const float* u, const float* v,
                            const float* px, const float* py, const float* pz, float* out, size_t n) {
    for (size_t k = 0; k < n; ++k) {
        const glm::vec3 p(px[k], py[k], pz[k]);
        const float w = mask_threshold(wf.time, moving_term(params, wf, p), static_term(params, p));
        out[k] = mask_M(mask_D(params, glm::vec2(u[k], v[k])), w);
    }
}

// M with the print edge filtered over the pixel footprint (wet_mask.h, spec 2.2's quality option)
void mask_M_filtered_batch_reference(const WetParams& params, const WetFrame& wf, const float* u, const float* v,
                                     const float* dudx, const float* dvdx, const float* dudy, const float* dvdy,
                                     const float* px, const float* py, const float* pz, float* out, size_t n) {
    for (size_t k = 0; k < n; ++k) {
        const glm::vec3 p(px[k], py[k], pz[k]);
        const float w = mask_threshold(wf.time, moving_term(params, wf, p), static_term(params, p));
        out[k] =
            mask_M_filtered(params, glm::vec2(u[k], v[k]), glm::vec2(dudx[k], dvdx[k]), glm::vec2(dudy[k], dvdy[k]), w);
    }
}

}  // namespace wc
