// The scalar reference of the skinning kernel (skinning.h): the readable formulas, in the order
// the SIMD version (skinning.cpp) evaluates them.
#include "engine/scene/skinning.h"

#include <cmath>

namespace wc {

namespace {

// The normal rule of skinning.h on the cofactor product c and determinant det.
void finish_normal(float cx, float cy, float cz, float det, float* out) {
    if (det < 0.0f) cx = -cx, cy = -cy, cz = -cz;
    const float len = std::sqrt((cx * cx + cy * cy) + cz * cz);
    if (len > 0.0f && len <= 3.40282347e38f) {
        out[0] = cx / len, out[1] = cy / len, out[2] = cz / len;
    } else if (len == 0.0f) {
        out[0] = 0.0f, out[1] = 0.0f, out[2] = 1.0f;
    } else {
        out[0] = cx, out[1] = cy, out[2] = cz;
    }
}

}  // namespace

// Linear blend skinning of one vertex at a time (glTF 2.0, skins: sum_k w_k J_k IBM_k).
void skin_vertices_reference(const SkinningInput& in, size_t begin, size_t end, float* out_positions,
                             float* out_normals) {
    for (size_t v = begin; v < end; ++v) {
        float a[12];
        const float* m0 = in.joint_rows + 12 * size_t(in.joints[v]);
        for (int c = 0; c < 12; ++c) a[c] = in.weights[v] * m0[c];
        for (int k = 1; k < in.influences; ++k) {
            const size_t slot = size_t(k) * in.count + v;
            const float w = in.weights[slot];
            const float* m = in.joint_rows + 12 * size_t(in.joints[slot]);
            for (int c = 0; c < 12; ++c) a[c] = a[c] + w * m[c];
        }
        const float x = in.positions[3 * v], y = in.positions[3 * v + 1], z = in.positions[3 * v + 2];
        for (int r = 0; r < 3; ++r)
            out_positions[3 * v + r] = ((a[4 * r] * x + a[4 * r + 1] * y) + a[4 * r + 2] * z) + a[4 * r + 3];
        // The cofactors of the 3x3 part, a[4 r + c] its row r, column c.
        const float c00 = a[5] * a[10] - a[6] * a[9], c01 = a[6] * a[8] - a[4] * a[10], c02 = a[4] * a[9] - a[5] * a[8];
        const float c10 = a[2] * a[9] - a[1] * a[10], c11 = a[0] * a[10] - a[2] * a[8], c12 = a[1] * a[8] - a[0] * a[9];
        const float c20 = a[1] * a[6] - a[2] * a[5], c21 = a[2] * a[4] - a[0] * a[6], c22 = a[0] * a[5] - a[1] * a[4];
        const float det = (a[0] * c00 + a[1] * c01) + a[2] * c02;
        const float nx = in.normals[3 * v], ny = in.normals[3 * v + 1], nz = in.normals[3 * v + 2];
        finish_normal((c00 * nx + c01 * ny) + c02 * nz, (c10 * nx + c11 * ny) + c12 * nz,
                      (c20 * nx + c21 * ny) + c22 * nz, det, out_normals + 3 * v);
    }
}

}  // namespace wc
