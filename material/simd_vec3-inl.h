// Per-target lane helpers for 3-vectors, shared by the Highway kernels of shade_simd.cpp and
// probe_simd.cpp: dot product, scale, select and the normalization of shade.cpp's
// normalize_into, each in the scalar code's operation order so the kernels keep its bits.
// Included once per target after <hwy/highway.h> (Highway's -inl.h convention: the guard
// toggles with HWY_TARGET_TOGGLE).
#if defined(WETCLOTH_MATERIAL_SIMD_VEC3_INL_H_) == defined(HWY_TARGET_TOGGLE)
#ifdef WETCLOTH_MATERIAL_SIMD_VEC3_INL_H_
#undef WETCLOTH_MATERIAL_SIMD_VEC3_INL_H_
#else
#define WETCLOTH_MATERIAL_SIMD_VEC3_INL_H_
#endif

#include <hwy/highway.h>

#include <cfloat>

HWY_BEFORE_NAMESPACE();
namespace wc {
namespace HWY_NAMESPACE {
#if HWY_TARGET != HWY_SCALAR  // the SCALAR target runs the scalar references themselves

using DF = hwy::HWY_NAMESPACE::ScalableTag<float>;
using VF = hwy::HWY_NAMESPACE::Vec<DF>;
using MF = hwy::HWY_NAMESPACE::Mask<DF>;

struct V3 {
    VF x, y, z;
};

// brdf.cpp's dot3: (a.x b.x + a.y b.y) + a.z b.z.
HWY_INLINE VF Dot3(const V3& a, const V3& b) {
    namespace hn = hwy::HWY_NAMESPACE;
    return hn::Add(hn::Add(hn::Mul(a.x, b.x), hn::Mul(a.y, b.y)), hn::Mul(a.z, b.z));
}

HWY_INLINE V3 Scale(const V3& a, VF s) {
    namespace hn = hwy::HWY_NAMESPACE;
    return {hn::Mul(a.x, s), hn::Mul(a.y, s), hn::Mul(a.z, s)};
}

HWY_INLINE V3 Select(MF m, const V3& a, const V3& b) {
    namespace hn = hwy::HWY_NAMESPACE;
    return {hn::IfThenElse(m, a.x, b.x), hn::IfThenElse(m, a.y, b.y), hn::IfThenElse(m, a.z, b.z)};
}

// shade.cpp's normalize_into. A squared length in (1e-30, FLT_MAX] is used directly; outside
// it (underflow or overflow) the vector is first divided by its largest component, and only a
// zero, NaN or infinite vector has no direction (ok = false). Lanes compute both paths.
HWY_INLINE V3 Normalize(DF df, const V3& p, MF& ok) {
    namespace hn = hwy::HWY_NAMESPACE;
    const VF one = hn::Set(df, 1.0f), max_float = hn::Set(df, FLT_MAX);
    const VF length2 = Dot3(p, p);
    const MF direct = hn::And(hn::Gt(length2, hn::Set(df, 1.0e-30f)), hn::Le(length2, max_float));
    if (HWY_LIKELY(hn::AllTrue(df, direct))) {  // the usual case: skip the rescale's divisions
        ok = direct;
        return Scale(p, hn::Div(one, hn::Sqrt(length2)));
    }
    // std::max(|x|, std::max(|y|, |z|)); lanes with a NaN component fail below either way.
    const VF largest = hn::Max(hn::Abs(p.x), hn::Max(hn::Abs(p.y), hn::Abs(p.z)));
    const V3 scaled = {hn::Div(p.x, largest), hn::Div(p.y, largest), hn::Div(p.z, largest)};
    const VF scaled_length2 = Dot3(scaled, scaled);  // in [1, 3] unless a component was NaN
    const MF rescaled = hn::And(hn::And(hn::Gt(largest, hn::Zero(df)), hn::Le(largest, max_float)),
                                hn::And(hn::Ge(scaled_length2, one), hn::Le(scaled_length2, hn::Set(df, 3.0f))));
    ok = hn::Or(direct, rescaled);
    const V3 q = Select(direct, p, scaled);
    const VF q_length2 = hn::IfThenElse(direct, length2, scaled_length2);
    return Scale(q, hn::Div(one, hn::Sqrt(q_length2)));
}

#endif  // HWY_TARGET != HWY_SCALAR
}  // namespace HWY_NAMESPACE
}  // namespace wc
HWY_AFTER_NAMESPACE();

#endif  // include guard
