// Rasterizer conformance in the manner of the trusted suites: piglit's
// triangle-rasterization-overdraw (a fan hits every pixel exactly once), dEQP's fill_rules (a
// rotated grid of quads has no double hits and no holes), and agreement of tiny triangles with
// a plain fixed-point reference rasterizer written independently here.
#include "engine/raster/raster.h"

#include <catch2/catch.hpp>

#include <cmath>
#include <cstdint>
#include <iomanip>
#include <random>
#include <vector>

namespace {

using wc::ClipVertex;
using wc::SetupTriangle;

constexpr double kPi = 3.14159265358979323846;

// A vertex at screen position (sx, sy) in a width x height viewport (w = 1).
ClipVertex screen_vertex(double sx, double sy, int width, int height) {
    ClipVertex v;
    v.clip = glm::vec4(float(2.0 * sx / width - 1.0), float(1.0 - 2.0 * sy / height), 0.0f, 1.0f);
    v.source_bary = glm::vec3(1.0f, 0.0f, 0.0f);
    return v;
}

// Adds the pixel hits of one triangle to `hits` through setup_triangle and block_coverage.
void rasterize(const ClipVertex& a, const ClipVertex& b, const ClipVertex& c, int width, int height,
               std::vector<int>& hits, wc::CullMode cull = wc::CullMode::None) {
    SetupTriangle tri;
    if (!wc::setup_triangle(a, b, c, width, height, cull, 0, tri)) return;
    for (int by = tri.min_y / wc::kBlockSize; by <= tri.max_y / wc::kBlockSize; ++by)
        for (int bx = tri.min_x / wc::kBlockSize; bx <= tri.max_x / wc::kBlockSize; ++bx) {
            uint64_t mask = wc::block_coverage(tri, bx * wc::kBlockSize, by * wc::kBlockSize);
            for (int bit = 0; bit < 64; ++bit)
                if (mask >> bit & 1) {
                    int x = bx * wc::kBlockSize + (bit & 7), y = by * wc::kBlockSize + (bit >> 3);
                    REQUIRE(x < width);
                    REQUIRE(y < height);
                    ++hits[size_t(y) * width + x];
                }
        }
}

// Independent reference: pixel centres against edges of 1/256-snapped vertices, with the
// top-left rule stated the D3D way (y down, clockwise): an edge is "top" when horizontal with
// the third vertex below it, "left" when it goes up.
std::vector<int> reference_coverage(const int64_t X[3], const int64_t Y[3], int width, int height) {
    std::vector<int> out(size_t(width) * height, 0);
    int64_t x[3] = {X[0], X[1], X[2]}, y[3] = {Y[0], Y[1], Y[2]};
    int64_t area = (x[1] - x[0]) * (y[2] - y[0]) - (x[2] - x[0]) * (y[1] - y[0]);
    if (area == 0) return out;
    if (area < 0) {  // make it clockwise on a y-down screen
        std::swap(x[1], x[2]);
        std::swap(y[1], y[2]);
    }
    for (int py = 0; py < height; ++py)
        for (int px = 0; px < width; ++px) {
            int64_t cx = int64_t(px) * 256 + 128, cy = int64_t(py) * 256 + 128;
            bool inside = true;
            for (int e = 0; e < 3; ++e) {
                int i = e, j = (e + 1) % 3;
                int64_t cross = (x[j] - x[i]) * (cy - y[i]) - (y[j] - y[i]) * (cx - x[i]);
                bool top = y[i] == y[j] && x[j] > x[i];  // horizontal, walked rightwards: interior below
                bool left = y[j] < y[i];                 // walked upwards
                inside &= cross > 0 || (cross == 0 && (top || left));
            }
            out[size_t(py) * width + px] = inside;
        }
    return out;
}

}  // namespace

TEST_CASE("fan around a random centre hits every pixel exactly once", "[raster][conformance]") {
    const int width = 67, height = 45;  // not multiples of the block or tile size
    std::mt19937 rng(12345);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    for (int trial = 0; trial < 20; ++trial) {
        double cx = 5 + unit(rng) * (width - 10), cy = 5 + unit(rng) * (height - 10);
        const int spokes = 7 + trial;
        // Outer vertices far outside the viewport, so the fan covers all of it.
        std::vector<ClipVertex> ring;
        double angle0 = unit(rng) * 2 * kPi;
        for (int i = 0; i < spokes; ++i) {
            double angle = angle0 + 2 * kPi * (i + 0.3 * unit(rng)) / spokes;
            double r = 200 + 100 * unit(rng);
            ring.push_back(screen_vertex(cx + r * std::cos(angle), cy + r * std::sin(angle), width, height));
        }
        ClipVertex centre = screen_vertex(cx + unit(rng) / 256, cy + unit(rng) / 256, width, height);
        std::vector<int> hits(size_t(width) * height, 0);
        for (int i = 0; i < spokes; ++i) rasterize(centre, ring[i], ring[(i + 1) % spokes], width, height, hits);
        for (int y = 0; y < height; ++y)
            for (int x = 0; x < width; ++x) {
                INFO("trial " << trial << " pixel " << x << "," << y);
                REQUIRE(hits[size_t(y) * width + x] == 1);
            }
    }
}

TEST_CASE("rotated grid of quads has no double hits and no holes", "[raster][conformance]") {
    const int width = 64, height = 64;
    for (double scale : {3.7, 11.3, 40.0}) {  // 40 px quads: the 4x4 grid is larger than the viewport
        for (double degrees : {0.0, 7.0, 30.0, 45.0, 63.0}) {
            double a = degrees * kPi / 180.0;
            double ux = std::cos(a) * scale, uy = std::sin(a) * scale;   // grid axis u
            double vx = -std::sin(a) * scale, vy = std::cos(a) * scale;  // grid axis v
            double ox = width / 2.0 - 2 * (ux + vx), oy = height / 2.0 - 2 * (uy + vy);
            auto corner = [&](int i, int j) {
                return screen_vertex(ox + i * ux + j * vx, oy + i * uy + j * vy, width, height);
            };
            std::vector<int> hits(size_t(width) * height, 0);
            for (int j = 0; j < 4; ++j)
                for (int i = 0; i < 4; ++i) {
                    rasterize(corner(i, j), corner(i + 1, j), corner(i + 1, j + 1), width, height, hits);
                    rasterize(corner(i, j), corner(i + 1, j + 1), corner(i, j + 1), width, height, hits);
                }
            for (int y = 0; y < height; ++y)
                for (int x = 0; x < width; ++x) {
                    // Grid coordinates of the pixel centre; well inside or outside the grid outline
                    // (a margin for vertex snapping), the count must be exactly 1 or 0.
                    double dx = x + 0.5 - ox, dy = y + 0.5 - oy;
                    double gi = (dx * ux + dy * uy) / (scale * scale), gj = (dx * vx + dy * vy) / (scale * scale);
                    double margin = 0.02 / scale;
                    int h = hits[size_t(y) * width + x];
                    INFO("scale " << scale << " angle " << degrees << " pixel " << x << "," << y);
                    REQUIRE(h <= 1);
                    if (gi > margin && gi < 4 - margin && gj > margin && gj < 4 - margin) REQUIRE(h == 1);
                    if (gi < -margin || gi > 4 + margin || gj < -margin || gj > 4 + margin) REQUIRE(h == 0);
                }
        }
    }
}

TEST_CASE("tiny triangles at 1/256 px offsets match a fixed-point reference rasterizer", "[raster][conformance]") {
    const int width = 16, height = 16;
    std::mt19937 rng(777);
    std::uniform_int_distribution<int> pixel(2, 13), offset(-3, 3), size(-2 * 256, 2 * 256);
    int compared = 0, nonempty = 0;
    for (int trial = 0; trial < 3000; ++trial) {
        int64_t X[3], Y[3];
        int64_t bx = int64_t(pixel(rng)) * 256 + 128, by = int64_t(pixel(rng)) * 256 + 128;
        for (int i = 0; i < 3; ++i) {
            // Vertices at pixel centres nudged by a few 1/256 px, or small random spans.
            X[i] = bx + (trial % 2 ? offset(rng) : size(rng)) + (i == 1 ? 256 : 0);
            Y[i] = by + (trial % 2 ? offset(rng) : size(rng)) + (i == 2 ? 256 : 0);
        }
        std::vector<int> expected = reference_coverage(X, Y, width, height);
        std::vector<int> hits(size_t(width) * height, 0);
        rasterize(screen_vertex(X[0] / 256.0, Y[0] / 256.0, width, height),
                  screen_vertex(X[1] / 256.0, Y[1] / 256.0, width, height),
                  screen_vertex(X[2] / 256.0, Y[2] / 256.0, width, height), width, height, hits);
        for (size_t p = 0; p < hits.size(); ++p) {
            INFO("trial " << trial << " pixel " << p % width << "," << p / width);
            REQUIRE(hits[p] == expected[p]);
            nonempty += expected[p];
        }
        ++compared;
    }
    REQUIRE(compared == 3000);
    REQUIRE(nonempty > 1000);  // the sample must actually cover pixels
}

TEST_CASE("back faces are culled and reported as such", "[raster]") {
    const int width = 32, height = 32;
    // Counter-clockwise as seen on screen: a glTF front face.
    ClipVertex a = screen_vertex(4, 28, width, height), b = screen_vertex(28, 28, width, height),
               c = screen_vertex(16, 4, width, height);
    SetupTriangle tri;
    REQUIRE(wc::setup_triangle(a, b, c, width, height, wc::CullMode::Back, 0, tri));
    REQUIRE_FALSE(tri.back_facing);
    REQUIRE_FALSE(wc::setup_triangle(a, c, b, width, height, wc::CullMode::Back, 0, tri));
    REQUIRE(wc::setup_triangle(a, c, b, width, height, wc::CullMode::None, 0, tri));
    REQUIRE(tri.back_facing);
}

TEST_CASE("clipping keeps triangles crossing the near plane and huge ones", "[raster][clip]") {
    // A triangle with one vertex behind the camera (w < 0) and one far outside the guard band.
    std::array<glm::vec4, 3> clip = {glm::vec4(-0.5f, -0.5f, 0.5f, 1.0f), glm::vec4(0.5f, -0.5f, -3.0f, -1.0f),
                                     glm::vec4(1e6f, 0.5f, 0.5f, 1.0f)};
    const float guard = 8.0f;
    auto outcode = [&](const glm::vec4& c) { return wc::clip_outcode(c, guard, guard); };
    REQUIRE(outcode(clip[0]) == 0);
    REQUIRE(outcode(clip[1]) & wc::kOutNear);
    REQUIRE(outcode(clip[2]) == (wc::kOutRight | wc::kOutGuard));
    REQUIRE(wc::needs_clipping(outcode(clip[0]), outcode(clip[1]), outcode(clip[2])));
    REQUIRE_FALSE(wc::outside_one_plane(outcode(clip[0]), outcode(clip[1]), outcode(clip[2])));
    std::array<ClipVertex, wc::kMaxClipVertices> poly;
    int n = wc::clip_triangle(clip, guard, guard, poly);
    REQUIRE(n >= 3);
    for (int i = 0; i < n; ++i) {
        const glm::vec4& c = poly[i].clip;
        REQUIRE(c.z >= -c.w * 1.0001f);
        REQUIRE(std::fabs(c.x) <= guard * c.w * 1.0001f);
        float bary_sum = poly[i].source_bary.x + poly[i].source_bary.y + poly[i].source_bary.z;
        REQUIRE(bary_sum == Approx(1.0f).margin(1e-5));
        // The clipped vertex is the source triangle at its barycentrics.
        glm::vec4 back =
            poly[i].source_bary.x * clip[0] + poly[i].source_bary.y * clip[1] + poly[i].source_bary.z * clip[2];
        REQUIRE(back.x == Approx(c.x).epsilon(1e-3).margin(1e-2));
        REQUIRE(back.w == Approx(c.w).margin(1e-4));
    }
    // Entirely behind the near plane: nothing left.
    std::array<glm::vec4, 3> behind = {glm::vec4(0, 0, -2, -1), glm::vec4(1, 0, -2, -1), glm::vec4(0, 1, -2, -1)};
    REQUIRE(wc::outside_one_plane(outcode(behind[0]), outcode(behind[1]), outcode(behind[2])));
    REQUIRE(wc::clip_triangle(behind, guard, guard, poly) == 0);
}

TEST_CASE("the vertex outcode: a bit per frustum plane crossed, the guard band, planes inclusive", "[raster][clip]") {
    const float guard = 4.0f;
    // On every plane at once (|x|, |y|, |z| = w): inside, nothing to clip.
    REQUIRE(wc::clip_outcode(glm::vec4(2, -2, 2, 2), guard, guard) == 0);
    REQUIRE(wc::clip_outcode(glm::vec4(-2, 2, -2, 2), guard, guard) == 0);
    REQUIRE(wc::clip_outcode(glm::vec4(2.5f, 0, 0, 2), guard, guard) == wc::kOutRight);
    REQUIRE(wc::clip_outcode(glm::vec4(0, -2.5f, 0, 2), guard, guard) == wc::kOutBottom);
    REQUIRE(wc::clip_outcode(glm::vec4(0, 0, 2.5f, 2), guard, guard) == wc::kOutFar);
    // Outside the screen but inside the guard band (guard x w = 8): no clipping needed.
    const uint16_t left = wc::clip_outcode(glm::vec4(-8, 0, 0, 2), guard, guard);
    REQUIRE(left == wc::kOutLeft);
    REQUIRE(wc::clip_outcode(glm::vec4(-8.5f, 0, 0, 2), guard, guard) == (wc::kOutLeft | wc::kOutGuard));
    REQUIRE(wc::clip_outcode(glm::vec4(0, 9, 0, 2), guard, guard) == (wc::kOutTop | wc::kOutGuard));
    // NaN fails every comparison but the guard band's, so it is clipped, never trusted.
    REQUIRE(wc::clip_outcode(glm::vec4(NAN, 0, 0, 1), guard, guard) & wc::kOutGuard);
    // Triangles: culled only when all three share a plane, clipped when one needs it.
    const uint16_t right = wc::kOutRight, top_right = wc::kOutRight | wc::kOutTop;
    REQUIRE(wc::outside_one_plane(right, top_right, right));
    REQUIRE_FALSE(wc::outside_one_plane(left, right, right));
    REQUIRE_FALSE(wc::needs_clipping(left, right, top_right));
    REQUIRE(wc::needs_clipping(0, 0, wc::kOutNear));
}

TEST_CASE("perspective-correct barycentrics recover the source attributes", "[raster][interpolation]") {
    const int width = 64, height = 64;
    // A triangle receding in depth: w differs per vertex.
    ClipVertex v[3];
    glm::vec4 clip[3] = {glm::vec4(-0.8f, -0.8f, 0.1f, 1.0f), glm::vec4(2.4f, -2.4f, 2.5f, 3.0f),
                         glm::vec4(-0.5f, 4.0f, 4.5f, 5.0f)};
    for (int i = 0; i < 3; ++i) {
        v[i].clip = clip[i];
        v[i].source_bary = glm::vec3(0.0f);
        v[i].source_bary[i] = 1.0f;
    }
    SetupTriangle tri;
    REQUIRE(wc::setup_triangle(v[0], v[1], v[2], width, height, wc::CullMode::None, 0, tri));
    // At each covered pixel, the perspective-correct barycentrics reproduce the pixel centre when
    // used to interpolate clip-space positions and divide (the definition of perspective-correct).
    int checked = 0;
    for (int y = tri.min_y; y <= tri.max_y; ++y)
        for (int x = tri.min_x; x <= tri.max_x; ++x) {
            glm::vec3 b = wc::source_barycentrics(tri, wc::screen_barycentrics(tri, x, y));
            glm::vec4 c = b.x * clip[0] + b.y * clip[1] + b.z * clip[2];
            double sx = (c.x / c.w * 0.5 + 0.5) * width, sy = (0.5 - c.y / c.w * 0.5) * height;
            REQUIRE(sx == Approx(x + 0.5).margin(0.02));
            REQUIRE(sy == Approx(y + 0.5).margin(0.02));
            ++checked;
        }
    REQUIRE(checked > 100);
}

TEST_CASE("round_half_away is std::llround on the fixed-point range, halves and their neighbours included",
          "[raster]") {
    std::vector<double> xs = {0.0,
                              -0.0,
                              0.5,
                              -0.5,
                              1.5,
                              -1.5,
                              2.5,
                              -2.5,
                              0.49999999999999994,
                              -0.49999999999999994,
                              4503599627370495.5,
                              -4503599627370495.5,
                              16777216.5,
                              -16777215.5};
    std::mt19937_64 rng(5);
    for (int i = 0; i < 200000; ++i) {
        // Values as project_vertex forms them: pixel coordinates x 256 within +-2^24, and exact
        // halves and their float neighbours.
        const double half = double(int64_t(rng() % (uint64_t(1) << 25)) - (int64_t(1) << 24)) + 0.5;
        xs.push_back(half);
        xs.push_back(std::nextafter(half, 0.0));
        xs.push_back(std::nextafter(half, half * 2.0));
        xs.push_back(std::ldexp(double(int64_t(rng() >> 11) - (int64_t(1) << 52)), -28));
    }
    for (double x : xs) {
        INFO(std::setprecision(20) << x);
        REQUIRE(wc::round_half_away(x) == std::llround(x));
    }
}
