// SIMD batch shading (shade_simd.h): spec 2.1-2.3 with the "analytic" lighting, per target
// (Highway foreach_target). Every float operation is shade.cpp's and brdf.cpp's, in their
// order and grouping (dot products as (a.x b.x + a.y b.y) + a.z b.z, divisions and square
// roots correctly rounded, no contraction), so the lanes reproduce the scalar bits. Two
// details matter for that: the reference's std::fmax is glibc's fmaxf, which on x86-64 is
// maxss (x > y ? x : y, so NaN and -0 give y), exactly what Max(x, y) compiles to; and its
// clamps are selects, which lanes do with masks.
#include "wetcloth/material/shade_simd.h"

#include <algorithm>
#include <cfloat>
#include <cstring>

#include "wetcloth/material/brdf.h"
#include "wetcloth/material/noise_simd.h"

#ifndef WETCLOTH_SHADE_SIMD_JOB_
#define WETCLOTH_SHADE_SIMD_JOB_
namespace wc::shade_simd_detail {
// What shades a batch: the wet material (mask from the fused kernels, then the wet mix of
// paper 2.3.1-2.3.2) or the dry one (C = B, fixed R and S). Outside the per-target
// namespaces: every target's entry point takes this one type.
struct ShadeJob {
    const WetParams* wet = nullptr;  // null: dry
    const WetFrame* frame = nullptr;
    const DryParams* dry = nullptr;
};
}  // namespace wc::shade_simd_detail
#endif

#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "wetcloth/material/shade_simd.cpp"
#include <hwy/foreach_target.h>  // IWYU pragma: keep
#include <hwy/highway.h>

#include "wetcloth/material/simd_vec3-inl.h"

HWY_BEFORE_NAMESPACE();
namespace wc {
namespace HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

using shade_simd_detail::ShadeJob;

#if HWY_TARGET == HWY_SCALAR

// One lane: the scalar reference is the kernel.
void ShadeBatch(const ShadeJob& job, const AnalyticLighting& lighting, const ShadeInputs& in, const ShadeOutputs& out) {
    if (job.wet)
        shade_wet_batch_reference(*job.wet, *job.frame, lighting, in, out);
    else
        shade_dry_batch_reference(*job.dry, lighting, in, out);
}

#else

// Dot3, Scale3, Select3 and Normalize: material/simd_vec3-inl.h. A 3-vector of lanes is
// three VF variables (SVE's sizeless vectors can be neither members nor array elements).

// Spec 2.3 analytic lighting, shade.cpp's analytic_radiance with brdf.cpp's brdf_cos and
// specular_lobe inlined: sum_i (k_d C / pi + k_s D V F) max(n.l_i, 0) E_i + L_a C, for unit n
// and v and the per-lane material: colour C (cx, cy, cz), perceptual roughness R and specular S.
HWY_INLINE void Radiance(DF df, const AnalyticLighting& lighting, VF nx, VF ny, VF nz, VF vx, VF vy, VF vz, VF cx,
                         VF cy, VF cz, VF roughness, VF specular, float k_d, float k_s, bool fast_smith, VF& out_x,
                         VF& out_y, VF& out_z) {
    const VF zero = hn::Zero(df), one = hn::Set(df, 1.0f);
    const VF pi = hn::Set(df, kPi);
    // ggx_alpha: a = R^2, floored (a NaN R also gives the floor).
    const VF a_raw = hn::Mul(roughness, roughness);
    const VF min_alpha = hn::Set(df, kMinGgxAlpha);
    const VF alpha = hn::IfThenElse(hn::Gt(a_raw, min_alpha), a_raw, min_alpha);
    const VF a2 = hn::Mul(alpha, alpha);
    const VF a2m1 = hn::Sub(a2, one);
    const VF one_minus_a2 = hn::Sub(one, a2);
    const VF one_minus_a = hn::Sub(one, alpha);
    const VF f0 = hn::Mul(hn::Set(df, 0.08f), specular);  // UE4 convention (spec 2.3)
    const VF one_minus_f0 = hn::Sub(one, f0);
    const VF kd = hn::Set(df, k_d), ks = hn::Set(df, k_s);
    // k_d C / pi, light-independent.
    const VF diffuse_x = hn::Div(hn::Mul(kd, cx), pi), diffuse_y = hn::Div(hn::Mul(kd, cy), pi),
             diffuse_z = hn::Div(hn::Mul(kd, cz), pi);
    const VF n_dot_v = hn::Max(Dot3(nx, ny, nz, vx, vy, vz), hn::Set(df, kMinNdotV));
    VF sum_x = zero, sum_y = zero, sum_z = zero;
    const int light_count = std::min(lighting.light_count, kMaxDirectionalLights);
    for (int i = 0; i < light_count; ++i) {
        const glm::vec3 lv = lighting.to_light[i];
        const VF lx = hn::Set(df, lv.x), ly = hn::Set(df, lv.y), lz = hn::Set(df, lv.z);
        // h = normalize(v + l), or n where v + l has no direction.
        VF hx = hn::Add(vx, lx), hy = hn::Add(vy, ly), hz = hn::Add(vz, lz);
        const VF h_length2 = Dot3(hx, hy, hz, hx, hy, hz);
        Scale3(hx, hy, hz, hn::Div(one, hn::Sqrt(h_length2)));
        Select3(hn::Gt(h_length2, hn::Set(df, 1.0e-12f)), hx, hy, hz, nx, ny, nz, hx, hy, hz);
        const VF n_dot_l = hn::Max(Dot3(nx, ny, nz, lx, ly, lz), zero);
        // brdf.cpp's std::fmin(std::fmax(x, 0), 1): rounding can put a dot of unit vectors
        // just above 1, and (1 - v.h)^5 or D_GGX must not see it.
        const VF n_dot_h = hn::Min(hn::Max(Dot3(nx, ny, nz, hx, hy, hz), zero), one);
        const VF v_dot_h = hn::Min(hn::Max(Dot3(vx, vy, vz, hx, hy, hz), zero), one);
        // d_ggx = a^2 / (pi d d), d = (n.h)^2 (a^2 - 1) + 1.
        const VF d = hn::Add(hn::Mul(hn::Mul(n_dot_h, n_dot_h), a2m1), one);
        const VF d_ggx = hn::Div(a2, hn::Mul(hn::Mul(pi, d), d));
        VF lambda_v, lambda_l;
        if (fast_smith) {
            // v_smith_ggx_correlated_fast = 0.5 / (n.l (n.v (1 - a) + a) + n.v (n.l (1 - a) + a)).
            lambda_v = hn::Mul(n_dot_l, hn::Add(hn::Mul(n_dot_v, one_minus_a), alpha));
            lambda_l = hn::Mul(n_dot_v, hn::Add(hn::Mul(n_dot_l, one_minus_a), alpha));
        } else {
            // v_smith_ggx_correlated = 0.5 / (n.l sqrt((n.v)^2 (1 - a^2) + a^2) + n.v sqrt(...)).
            lambda_v = hn::Mul(n_dot_l, hn::Sqrt(hn::Add(hn::Mul(hn::Mul(n_dot_v, n_dot_v), one_minus_a2), a2)));
            lambda_l = hn::Mul(n_dot_v, hn::Sqrt(hn::Add(hn::Mul(hn::Mul(n_dot_l, n_dot_l), one_minus_a2), a2)));
        }
        const VF vis = hn::Div(hn::Set(df, 0.5f), hn::Add(lambda_v, lambda_l));
        // f_schlick = F0 + (1 - F0) x^5, x = 1 - v.h.
        const VF x = hn::Sub(one, v_dot_h);
        const VF x2 = hn::Mul(x, x);
        const VF fresnel = hn::Add(f0, hn::Mul(one_minus_f0, hn::Mul(hn::Mul(x2, x2), x)));
        const VF spec = hn::Mul(ks, hn::Mul(hn::Mul(d_ggx, vis), fresnel));
        const glm::vec3 e = lighting.irradiance[i];
        const auto channel = [&](VF acc, VF diff, float irradiance) {
            const VF f = hn::Mul(hn::Add(diff, spec), n_dot_l);
            return hn::Add(acc, hn::Mul(f, hn::Set(df, irradiance)));
        };
        sum_x = channel(sum_x, diffuse_x, e.x);
        sum_y = channel(sum_y, diffuse_y, e.y);
        sum_z = channel(sum_z, diffuse_z, e.z);
    }
    const glm::vec3 la = lighting.ambient_radiance;
    out_x = hn::Add(sum_x, hn::Mul(hn::Set(df, la.x), cx));
    out_y = hn::Add(sum_y, hn::Mul(hn::Set(df, la.y), cy));
    out_z = hn::Add(sum_z, hn::Mul(hn::Set(df, la.z), cz));
}

// The 12 per-point input streams of ShadeInputs used here (uv and p feed the mask only).
struct Streams {
    const float *nx, *ny, *nz, *vx, *vy, *vz, *br, *bg, *bb;
};

// One vector of points starting at k: unit n and v (shade.cpp's unit_normal_and_view), the
// surface (colour c, roughness, specular), the radiance (lo).
HWY_INLINE void ShadeVector(DF df, const ShadeJob& job, const AnalyticLighting& lighting, const Streams& s,
                            const float* M, size_t k, bool fast_smith, VF& cx, VF& cy, VF& cz, VF& roughness,
                            VF& specular, VF& lo_x, VF& lo_y, VF& lo_z) {
    const VF ux = hn::LoadU(df, s.nx + k), uy = hn::LoadU(df, s.ny + k), uz = hn::LoadU(df, s.nz + k);
    const VF wx = hn::LoadU(df, s.vx + k), wy = hn::LoadU(df, s.vy + k), wz = hn::LoadU(df, s.vz + k);
    VF nx, ny, nz, vx, vy, vz;
    UnitNormalAndView(df, ux, uy, uz, wx, wy, wz, nx, ny, nz, vx, vy, vz);
    const VF bx = hn::LoadU(df, s.br + k), by = hn::LoadU(df, s.bg + k), bz = hn::LoadU(df, s.bb + k);
    float k_d, k_s;
    if (job.wet) {
        const WetParams& p = *job.wet;
        // Paper 2.3.1-2.3.2 (brdf.cpp's wet_dark_color and wet_surface_mix):
        // T = beta A + (1 - beta) B; C = (1 - M) B + M T; R = (1 - M) J + M K; S = (1 - M) Y + M Z.
        const VF m = hn::Load(df, M + k);
        const VF dry = hn::Sub(hn::Set(df, 1.0f), m);
        const VF beta = hn::Set(df, p.beta), rest = hn::Set(df, 1.0f - p.beta);
        const auto mix = [&](VF b, float a) {
            const VF t = hn::Add(hn::Mul(beta, hn::Set(df, a)), hn::Mul(rest, b));
            return hn::Add(hn::Mul(dry, b), hn::Mul(m, t));
        };
        cx = mix(bx, p.dark_color.x);
        cy = mix(by, p.dark_color.y);
        cz = mix(bz, p.dark_color.z);
        roughness = hn::Add(hn::Mul(dry, hn::Set(df, p.roughness_dry)), hn::Mul(m, hn::Set(df, p.roughness_wet)));
        specular = hn::Add(hn::Mul(dry, hn::Set(df, p.specular_dry)), hn::Mul(m, hn::Set(df, p.specular_wet)));
        k_d = p.k_d;
        k_s = p.k_s;
    } else {
        cx = bx;
        cy = by;
        cz = bz;
        roughness = hn::Set(df, job.dry->roughness);
        specular = hn::Set(df, job.dry->specular);
        k_d = job.dry->k_d;
        k_s = job.dry->k_s;
    }
    Radiance(df, lighting, nx, ny, nz, vx, vy, vz, cx, cy, cz, roughness, specular, k_d, k_s, fast_smith, lo_x, lo_y,
             lo_z);
}

// Points per block: the mask kernels' block size.
constexpr size_t kBlock = 256;
// Lanes of the widest vector any target has (SVE's 2048 bits).
constexpr size_t kMaxLanes = 64;

void ShadeBatch(const ShadeJob& job, const AnalyticLighting& lighting, const ShadeInputs& in, const ShadeOutputs& out) {
    const DF df;
    const size_t N = hn::Lanes(df);
    HWY_ALIGN float M[kBlock];
    const bool fast_smith = in.quality.fast_smith;
    const bool filter = in.quality.mask_filter && in.dudx && in.dvdx && in.dudy && in.dvdy;
    for (size_t base = 0; base < in.count; base += kBlock) {
        const size_t m = std::min(kBlock, in.count - base);
        if (job.wet && in.mask) {
            std::memcpy(M, in.mask + base, m * sizeof(float));
        } else if (job.wet && filter) {
            mask_M_filtered_batch_simd(*job.wet, *job.frame, in.u + base, in.v + base, in.dudx + base, in.dvdx + base,
                                       in.dudy + base, in.dvdy + base, in.px + base, in.py + base, in.pz + base, M, m);
        } else if (job.wet) {
            mask_M_batch_simd(*job.wet, *job.frame, in.u + base, in.v + base, in.px + base, in.py + base, in.pz + base,
                              M, m);
        } else {
            std::fill(M, M + m, 0.0f);
        }
        const Streams s = {in.nx + base, in.ny + base, in.nz + base, in.vx + base, in.vy + base,
                           in.vz + base, in.br + base, in.bg + base, in.bb + base};
        size_t k = 0;
        for (; k + N <= m; k += N) {
            VF cx, cy, cz, roughness, specular, lo_x, lo_y, lo_z;
            ShadeVector(df, job, lighting, s, M, k, fast_smith, cx, cy, cz, roughness, specular, lo_x, lo_y, lo_z);
            hn::StoreU(lo_x, df, out.r + base + k);
            hn::StoreU(lo_y, df, out.g + base + k);
            hn::StoreU(lo_z, df, out.b + base + k);
            if (out.cr) {
                hn::StoreU(cx, df, out.cr + base + k);
                hn::StoreU(cy, df, out.cg + base + k);
                hn::StoreU(cz, df, out.cb + base + k);
                hn::StoreU(roughness, df, out.roughness + base + k);
                hn::StoreU(specular, df, out.specular + base + k);
            }
        }
        if (k < m) {
            // The last partial vector from zero-padded copies (zeros take the fallbacks,
            // never NaN; their lanes are dropped).
            const size_t rest = m - k;
            HWY_ALIGN float pad[9][kMaxLanes] = {};
            const float* src[9] = {s.nx, s.ny, s.nz, s.vx, s.vy, s.vz, s.br, s.bg, s.bb};
            for (int c = 0; c < 9; ++c) std::memcpy(pad[c], src[c] + k, rest * sizeof(float));
            const Streams ps = {pad[0], pad[1], pad[2], pad[3], pad[4], pad[5], pad[6], pad[7], pad[8]};
            HWY_ALIGN float pm[kMaxLanes] = {};
            std::memcpy(pm, M + k, rest * sizeof(float));
            VF cx, cy, cz, roughness, specular, lo_x, lo_y, lo_z;
            ShadeVector(df, job, lighting, ps, pm, 0, fast_smith, cx, cy, cz, roughness, specular, lo_x, lo_y, lo_z);
            HWY_ALIGN float lanes[kMaxLanes];
            const auto put = [&](VF v, float* dst) {
                hn::Store(v, df, lanes);
                std::memcpy(dst + base + k, lanes, rest * sizeof(float));
            };
            put(lo_x, out.r);
            put(lo_y, out.g);
            put(lo_z, out.b);
            if (out.cr) {
                put(cx, out.cr);
                put(cy, out.cg);
                put(cz, out.cb);
                put(roughness, out.roughness);
                put(specular, out.specular);
            }
        }
        if (out.mask) std::memcpy(out.mask + base, M, m * sizeof(float));
    }
}

#endif  // HWY_TARGET == HWY_SCALAR

}  // namespace HWY_NAMESPACE
}  // namespace wc
HWY_AFTER_NAMESPACE();

#if HWY_ONCE

namespace wc {

HWY_EXPORT(ShadeBatch);

void shade_wet_batch_simd(const WetParams& params, const WetFrame& frame, const AnalyticLighting& lighting,
                          const ShadeInputs& in, const ShadeOutputs& out) {
    HWY_DYNAMIC_DISPATCH(ShadeBatch)(shade_simd_detail::ShadeJob{&params, &frame, nullptr}, lighting, in, out);
}

void shade_dry_batch_simd(const DryParams& params, const AnalyticLighting& lighting, const ShadeInputs& in,
                          const ShadeOutputs& out) {
    HWY_DYNAMIC_DISPATCH(ShadeBatch)(shade_simd_detail::ShadeJob{nullptr, nullptr, &params}, lighting, in, out);
}

}  // namespace wc

#endif  // HWY_ONCE
