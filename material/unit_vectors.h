// Unit normal and view vectors of a shading point, shared by every scalar kernel of material/
// (shade.cpp, probe.cpp) so a probe pass sees exactly the n and v of the shading before it.
// The SIMD kernels mirror these in lanes (shade_simd.cpp's Normalize, probe_simd.cpp).
#pragma once

#include <glm/vec3.hpp>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>

namespace wc::unit_vectors {

// Squared lengths in (kMinLength2, FLT_MAX] are normalized directly. Outside that range the
// square underflowed or overflowed (|x| below about 1e-15 or above 1.8e19, e.g. normals of an
// instance scaled by 1e20 or 1e-20) though the vector may still have a direction: it is first
// divided by its largest component. Only a zero, NaN or infinite vector has no direction and
// takes the fallback.
inline constexpr float kMinLength2 = 1.0e-30f;

inline bool normalize_into(float x, float y, float z, glm::vec3& out) {
    float length2 = (x * x + y * y) + z * z;
    if (!(length2 > kMinLength2 && length2 <= std::numeric_limits<float>::max())) {
        const float largest = std::max(std::fabs(x), std::max(std::fabs(y), std::fabs(z)));
        if (!(largest > 0.0f && largest <= std::numeric_limits<float>::max())) return false;
        x /= largest, y /= largest, z /= largest;
        length2 = (x * x + y * y) + z * z;  // in [1, 3] unless a component was NaN
        if (!(length2 >= 1.0f && length2 <= 3.0f)) return false;
    }
    const float inv_length = 1.0f / std::sqrt(length2);
    out = glm::vec3(x * inv_length, y * inv_length, z * inv_length);
    return true;
}

// Unit n and v at point k of a structure-of-arrays batch (any struct with nx..nz, vx..vz).
// Degenerate input never gives NaN: a zero (or non-finite) view vector looks along the normal
// (v = n); a zero normal faces the viewer (n = v); both zero give n = v = (0, 0, 1).
template <class Inputs>
inline void unit_normal_and_view(const Inputs& in, size_t k, glm::vec3& n, glm::vec3& v) {
    const bool has_n = normalize_into(in.nx[k], in.ny[k], in.nz[k], n);
    const bool has_v = normalize_into(in.vx[k], in.vy[k], in.vz[k], v);
    if (!has_n && !has_v) {
        n = v = glm::vec3(0.0f, 0.0f, 1.0f);
    } else if (!has_n) {
        n = v;
    } else if (!has_v) {
        v = n;
    }
}

}  // namespace wc::unit_vectors
