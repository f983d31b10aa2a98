// Linear blend skinning of a mesh's vertices (glTF 2.0, skins): each vertex by the weighted sum
// of its joints' matrices, positions by that blend, normals by its inverse transpose. A plain
// scalar reference and a Highway SIMD version (dynamic dispatch) compute the same float
// formulas in the same order, so they give the same bits (tested on every target).
#pragma once

#include <cstddef>
#include <cstdint>

namespace wc {

// One mesh's skinning inputs. Joint matrices are the affine 3x4 rows of joint global transform
// x inverse bind matrix: joint j's row r at joint_rows[12 j + 4 r .. 12 j + 4 r + 3].
struct SkinningInput {
    const float* positions = nullptr;  // count x 3, bind pose (object space)
    const float* normals = nullptr;    // count x 3
    const int32_t* joints = nullptr;   // influences x count, influence-major; each a valid joint
    const float* weights = nullptr;    // influences x count, summing to 1 per vertex
    int influences = 4;                // 1..8
    const float* joint_rows = nullptr;
    size_t count = 0;
};

// Vertices [begin, end): out_positions = A p and out_normals = normalize(sign(det) cof(A) n),
// A = sum_k w_k M_{j_k} (in influence order), cof(A) the cofactor matrix of its 3x3 part,
// which is det(A) times its inverse transpose, so the normal is that of the glTF rule without
// a division. A zero normal becomes +Z (as the loader's), a non-finite one stays.
void skin_vertices_reference(const SkinningInput& in, size_t begin, size_t end, float* out_positions,
                             float* out_normals);
void skin_vertices_simd(const SkinningInput& in, size_t begin, size_t end, float* out_positions, float* out_normals);

}  // namespace wc
