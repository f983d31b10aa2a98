// Highway version of the skinning kernel (skinning.h), compiled once per SIMD target
// (foreach_target) and chosen at run time: a vector of vertices at a time, the joint matrices
// gathered per lane. It evaluates skinning_reference.cpp's formulas in the same order (no FMA:
// -ffp-contract=off, and Mul/Add rather than MulAdd), so both give the same bits; the last
// vertices that do not fill a vector go through the reference.
#include "engine/scene/skinning.h"

#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "engine/scene/skinning.cpp"
#include <hwy/foreach_target.h>  // IWYU pragma: keep
#include <hwy/highway.h>

HWY_BEFORE_NAMESPACE();
namespace wc {
namespace HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

using DF = hn::ScalableTag<float>;
using VF = hn::Vec<DF>;

// A = sum_k w_k M_{j_k} for the lanes' vertices starting at v (the reference's order), row-major
// 3x4, one vector per entry: twelve variables, not an array, since SVE vectors are sizeless and
// cannot be array elements (docs/porting.md, "Highway on Arm").
HWY_INLINE void BlendJoints(const SkinningInput& in, size_t v, VF& a0, VF& a1, VF& a2, VF& a3, VF& a4, VF& a5, VF& a6,
                            VF& a7, VF& a8, VF& a9, VF& a10, VF& a11) {
    const DF df;
    const hn::RebindToSigned<DF> di;
    const auto twelve = hn::Set(di, 12);
    const VF w0 = hn::LoadU(df, in.weights + v);
    const auto offset0 = hn::Mul(hn::LoadU(di, in.joints + v), twelve);
    const auto first = [&](int c) { return hn::Mul(w0, hn::GatherIndex(df, in.joint_rows + c, offset0)); };
    a0 = first(0), a1 = first(1), a2 = first(2), a3 = first(3), a4 = first(4), a5 = first(5);
    a6 = first(6), a7 = first(7), a8 = first(8), a9 = first(9), a10 = first(10), a11 = first(11);
    for (int k = 1; k < in.influences; ++k) {
        const size_t slot = size_t(k) * in.count + v;
        const VF w = hn::LoadU(df, in.weights + slot);
        const auto offset = hn::Mul(hn::LoadU(di, in.joints + slot), twelve);
        const auto add = [&](VF& a, int c) {
            a = hn::Add(a, hn::Mul(w, hn::GatherIndex(df, in.joint_rows + c, offset)));
        };
        add(a0, 0), add(a1, 1), add(a2, 2), add(a3, 3), add(a4, 4), add(a5, 5);
        add(a6, 6), add(a7, 7), add(a8, 8), add(a9, 9), add(a10, 10), add(a11, 11);
    }
}

// ((a0 x + a1 y) + a2 z) + a3, the reference's row product.
HWY_INLINE VF Row(VF a0, VF a1, VF a2, VF x, VF y, VF z) {
    return hn::Add(hn::Add(hn::Mul(a0, x), hn::Mul(a1, y)), hn::Mul(a2, z));
}

HWY_INLINE VF Minor(VF a, VF b, VF c, VF d) { return hn::Sub(hn::Mul(a, b), hn::Mul(c, d)); }

// The normals of the lanes: sign(det) cof(A) n, normalized; zero gives +Z, non-finite stays.
// Takes A's 3x3 part (a0 a1 a2 / a4 a5 a6 / a8 a9 a10).
HWY_INLINE void SkinNormals(VF a0, VF a1, VF a2, VF a4, VF a5, VF a6, VF a8, VF a9, VF a10, VF nx, VF ny, VF nz, VF& ox,
                            VF& oy, VF& oz) {
    const DF df;
    const VF c00 = Minor(a5, a10, a6, a9), c01 = Minor(a6, a8, a4, a10), c02 = Minor(a4, a9, a5, a8);
    const VF c10 = Minor(a2, a9, a1, a10), c11 = Minor(a0, a10, a2, a8), c12 = Minor(a1, a8, a0, a9);
    const VF c20 = Minor(a1, a6, a2, a5), c21 = Minor(a2, a4, a0, a6), c22 = Minor(a0, a5, a1, a4);
    const VF det = Row(a0, a1, a2, c00, c01, c02);
    const auto flip = hn::Lt(det, hn::Zero(df));
    VF cx = Row(c00, c01, c02, nx, ny, nz), cy = Row(c10, c11, c12, nx, ny, nz), cz = Row(c20, c21, c22, nx, ny, nz);
    cx = hn::IfThenElse(flip, hn::Neg(cx), cx);
    cy = hn::IfThenElse(flip, hn::Neg(cy), cy);
    cz = hn::IfThenElse(flip, hn::Neg(cz), cz);
    const VF len = hn::Sqrt(hn::Add(hn::Add(hn::Mul(cx, cx), hn::Mul(cy, cy)), hn::Mul(cz, cz)));
    const auto divide = hn::And(hn::Gt(len, hn::Zero(df)), hn::Le(len, hn::Set(df, 3.40282347e38f)));
    const auto zero = hn::Eq(len, hn::Zero(df));
    ox = hn::IfThenElse(divide, hn::Div(cx, len), hn::IfThenElse(zero, hn::Zero(df), cx));
    oy = hn::IfThenElse(divide, hn::Div(cy, len), hn::IfThenElse(zero, hn::Zero(df), cy));
    oz = hn::IfThenElse(divide, hn::Div(cz, len), hn::IfThenElse(zero, hn::Set(df, 1.0f), cz));
}

void SkinVertices(const SkinningInput& in, size_t begin, size_t end, float* out_positions, float* out_normals) {
    const DF df;
    const size_t N = hn::Lanes(df);
    size_t v = begin;
    for (; v + N <= end; v += N) {
        VF a0, a1, a2, a3, a4, a5, a6, a7, a8, a9, a10, a11;
        BlendJoints(in, v, a0, a1, a2, a3, a4, a5, a6, a7, a8, a9, a10, a11);
        VF x, y, z;
        hn::LoadInterleaved3(df, in.positions + 3 * v, x, y, z);
        const VF px = hn::Add(Row(a0, a1, a2, x, y, z), a3);
        const VF py = hn::Add(Row(a4, a5, a6, x, y, z), a7);
        const VF pz = hn::Add(Row(a8, a9, a10, x, y, z), a11);
        hn::StoreInterleaved3(px, py, pz, df, out_positions + 3 * v);
        hn::LoadInterleaved3(df, in.normals + 3 * v, x, y, z);
        VF ox, oy, oz;
        SkinNormals(a0, a1, a2, a4, a5, a6, a8, a9, a10, x, y, z, ox, oy, oz);
        hn::StoreInterleaved3(ox, oy, oz, df, out_normals + 3 * v);
    }
    if (v < end) skin_vertices_reference(in, v, end, out_positions, out_normals);
}

}  // namespace HWY_NAMESPACE
}  // namespace wc
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace wc {
HWY_EXPORT(SkinVertices);

void skin_vertices_simd(const SkinningInput& in, size_t begin, size_t end, float* out_positions, float* out_normals) {
    HWY_DYNAMIC_DISPATCH(SkinVertices)(in, begin, end, out_positions, out_normals);
}
}  // namespace wc
#endif
