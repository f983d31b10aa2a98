// The fixed-function rasterizer: fixed-point triangle setup with the top-left fill rule, binning
// into screen tiles, and block coverage (homogeneous clipping: clip.h). Every kernel here is the
// plain scalar reference over a batch; SIMD versions replace the insides, not the interfaces.
#pragma once

#include "engine/raster/clip.h"

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

#include <array>
#include <cmath>
#include <cstdint>
#include <vector>

namespace wc {

inline constexpr int kSubpixelBits = 8;  // 1/256 pixel vertex precision
inline constexpr int kSubpixelOne = 1 << kSubpixelBits;
inline constexpr int kTileSize = 64;  // pixels per tile side (binning unit)
inline constexpr int kBlockSize = 8;  // pixels per block side (coverage mask unit)
inline constexpr int kBlocksPerTile = kTileSize / kBlockSize;
// Largest image side. With the guard band (clip.h), fixed-point vertices stay within 2^23 and
// edge-function products within 2^47: int64 is exact.
inline constexpr int kMaxImageSide = 8192;

// A triangle ready to rasterize: fixed-point edge functions, screen bounds, and the planes used
// to interpolate depth and perspective-correct barycentrics.
struct SetupTriangle {
    // Edge function i is E_i(x, y) = a[i] x + b[i] y + c[i] in 8.8 fixed point at pixel
    // centres; a pixel is covered when all three are >= 0 (the top-left rule is folded into c).
    int64_t a[3], b[3], c[3];
    int32_t min_x, min_y, max_x, max_y;  // inclusive pixel bounds, clipped to the viewport
    // Screen-space (affine) barycentrics of vertices 1 and 2 at the centre of pixel (x, y):
    // lambda = l0 + ldx (x - min_x) + ldy (y - min_y). Measured from the triangle's own corner so
    // float keeps its precision far from the image origin.
    float l1_0, l1_dx, l1_dy, l2_0, l2_dx, l2_dy;
    // NDC depth, affine in screen space: z = (z0 + z_dx (x - min_x)) + z_dy (y - min_y).
    float z0, z_dx, z_dy;
    float inv_w[3];            // 1 / w of the three vertices (for perspective correction)
    glm::vec3 source_bary[3];  // barycentrics of each vertex in the source triangle
    uint32_t source;           // index of the source triangle in the frame's triangle list
    bool back_facing;          // drawn from its back (double-sided materials): flip the normal
    bool clipped;              // source_bary is not the identity
};

// A vertex projected to the screen: 8.8 fixed-point position (rows top to bottom), NDC depth
// and 1/w. Computed once per vertex by the vertex stage for vertices that need no clipping.
struct ScreenVertex {
    int64_t x, y;
    float z, inv_w;
};

// std::llround (halves away from zero) for |x| < 2^52, inline: the library call was most of
// project_vertex's time. Exact there: the conversion truncates and x - t is representable.
inline int64_t round_half_away(double x) {
    const int64_t t = int64_t(x);
    const double frac = x - double(t);
    return t + (frac >= 0.5) - (frac <= -0.5);
}

// Projects a clip-space vertex with w > 0 inside the guard band; false for anything else.
bool project_vertex(const glm::vec4& clip, int width, int height, ScreenVertex& out);

enum class CullMode { Back, None };

// Fixed-point setup of a (clipped) triangle in a width x height viewport. Returns false when the
// triangle is culled: back-facing under CullMode::Back, zero area after snapping, or no pixel
// centre inside the viewport bounds.
bool setup_triangle(const ClipVertex& v0, const ClipVertex& v1, const ClipVertex& v2, int width, int height,
                    CullMode cull, uint32_t source, SetupTriangle& out);

// The same setup from already projected vertices of an unclipped triangle (identity
// barycentrics); gives bit-identical results to setup_triangle.
bool setup_projected_triangle(const ScreenVertex& v0, const ScreenVertex& v1, const ScreenVertex& v2, int width,
                              int height, CullMode cull, uint32_t source, SetupTriangle& out);

// Coverage of one 8x8 block whose top-left pixel is (x0, y0): bit (row * 8 + col) is set when
// the pixel centre is inside the triangle and inside the viewport bounds of the triangle.
uint64_t block_coverage(const SetupTriangle& tri, int x0, int y0);

// Depth of the triangle at the centre of pixel (x, y): z interpolated affinely in screen space.
float triangle_depth(const SetupTriangle& tri, int x, int y);

// Screen-space barycentrics (lambda0, lambda1, lambda2) at the centre of pixel (x, y); helper
// pixels outside the triangle extrapolate the same planes.
glm::vec3 screen_barycentrics(const SetupTriangle& tri, int x, int y);

// Perspective-correct barycentrics in the source triangle from screen-space ones.
glm::vec3 source_barycentrics(const SetupTriangle& tri, glm::vec3 lambda);

}  // namespace wc
