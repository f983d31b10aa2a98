#include "engine/raster/clip.h"

#include <utility>

namespace wc {

namespace {

// Signed distances to the clip planes, inside >= 0 (GL clip space: -w <= z <= w). Double:
// vertices thousands of times outside the screen must still land on the plane.
struct PlaneSet {
    double guard_x, guard_y;
    static constexpr int kCount = 6;
    double distance(int plane, const glm::dvec4& c) const {
        switch (plane) {
            case 0: return c.z + c.w;             // near
            case 1: return c.w - c.z;             // far
            case 2: return guard_x * c.w - c.x;   // guard band right
            case 3: return guard_x * c.w + c.x;   // guard band left
            case 4: return guard_y * c.w - c.y;   // guard band top
            default: return guard_y * c.w + c.y;  // guard band bottom
        }
    }
};

}  // namespace

int clip_triangle(const std::array<glm::vec4, 3>& clip, float guard_x, float guard_y,
                  std::array<ClipVertex, kMaxClipVertices>& out) {
    struct Vertex {
        glm::dvec4 clip;
        glm::dvec3 bary;
    };
    PlaneSet planes{guard_x, guard_y};
    Vertex a_buf[kMaxClipVertices], b_buf[kMaxClipVertices];
    Vertex* src = a_buf;
    Vertex* dst = b_buf;
    int count = 3;
    for (int i = 0; i < 3; ++i) {
        src[i].clip = glm::dvec4(clip[i]);
        src[i].bary = glm::dvec3(0.0);
        src[i].bary[i] = 1.0;
    }
    // Each plane adds at most one vertex to a convex polygon: 3 + 6 = kMaxClipVertices.
    for (int p = 0; p < PlaneSet::kCount && count > 0; ++p) {
        int written = 0;
        for (int i = 0; i < count; ++i) {
            const Vertex& a = src[i];
            const Vertex& b = src[(i + 1) % count];
            double da = planes.distance(p, a.clip), db = planes.distance(p, b.clip);
            bool a_in = da >= 0.0, b_in = db >= 0.0;
            if (a_in) dst[written++] = a;
            if (a_in != b_in) {
                // Interpolate from the inside vertex so the same edge always gives the same point.
                const Vertex& in = a_in ? a : b;
                const Vertex& outside = a_in ? b : a;
                double din = a_in ? da : db, dout = a_in ? db : da;
                double t = din / (din - dout);
                dst[written++] = {in.clip + t * (outside.clip - in.clip), in.bary + t * (outside.bary - in.bary)};
            }
        }
        count = written;
        std::swap(src, dst);
    }
    for (int i = 0; i < count; ++i) out[i] = {glm::vec4(src[i].clip), glm::vec3(src[i].bary)};
    return count;
}

}  // namespace wc
