// Highway version of the batch setup (setup_kernels.h): one triangle per double lane. Every
// quantity of setup_core (raster.cpp) is an integer below 2^53 or its double formula in the same
// order (no FMA: -ffp-contract=off), so the lanes give the scalar setup's very bits.
#include "engine/raster/setup_kernels.h"

#include <cstring>

#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "engine/raster/setup_kernels.cpp"
#include <hwy/foreach_target.h>  // IWYU pragma: keep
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

// The edges of setup_core: edge k opposite vertex k, negated for front faces, with the top-left
// rule folded into c (a left edge has a > 0, a top edge a == 0 and b > 0).
template <class D, class V>
HWY_INLINE void SetupEdges(D d, const V* X, const V* Y, V sign, SetupLanes& out) {
    const double kOne = double(kSubpixelOne), kHalf = 0.5 * kSubpixelOne;
    for (int k = 0; k < 3; ++k) {
        const int i = (k + 1) % 3, j = (k + 2) % 3;
        const V a = hn::Mul(sign, hn::Sub(Y[i], Y[j]));
        const V b = hn::Mul(sign, hn::Sub(X[j], X[i]));
        const V c = hn::Mul(sign, hn::Sub(hn::Mul(X[i], Y[j]), hn::Mul(X[j], Y[i])));
        const auto zero = hn::Zero(d);
        const auto top_left = hn::Or(hn::Gt(a, zero), hn::And(hn::Eq(a, zero), hn::Gt(b, zero)));
        hn::Store(hn::Mul(a, hn::Set(d, kOne)), d, out.a[k]);
        hn::Store(hn::Mul(b, hn::Set(d, kOne)), d, out.b[k]);
        const V bias = hn::IfThenZeroElse(top_left, hn::Set(d, 1.0));
        hn::Store(hn::Sub(hn::Add(c, hn::Mul(hn::Add(a, b), hn::Set(d, kHalf))), bias), d, out.c[k]);
    }
}

// Culls, bounds, edges and planes of one vector of triangles.
template <class D>
HWY_INLINE void SetupVector(D d, const SetupInputs& in, double width, double height, SetupLanes& out) {
    using V = hn::Vec<D>;
    V X[3], Y[3], Z[3];
    for (int i = 0; i < 3; ++i) X[i] = hn::Load(d, in.x[i]), Y[i] = hn::Load(d, in.y[i]), Z[i] = hn::Load(d, in.z[i]);
    const auto zero = hn::Zero(d), one = hn::Set(d, 1.0);
    // Twice the signed area in y-down screen space: negative for glTF/GL front faces (CCW).
    const V area2 =
        hn::Sub(hn::Mul(hn::Sub(X[1], X[0]), hn::Sub(Y[2], Y[0])), hn::Mul(hn::Sub(X[2], X[0]), hn::Sub(Y[1], Y[0])));
    const auto back = hn::Gt(area2, zero);
    auto keep = hn::AndNot(hn::And(back, hn::Gt(hn::Load(d, in.cull), zero)), hn::Ne(area2, zero));
    // Pixel p is a candidate when its centre p*256 + 128 lies in the fixed-point bounds; the
    // scaling by 1/256 is exact, so floor and ceil give setup_core's integer divisions.
    const auto half = hn::Set(d, 0.5 * kSubpixelOne), inv_one = hn::Set(d, 1.0 / kSubpixelOne);
    const V min_x = hn::Min(hn::Min(X[0], X[1]), X[2]), max_x = hn::Max(hn::Max(X[0], X[1]), X[2]);
    const V min_y = hn::Min(hn::Min(Y[0], Y[1]), Y[2]), max_y = hn::Max(hn::Max(Y[0], Y[1]), Y[2]);
    const V bx0 = hn::Max(zero, hn::Ceil(hn::Mul(hn::Sub(min_x, half), inv_one)));
    const V by0 = hn::Max(zero, hn::Ceil(hn::Mul(hn::Sub(min_y, half), inv_one)));
    const V bx1 = hn::Min(hn::Set(d, width - 1), hn::Floor(hn::Mul(hn::Sub(max_x, half), inv_one)));
    const V by1 = hn::Min(hn::Set(d, height - 1), hn::Floor(hn::Mul(hn::Sub(max_y, half), inv_one)));
    keep = hn::And(keep, hn::And(hn::Le(bx0, bx1), hn::Le(by0, by1)));
    hn::Store(hn::IfThenElseZero(keep, one), d, out.keep);
    hn::Store(hn::IfThenElseZero(back, one), d, out.back);
    hn::Store(bx0, d, out.bounds[0]), hn::Store(by0, d, out.bounds[1]);
    hn::Store(bx1, d, out.bounds[2]), hn::Store(by1, d, out.bounds[3]);
    SetupEdges(d, X, Y, hn::IfThenElse(back, one, hn::Neg(one)), out);
    // Affine barycentrics and depth relative to the bounds corner (lambda_k = E_k / area).
    const double kOne = double(kSubpixelOne);
    const V inv_area = hn::Div(one, area2);
    const V cx = hn::Add(hn::Mul(bx0, hn::Set(d, kOne)), half), cy = hn::Add(hn::Mul(by0, hn::Set(d, kOne)), half);
    V l0[3], ldx[3], ldy[3];
    for (int k = 1; k < 3; ++k) {
        const int i = (k + 1) % 3, j = (k + 2) % 3;
        const V a = hn::Sub(Y[i], Y[j]), b = hn::Sub(X[j], X[i]);
        l0[k] = hn::Mul(hn::Add(hn::Mul(a, hn::Sub(cx, X[i])), hn::Mul(b, hn::Sub(cy, Y[i]))), inv_area);
        ldx[k] = hn::Mul(hn::Mul(a, hn::Set(d, kOne)), inv_area);
        ldy[k] = hn::Mul(hn::Mul(b, hn::Set(d, kOne)), inv_area);
        hn::Store(l0[k], d, out.l0[k]), hn::Store(ldx[k], d, out.ldx[k]), hn::Store(ldy[k], d, out.ldy[k]);
    }
    const V dz1 = hn::Sub(Z[1], Z[0]), dz2 = hn::Sub(Z[2], Z[0]);
    hn::Store(hn::Add(hn::Add(Z[0], hn::Mul(l0[1], dz1)), hn::Mul(l0[2], dz2)), d, out.z0);
    hn::Store(hn::Add(hn::Mul(ldx[1], dz1), hn::Mul(ldx[2], dz2)), d, out.z_dx);
    hn::Store(hn::Add(hn::Mul(ldy[1], dz1), hn::Mul(ldy[2], dz2)), d, out.z_dy);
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

}  // namespace HWY_NAMESPACE
}  // namespace wc
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace wc {
HWY_EXPORT(SetupProjectedBatch);

void setup_projected_batch_simd(const SetupBatch& batch, int width, int height, SetupTriangle* out, uint8_t* kept) {
    HWY_DYNAMIC_DISPATCH(SetupProjectedBatch)(batch, width, height, out, kept);
}
}  // namespace wc
#endif
