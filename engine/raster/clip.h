// Homogeneous clip space: the one per-vertex outcode rule (which frustum planes a vertex lies
// outside, and whether it leaves the guard band), the triangle tests built on it, and
// Sutherland-Hodgman clipping against the near and far planes and the guard band.
#pragma once

#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>

namespace wc {

// Guard band: vertices are clipped to this many pixels around the viewport centre, so huge
// triangles neither overflow fixed point nor get lost.
inline constexpr float kGuardBandPixels = 16384.0f;

// Largest |x| or |y| of a triangle's clip-space vertices, relative to its largest |w|, that
// clipping handles exactly (to 1/256 px): past it, interpolation in double between vertices that
// far apart cannot place the clipped vertices accurately, so such triangles are refused and
// counted (FrameCounters::triangles_out_of_range) rather than drawn wrong.
inline constexpr double kMaxClipRatio = 4398046511104.0;  // 2^42

// Per-vertex outcode bits (GL clip space: -w <= x, y, z <= w inside the frustum).
enum : uint16_t {
    kOutRight = 1,
    kOutLeft = 2,
    kOutTop = 4,
    kOutBottom = 8,
    kOutNear = 16,
    kOutFar = 32,        // frustum
    kOutGuard = 64,      // outside the guard band: needs clipping
    kOutNonFinite = 128  // NaN or Inf in what the vertex carries (set by the vertex stage)
};
inline constexpr uint16_t kFrustumBits = kOutRight | kOutLeft | kOutTop | kOutBottom | kOutNear | kOutFar;
inline constexpr uint16_t kClipBits = kOutNear | kOutFar | kOutGuard;

// The outcode of one clip-space vertex; guard_x, guard_y are the guard band's half extents in
// NDC units. Inline: the vertex stage calls it per vertex.
inline uint16_t clip_outcode(const glm::vec4& c, float guard_x, float guard_y) {
    uint16_t code = 0;
    code |= c.x > c.w ? kOutRight : 0;
    code |= c.x < -c.w ? kOutLeft : 0;
    code |= c.y > c.w ? kOutTop : 0;
    code |= c.y < -c.w ? kOutBottom : 0;
    code |= c.z < -c.w ? kOutNear : 0;
    code |= c.z > c.w ? kOutFar : 0;
    if (!(std::fabs(c.x) <= guard_x * c.w && std::fabs(c.y) <= guard_y * c.w)) code |= kOutGuard;
    return code;
}

// All three vertices outside one frustum plane: the triangle is trivially invisible.
inline bool outside_one_plane(uint16_t o0, uint16_t o1, uint16_t o2) { return (o0 & o1 & o2 & kFrustumBits) != 0; }

// A vertex outside the near or far plane or the guard band: the triangle needs clipping.
inline bool needs_clipping(uint16_t o0, uint16_t o1, uint16_t o2) { return ((o0 | o1 | o2) & kClipBits) != 0; }

// Whether clipping can place the triangle's clipped vertices exactly (kMaxClipRatio).
inline bool clip_in_range(const std::array<glm::vec4, 3>& clip) {
    double extent = 0.0, depth = 0.0;
    for (const glm::vec4& c : clip) {
        extent = std::max({extent, std::fabs(double(c.x)), std::fabs(double(c.y))});
        depth = std::max(depth, std::fabs(double(c.w)));
    }
    return extent <= kMaxClipRatio * depth;
}

// A vertex after clipping: clip-space position, and its barycentric weights with respect to
// the source triangle's three vertices (identity for unclipped vertices), so attributes are
// interpolated from the source vertices whatever clipping did.
struct ClipVertex {
    glm::vec4 clip;
    glm::vec3 source_bary;
};

// Sutherland-Hodgman clipping of one triangle against the near and far planes and the guard
// band, in homogeneous clip space (GL convention: -w <= z <= w). Writes a convex polygon of up
// to kMaxClipVertices vertices and returns its vertex count (0 when nothing is left).
inline constexpr int kMaxClipVertices = 9;
int clip_triangle(const std::array<glm::vec4, 3>& clip, float guard_x, float guard_y,
                  std::array<ClipVertex, kMaxClipVertices>& out);

}  // namespace wc
