#include "engine/pipeline/rain.h"

#include "engine/pipeline/rain_rows.h"

#include "engine/core/error.h"
#include "engine/core/parallel.h"

#include <glm/mat4x4.hpp>
#include <glm/vec4.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <string>

namespace wc {

void RainStreaks::clear() {
    for (auto* v : {&x0, &y0, &dx, &dy, &inv_len2, &z0, &dz, &half_width, &alpha, &wx, &wy, &wz}) v->clear();
    for (auto* v : {&min_x, &min_y, &max_x, &max_y}) v->clear();
}

void RainStreaks::append(const RainStreaks& o) {
    const auto add = [](auto& to, const auto& from) { to.insert(to.end(), from.begin(), from.end()); };
    add(x0, o.x0), add(y0, o.y0), add(dx, o.dx), add(dy, o.dy), add(inv_len2, o.inv_len2), add(z0, o.z0);
    add(dz, o.dz), add(half_width, o.half_width), add(alpha, o.alpha), add(min_x, o.min_x), add(min_y, o.min_y);
    add(max_x, o.max_x), add(max_y, o.max_y), add(wx, o.wx), add(wy, o.wy), add(wz, o.wz);
}

void RainStreaks::push(float x0_, float y0_, float dx_, float dy_, float z0_, float dz_, float half_width_,
                       float alpha_, int min_x_, int min_y_, int max_x_, int max_y_, const glm::dvec3& world) {
    const float len2 = dx_ * dx_ + dy_ * dy_;
    x0.push_back(x0_);
    y0.push_back(y0_);
    dx.push_back(dx_);
    dy.push_back(dy_);
    inv_len2.push_back(len2 > 0.0f ? 1.0f / len2 : 0.0f);
    z0.push_back(z0_);
    dz.push_back(dz_);
    half_width.push_back(half_width_);
    alpha.push_back(alpha_);
    min_x.push_back(min_x_);
    min_y.push_back(min_y_);
    max_x.push_back(max_x_);
    max_y.push_back(max_y_);
    wx.push_back(float(world.x));
    wy.push_back(float(world.y));
    wz.push_back(float(world.z));
}

namespace {

// SplitMix64 (Steele, Lea, Flood 2014): a bijective 64-bit mix, so distinct cells and drops
// get independent-looking bits.
uint64_t mix64(uint64_t x) {
    x += 0x9e3779b97f4a7c15ull;
    x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ull;
    x = (x ^ (x >> 27)) * 0x94d049bb133111ebull;
    return x ^ (x >> 31);
}
double unit(uint64_t bits) { return double(bits >> 11) * 0x1p-53; }  // [0, 1)

constexpr double kCell = 1.0;  // metres: the rain lattice's cell edge

struct Frustum {
    // Planes (a, b, c, d): inside when a x + b y + c z + d >= 0 (Gribb and Hartmann 2001: rows of
    // view_proj), the last the extent cut (view depth w <= extent).
    std::array<glm::dvec4, 7> planes;
    int count = 0;
    bool inside(const glm::dvec4& clip, double extent, double zfar) const {
        return clip.w > 0.0 && std::fabs(clip.x) <= clip.w && std::fabs(clip.y) <= clip.w && clip.z >= -clip.w &&
               clip.w <= extent && (zfar <= 0.0 || clip.z <= clip.w);
    }
    // A box [lo, hi] is outside when one plane has all its corners outside (conservative).
    bool box_outside(const glm::dvec3& lo, const glm::dvec3& hi) const {
        for (int k = 0; k < count; ++k) {
            const glm::dvec4& p = planes[size_t(k)];
            const glm::dvec3 far{p.x >= 0 ? hi.x : lo.x, p.y >= 0 ? hi.y : lo.y, p.z >= 0 ? hi.z : lo.z};
            if (p.x * far.x + p.y * far.y + p.z * far.z + p.w < 0.0) return true;
        }
        return false;
    }
};

// The segment a -> b of clip space cut to the near and side planes (Liang-Barsky): its parameter
// range [t0, t1], empty when t0 > t1.
bool clip_segment(const glm::dvec4& a, const glm::dvec4& b, double& t0, double& t1) {
    t0 = 0.0;
    t1 = 1.0;
    const double da[5] = {a.w + a.z, a.w + a.x, a.w - a.x, a.w + a.y, a.w - a.y};
    const double db[5] = {b.w + b.z, b.w + b.x, b.w - b.x, b.w + b.y, b.w - b.y};
    for (int k = 0; k < 5; ++k) {
        if (da[k] < 0.0 && db[k] < 0.0) return false;
        if (da[k] < 0.0) t0 = std::max(t0, da[k] / (da[k] - db[k]));
        if (db[k] < 0.0) t1 = std::min(t1, da[k] / (da[k] - db[k]));
    }
    return t0 <= t1;
}

}  // namespace

namespace {

// What every drop of one frame is tested and projected with.
struct RainFrame {
    glm::dmat4 M{1.0};
    Frustum frustum;
    double extent = 0.0, zfar = 0.0;
    glm::dvec3 motion{0.0};  // head - tail: the velocity over the exposure
    glm::dvec3 shift{0.0};   // the lattice's fall: velocity x seconds
    glm::dvec3 cell_lo{0.0}, cell_hi{0.0};
    glm::dvec4 clip_motion{0.0};                     // motion in clip space
    double whole = 0.0, fraction = 0.0;              // drops per cell: floor(m), frac(m)
    double half_w = 0.0, half_h = 0.0, focal = 0.0;  // focal: pixels per metre at view depth 1

    // The visibility cut's bound (cell_invisible): min_alpha, and the drop's diameter in pixels
    // at view depth 1 (width x focal).
    double min_alpha = 0.0, diameter_1 = 0.0;

    // Cell (i, j, k)'s box in the world, reaching back by the motion (its drops' tails).
    void cell_box(double i, double j, double k, glm::dvec3& lo, glm::dvec3& hi) const {
        lo = glm::dvec3(i, j, k) * kCell + shift;
        hi = lo + kCell;
        lo = glm::min(lo, lo - motion);
        hi = glm::max(hi, hi - motion);
    }
    bool cell_outside(double i, double j, double k) const {
        glm::dvec3 lo, hi;
        cell_box(i, j, k, lo, hi);
        return frustum.box_outside(lo, hi);
    }
    // Whether no drop of the cell can pass drop_streak's visibility cut, so its drops need not be
    // made. A drawn streak's ends a, b (tail -> head, clipped to the near and side planes) lie in
    // the cell's box, in front of the camera, so its depth 0.5 (a.w + b.w) >= w_lo, the box's
    // nearest view depth, and its diameter d <= diameter_1 / w_lo. Its length: for clip points a
    // and b = a + s m (m the clip motion, s = t1 - t0), b/b.w - a/a.w = s (m.xy - n m.w) / b.w with
    // n = a.xy / a.w, which lies in [-1, 1]^2 (a is inside the side planes) and in the box's
    // screen extent, so L (that in pixels, over s) >= |least (m.xy - n m.w) in pixels| / w_hi.
    // With d <= 1 (W = 1) the opacity d^2 / max(L + d, 1) <= d^2 / max(L, 1). A 1% margin covers
    // rounding.
    bool cell_invisible(double i, double j, double k) const {
        if (!(min_alpha > 0.0)) return false;
        glm::dvec3 lo, hi;
        cell_box(i, j, k, lo, hi);
        double w_lo = 1e300, w_hi = -1e300;
        glm::dvec2 n_lo(1e300), n_hi(-1e300);  // the box's screen extent (ndc)
        for (int c = 0; c < 8; ++c) {
            const glm::dvec4 q = M * glm::dvec4(c & 1 ? hi.x : lo.x, c & 2 ? hi.y : lo.y, c & 4 ? hi.z : lo.z, 1.0);
            w_lo = std::min(w_lo, q.w);
            w_hi = std::max(w_hi, q.w);
            if (!(q.w > 0.0)) return false;
            n_lo = glm::min(n_lo, glm::dvec2(q) / q.w);
            n_hi = glm::max(n_hi, glm::dvec2(q) / q.w);
        }
        const double d = diameter_1 / w_lo;
        if (!(d <= 1.0)) return false;
        // min over n in [lo, hi] of |m - n m.w|: linear in n, zero where it changes sign.
        const auto least = [](double m, double mw, double n0, double n1) {
            n0 = std::max(n0, -1.0);
            n1 = std::min(n1, 1.0);
            if (n0 > n1) return std::fabs(m) + std::fabs(mw);  // unreachable: the box is on screen
            const double e0 = m - n0 * mw, e1 = m - n1 * mw;
            return (e0 > 0.0) == (e1 > 0.0) ? std::min(std::fabs(e0), std::fabs(e1)) : 0.0;
        };
        const glm::dvec4& m = clip_motion;
        const double length =
            std::hypot(half_w * least(m.x, m.w, n_lo.x, n_hi.x), half_h * least(m.y, m.w, n_lo.y, n_hi.y)) / w_hi;
        const double bound = d * d / std::max(length, 1.0);
        return bound * 1.01 < min_alpha;
    }
};

RainFrame rain_frame(const RainParams& rain, const RainView& view) {
    RainFrame r;
    r.M = glm::dmat4(view.view_proj);
    glm::dvec4 row[4];
    for (int i = 0; i < 4; ++i) row[i] = glm::dvec4(r.M[0][i], r.M[1][i], r.M[2][i], r.M[3][i]);
    r.zfar = double(view.zfar);
    r.extent = r.zfar > 0.0 ? std::min(rain.extent, r.zfar) : rain.extent;
    Frustum& f = r.frustum;
    for (const glm::dvec4& p : {row[3] + row[0], row[3] - row[0], row[3] + row[1], row[3] - row[1], row[3] + row[2]})
        f.planes[size_t(f.count++)] = p;
    f.planes[size_t(f.count++)] = glm::dvec4(0.0, 0.0, 0.0, r.extent) - row[3];
    if (r.zfar > 0.0) f.planes[size_t(f.count++)] = row[3] - row[2];

    // The frustum's corners: the near plane's through the inverse, the extent's along the rays
    // from the camera through them.
    const glm::dmat4 inv = glm::inverse(r.M);
    const glm::dvec3 eye(view.camera_position);
    glm::dvec3 lo(1e300), hi(-1e300);
    for (int c = 0; c < 4; ++c) {
        const glm::dvec4 h = inv * glm::dvec4(c & 1 ? 1.0 : -1.0, c & 2 ? 1.0 : -1.0, -1.0, 1.0);
        const glm::dvec3 near_corner = glm::dvec3(h) / h.w;
        const double w = glm::dot(row[3], glm::dvec4(near_corner, 1.0));
        const glm::dvec3 far_corner = eye + (near_corner - eye) * (r.extent / w);
        for (const glm::dvec3& q : {near_corner, far_corner}) {
            lo = glm::min(lo, q);
            hi = glm::max(hi, q);
        }
    }
    // Heads lie in the frustum or, for a tail inside, in it moved by the motion over the
    // exposure.
    const glm::dvec3 velocity = glm::dvec3(0.0, -rain.speed, 0.0) + rain.wind;
    r.motion = velocity * rain.exposure;
    lo = glm::min(lo, lo + r.motion);
    hi = glm::max(hi, hi + r.motion);
    // The lattice falls: a drop at rain-space point q is at q + velocity x seconds.
    r.shift = velocity * view.seconds;
    r.cell_lo = glm::floor((lo - r.shift) / kCell);
    r.cell_hi = glm::floor((hi - r.shift) / kCell);
    const double per_cell = rain.density * kCell * kCell * kCell;
    r.whole = std::floor(per_cell);
    r.fraction = per_cell - r.whole;
    r.half_w = 0.5 * view.width;
    r.half_h = 0.5 * view.height;
    r.focal = double(view.proj_y) * r.half_h;
    r.clip_motion = r.M * glm::dvec4(r.motion, 0.0);
    r.min_alpha = view.skip_invisible_cells ? double(view.min_alpha) : 0.0;
    r.diameter_1 = rain.width * r.focal;
    return r;
}

// The drop whose head is at `head`: counted when its head or tail is in the frustum, and its
// streak appended when it is on screen and visible.
void drop_streak(const RainFrame& r, const RainParams& rain, const RainView& view, const glm::dvec3& head,
                 RainStreaks& part, uint64_t& generated) {
    const glm::dvec4 ch = r.M * glm::dvec4(head, 1.0), ct = ch - r.clip_motion;
    if (!r.frustum.inside(ch, r.extent, r.zfar) && !r.frustum.inside(ct, r.extent, r.zfar)) return;
    ++generated;
    double t0, t1;  // along tail -> head
    // Less than a millionth of the streak on screen (a point where it grazes a plane): not drawn,
    // so that the length below, clipped / (t1 - t0), is a ratio of resolved numbers.
    if (!clip_segment(ct, ch, t0, t1) || !(t1 - t0 >= 1e-6)) return;
    const glm::dvec4 a = ct + (ch - ct) * t0, b = ct + (ch - ct) * t1;
    const double ax = (a.x / a.w + 1.0) * r.half_w, ay = (1.0 - a.y / a.w) * r.half_h;
    const double bx = (b.x / b.w + 1.0) * r.half_w, by = (1.0 - b.y / b.w) * r.half_h;
    // Garg and Nayar 2006: a pixel on the streak sees the drop for diameter / speed of the
    // exposure, so its opacity is about d / L (d, L the drop's diameter and the streak's length in
    // pixels); a drop under a pixel wide covers d of the width drawn. Drawn W = max(d, 1) wide,
    // a = d^2 / (W max(L + d, W)): the streak's opacity integrates to the drop's area at any size.
    const double depth = 0.5 * (a.w + b.w);
    const double d = rain.width * r.focal / depth;
    const double clipped = std::sqrt((bx - ax) * (bx - ax) + (by - ay) * (by - ay));
    const double length = t1 > t0 ? clipped / (t1 - t0) : clipped;
    const double W = std::max(d, 1.0);
    const double alpha = std::min(1.0, d * d / (W * std::max(length + d, W)));
    if (!(alpha >= double(view.min_alpha)) || alpha <= 0.0) return;
    const double reach = 0.5 * W + 0.5;  // where coverage reaches 0
    const int x_lo = int(std::max(0.0, std::floor(std::min(ax, bx) - reach)));
    const int y_lo = int(std::max(0.0, std::floor(std::min(ay, by) - reach)));
    const int x_hi = int(std::min(double(view.width - 1), std::ceil(std::max(ax, bx) + reach)));
    const int y_hi = int(std::min(double(view.height - 1), std::ceil(std::max(ay, by) + reach)));
    if (x_lo > x_hi || y_lo > y_hi) return;
    const double za = a.z / a.w, zb = b.z / b.w;
    part.push(float(ax), float(ay), float(bx - ax), float(by - ay), float(za), float(zb - za), float(0.5 * W),
              float(alpha), x_lo, y_lo, x_hi, y_hi, head);
}

// The drops of layer k of the lattice's cells, in (j, i, drop) order.
void rain_layer(const RainFrame& r, const RainParams& rain, const RainView& view, double k, RainStreaks& part,
                uint64_t& generated) {
    part.clear();
    for (double j = r.cell_lo.y; j <= r.cell_hi.y; ++j)
        for (double i = r.cell_lo.x; i <= r.cell_hi.x; ++i) {
            if (r.cell_outside(i, j, k) || r.cell_invisible(i, j, k)) continue;
            const uint64_t cell = mix64(
                rain.seed ^ mix64(uint64_t(int64_t(i)) ^ mix64(uint64_t(int64_t(j)) ^ mix64(uint64_t(int64_t(k))))));
            const uint64_t drops = uint64_t(r.whole) + (unit(mix64(cell)) < r.fraction ? 1u : 0u);
            for (uint64_t drop = 0; drop < drops; ++drop) {
                // The drop's place in its cell: three 21-bit fractions of one hash.
                const uint64_t h = mix64(cell + (drop + 1) * 0xd1b54a32d192ed03ull);
                constexpr double kFraction = 1.0 / double(1u << 21);
                const glm::dvec3 q{double(h >> 43) * kFraction, double((h >> 22) & 0x1fffff) * kFraction,
                                   double((h >> 1) & 0x1fffff) * kFraction};
                drop_streak(r, rain, view, (glm::dvec3(i, j, k) + q) * kCell + r.shift, part, generated);
            }
        }
}

}  // namespace

void generate_rain(const RainParams& rain, const RainView& view, RainStreaks& out, RainGenCounts& counts) {
    out.clear();
    counts = RainGenCounts{};
    if (!rain.enabled || !(rain.density > 0.0)) return;
    const RainFrame r = rain_frame(rain, view);
    const glm::dvec3 span = r.cell_hi - r.cell_lo + 1.0;
    char message[320];
    if (!(span.x * span.y * span.z <= double(kMaxRainStreaks) * 4.0)) {
        std::snprintf(message, sizeof message,
                      "rain: the view spans %.4g cells of 1 m^3 within extras.rain.extent %g m: lower the extent",
                      span.x * span.y * span.z, r.extent);
        fail(message);
    }
    // First pass: the frustum's cells, to refuse an absurd frame before generating it.
    uint64_t cells = 0;
    for (double k = r.cell_lo.z; k <= r.cell_hi.z; ++k)
        for (double j = r.cell_lo.y; j <= r.cell_hi.y; ++j)
            for (double i = r.cell_lo.x; i <= r.cell_hi.x; ++i) cells += !r.cell_outside(i, j, k);
    counts.cells = cells;
    if (double(cells) * (r.whole + 1.0) > double(kMaxRainStreaks)) {
        std::snprintf(message, sizeof message,
                      "rain: density %g drops/m^3 over the %llu m^3 of view would make more than the cap of %llu "
                      "streaks a frame: lower extras.rain density (--rain) or extent",
                      rain.density, (unsigned long long)cells, (unsigned long long)kMaxRainStreaks);
        fail(message);
    }
    // One layer of cells (fixed k) per task, each into its own streak list; the lists are joined
    // in layer order, so the ids are those of one serial pass whatever the threads.
    const size_t layers = size_t(span.z);
    out.slabs.resize(std::max(out.slabs.size(), layers));
    std::vector<uint64_t> generated(layers, 0);
    parallel_for(size_t(0), layers, [&](size_t slab) {
        rain_layer(r, rain, view, r.cell_lo.z + double(slab), out.slabs[slab], generated[slab]);
    });
    for (size_t slab = 0; slab < layers; ++slab) {
        counts.generated += generated[slab];
        out.append(out.slabs[slab]);
    }
}

void bin_rain(const RainStreaks& s, int tiles_x, int tiles_y, std::vector<uint32_t>& offsets,
              std::vector<uint32_t>& list) {
    const size_t tiles = size_t(tiles_x) * size_t(tiles_y);
    // f(tile) for every tile streak n's bounds touch.
    const auto for_each_tile = [&](size_t n, auto&& f) {
        for (int ty = s.min_y[n] / kTileSize; ty <= s.max_y[n] / kTileSize; ++ty)
            for (int tx = s.min_x[n] / kTileSize; tx <= s.max_x[n] / kTileSize; ++tx)
                f(size_t(ty) * size_t(tiles_x) + size_t(tx));
    };
    offsets.assign(tiles + 1, 0);
    for (size_t n = 0; n < s.size(); ++n) for_each_tile(n, [&](size_t tile) { ++offsets[tile + 1]; });
    for (size_t t = 0; t < tiles; ++t) offsets[t + 1] += offsets[t];
    list.resize(offsets[tiles]);
    std::vector<uint32_t> fill(offsets.begin(), offsets.end() - 1);
    // Streaks in id order: every tile's list is in id order.
    for (size_t n = 0; n < s.size(); ++n) for_each_tile(n, [&](size_t tile) { list[fill[tile]++] = uint32_t(n); });
}

void rain_block_max_depth(const TileRegion& tile, const float* depth, float* block_max) {
    for (int block = 0; block < kBlocksPerTile * kBlocksPerTile; ++block) {
        const int bx = block % kBlocksPerTile, by = block / kBlocksPerTile;
        float m = -2.0f;  // blocks outside the image: nothing to draw
        if (bx * kBlockSize < tile.width && by * kBlockSize < tile.height)
            for (int p = 0; p < 64; ++p) m = std::max(m, depth[block * 64 + p]);
        block_max[block] = m;
    }
}

void rain_tile_reference(const RainStreaks& s, const uint32_t* list, uint32_t count, const TileRegion& tile,
                         const float color[3], const float background[3], const float* depth, const float* block_max,
                         uint32_t* ids, float* r, float* g, float* b, RainTileCounts& counts) {
    // Everything the pixels read is in locals: the colour planes are float stores that could
    // alias the streaks' arrays, the colours and the counter, which would be reloaded per pixel.
    const float red = color[0], green = color[1], blue = color[2];
    const float back_r = background[0], back_g = background[1], back_b = background[2];
    uint64_t blended = 0;
    rain_detail::walk_rain_rows(s, list, count, tile, block_max, [&](const rain_detail::StreakRow& q) {
        const float x0 = q.x0, dx = q.dx, dy = q.dy, inv_len2 = q.inv_len2, z0 = q.z0, dz = q.dz, reach = q.reach;
        const float alpha = q.alpha, cy = q.cy;
        const int y = q.y;
        for (int x = q.xlo; x <= q.xhi; ++x) {
            const float cx = (float(x) + 0.5f) - x0;
            const float t = std::clamp((cx * dx + cy * dy) * inv_len2, 0.0f, 1.0f);
            const float ex = cx - t * dx, ey = cy - t * dy;
            const float coverage = std::min(1.0f, reach - std::sqrt(ex * ex + ey * ey));
            if (!(coverage > 0.0f)) continue;
            const float z = z0 + t * dz;
            const int p = tile_pixel_index(x - tile.x0, y - tile.y0);
            if (!(z < depth[p] && z >= -1.0f)) continue;
            float pr = r[p], pg = g[p], pb = b[p];
            if (ids[p] == kNoTriangle) {
                pr = back_r, pg = back_g, pb = back_b;
                ids[p] = kRainOverBackground;
            }
            const float a = alpha * coverage;
            r[p] = pr + a * (red - pr);
            g[p] = pg + a * (green - pg);
            b[p] = pb + a * (blue - pb);
            ++blended;
        }
    });
    counts.pixels += blended;
}

}  // namespace wc
