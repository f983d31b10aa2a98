#include "engine/raster/raster.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace wc {

namespace {

int64_t floor_div(int64_t a, int64_t b) {  // b > 0
    int64_t q = a / b;
    return (a % b != 0 && a < 0) ? q - 1 : q;
}

}  // namespace

bool project_vertex(const glm::vec4& c, int width, int height, ScreenVertex& out) {
    if (!(c.w > 0.0f)) return false;  // clipping leaves w >= near; reject anything else (NaN)
    out.inv_w = 1.0f / c.w;
    double sx = (double(c.x) * out.inv_w * 0.5 + 0.5) * width;
    double sy = (0.5 - double(c.y) * out.inv_w * 0.5) * height;  // rows top to bottom
    // The guard band keeps |sx|, |sy| well inside 2^15; anything else is malformed input.
    if (!(std::fabs(sx) < 65536.0 && std::fabs(sy) < 65536.0)) return false;
    out.x = round_half_away(sx * kSubpixelOne);
    out.y = round_half_away(sy * kSubpixelOne);
    out.z = c.z * out.inv_w;
    return true;
}

namespace {

const glm::vec3 kIdentityBary[3] = {glm::vec3(1, 0, 0), glm::vec3(0, 1, 0), glm::vec3(0, 0, 1)};

bool setup_core(const ScreenVertex* v[3], const glm::vec3* bary[3], bool clipped, int width, int height, CullMode cull,
                uint32_t source, SetupTriangle& out) {
    // Twice the signed area in y-down screen space: negative for glTF/GL front faces (CCW).
    int64_t area2 = (v[1]->x - v[0]->x) * (v[2]->y - v[0]->y) - (v[2]->x - v[0]->x) * (v[1]->y - v[0]->y);
    if (area2 == 0) return false;
    bool back_facing = area2 > 0;
    if (back_facing && cull == CullMode::Back) return false;
    // Vertices keep their order (so barycentrics are the source's); the edge functions are
    // negated for front faces so that "inside" is E >= 0 either way.
    const int64_t sign = back_facing ? 1 : -1;
    int64_t px[3], py[3];
    float z[3];
    for (int i = 0; i < 3; ++i) {
        px[i] = v[i]->x;
        py[i] = v[i]->y;
        z[i] = v[i]->z;
        out.inv_w[i] = v[i]->inv_w;
        out.source_bary[i] = *bary[i];
    }
    int64_t min_x = std::min({px[0], px[1], px[2]}), max_x = std::max({px[0], px[1], px[2]});
    int64_t min_y = std::min({py[0], py[1], py[2]}), max_y = std::max({py[0], py[1], py[2]});
    // Pixel p is a candidate when its centre p*256 + 128 lies in the fixed-point bounds.
    const int64_t half = kSubpixelOne / 2;
    int64_t bx0 = std::max<int64_t>(0, -floor_div(-(min_x - half), kSubpixelOne));
    int64_t by0 = std::max<int64_t>(0, -floor_div(-(min_y - half), kSubpixelOne));
    int64_t bx1 = std::min<int64_t>(width - 1, floor_div(max_x - half, kSubpixelOne));
    int64_t by1 = std::min<int64_t>(height - 1, floor_div(max_y - half, kSubpixelOne));
    if (bx0 > bx1 || by0 > by1) return false;
    out.min_x = int32_t(bx0);
    out.min_y = int32_t(by0);
    out.max_x = int32_t(bx1);
    out.max_y = int32_t(by1);

    // Edge k is opposite vertex k: from vertex (k+1)%3 to (k+2)%3.
    for (int k = 0; k < 3; ++k) {
        int i = (k + 1) % 3, j = (k + 2) % 3;
        int64_t a = sign * (py[i] - py[j]);
        int64_t b = sign * (px[j] - px[i]);
        int64_t c = sign * (px[i] * py[j] - px[j] * py[i]);
        // Top-left rule (y down, inside on the right of i->j): a left edge has a > 0, a top edge
        // a == 0 and b > 0. Pixels exactly on any other edge belong to the neighbour.
        bool top_left = a > 0 || (a == 0 && b > 0);
        // E at pixel centre (x, y) with fixed-point centre coordinates X = 256 x + 128.
        out.a[k] = a * kSubpixelOne;
        out.b[k] = b * kSubpixelOne;
        out.c[k] = c + (a + b) * half - (top_left ? 0 : 1);
    }
    // Affine barycentrics and depth relative to the bounds corner, formed exactly in double
    // (lambda_k = E_k / area with both signed: the orientation cancels).
    double inv_area = 1.0 / double(area2);
    double cx = double(bx0) * kSubpixelOne + half, cy = double(by0) * kSubpixelOne + half;
    double l0[3], ldx[3], ldy[3];
    for (int k = 1; k < 3; ++k) {
        int i = (k + 1) % 3, j = (k + 2) % 3;
        double a = double(py[i] - py[j]), b = double(px[j] - px[i]);
        l0[k] = (a * (cx - double(px[i])) + b * (cy - double(py[i]))) * inv_area;  // E without the fill bias
        ldx[k] = a * kSubpixelOne * inv_area;
        ldy[k] = b * kSubpixelOne * inv_area;
    }
    out.l1_0 = float(l0[1]), out.l1_dx = float(ldx[1]), out.l1_dy = float(ldy[1]);
    out.l2_0 = float(l0[2]), out.l2_dx = float(ldx[2]), out.l2_dy = float(ldy[2]);
    double dz1 = double(z[1]) - z[0], dz2 = double(z[2]) - z[0];
    out.z0 = float(z[0] + l0[1] * dz1 + l0[2] * dz2);
    out.z_dx = float(ldx[1] * dz1 + ldx[2] * dz2);
    out.z_dy = float(ldy[1] * dz1 + ldy[2] * dz2);
    out.source = source;
    out.back_facing = back_facing;
    out.clipped = clipped;
    return true;
}

}  // namespace

bool setup_triangle(const ClipVertex& v0, const ClipVertex& v1, const ClipVertex& v2, int width, int height,
                    CullMode cull, uint32_t source, SetupTriangle& out) {
    ScreenVertex s[3];
    const ClipVertex* c[3] = {&v0, &v1, &v2};
    bool clipped = false;
    for (int i = 0; i < 3; ++i) {
        if (!project_vertex(c[i]->clip, width, height, s[i])) return false;
        clipped |= c[i]->source_bary != kIdentityBary[i];
    }
    const ScreenVertex* v[3] = {&s[0], &s[1], &s[2]};
    const glm::vec3* bary[3] = {&v0.source_bary, &v1.source_bary, &v2.source_bary};
    return setup_core(v, bary, clipped, width, height, cull, source, out);
}

bool setup_projected_triangle(const ScreenVertex& v0, const ScreenVertex& v1, const ScreenVertex& v2, int width,
                              int height, CullMode cull, uint32_t source, SetupTriangle& out) {
    const ScreenVertex* v[3] = {&v0, &v1, &v2};
    const glm::vec3* bary[3] = {&kIdentityBary[0], &kIdentityBary[1], &kIdentityBary[2]};
    return setup_core(v, bary, false, width, height, cull, source, out);
}

uint64_t block_coverage(const SetupTriangle& tri, int x0, int y0) {
    uint64_t mask = 0;
    for (int row = 0; row < kBlockSize; ++row) {
        int y = y0 + row;
        if (y < tri.min_y || y > tri.max_y) continue;
        for (int col = 0; col < kBlockSize; ++col) {
            int x = x0 + col;
            if (x < tri.min_x || x > tri.max_x) continue;
            bool inside = true;
            for (int k = 0; k < 3; ++k) inside &= tri.a[k] * x + tri.b[k] * y + tri.c[k] >= 0;
            if (inside) mask |= uint64_t(1) << (row * kBlockSize + col);
        }
    }
    return mask;
}

glm::vec3 screen_barycentrics(const SetupTriangle& tri, int x, int y) {
    float dx = float(x - tri.min_x), dy = float(y - tri.min_y);
    float l1 = tri.l1_0 + tri.l1_dx * dx + tri.l1_dy * dy;
    float l2 = tri.l2_0 + tri.l2_dx * dx + tri.l2_dy * dy;
    return {1.0f - l1 - l2, l1, l2};
}

float triangle_depth(const SetupTriangle& tri, int x, int y) {
    float dx = float(x - tri.min_x), dy = float(y - tri.min_y);
    return (tri.z0 + tri.z_dx * dx) + tri.z_dy * dy;
}

glm::vec3 source_barycentrics(const SetupTriangle& tri, glm::vec3 lambda) {
    // 1/w is affine in screen space; attribute/w too: divide by the interpolated 1/w.
    glm::vec3 q = lambda * glm::vec3(tri.inv_w[0], tri.inv_w[1], tri.inv_w[2]);
    float sum = q.x + q.y + q.z;
    // Helper pixels extrapolated past the horizon can make the sum vanish: fall back to affine.
    glm::vec3 b = (std::fabs(sum) > std::numeric_limits<float>::min()) ? q / sum : lambda;
    return b.x * tri.source_bary[0] + b.y * tri.source_bary[1] + b.z * tri.source_bary[2];
}

}  // namespace wc
