// One shading batch (a tile's visible pixels of one material and probe, gathered in structure
// of arrays): base colour, the wet mask by its chosen path, the BRDF, the probe's light, the
// write into the tile's colour planes, and (profiled) the batch's block charges. README
// "Pipeline": shade.
#include "engine/pipeline/renderer_impl.h"

#include "wetcloth/material/noise_simd.h"
#include "wetcloth/material/probe_simd.h"
#include "wetcloth/material/shade_simd.h"
#include "wetcloth/material/wet_mask.h"

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include <algorithm>

namespace wc {

using pipeline_detail::Clock;
using pipeline_detail::ms_since;

namespace pipeline_detail {

namespace {

constexpr ShadeKernels kSimdKernels{mask_D_batch_simd,    moving_term_batch_simd,     mask_threshold_batch_simd,
                                    mask_M_batch_simd,    mask_M_filtered_batch_simd, shade_wet_batch_simd,
                                    shade_dry_batch_simd, probe_lighting_batch_simd};
constexpr ShadeKernels kReferenceKernels{mask_D_batch_reference,          moving_term_batch_reference,
                                         mask_threshold_batch_reference,  mask_M_batch_reference,
                                         mask_M_filtered_batch_reference, shade_wet_batch_reference,
                                         shade_dry_batch_reference,       probe_lighting_batch_reference};

}  // namespace

const ShadeKernels& shade_kernels(KernelPath path) {
    return path == KernelPath::Simd ? kSimdKernels : kReferenceKernels;
}

}  // namespace pipeline_detail

void Renderer::Impl::flush_batch(TileScratch& s, const TileRegion& region, Frame& frame) {
    GatherBatch& b = *s.batch;
    const uint32_t n = b.count;
    if (n == 0 || s.batch_material < 0) {
        b.count = 0;
        return;
    }
    const auto start = Clock::now();
    SplitTimer timer(settings.profile, start);
    const Material& mat = scene.materials[s.batch_material];
    fill_base_color(s, mat, n);
    timer.split(s.texture_ms);

    TileScratch::Shade& sh = *s.shade;
    TileScratch::Extra& ex = *s.extra;
    ShadeInputs in;
    in.count = n;
    in.u = b.u, in.v = b.v;
    in.px = b.px, in.py = b.py, in.pz = b.pz;
    in.nx = b.nx, in.ny = b.ny, in.nz = b.nz;
    in.vx = b.vx, in.vy = b.vy, in.vz = b.vz;
    in.br = sh.br, in.bg = sh.bg, in.bb = sh.bb;
    in.quality = settings.quality;
    if (settings.quality.mask_filter && mat.wet) in.dudx = b.dudx, in.dvdx = b.dvdx, in.dudy = b.dudy, in.dvdy = b.dvdy;
    ShadeOutputs out{sh.r, sh.g, sh.b, sh.mask};
    if (s.batch_probe >= 0) {  // the surface the probe pass reads
        out.cr = ex.cr, out.cg = ex.cg, out.cb = ex.cb;
        out.roughness = ex.roughness, out.specular = ex.specular;
    }
    const AnalyticLighting& light = s.batch_probe >= 0 ? direct_lighting : lighting;
    if (mat.wet)
        shade_wet_batch(s, mat, light, in, out, timer);
    else
        shade->shade_dry(DryParams{mat.roughness, mat.specular, 1.0f, 1.0f}, light, in, out);
    timer.split(s.brdf_ms);
    if (s.batch_probe >= 0) {
        probe_light(s, mat);
        timer.split(s.probe_ms);
    }
    s.counters.shaded_pixels += n;
    const double shade_ms = ms_since(start);
    s.shade_ms += shade_ms;

    const double write_ms = write_batch(s, mat, frame.exposure);
    s.write_ms += write_ms;
    if (settings.profile) charge_blocks(s, [&] { profile_batch(s, region, mat, shade_ms + write_ms, frame); });
    b.count = 0;
}

// The base colour B of the batch's pixels: the factor times the texture, or the constant factor.
void Renderer::Impl::fill_base_color(TileScratch& s, const Material& mat, uint32_t n) {
    const GatherBatch& b = *s.batch;
    TileScratch::Shade& sh = *s.shade;
    if (mat.base_color.texture >= 0) {
        std::fill_n(sh.br, n, mat.base_color_factor.r);
        std::fill_n(sh.bg, n, mat.base_color_factor.g);
        std::fill_n(sh.bb, n, mat.base_color_factor.b);
        sample_texture_batch(scene.textures[mat.base_color.texture], mat.base_color, n, b.u, b.v, b.dudx, b.dvdx,
                             b.dudy, b.dvdy, sh.br, sh.bg, sh.bb);
        s.counters.texel_fetches += uint64_t(n) * (mat.base_color.nearest ? 1 : 8);  // trilinear: 2 x 4
        sh.filled_material = -1;
    } else if (sh.filled_material != s.batch_material || sh.filled_count < n) {
        // An untextured base colour is one constant: the planes keep it from the last batch of
        // the same material (most tiles hold one), filling only what that batch did not.
        const uint32_t from = sh.filled_material == s.batch_material ? sh.filled_count : 0;
        std::fill(sh.br + from, sh.br + n, mat.base_color_factor.r);
        std::fill(sh.bg + from, sh.bg + n, mat.base_color_factor.g);
        std::fill(sh.bb + from, sh.bb + n, mat.base_color_factor.b);
        sh.filled_material = s.batch_material;
        sh.filled_count = n;
    }
}

// How this frame evaluates a wet batch's mask. The static term per vertex implies the per-pixel
// rate (validate_settings); unprofiled per-pixel batches leave M to the fused shading kernel.
Renderer::Impl::MaskPath Renderer::Impl::mask_path() const {
    if (settings.static_per_vertex) return MaskPath::StaticPerVertex;
    if (settings.wet_shading_rate == 2) return MaskPath::PerQuad;
    if (settings.profile) return MaskPath::Profiled;
    return MaskPath::Fused;
}

// A wet batch: M by the frame's mask path, then the wet BRDF (spec 2.1-2.3).
void Renderer::Impl::shade_wet_batch(TileScratch& s, const Material& mat, const AnalyticLighting& light,
                                     ShadeInputs& in, const ShadeOutputs& out, SplitTimer& timer) {
    const uint32_t n = s.batch->count;
    const WetParams& params = mat.wet_params;
    const WetFrame& wf = wet_frames[s.batch_material];
    const bool filter = settings.quality.mask_filter;
    // Noise evaluations per mask point: O octaves of D (three D evaluations when filtered), the
    // moving term, and the static term unless the vertices carry it.
    const uint64_t noise_per_point =
        uint64_t(params.mask_octaves) * (filter ? 3 : 1) + (settings.static_per_vertex ? 1 : 2);
    uint64_t mask_points = n;
    const MaskPath path = mask_path();
    switch (path) {
        case MaskPath::Fused: break;
        case MaskPath::StaticPerVertex: mask_static_per_vertex(s, params, wf, filter, timer); break;
        case MaskPath::PerQuad: mask_points = mask_per_quad(s, params, wf, filter, timer); break;
        case MaskPath::Profiled: mask_profiled(s, params, wf, filter, timer); break;
    }
    if (path != MaskPath::Fused) in.mask = s.extra->M;
    shade->shade_wet(params, wf, light, in, out);
    s.counters.wet_material_pixels += n;
    s.counters.noise_evaluations += mask_points * noise_per_point;
    const float* mask = s.shade->mask;
    for (uint32_t k = 0; k < n; ++k) s.counters.wet_pixels += mask[k] > 0.0f;
}

// The static term from the vertices (RenderSettings::static_per_vertex): D and the moving term
// per pixel, then w_P(t) = (t + moving) - static and M (paper 2.1-2.2).
void Renderer::Impl::mask_static_per_vertex(TileScratch& s, const WetParams& params, const WetFrame& wf, bool filter,
                                            SplitTimer& timer) {
    const GatherBatch& b = *s.batch;
    TileScratch::Extra& ex = *s.extra;
    const uint32_t n = b.count;
    shade->mask_D(params, b.u, b.v, ex.D, n);
    timer.split(s.mask_noise_ms);
    shade->moving_term(params, wf, b.px, b.py, b.pz, ex.w, n);
    for (uint32_t k = 0; k < n; ++k) {
        const float w = mask_threshold(wf.time, ex.w[k], b.st[k]);
        ex.M[k] = filter ? mask_M_filtered(params, glm::vec2(b.u[k], b.v[k]), glm::vec2(b.dudx[k], b.dvdx[k]),
                                           glm::vec2(b.dudy[k], b.dvdy[k]), w)
                         : mask_M(ex.D[k], w);
    }
    timer.split(s.threshold_noise_ms);
}

// Wet shading rate 2: M once per 2x2 quad, at the first of its pixels the batch holds, shared
// by the quad's pixels. Returns the number of quads evaluated.
uint32_t Renderer::Impl::mask_per_quad(TileScratch& s, const WetParams& params, const WetFrame& wf, bool filter,
                                       SplitTimer& timer) {
    const GatherBatch& b = *s.batch;
    TileScratch::Extra& ex = *s.extra;
    const uint32_t n = b.count;
    const uint32_t stamp = ++s.stamp;
    uint32_t quads = 0;
    for (uint32_t k = 0; k < n; ++k) {
        const uint32_t p = b.pixel[k];
        const int block = int(p >> 6), lx = (block % kBlocksPerTile) * kBlockSize + int(p & 7),
                  ly = (block / kBlocksPerTile) * kBlockSize + int((p >> 3) & 7);
        const int q = (ly >> 1) * (kTileSize / 2) + (lx >> 1);
        if (s.quad_stamp[q] != stamp) {
            s.quad_stamp[q] = stamp;
            s.quad_entry[q] = uint16_t(quads);
            ex.qu[quads] = b.u[k], ex.qv[quads] = b.v[k];
            ex.qpx[quads] = b.px[k], ex.qpy[quads] = b.py[k], ex.qpz[quads] = b.pz[k];
            if (filter) {
                ex.qdudx[quads] = b.dudx[k], ex.qdvdx[quads] = b.dvdx[k];
                ex.qdudy[quads] = b.dudy[k], ex.qdvdy[quads] = b.dvdy[k];
            }
            ++quads;
        }
        ex.quad_of[k] = s.quad_entry[q];
    }
    timer.skip();
    if (filter)
        shade->mask_M_filtered(params, wf, ex.qu, ex.qv, ex.qdudx, ex.qdvdx, ex.qdudy, ex.qdvdy, ex.qpx, ex.qpy, ex.qpz,
                               ex.qM, quads);
    else
        shade->mask_M(params, wf, ex.qu, ex.qv, ex.qpx, ex.qpy, ex.qpz, ex.qM, quads);
    for (uint32_t k = 0; k < n; ++k) ex.M[k] = ex.qM[ex.quad_of[k]];
    timer.split(s.mask_noise_ms);  // one fused mask kernel: charged to the mask noise stage
    return quads;
}

// Profiled frames: the mask's two noise stages, D and w_P(t), timed apart, then M = mask_M(D, w)
// (paper 2.1-2.2). The filtered mask is one fused kernel (three D evaluations and the
// threshold), charged to the mask noise stage.
void Renderer::Impl::mask_profiled(TileScratch& s, const WetParams& params, const WetFrame& wf, bool filter,
                                   SplitTimer& timer) {
    const GatherBatch& b = *s.batch;
    TileScratch::Extra& ex = *s.extra;
    const uint32_t n = b.count;
    if (filter) {
        shade->mask_M_filtered(params, wf, b.u, b.v, b.dudx, b.dvdx, b.dudy, b.dvdy, b.px, b.py, b.pz, ex.M, n);
        timer.split(s.mask_noise_ms);
        return;
    }
    shade->mask_D(params, b.u, b.v, ex.D, n);
    timer.split(s.mask_noise_ms);
    shade->mask_threshold(params, wf, b.px, b.py, b.pz, ex.w, n);
    for (uint32_t k = 0; k < n; ++k) ex.M[k] = mask_M(ex.D[k], ex.w[k]);
    timer.split(s.threshold_noise_ms);
}

// Probe mode: the probe's image-based light added to the batch's direct light (spec "probe").
void Renderer::Impl::probe_light(TileScratch& s, const Material& mat) {
    const GatherBatch& b = *s.batch;
    TileScratch::Shade& sh = *s.shade;
    TileScratch::Extra& ex = *s.extra;
    const uint32_t n = b.count;
    const ProbeView& probe = probes[s.batch_probe];
    // World positions back from the view vectors (v = camera - p).
    for (uint32_t k = 0; k < n; ++k) {
        ex.wx[k] = camera_position.x - b.vx[k];
        ex.wy[k] = camera_position.y - b.vy[k];
        ex.wz[k] = camera_position.z - b.vz[k];
    }
    ProbeInputs pin;
    pin.count = n;
    pin.wx = ex.wx, pin.wy = ex.wy, pin.wz = ex.wz;
    pin.nx = b.nx, pin.ny = b.ny, pin.nz = b.nz;
    pin.vx = b.vx, pin.vy = b.vy, pin.vz = b.vz;
    pin.cr = ex.cr, pin.cg = ex.cg, pin.cb = ex.cb;
    pin.roughness = ex.roughness, pin.specular = ex.specular;
    pin.k_d = mat.wet ? mat.wet_params.k_d : 1.0f;
    pin.k_s = mat.wet ? mat.wet_params.k_s : 1.0f;
    shade->probe_lighting(probe, pin, sh.r, sh.g, sh.b);
    s.counters.probe_pixels += n;
    // Trilinear cube sample (8 texels) plus the split-sum table's bilinear lookup (4).
    s.counters.texel_fetches += uint64_t(n) * (probe.env_brdf == EnvBrdfMode::SplitSum ? 12 : 8);
}

// The batch's colours into the tile: encoded to 8-bit words on the packed path, else into the
// colour planes (the wetmask view: red = M > 0, green = M). Returns the time taken.
double Renderer::Impl::write_batch(TileScratch& s, const Material& mat, float exposure) {
    const auto start = Clock::now();
    const GatherBatch& b = *s.batch;
    TileScratch::Shade& sh = *s.shade;
    const uint32_t n = b.count;
    if (settings.mode == ShadingMode::WetMask)
        for (uint32_t k = 0; k < n; ++k) {
            const float m = mat.wet ? sh.mask[k] : 0.0f;
            sh.r[k] = m > 0.0f ? 1.0f : 0.0f;
            sh.g[k] = m;
            sh.b[k] = 0.0f;
        }
    if (s.packed) {
        tile->encode_srgb8_words(sh.r, sh.g, sh.b, exposure, n, sh.words);
        for (uint32_t k = 0; k < n; ++k) s.words[b.pixel[k]] = sh.words[k];
    } else {
        for (uint32_t k = 0; k < n; ++k) {
            const uint32_t p = b.pixel[k];
            s.color_r[p] = sh.r[k];
            s.color_g[p] = sh.g[k];
            s.color_b[p] = sh.b[k];
        }
    }
    return ms_since(start);
}

}  // namespace wc
