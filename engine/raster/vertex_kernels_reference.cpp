// The scalar reference of the vertex kernel (vertex_kernels.h): one vertex at a time, in glm.
#include "engine/raster/clip.h"
#include "engine/raster/vertex_kernels.h"

#include <cmath>

namespace wc {

namespace {

// A NaN or Inf anywhere the shading reads of a vertex (clip position, normal, uv, object
// position). One sum answers for the common all-finite case; the element test only when it
// is not finite (an overflow of finite terms must not drop the vertex).
bool vertex_finite(const glm::vec4& c, const glm::vec3& n, const glm::vec2& uv, const glm::vec3& p) {
    const float sum = (c.x + c.y + c.z + c.w) + (n.x + n.y + n.z) + (uv.x + uv.y) + (p.x + p.y + p.z);
    return std::isfinite(sum) ||
           (std::isfinite(c.x) && std::isfinite(c.y) && std::isfinite(c.z) && std::isfinite(c.w) &&
            std::isfinite(n.x) && std::isfinite(n.y) && std::isfinite(n.z) && std::isfinite(uv.x) &&
            std::isfinite(uv.y) && std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z));
}

}  // namespace

void transform_vertices_reference(const VertexTransform& t, const VertexStreams& s, size_t begin, size_t end) {
    for (size_t k = begin; k < end; ++k) {
        const glm::vec4 wp = t.world * glm::vec4(s.positions[k], 1.0f);
        const glm::vec4 c = t.view_proj * wp;
        s.clip[k] = c;
        GatherVertex& gv = s.gather[k];
        const glm::vec3 wn = t.normal * s.normals[k];
        const glm::vec3& p = s.object_positions[k];
        gv.u = s.uvs[k].x, gv.v = s.uvs[k].y;
        for (int e = 0; e < 3; ++e) gv.p[e] = p[e], gv.n[e] = wn[e], gv.wp[e] = wp[e];
        gv.st = 0.0f;
        // A non-finite vertex drops its triangles; they are counted, and the rest of the frame renders.
        if (!vertex_finite(c, wn, s.uvs[k], p)) {
            s.outcode[k] = kOutNonFinite;
            continue;
        }
        uint16_t code = clip_outcode(c, t.guard_x, t.guard_y);
        if (!(code & kClipBits) && !project_vertex(c, t.width, t.height, s.screen[k])) code |= kOutGuard;
        s.outcode[k] = code;
    }
}

}  // namespace wc
