// Scalar batch references of the spec's "analytic" lighting. One point at a time through the
// scalar functions, so they are the exact model the SIMD kernels are tested against.
#include "wetcloth/material/shade.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "wetcloth/material/brdf.h"
#include "wetcloth/material/unit_vectors.h"

namespace wc {

namespace {

using unit_vectors::normalize_into;
using unit_vectors::unit_normal_and_view;

// Spec "analytic": sum_i f(l_i, v) E_i max(n.l_i, 0) + L_a C.
inline glm::vec3 analytic_radiance(const AnalyticLighting& lighting, glm::vec3 n, glm::vec3 v, glm::vec3 color,
                                   float roughness, float specular, float k_d, float k_s, bool fast_smith) {
    glm::vec3 sum(0.0f);
    const int light_count = std::min(lighting.light_count, kMaxDirectionalLights);
    for (int i = 0; i < light_count; ++i) {
        const glm::vec3 f = brdf_cos(n, v, lighting.to_light[i], color, roughness, specular, k_d, k_s, fast_smith);
        const glm::vec3 e = lighting.irradiance[i];
        sum = glm::vec3(sum.x + f.x * e.x, sum.y + f.y * e.y, sum.z + f.z * e.z);
    }
    const glm::vec3 la = lighting.ambient_radiance;
    return {sum.x + la.x * color.x, sum.y + la.y * color.y, sum.z + la.z * color.z};
}

inline void write_surface(const ShadeOutputs& out, size_t k, glm::vec3 color, float roughness, float specular) {
    if (!out.cr) return;
    out.cr[k] = color.x;
    out.cg[k] = color.y;
    out.cb[k] = color.z;
    out.roughness[k] = roughness;
    out.specular[k] = specular;
}

}  // namespace

// Spec 2.1-2.3, analytic lighting: D(uv), w_P(t), M, then C, R, S and
// L_o = sum f(l, v) E max(n.l, 0) + L_a C.
void shade_wet_batch_reference(const WetParams& params, const WetFrame& frame, const AnalyticLighting& lighting,
                               const ShadeInputs& in, const ShadeOutputs& out) {
    const bool filter = in.quality.mask_filter && in.dudx && in.dvdx && in.dudy && in.dvdy;
    for (size_t k = 0; k < in.count; ++k) {
        float M;
        if (in.mask) {
            M = in.mask[k];
        } else {
            const glm::vec2 uv(in.u[k], in.v[k]);
            const glm::vec3 p(in.px[k], in.py[k], in.pz[k]);
            const float w = mask_threshold(frame.time, moving_term(params, frame, p), static_term(params, p));
            M = filter ? mask_M_filtered(params, uv, glm::vec2(in.dudx[k], in.dvdx[k]),
                                         glm::vec2(in.dudy[k], in.dvdy[k]), w)
                       : mask_M(mask_D(params, uv), w);
        }
        const SurfaceMix mix = wet_surface_mix(params, M, glm::vec3(in.br[k], in.bg[k], in.bb[k]));
        glm::vec3 n, v;
        unit_normal_and_view(in, k, n, v);
        const glm::vec3 lo = analytic_radiance(lighting, n, v, mix.color, mix.roughness, mix.specular, params.k_d,
                                               params.k_s, in.quality.fast_smith);
        out.r[k] = lo.x;
        out.g[k] = lo.y;
        out.b[k] = lo.z;
        if (out.mask) out.mask[k] = M;
        write_surface(out, k, mix.color, mix.roughness, mix.specular);
    }
}

// Spec 2.3 with M = 0, analytic lighting: C = B, R and S from the dry material.
void shade_dry_batch_reference(const DryParams& params, const AnalyticLighting& lighting, const ShadeInputs& in,
                               const ShadeOutputs& out) {
    for (size_t k = 0; k < in.count; ++k) {
        glm::vec3 n, v;
        unit_normal_and_view(in, k, n, v);
        const glm::vec3 lo = analytic_radiance(lighting, n, v, glm::vec3(in.br[k], in.bg[k], in.bb[k]),
                                               params.roughness, params.specular, params.k_d, params.k_s,
                                               in.quality.fast_smith);
        out.r[k] = lo.x;
        out.g[k] = lo.y;
        out.b[k] = lo.z;
        if (out.mask) out.mask[k] = 0.0f;
        write_surface(out, k, glm::vec3(in.br[k], in.bg[k], in.bb[k]), params.roughness, params.specular);
    }
}

}  // namespace wc
