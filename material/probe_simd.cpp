// SIMD probe pass (probe_simd.h): spec "probe" lighting per target (Highway foreach_target).
// Every float operation is probe.cpp's, in its order and grouping (dot products as
// (a.x b.x + a.y b.y) + a.z b.z, divisions and square roots correctly rounded, no
// contraction), and each of its clamps (written there as x > y ? x : y) is the same select
// here, so the lanes reproduce the scalar bits.
#include "wetcloth/material/probe_simd.h"

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <cstring>

#include "wetcloth/material/brdf.h"

#ifndef WETCLOTH_PROBE_SIMD_JOB_
#define WETCLOTH_PROBE_SIMD_JOB_
namespace wc {
namespace probe_detail {
extern const float kShIrradiance[5];  // probe.cpp: A_l times the basis constants
}  // namespace probe_detail
namespace probe_simd_detail {
// The levels of the prefiltered chain, flattened for per-lane fetches: level i's size and its
// faces' texels (null where the level is not usable, as probe.cpp's level_usable: it samples
// black). Outside the per-target namespaces so every target takes this one type.
constexpr int kMaxChainLevels = 32;
struct Chain {
    int levels = 0;
    float size[kMaxChainLevels] = {};
    int last[kMaxChainLevels] = {};
    int32_t floats[kMaxChainLevels] = {};  // a face's floats, size * size * 3
    const float* face[kMaxChainLevels][kCubeFaces] = {};
    bool all_usable = false;  // no face pointer above is null
};
}  // namespace probe_simd_detail
}  // namespace wc
#endif

#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "wetcloth/material/probe_simd.cpp"
#include <hwy/foreach_target.h>  // IWYU pragma: keep
#include <hwy/highway.h>

#include "wetcloth/material/simd_vec3-inl.h"

HWY_BEFORE_NAMESPACE();
namespace wc {
namespace HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

using probe_simd_detail::Chain;

#if HWY_TARGET == HWY_SCALAR

// One lane: the scalar reference is the kernel.
void ProbeBatch(const ProbeView& probe, const Chain& chain, const ProbeInputs& in, float* r, float* g, float* b) {
    probe_lighting_batch_reference(probe, in, r, g, b);
}

#else

// Dot3, Scale3, Select3 and Normalize: material/simd_vec3-inl.h. A 3-vector of lanes is
// three VF variables (SVE's sizeless vectors can be neither members nor array elements).
using DI = hn::RebindToSigned<DF>;
using VI = hn::Vec<DI>;

// Lanes of the widest vector any target has (SVE's 2048 bits).
constexpr size_t kMaxLanes = 64;

// probe.cpp's x > lo ? (x < hi ? x : hi) : lo (NaN gives lo).
HWY_INLINE VF Clamp(VF x, VF lo, VF hi) {
    return hn::IfThenElse(hn::Gt(x, lo), hn::IfThenElse(hn::Lt(x, hi), x, hi), lo);
}

// probe.cpp's clamp_st: in [0, 1] as it is, else 1 above, 0 below, 0.5 for NaN.
HWY_INLINE VF ClampSt(DF df, VF s) {
    const VF zero = hn::Zero(df), one = hn::Set(df, 1.0f);
    const MF in_range = hn::And(hn::Ge(s, zero), hn::Le(s, one));
    const VF out = hn::IfThenElse(hn::Gt(s, one), one, hn::IfThenElse(hn::Lt(s, zero), zero, hn::Set(df, 0.5f)));
    return hn::IfThenElse(in_range, s, out);
}

// probe.cpp's cube_face_st (OpenGL's table): face (as int lanes), s, t.
HWY_INLINE void FaceSt(DF df, VF dx, VF dy, VF dz, VI& face, VF& s, VF& t) {
    const DI di;
    const VF zero = hn::Zero(df), one = hn::Set(df, 1.0f), half = hn::Set(df, 0.5f);
    const VF ax = hn::Abs(dx), ay = hn::Abs(dy), az = hn::Abs(dz);
    const MF sel_x = hn::And(hn::Ge(ax, ay), hn::Ge(ax, az));
    const MF sel_y = hn::AndNot(sel_x, hn::Ge(ay, az));
    const MF pos_x = hn::Ge(dx, zero), pos_y = hn::Ge(dy, zero), pos_z = hn::Ge(dz, zero);
    const VF face_x = hn::IfThenElse(pos_x, zero, one);
    const VF face_y = hn::IfThenElse(pos_y, hn::Set(df, 2.0f), hn::Set(df, 3.0f));
    const VF face_z = hn::IfThenElse(pos_z, hn::Set(df, 4.0f), hn::Set(df, 5.0f));
    face = hn::ConvertTo(di, hn::IfThenElse(sel_x, face_x, hn::IfThenElse(sel_y, face_y, face_z)));
    const VF ma = hn::IfThenElse(sel_x, ax, hn::IfThenElse(sel_y, ay, az));
    const VF sc = hn::IfThenElse(sel_x, hn::IfThenElse(pos_x, hn::Neg(dz), dz),
                                 hn::IfThenElse(sel_y, dx, hn::IfThenElse(pos_z, dx, hn::Neg(dx))));
    const VF tc =
        hn::IfThenElse(sel_x, hn::Neg(dy), hn::IfThenElse(sel_y, hn::IfThenElse(pos_y, dz, hn::Neg(dz)), hn::Neg(dy)));
    s = ClampSt(df, hn::Mul(hn::Add(hn::Div(sc, ma), one), half));
    t = ClampSt(df, hn::Mul(hn::Add(hn::Div(tc, ma), one), half));
}

// One level's texel fetch for a vector of lanes: each lane's level and the float index of its
// four texels (x0 y0, x1 y0, x0 y1, x1 y1), staged in arrays (SVE vectors cannot be members).
struct alignas(64) TexelFetch {
    int32_t lev[kMaxLanes];
    int32_t idx[4][kMaxLanes];
    bool inside;  // every level usable and every lane's 16 bytes inside its face: no test per texel
};

// Texels, one 16-byte row of four floats a lane and corner: the texel's three floats and a
// fourth that is not used (the next texel's red).
using TexelRows = float[4][4 * kMaxLanes];

// probe.cpp's bilinear coordinates on each lane's own level: the texel indices into `fetch`,
// the fractions into fx, fy.
HWY_INLINE void PrepareBilinear(DF df, const Chain& chain, VI level, VF s, VF t, TexelFetch& fetch, VF& fx, VF& fy) {
    const DI di;
    const size_t N = hn::Lanes(df);
    hn::Store(level, di, fetch.lev);
    // The lanes' level sizes: one permute of the chain's table when it fits a vector (every
    // x86 chain of up to 16 levels on AVX-512), else per-lane loads.
    VF fsize;
    VI last, floats;
    if (size_t(chain.levels) <= N && N <= size_t(probe_simd_detail::kMaxChainLevels)) {
        const auto lanes = hn::IndicesFromVec(di, level);
        fsize = hn::TableLookupLanes(hn::LoadU(df, chain.size), hn::IndicesFromVec(df, level));
        last = hn::TableLookupLanes(hn::LoadU(di, chain.last), lanes);
        floats = hn::TableLookupLanes(hn::LoadU(di, chain.floats), lanes);
    } else {
        HWY_ALIGN float sizes[kMaxLanes];
        HWY_ALIGN int32_t lasts[kMaxLanes], ends[kMaxLanes];
        for (size_t j = 0; j < N; ++j) {
            const int32_t l = fetch.lev[j];
            sizes[j] = chain.size[l], lasts[j] = chain.last[l], ends[j] = chain.floats[l];
        }
        fsize = hn::Load(df, sizes);
        last = hn::Load(di, lasts);
        floats = hn::Load(di, ends);
    }
    const VF half = hn::Set(df, 0.5f);
    const VF u = hn::Sub(hn::Mul(s, fsize), half), v = hn::Sub(hn::Mul(t, fsize), half);
    const VF u0 = hn::Floor(u), v0 = hn::Floor(v);
    fx = hn::Sub(u, u0), fy = hn::Sub(v, v0);
    const VI x0i = hn::ConvertTo(di, u0), y0i = hn::ConvertTo(di, v0);
    const VI ione = hn::Set(di, 1), izero = hn::Zero(di), three = hn::Set(di, 3);
    const VI x0 = hn::Max(x0i, izero), y0 = hn::Max(y0i, izero);
    const VI x1 = hn::Min(hn::Add(x0i, ione), last), y1 = hn::Min(hn::Add(y0i, ione), last);
    const VI isize = hn::ConvertTo(di, fsize);
    const VI row0 = hn::Mul(y0, isize), row1 = hn::Mul(y1, isize);
    const VI idx11 = hn::Mul(hn::Add(row1, x1), three);  // the largest of the four (y1 >= y0, x1 >= x0)
    hn::Store(hn::Mul(hn::Add(row0, x0), three), di, fetch.idx[0]);
    hn::Store(hn::Mul(hn::Add(row0, x1), three), di, fetch.idx[1]);
    hn::Store(hn::Mul(hn::Add(row1, x0), three), di, fetch.idx[2]);
    hn::Store(idx11, di, fetch.idx[3]);
    fetch.inside = chain.all_usable && hn::AllTrue(di, hn::Lt(hn::Add(idx11, hn::Set(di, 3)), floats));
}

// Without fetch.inside: a texel whose 16 bytes would pass its face's end (the last one, a 1x1
// level) is copied by floats, and a missing face gives zeros. Out of line: it is rare, and
// inlined into every caller it made the probe loop that llvm-mca prices (perf/mca.py) twice as
// long.
HWY_NOINLINE void CopyTexelsChecked(const Chain& chain, const TexelFetch& fetch, const int32_t* faces, size_t N,
                                    TexelRows& rows) {
    for (size_t j = 0; j < N; ++j) {
        const float* f = chain.face[fetch.lev[j]][faces[j]];
        const int32_t end = chain.floats[fetch.lev[j]];
        for (int c = 0; c < 4; ++c) {
            float* q = &rows[c][4 * j];
            const int32_t at = fetch.idx[c][j];
            if (f && at + 4 <= end) {
                std::memcpy(q, f + at, 4 * sizeof(float));
            } else {
                q[0] = f ? f[at] : 0.0f, q[1] = f ? f[at + 1] : 0.0f, q[2] = f ? f[at + 2] : 0.0f, q[3] = 0.0f;
            }
        }
    }
}

// Each texel's three floats by one 16-byte copy into a lane-interleaved row per corner, split
// into channels by LoadInterleaved4 (BlendTexels): a third of the per-lane loads and stores of
// three floats each, the same values.
HWY_INLINE void CopyTexels(const Chain& chain, const TexelFetch& fetch, const int32_t* faces, size_t N,
                           TexelRows& rows) {
    if (!fetch.inside) {
        CopyTexelsChecked(chain, fetch, faces, N, rows);
        return;
    }
    for (size_t j = 0; j < N; ++j) {
        const float* f = chain.face[fetch.lev[j]][faces[j]];
        for (int c = 0; c < 4; ++c) std::memcpy(&rows[c][4 * j], f + fetch.idx[c][j], 4 * sizeof(float));
    }
}

// Two levels where one is not inside (out of line, as CopyTexelsChecked).
HWY_NOINLINE void CopyTexelsEach(const Chain& chain, const TexelFetch& a, const TexelFetch& b, const int32_t* faces,
                                 size_t N, TexelRows& rows_a, TexelRows& rows_b) {
    CopyTexels(chain, a, faces, N, rows_a);
    CopyTexels(chain, b, faces, N, rows_b);
}

// The two levels of a trilinear lookup by one loop over the lanes (each lane's face once).
HWY_INLINE void CopyTexels2(const Chain& chain, const TexelFetch& a, const TexelFetch& b, const int32_t* faces,
                            size_t N, TexelRows& rows_a, TexelRows& rows_b) {
    if (!a.inside || !b.inside) {
        CopyTexelsEach(chain, a, b, faces, N, rows_a, rows_b);
        return;
    }
    for (size_t j = 0; j < N; ++j) {
        const int32_t face = faces[j];
        const float* fa = chain.face[a.lev[j]][face];
        const float* fb = chain.face[b.lev[j]][face];
        for (int c = 0; c < 4; ++c) {
            std::memcpy(&rows_a[c][4 * j], fa + a.idx[c][j], 4 * sizeof(float));
            std::memcpy(&rows_b[c][4 * j], fb + b.idx[c][j], 4 * sizeof(float));
        }
    }
}

// probe.cpp's bilinear blend of the staged texels.
HWY_INLINE void BlendTexels(DF df, const TexelRows& rows, VF fx, VF fy, VF& out_x, VF& out_y, VF& out_z) {
    VF r00, g00, b00, r10, g10, b10, r01, g01, b01, r11, g11, b11, unused;
    hn::LoadInterleaved4(df, rows[0], r00, g00, b00, unused);
    hn::LoadInterleaved4(df, rows[1], r10, g10, b10, unused);
    hn::LoadInterleaved4(df, rows[2], r01, g01, b01, unused);
    hn::LoadInterleaved4(df, rows[3], r11, g11, b11, unused);
    const VF one = hn::Set(df, 1.0f);
    const VF gx = hn::Sub(one, fx), gy = hn::Sub(one, fy);
    const auto blend = [&](VF t00, VF t10, VF t01, VF t11) {
        const VF top = hn::Add(hn::Mul(t00, gx), hn::Mul(t10, fx));
        const VF bottom = hn::Add(hn::Mul(t01, gx), hn::Mul(t11, fx));
        return hn::Add(hn::Mul(top, gy), hn::Mul(bottom, fy));
    };
    out_x = blend(r00, r10, r01, r11);
    out_y = blend(g00, g10, g01, g11);
    out_z = blend(b00, b10, b01, b11);
}

// probe.cpp's sample_cube_lod: c0 where the fraction is 0, else c0 (1 - f) + c1 f.
HWY_INLINE void SampleLod(DF df, const Chain& chain, VF dx, VF dy, VF dz, VF lod, VF& out_x, VF& out_y, VF& out_z) {
    const DI di;
    const size_t N = hn::Lanes(df);
    VI face;
    VF s, t;
    FaceSt(df, dx, dy, dz, face, s, t);
    HWY_ALIGN int32_t faces[kMaxLanes];
    hn::Store(face, di, faces);
    const VF l = Clamp(lod, hn::Zero(df), hn::Set(df, float(chain.levels - 1)));
    const VF l0 = hn::Floor(l);
    const VF f = hn::Sub(l, l0);
    const VI i0 = hn::ConvertTo(di, l0);
    const MF exact = hn::Eq(f, hn::Zero(df));
    // Level 0's coordinates, copies (with level 1's, in one loop, unless every lane is exact)
    // and blend, then level 1's blend: one copy of each part in the loop (llvm-mca charges
    // every block of it, perf/mca.py).
    TexelFetch fetch0, fetch1;
    HWY_ALIGN TexelRows rows0, rows1;
    VF fx0, fy0, fx1 = hn::Zero(df), fy1 = hn::Zero(df), c0x, c0y, c0z, c1x, c1y, c1z;
    PrepareBilinear(df, chain, i0, s, t, fetch0, fx0, fy0);
    const bool all_exact = hn::AllTrue(df, exact);
    const VI i1 = hn::Min(hn::Add(i0, hn::Set(di, 1)), hn::Set(di, chain.levels - 1));
    if (all_exact) {
        CopyTexels(chain, fetch0, faces, N, rows0);
    } else {
        PrepareBilinear(df, chain, i1, s, t, fetch1, fx1, fy1);
        CopyTexels2(chain, fetch0, fetch1, faces, N, rows0, rows1);
    }
    BlendTexels(df, rows0, fx0, fy0, c0x, c0y, c0z);
    if (all_exact) {
        out_x = c0x, out_y = c0y, out_z = c0z;
        return;
    }
    BlendTexels(df, rows1, fx1, fy1, c1x, c1y, c1z);
    const VF g = hn::Sub(hn::Set(df, 1.0f), f);
    const VF bx = hn::Add(hn::Mul(c0x, g), hn::Mul(c1x, f)), by = hn::Add(hn::Mul(c0y, g), hn::Mul(c1y, f)),
             bz = hn::Add(hn::Mul(c0z, g), hn::Mul(c1z, f));
    Select3(exact, c0x, c0y, c0z, bx, by, bz, out_x, out_y, out_z);
}

// probe.cpp's box_corrected_direction, for lanes (parallax on and a box with volume): the
// direction (rx, ry, rz) from the point (px, py, pz), corrected in place.
HWY_INLINE void BoxCorrect(DF df, const ProbeBox& box, VF px, VF py, VF pz, VF& rx, VF& ry, VF& rz) {
    const VF zero = hn::Zero(df), inf = hn::Set(df, HUGE_VALF);
    const VF lo_x = hn::Set(df, box.box_min.x), lo_y = hn::Set(df, box.box_min.y), lo_z = hn::Set(df, box.box_min.z);
    const VF hi_x = hn::Set(df, box.box_max.x), hi_y = hn::Set(df, box.box_max.y), hi_z = hn::Set(df, box.box_max.z);
    const MF inside =
        hn::And(hn::And(hn::And(hn::Ge(px, lo_x), hn::Le(px, hi_x)), hn::And(hn::Ge(py, lo_y), hn::Le(py, hi_y))),
                hn::And(hn::Ge(pz, lo_z), hn::Le(pz, hi_z)));
    const auto axis = [&](VF pc, VF rc, VF loc, VF hic) {
        const MF up = hn::Gt(rc, zero);
        const VF q = hn::Div(hn::IfThenElse(up, hn::Sub(hic, pc), hn::Sub(loc, pc)), rc);
        return hn::IfThenElse(hn::Or(up, hn::Lt(rc, zero)), q, inf);
    };
    const VF tx = axis(px, rx, lo_x, hi_x), ty = axis(py, ry, lo_y, hi_y), tz = axis(pz, rz, lo_z, hi_z);
    VF t = hn::IfThenElse(hn::Lt(tx, ty), tx, ty);
    t = hn::IfThenElse(hn::Lt(t, tz), t, tz);
    VF dx = hn::Sub(hn::Add(px, hn::Mul(rx, t)), hn::Set(df, box.position.x));
    VF dy = hn::Sub(hn::Add(py, hn::Mul(ry, t)), hn::Set(df, box.position.y));
    VF dz = hn::Sub(hn::Add(pz, hn::Mul(rz, t)), hn::Set(df, box.position.z));
    const VF length2 = Dot3(dx, dy, dz, dx, dy, dz);
    const MF ok = hn::And(hn::Gt(length2, hn::Set(df, 1.0e-30f)), hn::Le(length2, hn::Set(df, FLT_MAX)));
    Scale3(dx, dy, dz, hn::Div(hn::Set(df, 1.0f), hn::Sqrt(length2)));
    Select3(hn::And(inside, ok), dx, dy, dz, rx, ry, rz, rx, ry, rz);
}

// probe.cpp's env_brdf_split_sum with a usable table: coordinates in lanes, entries by gathers.
HWY_INLINE void SplitSum(DF df, const EnvBrdfLut& lut, VF n_dot_v, VF roughness, VF& scale, VF& bias) {
    const DI di;
    const int size = lut.size;
    const VF fsize = hn::Set(df, float(size)), last = hn::Set(df, float(size - 1)), half = hn::Set(df, 0.5f);
    const VF zero = hn::Zero(df), one = hn::Set(df, 1.0f);
    const VF u = Clamp(hn::Sub(hn::Mul(n_dot_v, fsize), half), zero, last);
    const VF v = Clamp(hn::Sub(hn::Mul(roughness, fsize), half), zero, last);
    const VF u0 = hn::Floor(u), v0 = hn::Floor(v);
    const VF fx = hn::Sub(u, u0), fy = hn::Sub(v, v0);
    const VI i0 = hn::ConvertTo(di, u0), j0 = hn::ConvertTo(di, v0);
    const VI ilast = hn::Set(di, size - 1), ione = hn::Set(di, 1), isize = hn::Set(di, size), two = hn::Set(di, 2);
    const VI i1 = hn::Min(hn::Add(i0, ione), ilast), j1 = hn::Min(hn::Add(j0, ione), ilast);
    const VI r0 = hn::Mul(j0, isize), r1 = hn::Mul(j1, isize);
    const float* base = &lut.scale_bias[0].x;
    const VI k00 = hn::Mul(hn::Add(r0, i0), two), k10 = hn::Mul(hn::Add(r0, i1), two);
    const VI k01 = hn::Mul(hn::Add(r1, i0), two), k11 = hn::Mul(hn::Add(r1, i1), two);
    // Each entry's (scale, bias) pair by one 8-byte copy a lane and corner into interleaved
    // rows, split by LoadInterleaved2 (as Bilinear's texels).
    const size_t N = hn::Lanes(df);
    HWY_ALIGN int32_t k[4][kMaxLanes];
    hn::Store(k00, di, k[0]);
    hn::Store(k10, di, k[1]);
    hn::Store(k01, di, k[2]);
    hn::Store(k11, di, k[3]);
    HWY_ALIGN float pairs[4][2 * kMaxLanes];
    for (size_t j = 0; j < N; ++j)
        for (int c = 0; c < 4; ++c) std::memcpy(&pairs[c][2 * j], base + k[c][j], 2 * sizeof(float));
    VF s00, b00, s10, b10, s01, b01, s11, b11;
    hn::LoadInterleaved2(df, pairs[0], s00, b00);
    hn::LoadInterleaved2(df, pairs[1], s10, b10);
    hn::LoadInterleaved2(df, pairs[2], s01, b01);
    hn::LoadInterleaved2(df, pairs[3], s11, b11);
    const VF gx = hn::Sub(one, fx), gy = hn::Sub(one, fy);
    const auto blend = [&](VF e00, VF e10, VF e01, VF e11) {
        return hn::Add(hn::Mul(hn::Add(hn::Mul(e00, gx), hn::Mul(e10, fx)), gy),
                       hn::Mul(hn::Add(hn::Mul(e01, gx), hn::Mul(e11, fx)), fy));
    };
    scale = blend(s00, s10, s01, s11);
    bias = blend(b00, b10, b01, b11);
}

// probe.cpp's env_brdf_analytic (Karis 2014); exp2 per lane through std::exp2.
HWY_INLINE void Analytic(DF df, VF n_dot_v, VF roughness, VF& scale, VF& bias) {
    const size_t N = hn::Lanes(df);
    const VF zero = hn::Zero(df), one = hn::Set(df, 1.0f);
    const VF nv = Clamp(n_dot_v, zero, one), rr = Clamp(roughness, zero, one);
    const VF rx = hn::Add(hn::Mul(rr, hn::Set(df, -1.0f)), one);
    const VF ry = hn::Add(hn::Mul(rr, hn::Set(df, -0.0275f)), hn::Set(df, 0.0425f));
    const VF rz = hn::Add(hn::Mul(rr, hn::Set(df, -0.572f)), hn::Set(df, 1.04f));
    const VF rw = hn::Add(hn::Mul(rr, hn::Set(df, 0.022f)), hn::Set(df, -0.04f));
    HWY_ALIGN float e[kMaxLanes];
    hn::Store(hn::Mul(hn::Set(df, -9.28f), nv), df, e);
    for (size_t j = 0; j < N; ++j) e[j] = std::exp2(e[j]);
    const VF ev = hn::Load(df, e);
    const VF rx2 = hn::Mul(rx, rx);
    const VF a004 = hn::Add(hn::Mul(hn::IfThenElse(hn::Lt(rx2, ev), rx2, ev), rx), ry);
    const VF s = hn::Add(hn::Mul(hn::Set(df, -1.04f), a004), rz);
    const VF b = hn::Add(hn::Mul(hn::Set(df, 1.04f), a004), rw);
    scale = hn::IfThenElse(hn::Gt(s, zero), s, zero);
    bias = hn::IfThenElse(hn::Gt(b, zero), b, zero);
}

// What the whole batch shares.
struct Job {
    const ProbeView* probe;
    const Chain* chain;
    const EnvBrdfLut* lut;  // null: the analytic fit
    bool box;               // parallax on and the box has volume
    float k_d, k_s;
};

// The 14 per-point input streams and the 3 accumulators.
struct Streams {
    const float* in[14];  // wx wy wz nx ny nz vx vy vz cr cg cb roughness specular
    const float* acc[3];
};

// One vector of points at offset k: probe.cpp's probe_lighting_batch_reference loop body,
// the accumulators plus this pass's light (out).
HWY_INLINE void ProbeVector(DF df, const Job& job, const Streams& s, size_t k, VF& out_x, VF& out_y, VF& out_z) {
    const auto load = [&](int i) { return hn::LoadU(df, s.in[i] + k); };
    const VF ux = load(3), uy = load(4), uz = load(5);
    const VF wx = load(6), wy = load(7), wz = load(8);
    VF nx, ny, nz, vx, vy, vz;
    UnitNormalAndView(df, ux, uy, uz, wx, wy, wz, nx, ny, nz, vx, vy, vz);
    const VF zero = hn::Zero(df), one = hn::Set(df, 1.0f);
    const VF n_dot_v_raw = Dot3(nx, ny, nz, vx, vy, vz);
    const VF min_nv = hn::Set(df, kMinNdotV);
    const VF n_dot_v = hn::IfThenElse(hn::Gt(n_dot_v_raw, min_nv), n_dot_v_raw, min_nv);
    VF acc_x = hn::LoadU(df, s.acc[0] + k), acc_y = hn::LoadU(df, s.acc[1] + k), acc_z = hn::LoadU(df, s.acc[2] + k);
    if (const SH9* sh = job.probe->irradiance) {
        // probe.cpp's sh9_irradiance: the basis polynomials, then the coefficients in order.
        const float* kw = probe_detail::kShIrradiance;
        const VF k1 = hn::Set(df, kw[1]), k2 = hn::Set(df, kw[2]);
        const VF b0 = hn::Set(df, kw[0]);
        const VF b1 = hn::Mul(k1, ny);
        const VF b2 = hn::Mul(k1, nz);
        const VF b3 = hn::Mul(k1, nx);
        const VF b4 = hn::Mul(k2, hn::Mul(nx, ny));
        const VF b5 = hn::Mul(k2, hn::Mul(ny, nz));
        const VF b6 = hn::Mul(hn::Set(df, kw[3]), hn::Sub(hn::Mul(hn::Set(df, 3.0f), hn::Mul(nz, nz)), one));
        const VF b7 = hn::Mul(k2, hn::Mul(nx, nz));
        const VF b8 = hn::Mul(hn::Set(df, kw[4]), hn::Sub(hn::Mul(nx, nx), hn::Mul(ny, ny)));
        const VF kd = hn::Set(df, job.k_d), pi = hn::Set(df, kPi);
        const auto channel = [&](int c, VF a, VF col) {
            const auto term = [&](int i, VF basis) { return hn::Mul(hn::Set(df, sh->c[size_t(i)][c]), basis); };
            VF e = term(0, b0);
            e = hn::Add(e, term(1, b1));
            e = hn::Add(e, term(2, b2));
            e = hn::Add(e, term(3, b3));
            e = hn::Add(e, term(4, b4));
            e = hn::Add(e, term(5, b5));
            e = hn::Add(e, term(6, b6));
            e = hn::Add(e, term(7, b7));
            e = hn::Add(e, term(8, b8));
            e = hn::IfThenElse(hn::Gt(e, zero), e, zero);
            return hn::Add(a, hn::Div(hn::Mul(hn::Mul(kd, col), e), pi));
        };
        acc_x = channel(0, acc_x, load(9));
        acc_y = channel(1, acc_y, load(10));
        acc_z = channel(2, acc_z, load(11));
    }
    if (job.chain->levels > 0) {
        const VF two_nv = hn::Mul(hn::Set(df, 2.0f), n_dot_v_raw);
        VF dx = hn::Sub(hn::Mul(two_nv, nx), vx), dy = hn::Sub(hn::Mul(two_nv, ny), vy),
           dz = hn::Sub(hn::Mul(two_nv, nz), vz);  // the reflection
        if (job.box) BoxCorrect(df, job.probe->box, load(0), load(1), load(2), dx, dy, dz);
        const VF roughness = Clamp(load(12), zero, one);
        // lod_for_roughness: its clamp again (a no-op here), then R (levels - 1).
        const VF lod = job.chain->levels > 1 ? hn::Mul(roughness, hn::Set(df, float(job.chain->levels - 1))) : zero;
        VF lx, ly, lz;
        SampleLod(df, *job.chain, dx, dy, dz, lod, lx, ly, lz);
        VF scale, bias;
        if (job.lut)
            SplitSum(df, *job.lut, n_dot_v, roughness, scale, bias);
        else
            Analytic(df, n_dot_v, roughness, scale, bias);
        const VF f0 = hn::Mul(hn::Set(df, 0.08f), load(13));  // UE4 convention (spec 2.3)
        const VF env = hn::Add(hn::Mul(f0, scale), bias);
        const VF ks_env = hn::Mul(hn::Set(df, job.k_s), env);
        acc_x = hn::Add(acc_x, hn::Mul(lx, ks_env));
        acc_y = hn::Add(acc_y, hn::Mul(ly, ks_env));
        acc_z = hn::Add(acc_z, hn::Mul(lz, ks_env));
    }
    out_x = acc_x, out_y = acc_y, out_z = acc_z;
}

void ProbeBatch(const ProbeView& probe, const Chain& chain, const ProbeInputs& in, float* r, float* g, float* b) {
    if (in.count == 0) return;
    const DF df;
    const size_t N = hn::Lanes(df);
    Job job;
    job.probe = &probe;
    job.chain = &chain;
    job.lut = nullptr;
    if (probe.env_brdf == EnvBrdfMode::SplitSum) {
        const EnvBrdfLut* lut = probe.lut ? probe.lut : &env_brdf_lut();
        // probe.cpp's env_brdf_split_sum falls back to the fit for an unusable table.
        if (lut->size > 0 && lut->scale_bias.size() >= size_t(lut->size) * size_t(lut->size)) job.lut = lut;
    }
    const ProbeBox& box = probe.box;
    job.box = box.parallax && box.box_max.x > box.box_min.x && box.box_max.y > box.box_min.y &&
              box.box_max.z > box.box_min.z;
    job.k_d = in.k_d, job.k_s = in.k_s;
    const Streams s = {
        {in.wx, in.wy, in.wz, in.nx, in.ny, in.nz, in.vx, in.vy, in.vz, in.cr, in.cg, in.cb, in.roughness, in.specular},
        {r, g, b}};
    float* const out[3] = {r, g, b};
    size_t k = 0;
    for (; k + N <= in.count; k += N) {
        VF lo_x, lo_y, lo_z;
        ProbeVector(df, job, s, k, lo_x, lo_y, lo_z);
        hn::StoreU(lo_x, df, r + k);
        hn::StoreU(lo_y, df, g + k);
        hn::StoreU(lo_z, df, b + k);
    }
    if (k < in.count) {
        // The last partial vector from zero-padded copies (zeros take the fallbacks, never
        // NaN; their lanes are dropped).
        const size_t rest = in.count - k;
        HWY_ALIGN float pad[17][kMaxLanes] = {};
        Streams ps;
        for (int c = 0; c < 14; ++c) {
            std::memcpy(pad[c], s.in[c] + k, rest * sizeof(float));
            ps.in[c] = pad[c];
        }
        for (int c = 0; c < 3; ++c) {
            std::memcpy(pad[14 + c], out[c] + k, rest * sizeof(float));
            ps.acc[c] = pad[14 + c];
        }
        VF lo_x, lo_y, lo_z;
        ProbeVector(df, job, ps, 0, lo_x, lo_y, lo_z);
        HWY_ALIGN float lanes[kMaxLanes];
        const auto put = [&](VF v, float* dst) {
            hn::Store(v, df, lanes);
            std::memcpy(dst + k, lanes, rest * sizeof(float));
        };
        put(lo_x, out[0]);
        put(lo_y, out[1]);
        put(lo_z, out[2]);
    }
}

#endif  // HWY_TARGET == HWY_SCALAR

}  // namespace HWY_NAMESPACE
}  // namespace wc
HWY_AFTER_NAMESPACE();

#if HWY_ONCE

namespace wc {

HWY_EXPORT(ProbeBatch);

void probe_lighting_batch_simd(const ProbeView& probe, const ProbeInputs& in, float* r, float* g, float* b) {
    probe_simd_detail::Chain chain;
    const CubeMap* map = probe.specular;
    // A chain longer than kMaxChainLevels (a 2^31 base) is not a probe; the reference handles it.
    if (map && map->levels.size() > size_t(probe_simd_detail::kMaxChainLevels)) {
        probe_lighting_batch_reference(probe, in, r, g, b);
        return;
    }
    if (map) {
        chain.levels = int(map->levels.size());
        chain.all_usable = true;
        for (int i = 0; i < chain.levels; ++i) {
            const CubeLevel& level = map->levels[size_t(i)];
            chain.size[i] = float(level.size);
            chain.last[i] = level.size - 1;
            bool usable = level.size > 0;
            const size_t need = usable ? size_t(level.size) * size_t(level.size) * 3 : 0;
            for (const std::vector<float>& f : level.face) usable = usable && f.size() >= need;
            for (int f = 0; f < kCubeFaces; ++f) chain.face[i][f] = usable ? level.face[f].data() : nullptr;
            chain.all_usable = chain.all_usable && usable;
            chain.floats[i] = int32_t(need);
        }
    }
    HWY_DYNAMIC_DISPATCH(ProbeBatch)(probe, chain, in, r, g, b);
}

}  // namespace wc

#endif  // HWY_ONCE
