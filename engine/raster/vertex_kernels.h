// The vertex stage's per-vertex work across vertices: object -> world -> clip, the world normal,
// the gather record, the outcode (clip.h) and, where no clipping is needed, the projected screen
// vertex (project_vertex). A plain scalar reference and a Highway version (dynamic dispatch)
// compute the same float and double formulas in the same order, so they give the same bits
// (tested on every target); the last vertices that do not fill a vector go through the reference.
#pragma once

#include "engine/raster/raster.h"
#include "engine/raster/tile_kernels.h"

#include <glm/mat3x3.hpp>
#include <glm/mat4x4.hpp>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

#include <cstddef>
#include <cstdint>

namespace wc {

// One instance's transforms and the frame's viewport.
struct VertexTransform {
    glm::mat4 world{1.0f};                 // object -> world (identity for a mesh already posed in world space)
    glm::mat4 view_proj{1.0f};             // world -> clip
    glm::mat3 normal{1.0f};                // world normals: the 3x3 of normal_matrix(world), in float
    float guard_x = 1.0f, guard_y = 1.0f;  // the guard band's half extents in NDC units
    int width = 0, height = 0;             // the viewport, in pixels
};

// One instance's vertex arrays, read and written at the same indices.
struct VertexStreams {
    const glm::vec3* positions = nullptr;         // transformed by world (posed, or the mesh's)
    const glm::vec3* normals = nullptr;           // transformed by normal
    const glm::vec2* uvs = nullptr;               // TEXCOORD_0
    const glm::vec3* object_positions = nullptr;  // the noise domain: the mesh's own positions
    glm::vec4* clip = nullptr;
    GatherVertex* gather = nullptr;
    ScreenVertex* screen = nullptr;
    uint16_t* outcode = nullptr;
};

// Vertices [begin, end): clip = view_proj world (p, 1); gather = uv, object position, world
// normal, world position and st = 0 (the static term is the caller's); outcode = kOutNonFinite
// where anything the shading reads is NaN or Inf, else clip_outcode, plus kOutGuard where
// project_vertex fails; screen = project_vertex's vertex where the outcode has no kClipBits
// (unspecified elsewhere).
void transform_vertices_reference(const VertexTransform& t, const VertexStreams& s, size_t begin, size_t end);
void transform_vertices_simd(const VertexTransform& t, const VertexStreams& s, size_t begin, size_t end);

}  // namespace wc
