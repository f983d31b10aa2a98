// Highway version of the vertex kernel (vertex_kernels.h), compiled once per SIMD target
// (foreach_target) and chosen at run time: a vector of vertices at a time. The float products
// follow glm's order (mat4 * vec4: (m0 x + m1 y) + (m2 z + m3 w); mat3 * vec3: (m0 x + m1 y) +
// m2 z), the projection runs in double lanes as project_vertex does, and nothing fuses
// (-ffp-contract=off, Mul/Add rather than MulAdd), so both give the same bits.
#include "engine/raster/clip.h"
#include "engine/raster/vertex_kernels.h"

#include <cstring>
#include <limits>

#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "engine/raster/vertex_kernels.cpp"
#include <hwy/foreach_target.h>  // IWYU pragma: keep
#include <hwy/highway.h>

HWY_BEFORE_NAMESPACE();
namespace wc {
namespace HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

#if HWY_TARGET != HWY_SCALAR  // one lane has no halves to project in double: the reference serves

using DF = hn::ScalableTag<float>;
using VF = hn::Vec<DF>;

// A lane's code bit, above every outcode bit, for w <= 0 or NaN (project_vertex refuses it);
// cleared before the outcode is stored.
constexpr uint16_t kNoProjection = uint16_t(1) << 15;

// Row r of m times (x, y, z, w), in glm's order.
HWY_INLINE VF Row4(const glm::mat4& m, int r, VF x, VF y, VF z, VF w) {
    const DF df;
    return hn::Add(hn::Add(hn::Mul(hn::Set(df, m[0][r]), x), hn::Mul(hn::Set(df, m[1][r]), y)),
                   hn::Add(hn::Mul(hn::Set(df, m[2][r]), z), hn::Mul(hn::Set(df, m[3][r]), w)));
}

// Row r of m times (x, y, z), in glm's order.
HWY_INLINE VF Row3(const glm::mat3& m, int r, VF x, VF y, VF z) {
    const DF df;
    return hn::Add(hn::Add(hn::Mul(hn::Set(df, m[0][r]), x), hn::Mul(hn::Set(df, m[1][r]), y)),
                   hn::Mul(hn::Set(df, m[2][r]), z));
}

HWY_INLINE hn::Mask<DF> Finite(VF v) {
    const DF df;
    return hn::Lt(hn::Abs(v), hn::Set(df, std::numeric_limits<float>::infinity()));
}

// round_half_away (raster.h) per double lane: truncate, then step by the fraction's half.
template <class DD>
HWY_INLINE hn::Vec<hn::RebindToSigned<DD>> RoundHalfAway(DD dd, hn::Vec<DD> x) {
    const hn::RebindToSigned<DD> di;
    const auto t = hn::ConvertTo(di, x);
    const auto frac = hn::Sub(x, hn::ConvertTo(dd, t));
    const auto one = hn::Set(di, 1);
    const auto up = hn::IfThenElseZero(hn::RebindMask(di, hn::Ge(frac, hn::Set(dd, 0.5))), one);
    const auto down = hn::IfThenElseZero(hn::RebindMask(di, hn::Le(frac, hn::Set(dd, -0.5))), one);
    return hn::Sub(hn::Add(t, up), down);
}

// project_vertex's double part for one half of the lanes (cx, cy, inv_w promoted): the 8.8
// fixed-point position into x, y and, per lane, whether it lies inside +-65536 pixels.
template <class DD>
HWY_INLINE void ProjectHalf(DD dd, hn::Vec<DD> cx, hn::Vec<DD> cy, hn::Vec<DD> inv_w, double width, double height,
                            int64_t* x, int64_t* y, int64_t* in_range) {
    const hn::RebindToSigned<DD> di;
    const auto half = hn::Set(dd, 0.5);
    const auto sx = hn::Mul(hn::Add(hn::Mul(hn::Mul(cx, inv_w), half), half), hn::Set(dd, width));
    const auto sy = hn::Mul(hn::Sub(half, hn::Mul(hn::Mul(cy, inv_w), half)), hn::Set(dd, height));
    const auto limit = hn::Set(dd, 65536.0);
    const auto inside = hn::And(hn::Lt(hn::Abs(sx), limit), hn::Lt(hn::Abs(sy), limit));
    const auto one = hn::Set(dd, double(kSubpixelOne));
    // Outside the range the conversion's lanes are unspecified; they are not kept.
    const auto zero = hn::Zero(dd);
    hn::StoreU(RoundHalfAway(dd, hn::IfThenElse(inside, hn::Mul(sx, one), zero)), di, x);
    hn::StoreU(RoundHalfAway(dd, hn::IfThenElse(inside, hn::Mul(sy, one), zero)), di, y);
    hn::StoreU(hn::VecFromMask(di, hn::RebindMask(di, inside)), di, in_range);
}

void TransformVertices(const VertexTransform& t, const VertexStreams& s, size_t begin, size_t end) {
    const DF df;
    const hn::RebindToSigned<DF> di;
    const hn::Half<DF> dh;
    const hn::Repartition<double, DF> dd;
    const size_t N = hn::Lanes(df), H = hn::Lanes(dd);
    constexpr size_t kMax = hn::MaxLanes(DF());
    HWY_ALIGN float gather_rows[3][4 * kMax];  // the gather records' three 16-byte quarters per lane
    HWY_ALIGN float z[kMax], inv_w[kMax];
    HWY_ALIGN int32_t code[kMax];
    HWY_ALIGN int64_t sx[kMax], sy[kMax], in_range[kMax];
    const auto one = hn::Set(df, 1.0f), zero = hn::Zero(df);
    const auto bit = [&](hn::Mask<DF> m, uint16_t b) {
        return hn::IfThenElseZero(hn::RebindMask(di, m), hn::Set(di, int32_t(b)));
    };
    size_t k = begin;
    for (; k + N <= end; k += N) {
        VF x, y, zz;
        hn::LoadInterleaved3(df, &s.positions[k].x, x, y, zz);
        const VF wx = Row4(t.world, 0, x, y, zz, one), wy = Row4(t.world, 1, x, y, zz, one);
        const VF wz = Row4(t.world, 2, x, y, zz, one), ww = Row4(t.world, 3, x, y, zz, one);
        const VF cx = Row4(t.view_proj, 0, wx, wy, wz, ww), cy = Row4(t.view_proj, 1, wx, wy, wz, ww);
        const VF cz = Row4(t.view_proj, 2, wx, wy, wz, ww), cw = Row4(t.view_proj, 3, wx, wy, wz, ww);
        hn::StoreInterleaved4(cx, cy, cz, cw, df, &s.clip[k].x);
        VF nx, ny, nz;
        hn::LoadInterleaved3(df, &s.normals[k].x, nx, ny, nz);
        const VF mx = Row3(t.normal, 0, nx, ny, nz), my = Row3(t.normal, 1, nx, ny, nz);
        const VF mz = Row3(t.normal, 2, nx, ny, nz);
        VF u, v, px, py, pz;
        hn::LoadInterleaved2(df, &s.uvs[k].x, u, v);
        hn::LoadInterleaved3(df, &s.object_positions[k].x, px, py, pz);
        hn::StoreInterleaved4(u, v, px, py, df, gather_rows[0]);
        hn::StoreInterleaved4(pz, mx, my, mz, df, gather_rows[1]);
        hn::StoreInterleaved4(wx, wy, wz, zero, df, gather_rows[2]);
        static_assert(sizeof(GatherVertex) == 12 * sizeof(float));
        for (size_t l = 0; l < N; ++l) {
            float* to = &s.gather[k + l].u;
            std::memcpy(to, gather_rows[0] + 4 * l, 16);
            std::memcpy(to + 4, gather_rows[1] + 4 * l, 16);
            std::memcpy(to + 8, gather_rows[2] + 4 * l, 16);
        }
        // vertex_finite: every value the shading reads is finite.
        const auto finite = hn::And(hn::And(hn::And(Finite(cx), Finite(cy)), hn::And(Finite(cz), Finite(cw))),
                                    hn::And(hn::And(hn::And(Finite(mx), Finite(my)), hn::And(Finite(mz), Finite(u))),
                                            hn::And(hn::And(Finite(v), Finite(px)), hn::And(Finite(py), Finite(pz)))));
        // clip_outcode.
        const VF neg_w = hn::Neg(cw);
        auto c = hn::Or(hn::Or(bit(hn::Gt(cx, cw), kOutRight), bit(hn::Lt(cx, neg_w), kOutLeft)),
                        hn::Or(bit(hn::Gt(cy, cw), kOutTop), bit(hn::Lt(cy, neg_w), kOutBottom)));
        c = hn::Or(c, hn::Or(bit(hn::Lt(cz, neg_w), kOutNear), bit(hn::Gt(cz, cw), kOutFar)));
        const auto in_guard = hn::And(hn::Le(hn::Abs(cx), hn::Mul(hn::Set(df, t.guard_x), cw)),
                                      hn::Le(hn::Abs(cy), hn::Mul(hn::Set(df, t.guard_y), cw)));
        c = hn::Or(c, bit(hn::Not(in_guard), kOutGuard));
        // project_vertex: w > 0, then the float 1 / w and depth, and the position in doubles.
        c = hn::Or(c, bit(hn::Not(hn::Gt(cw, zero)), kNoProjection));
        c = hn::IfThenElse(hn::RebindMask(di, finite), c, hn::Set(di, int32_t(kOutNonFinite)));
        hn::Store(c, di, code);
        const VF iw = hn::Div(one, cw);
        hn::Store(iw, df, inv_w);
        hn::Store(hn::Mul(cz, iw), df, z);
        ProjectHalf(dd, hn::PromoteTo(dd, hn::LowerHalf(dh, cx)), hn::PromoteTo(dd, hn::LowerHalf(dh, cy)),
                    hn::PromoteTo(dd, hn::LowerHalf(dh, iw)), double(t.width), double(t.height), sx, sy, in_range);
        ProjectHalf(dd, hn::PromoteTo(dd, hn::UpperHalf(dh, cx)), hn::PromoteTo(dd, hn::UpperHalf(dh, cy)),
                    hn::PromoteTo(dd, hn::UpperHalf(dh, iw)), double(t.width), double(t.height), sx + H, sy + H,
                    in_range + H);
        for (size_t l = 0; l < N; ++l) {
            uint32_t lane = uint32_t(code[l]);
            if (lane != kOutNonFinite) {
                const bool projectable = !(lane & kNoProjection) && in_range[l] != 0;
                lane &= ~uint32_t(kNoProjection);
                if (!(lane & kClipBits)) {
                    if (projectable)
                        s.screen[k + l] = ScreenVertex{sx[l], sy[l], z[l], inv_w[l]};
                    else
                        lane |= kOutGuard;
                }
            }
            s.outcode[k + l] = uint16_t(lane);
        }
    }
    if (k < end) transform_vertices_reference(t, s, k, end);
}

#else

void TransformVertices(const VertexTransform& t, const VertexStreams& s, size_t begin, size_t end) {
    transform_vertices_reference(t, s, begin, end);
}

#endif

}  // namespace HWY_NAMESPACE
}  // namespace wc
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace wc {
HWY_EXPORT(TransformVertices);

void transform_vertices_simd(const VertexTransform& t, const VertexStreams& s, size_t begin, size_t end) {
    HWY_DYNAMIC_DISPATCH(TransformVertices)(t, s, begin, end);
}
}  // namespace wc
#endif
