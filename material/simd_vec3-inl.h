// Per-target lane helpers for 3-vectors, shared by the Highway kernels of shade_simd.cpp and
// probe_simd.cpp: dot product, scale, select, the normalization of shade.cpp's
// normalize_into and the choice of n and v, each in the scalar code's operation order so the kernels keep its bits.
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

// A 3-vector of lanes is three VF variables, passed and returned component by component
// (x, y, z), never a struct or an array of vectors: SVE's vectors are sizeless types, which
// can be neither members nor array elements, and a struct's implicit constructors would lie
// outside the per-target attribute region (NEON's "target specific option mismatch").

// brdf.cpp's dot3: (a.x b.x + a.y b.y) + a.z b.z.
HWY_INLINE VF Dot3(VF ax, VF ay, VF az, VF bx, VF by, VF bz) {
    namespace hn = hwy::HWY_NAMESPACE;
    return hn::Add(hn::Add(hn::Mul(ax, bx), hn::Mul(ay, by)), hn::Mul(az, bz));
}

// (x, y, z) *= s, in place.
HWY_INLINE void Scale3(VF& x, VF& y, VF& z, VF s) {
    namespace hn = hwy::HWY_NAMESPACE;
    x = hn::Mul(x, s);
    y = hn::Mul(y, s);
    z = hn::Mul(z, s);
}

// o = m ? a : b per lane and component (o may be a or b).
HWY_INLINE void Select3(MF m, VF ax, VF ay, VF az, VF bx, VF by, VF bz, VF& ox, VF& oy, VF& oz) {
    namespace hn = hwy::HWY_NAMESPACE;
    ox = hn::IfThenElse(m, ax, bx);
    oy = hn::IfThenElse(m, ay, by);
    oz = hn::IfThenElse(m, az, bz);
}

// shade.cpp's normalize_into, in place; returns where the vector has a direction. A squared
// length in (1e-30, FLT_MAX] is used directly; outside it (underflow or overflow) the vector
// is first divided by its largest component, and only a zero, NaN or infinite vector has no
// direction (false lanes). Lanes compute both paths.
HWY_INLINE MF Normalize(DF df, VF& x, VF& y, VF& z) {
    namespace hn = hwy::HWY_NAMESPACE;
    const VF one = hn::Set(df, 1.0f), max_float = hn::Set(df, FLT_MAX);
    const VF length2 = Dot3(x, y, z, x, y, z);
    const MF direct = hn::And(hn::Gt(length2, hn::Set(df, 1.0e-30f)), hn::Le(length2, max_float));
    if (HWY_LIKELY(hn::AllTrue(df, direct))) {  // the usual case: skip the rescale's divisions
        Scale3(x, y, z, hn::Div(one, hn::Sqrt(length2)));
        return direct;
    }
    // std::max(|x|, std::max(|y|, |z|)); lanes with a NaN component fail below either way.
    const VF largest = hn::Max(hn::Abs(x), hn::Max(hn::Abs(y), hn::Abs(z)));
    const VF sx = hn::Div(x, largest), sy = hn::Div(y, largest), sz = hn::Div(z, largest);
    const VF scaled_length2 = Dot3(sx, sy, sz, sx, sy, sz);  // in [1, 3] unless a component was NaN
    const MF rescaled = hn::And(hn::And(hn::Gt(largest, hn::Zero(df)), hn::Le(largest, max_float)),
                                hn::And(hn::Ge(scaled_length2, one), hn::Le(scaled_length2, hn::Set(df, 3.0f))));
    Select3(direct, x, y, z, sx, sy, sz, x, y, z);
    const VF q_length2 = hn::IfThenElse(direct, length2, scaled_length2);
    Scale3(x, y, z, hn::Div(one, hn::Sqrt(q_length2)));
    return hn::Or(direct, rescaled);
}

// unit_vectors.h's unit_normal_and_view: (ux, uy, uz) and (wx, wy, wz) normalized into n and v;
// where one has no direction it takes the other's, and where neither has, both are +z.
HWY_INLINE void UnitNormalAndView(DF df, VF ux, VF uy, VF uz, VF wx, VF wy, VF wz, VF& nx, VF& ny, VF& nz, VF& vx,
                                  VF& vy, VF& vz) {
    namespace hn = hwy::HWY_NAMESPACE;
    const MF has_n = Normalize(df, ux, uy, uz);
    const MF has_v = Normalize(df, wx, wy, wz);
    const VF zero = hn::Zero(df), one = hn::Set(df, 1.0f);
    Select3(has_v, wx, wy, wz, zero, zero, one, nx, ny, nz);
    Select3(has_n, ux, uy, uz, nx, ny, nz, nx, ny, nz);
    Select3(has_n, ux, uy, uz, zero, zero, one, vx, vy, vz);
    Select3(has_v, wx, wy, wz, vx, vy, vz, vx, vy, vz);
}

#endif  // HWY_TARGET != HWY_SCALAR
}  // namespace HWY_NAMESPACE
}  // namespace wc
HWY_AFTER_NAMESPACE();

#endif  // include guard
