// Highway version of the batch setup (setup_kernels.h): one triangle per double lane. Every
// quantity of setup_core (raster.cpp) is an integer below 2^53 or its double formula in the same
// order (no FMA: -ffp-contract=off), so the lanes give the scalar setup's very bits.
#include "engine/raster/setup_kernels.h"

#include <cstring>

#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "engine/raster/setup_kernels.cpp"
#include <hwy/foreach_target.h>  // IWYU pragma: keep
#include <hwy/cache_control.h>
#include <hwy/highway.h>

HWY_BEFORE_NAMESPACE();
namespace wc {
namespace HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

// One vector of triangles' setup results, per field one lane per triangle.
struct alignas(64) SetupLanes {
    static constexpr size_t kMax = 8;  // at most 512 bits of doubles
    double keep[kMax], back[kMax], bounds[4][kMax], a[3][kMax], b[3][kMax], c[3][kMax];
    double l0[3][kMax], ldx[3][kMax], ldy[3][kMax], z0[kMax], z_dx[kMax], z_dy[kMax];
};

// Inputs of one vector of triangles, gathered from their vertices (lanes past the batch: zero).
struct alignas(64) SetupInputs {
    double x[3][SetupLanes::kMax], y[3][SetupLanes::kMax], z[3][SetupLanes::kMax], cull[SetupLanes::kMax];
};

// Edge k of setup_core, opposite vertex k (from vertex i = k + 1 to j = k + 2, mod 3), negated
// for front faces, with the top-left rule folded into c (a left edge has a > 0, a top edge
// a == 0 and b > 0). The vertices come as separate vectors, not arrays: SVE vectors are
// sizeless and cannot be array elements (docs/porting.md, "Highway on Arm").
template <class D, class V>
HWY_INLINE void SetupEdge(D d, int k, V xi, V yi, V xj, V yj, V sign, SetupLanes& out) {
    const double kOne = double(kSubpixelOne), kHalf = 0.5 * kSubpixelOne;
    const V a = hn::Mul(sign, hn::Sub(yi, yj));
    const V b = hn::Mul(sign, hn::Sub(xj, xi));
    const V c = hn::Mul(sign, hn::Sub(hn::Mul(xi, yj), hn::Mul(xj, yi)));
    const auto zero = hn::Zero(d);
    const auto top_left = hn::Or(hn::Gt(a, zero), hn::And(hn::Eq(a, zero), hn::Gt(b, zero)));
    hn::Store(hn::Mul(a, hn::Set(d, kOne)), d, out.a[k]);
    hn::Store(hn::Mul(b, hn::Set(d, kOne)), d, out.b[k]);
    const V bias = hn::IfThenZeroElse(top_left, hn::Set(d, 1.0));
    hn::Store(hn::Sub(hn::Add(c, hn::Mul(hn::Add(a, b), hn::Set(d, kHalf))), bias), d, out.c[k]);
}

// Barycentric k (k = 1, 2; i = k + 1, j = k + 2, mod 3) at the bounds corner (cx, cy) and its
// steps per pixel: lambda_k = E_k / area.
template <class D, class V>
HWY_INLINE void SetupBarycentric(D d, int k, V xi, V yi, V xj, V yj, V cx, V cy, V inv_area, V& l0, V& ldx, V& ldy,
                                 SetupLanes& out) {
    const double kOne = double(kSubpixelOne);
    const V a = hn::Sub(yi, yj), b = hn::Sub(xj, xi);
    l0 = hn::Mul(hn::Add(hn::Mul(a, hn::Sub(cx, xi)), hn::Mul(b, hn::Sub(cy, yi))), inv_area);
    ldx = hn::Mul(hn::Mul(a, hn::Set(d, kOne)), inv_area);
    ldy = hn::Mul(hn::Mul(b, hn::Set(d, kOne)), inv_area);
    hn::Store(l0, d, out.l0[k]), hn::Store(ldx, d, out.ldx[k]), hn::Store(ldy, d, out.ldy[k]);
}

// Culls, bounds, edges and planes of one vector of triangles.
template <class D>
HWY_INLINE void SetupVector(D d, const SetupInputs& in, double width, double height, SetupLanes& out) {
    using V = hn::Vec<D>;
    const V X0 = hn::Load(d, in.x[0]), X1 = hn::Load(d, in.x[1]), X2 = hn::Load(d, in.x[2]);
    const V Y0 = hn::Load(d, in.y[0]), Y1 = hn::Load(d, in.y[1]), Y2 = hn::Load(d, in.y[2]);
    const V Z0 = hn::Load(d, in.z[0]), Z1 = hn::Load(d, in.z[1]), Z2 = hn::Load(d, in.z[2]);
    const auto zero = hn::Zero(d), one = hn::Set(d, 1.0);
    // Twice the signed area in y-down screen space: negative for glTF/GL front faces (CCW).
    const V area2 = hn::Sub(hn::Mul(hn::Sub(X1, X0), hn::Sub(Y2, Y0)), hn::Mul(hn::Sub(X2, X0), hn::Sub(Y1, Y0)));
    const auto back = hn::Gt(area2, zero);
    auto keep = hn::AndNot(hn::And(back, hn::Gt(hn::Load(d, in.cull), zero)), hn::Ne(area2, zero));
    // Pixel p is a candidate when its centre p*256 + 128 lies in the fixed-point bounds; the
    // scaling by 1/256 is exact, so floor and ceil give setup_core's integer divisions.
    const auto half = hn::Set(d, 0.5 * kSubpixelOne), inv_one = hn::Set(d, 1.0 / kSubpixelOne);
    const V min_x = hn::Min(hn::Min(X0, X1), X2), max_x = hn::Max(hn::Max(X0, X1), X2);
    const V min_y = hn::Min(hn::Min(Y0, Y1), Y2), max_y = hn::Max(hn::Max(Y0, Y1), Y2);
    const V bx0 = hn::Max(zero, hn::Ceil(hn::Mul(hn::Sub(min_x, half), inv_one)));
    const V by0 = hn::Max(zero, hn::Ceil(hn::Mul(hn::Sub(min_y, half), inv_one)));
    const V bx1 = hn::Min(hn::Set(d, width - 1), hn::Floor(hn::Mul(hn::Sub(max_x, half), inv_one)));
    const V by1 = hn::Min(hn::Set(d, height - 1), hn::Floor(hn::Mul(hn::Sub(max_y, half), inv_one)));
    keep = hn::And(keep, hn::And(hn::Le(bx0, bx1), hn::Le(by0, by1)));
    hn::Store(hn::IfThenElseZero(keep, one), d, out.keep);
    hn::Store(hn::IfThenElseZero(back, one), d, out.back);
    hn::Store(bx0, d, out.bounds[0]), hn::Store(by0, d, out.bounds[1]);
    hn::Store(bx1, d, out.bounds[2]), hn::Store(by1, d, out.bounds[3]);
    const V sign = hn::IfThenElse(back, one, hn::Neg(one));
    SetupEdge(d, 0, X1, Y1, X2, Y2, sign, out);
    SetupEdge(d, 1, X2, Y2, X0, Y0, sign, out);
    SetupEdge(d, 2, X0, Y0, X1, Y1, sign, out);
    // Affine barycentrics and depth relative to the bounds corner (lambda_k = E_k / area).
    const double kOne = double(kSubpixelOne);
    const V inv_area = hn::Div(one, area2);
    const V cx = hn::Add(hn::Mul(bx0, hn::Set(d, kOne)), half), cy = hn::Add(hn::Mul(by0, hn::Set(d, kOne)), half);
    V l01, ldx1, ldy1, l02, ldx2, ldy2;
    SetupBarycentric(d, 1, X2, Y2, X0, Y0, cx, cy, inv_area, l01, ldx1, ldy1, out);
    SetupBarycentric(d, 2, X0, Y0, X1, Y1, cx, cy, inv_area, l02, ldx2, ldy2, out);
    const V dz1 = hn::Sub(Z1, Z0), dz2 = hn::Sub(Z2, Z0);
    hn::Store(hn::Add(hn::Add(Z0, hn::Mul(l01, dz1)), hn::Mul(l02, dz2)), d, out.z0);
    hn::Store(hn::Add(hn::Mul(ldx1, dz1), hn::Mul(ldx2, dz2)), d, out.z_dx);
    hn::Store(hn::Add(hn::Mul(ldy1, dz1), hn::Mul(ldy2, dz2)), d, out.z_dy);
}

// The scalar tail of one kept triangle: its fields from its lane.
HWY_INLINE void StoreSetup(const SetupLanes& s, size_t lane, const SetupBatch& batch, uint32_t k, SetupTriangle& out) {
    for (int e = 0; e < 3; ++e) {
        out.a[e] = int64_t(s.a[e][lane]), out.b[e] = int64_t(s.b[e][lane]), out.c[e] = int64_t(s.c[e][lane]);
        out.inv_w[e] = batch.v[k][e]->inv_w;
    }
    out.min_x = int32_t(s.bounds[0][lane]), out.min_y = int32_t(s.bounds[1][lane]);
    out.max_x = int32_t(s.bounds[2][lane]), out.max_y = int32_t(s.bounds[3][lane]);
    out.l1_0 = float(s.l0[1][lane]), out.l1_dx = float(s.ldx[1][lane]), out.l1_dy = float(s.ldy[1][lane]);
    out.l2_0 = float(s.l0[2][lane]), out.l2_dx = float(s.ldx[2][lane]), out.l2_dy = float(s.ldy[2][lane]);
    out.z0 = float(s.z0[lane]), out.z_dx = float(s.z_dx[lane]), out.z_dy = float(s.z_dy[lane]);
    out.source_bary[0] = glm::vec3(1, 0, 0), out.source_bary[1] = glm::vec3(0, 1, 0);
    out.source_bary[2] = glm::vec3(0, 0, 1);
    out.source = batch.source[k];
    out.back_facing = s.back[lane] != 0.0;
    out.clipped = false;
}

void SetupProjectedBatch(const SetupBatch& batch, int width, int height, SetupTriangle* out, uint8_t* kept) {
    const hn::CappedTag<double, SetupLanes::kMax> d;
    const size_t N = hn::Lanes(d);
    SetupInputs in;
    SetupLanes lanes;
    for (uint32_t first = 0; first < batch.count; first += uint32_t(N)) {
        for (size_t l = 0; l < N; ++l) {
            const uint32_t k = first + uint32_t(l);
            for (int i = 0; i < 3; ++i) {
                const ScreenVertex* v = k < batch.count ? batch.v[k][i] : nullptr;
                in.x[i][l] = v ? double(v->x) : 0.0, in.y[i][l] = v ? double(v->y) : 0.0;
                in.z[i][l] = v ? double(v->z) : 0.0;
            }
            in.cull[l] = k < batch.count && batch.cull_back[k] ? 1.0 : 0.0;
        }
        SetupVector(d, in, double(width), double(height), lanes);
        for (size_t l = 0; l < N && first + l < batch.count; ++l) {
            const uint32_t k = first + uint32_t(l);
            kept[k] = lanes.keep[l] != 0.0;
            if (kept[k]) StoreSetup(lanes, l, batch, k, out[k]);
        }
    }
}

// Whole vectors by Stream (movntdq and wider on x86, stnt1 on SVE, a plain store on NEON), the
// tail of a vector by memcpy; then the fence that orders the streamed stores before the task's
// completion is published.
void StreamRecords(void* dst, const void* src, size_t bytes) {
    if (bytes == 0) return;  // dst may then be an empty vector's null data()
    const hn::ScalableTag<uint8_t> d;
    const size_t N = hn::Lanes(d);
    auto* to = static_cast<uint8_t*>(dst);
    const auto* from = static_cast<const uint8_t*>(src);
    size_t i = 0;
    for (; i + N <= bytes; i += N) hn::Stream(hn::LoadU(d, from + i), d, to + i);
    std::memcpy(to + i, from + i, bytes - i);
    hwy::FlushStream();
}

}  // namespace HWY_NAMESPACE
}  // namespace wc
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace wc {
HWY_EXPORT(SetupProjectedBatch);
HWY_EXPORT(StreamRecords);

void stream_records_reference(void* dst, const void* src, size_t bytes) {
    if (bytes > 0) std::memcpy(dst, src, bytes);  // dst may be an empty vector's null data() otherwise
}

void stream_records_simd(void* dst, const void* src, size_t bytes) {
    HWY_DYNAMIC_DISPATCH(StreamRecords)(dst, src, bytes);
}

void setup_projected_batch_simd(const SetupBatch& batch, int width, int height, SetupTriangle* out, uint8_t* kept) {
    HWY_DYNAMIC_DISPATCH(SetupProjectedBatch)(batch, width, height, out, kept);
}
}  // namespace wc
#endif
