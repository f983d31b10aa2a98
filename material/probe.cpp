// Reflection probes, the sampling half (material/probe.h; spec "Lighting for the full mode
// (probe)"): cube addressing and filtering, the GGX-prefiltered chain, SH9 irradiance, the
// split-sum environment BRDF and the scalar reference of the probe pass.
//
// The per-point path (cube_face_st, sample_cube_level, sample_cube_lod, sh9_irradiance,
// env_brdf_split_sum, env_brdf_analytic, box_corrected_direction, probe_lighting_batch_reference) writes
// every float operation out in a fixed order, with clamps as explicit selects (x > y ? x : y,
// never std::fmax), so probe_simd.cpp can reproduce its bits under -ffp-contract=off. The
// baking helpers (solid angles, SH projection, prefilter, the LUT) accumulate in double.
#include "wetcloth/material/probe.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

#include "wetcloth/material/brdf.h"
#include "wetcloth/material/unit_vectors.h"

namespace wc {

namespace {

inline float dot3(glm::vec3 a, glm::vec3 b) { return (a.x * b.x + a.y * b.y) + a.z * b.z; }

// A level is usable when it has texels and every face holds size^2 of them; anything else
// samples as black (0), never out of bounds.
inline bool level_usable(const CubeLevel& level) {
    if (level.size <= 0) return false;
    const size_t need = size_t(level.size) * size_t(level.size) * 3;
    for (const std::vector<float>& f : level.face)
        if (f.size() < need) return false;
    return true;
}

using unit_vectors::normalize_into;
using unit_vectors::unit_normal_and_view;

// A texture coordinate in [0, 1]; NaN (a zero, NaN or infinite direction) gives the centre.
inline float clamp_st(float s) {
    if (s >= 0.0f && s <= 1.0f) return s;
    return s > 1.0f ? 1.0f : (s < 0.0f ? 0.0f : 0.5f);
}

// One bilinear fetch of a usable level: face and (s, t) in [0, 1], texel centres at
// (x + 0.5) / size, clamped to the face's edge texels.
inline glm::vec3 bilinear(const CubeLevel& level, int face, float s, float t) {
    const int size = level.size;
    const float fsize = float(size);
    const float u = s * fsize - 0.5f, v = t * fsize - 0.5f;  // in [-0.5, size - 0.5]
    const float u0 = std::floor(u), v0 = std::floor(v);
    const float fx = u - u0, fy = v - v0;
    const int last = size - 1;
    int x0 = int(u0), y0 = int(v0);
    int x1 = x0 + 1, y1 = y0 + 1;
    x0 = x0 < 0 ? 0 : x0, y0 = y0 < 0 ? 0 : y0;
    x1 = x1 > last ? last : x1, y1 = y1 > last ? last : y1;
    const float* f = level.face[face].data();
    const float* t00 = f + (size_t(y0) * size + x0) * 3;
    const float* t10 = f + (size_t(y0) * size + x1) * 3;
    const float* t01 = f + (size_t(y1) * size + x0) * 3;
    const float* t11 = f + (size_t(y1) * size + x1) * 3;
    const float gx = 1.0f - fx, gy = 1.0f - fy;
    float c[3];
    for (int i = 0; i < 3; ++i) {
        const float top = t00[i] * gx + t10[i] * fx;
        const float bottom = t01[i] * gx + t11[i] * fx;
        c[i] = top * gy + bottom * fy;
    }
    return {c[0], c[1], c[2]};
}

// Hammersley point i of n: (i / n, radical inverse of i in base 2).
inline void hammersley(uint32_t i, uint32_t n, double& e1, double& e2) {
    uint32_t b = i;
    b = (b << 16) | (b >> 16);
    b = ((b & 0x55555555u) << 1) | ((b & 0xAAAAAAAAu) >> 1);
    b = ((b & 0x33333333u) << 2) | ((b & 0xCCCCCCCCu) >> 2);
    b = ((b & 0x0F0F0F0Fu) << 4) | ((b & 0xF0F0F0F0u) >> 4);
    b = ((b & 0x00FF00FFu) << 8) | ((b & 0xFF00FF00u) >> 8);
    e1 = double(i) / double(n);
    e2 = double(b) * 2.3283064365386963e-10;  // 2^-32
}

// GGX half vector about +z for Hammersley point (e1, e2) (Walter et al. 2007, eq. 35-36, with
// alpha2 = a^2): cos^2 theta = (1 - e1) / (1 + (a^2 - 1) e1).
inline void ggx_half_vector(double e1, double e2, double alpha2, double h[3]) {
    const double cos2 = (1.0 - e1) / (1.0 + (alpha2 - 1.0) * e1);
    const double cos_t = std::sqrt(cos2), sin_t = std::sqrt(std::max(0.0, 1.0 - cos2));
    const double phi = 2.0 * 3.14159265358979323846 * e2;
    h[0] = sin_t * std::cos(phi);
    h[1] = sin_t * std::sin(phi);
    h[2] = cos_t;
}

// Folded SH9 irradiance constants (Ramamoorthi & Hanrahan 2001, eq. 12-13): A_l times the
// real basis constant of each coefficient.
constexpr double kPiD = 3.14159265358979323846;
constexpr double kY0 = 0.28209479177387814;   // 1 / (2 sqrt(pi))
constexpr double kY1 = 0.48860251190291992;   // sqrt(3 / (4 pi))
constexpr double kY2 = 1.0925484305920792;    // sqrt(15 / (4 pi))
constexpr double kY20 = 0.31539156525252005;  // sqrt(5 / (16 pi))
constexpr double kY22 = 0.54627421529603959;  // sqrt(15 / (16 pi))

}  // namespace

namespace probe_detail {
// Irradiance weights per coefficient (A_l Y constant), shared with probe_simd.cpp.
extern const float kShIrradiance[5];
const float kShIrradiance[5] = {
    float(kPiD * kY0),              // c0:           A0 Y00
    float(2.0 * kPiD / 3.0 * kY1),  // c1, c2, c3:   A1 Y1m / (y, z, x)
    float(kPiD / 4.0 * kY2),        // c4, c5, c7:   A2 Y2m / (xy, yz, xz)
    float(kPiD / 4.0 * kY20),       // c6:           A2 Y20 / (3 z^2 - 1)
    float(kPiD / 4.0 * kY22),       // c8:           A2 Y22 / (x^2 - y^2)
};
}  // namespace probe_detail

size_t CubeMap::bytes() const {
    size_t total = 0;
    for (const CubeLevel& level : levels)
        for (const std::vector<float>& f : level.face) total += f.size() * sizeof(float);
    return total;
}

// ARB_texture_cube_map, table 3.x: the major axis ma picks the face, then
// s = (sc / |ma| + 1) / 2, t = (tc / |ma| + 1) / 2 with
//   +X: sc = -z, tc = -y    -X: sc = +z, tc = -y
//   +Y: sc = +x, tc = +z    -Y: sc = +x, tc = -z
//   +Z: sc = +x, tc = -y    -Z: sc = -x, tc = -y
// Ties go to X, then Y. A zero or NaN direction gives face +X at its centre.
void cube_face_st(glm::vec3 dir, int& face, float& s, float& t) {
    const float ax = std::fabs(dir.x), ay = std::fabs(dir.y), az = std::fabs(dir.z);
    float ma, sc, tc;
    if (ax >= ay && ax >= az) {
        const bool pos = dir.x >= 0.0f;
        face = pos ? 0 : 1, ma = ax, sc = pos ? -dir.z : dir.z, tc = -dir.y;
    } else if (ay >= az) {
        const bool pos = dir.y >= 0.0f;
        face = pos ? 2 : 3, ma = ay, sc = dir.x, tc = pos ? dir.z : -dir.z;
    } else {
        const bool pos = dir.z >= 0.0f;
        face = pos ? 4 : 5, ma = az, sc = pos ? dir.x : -dir.x, tc = -dir.y;
    }
    // |sc| <= ma, so the correctly rounded quotient stays in [-1, 1]; 0 / 0 and inf / inf
    // give NaN, which clamp_st turns into the centre.
    s = clamp_st((sc / ma + 1.0f) * 0.5f);
    t = clamp_st((tc / ma + 1.0f) * 0.5f);
}

// The inverse of the table above, normalized.
glm::vec3 cube_face_direction(int face, float s, float t) {
    const float sc = 2.0f * s - 1.0f, tc = 2.0f * t - 1.0f;
    glm::vec3 d;
    switch (face) {
        case 0: d = {1.0f, -tc, -sc}; break;
        case 1: d = {-1.0f, -tc, sc}; break;
        case 2: d = {sc, 1.0f, tc}; break;
        case 3: d = {sc, -1.0f, -tc}; break;
        case 4: d = {sc, -tc, 1.0f}; break;
        default: d = {-sc, -tc, -1.0f}; break;
    }
    const float inv = 1.0f / std::sqrt(dot3(d, d));
    return {d.x * inv, d.y * inv, d.z * inv};
}

glm::vec3 cube_texel_direction(int face, int size, int x, int y) {
    const float fsize = float(size);
    return cube_face_direction(face, (float(x) + 0.5f) / fsize, (float(y) + 0.5f) / fsize);
}

// Solid angle of the face rectangle [x0, x1] x [y0, y1] (face coordinates in [-1, 1] on the
// plane at distance 1): the integral of the area element dA / (1 + x^2 + y^2)^(3/2), whose
// antiderivative is atan2(x y, sqrt(x^2 + y^2 + 1)) (Driscoll). Double, so the 6 size^2
// texels sum to 4 pi to float precision for any size.
float cube_texel_solid_angle(int size, int x, int y) {
    if (size <= 0) return 0.0f;
    const auto corner = [](double a, double b) { return std::atan2(a * b, std::sqrt(a * a + b * b + 1.0)); };
    const double inv = 2.0 / double(size);
    const double x0 = x * inv - 1.0, x1 = (x + 1) * inv - 1.0;
    const double y0 = y * inv - 1.0, y1 = (y + 1) * inv - 1.0;
    return float(corner(x0, y0) - corner(x0, y1) - corner(x1, y0) + corner(x1, y1));
}

glm::vec3 sample_cube_level(const CubeLevel& level, glm::vec3 dir) {
    if (!level_usable(level)) return glm::vec3(0.0f);
    int face;
    float s, t;
    cube_face_st(dir, face, s, t);
    return bilinear(level, face, s, t);
}

// lod clamped to [0, levels - 1] (NaN: 0); c = c0 (1 - f) + c1 f, and exactly c0 where f = 0
// (R = 0 reads level 0 unchanged).
glm::vec3 sample_cube_lod(const CubeMap& map, glm::vec3 dir, float lod) {
    const int levels = int(map.levels.size());
    if (levels == 0) return glm::vec3(0.0f);
    const float last = float(levels - 1);
    const float l = lod > 0.0f ? (lod < last ? lod : last) : 0.0f;
    const float l0 = std::floor(l);
    const float f = l - l0;
    const int i0 = int(l0);
    const int i1 = i0 + 1 < levels ? i0 + 1 : levels - 1;
    const CubeLevel& a = map.levels[size_t(i0)];
    int face;
    float s, t;
    cube_face_st(dir, face, s, t);
    const glm::vec3 c0 = level_usable(a) ? bilinear(a, face, s, t) : glm::vec3(0.0f);
    if (f == 0.0f) return c0;
    const CubeLevel& b = map.levels[size_t(i1)];
    const glm::vec3 c1 = level_usable(b) ? bilinear(b, face, s, t) : glm::vec3(0.0f);
    const float g = 1.0f - f;
    return {c0.x * g + c1.x * f, c0.y * g + c1.y * f, c0.z * g + c1.z * f};
}

// 2x2 box averages; an odd size drops its last row and column (sizes are powers of two in
// practice). Stops at 1x1 or max_levels (at least the base).
CubeMap build_mip_chain(const CubeLevel& base, int max_levels) {
    CubeMap map;
    map.levels.push_back(base);
    if (!level_usable(base)) return map;
    while (int(map.levels.size()) < max_levels && map.levels.back().size > 1) {
        const CubeLevel& src = map.levels.back();
        CubeLevel dst;
        dst.size = src.size / 2;
        const int n = src.size, m = dst.size;
        for (int f = 0; f < kCubeFaces; ++f) {
            dst.face[f].resize(size_t(m) * m * 3);
            const float* s = src.face[f].data();
            for (int y = 0; y < m; ++y)
                for (int x = 0; x < m; ++x)
                    for (int c = 0; c < 3; ++c) {
                        const size_t i00 = (size_t(2 * y) * n + 2 * x) * 3 + c;
                        const size_t i01 = i00 + size_t(n) * 3;
                        dst.face[f][(size_t(y) * m + x) * 3 + c] =
                            ((s[i00] + s[i00 + 3]) + (s[i01] + s[i01 + 3])) * 0.25f;
                    }
        }
        map.levels.push_back(std::move(dst));
    }
    return map;
}

float roughness_for_level(int level, int levels) {
    if (levels <= 1) return 0.0f;
    const float r = float(level) / float(levels - 1);
    return r > 0.0f ? (r < 1.0f ? r : 1.0f) : 0.0f;
}

// lod = R (levels - 1), R clamped to [0, 1] (NaN: 0, the floor ggx_alpha also gives NaN).
float lod_for_roughness(float roughness, int levels) {
    const float r = roughness > 0.0f ? (roughness < 1.0f ? roughness : 1.0f) : 0.0f;
    return levels > 1 ? r * float(levels - 1) : 0.0f;
}

int prefilter_levels_for_size(int size) {
    int levels = 1;
    for (int s = size; s / 2 >= 4; s /= 2) ++levels;
    return levels;
}

// Karis 2013 (split sum, n = v = r): L_pre(r) = sum_k L(l_k) n.l_k / sum_k n.l_k with
// l_k = 2 (v.h_k) h_k - v over GGX half vectors h_k. Filtered importance sampling (Krivanek &
// Colbert 2008, eq. 13): sample k reads the source chain at
// lod = 0.5 log2(Omega_s / Omega_p) + 1, Omega_s = 1 / (N pdf(l_k)) its solid angle,
// Omega_p = 4 pi / (6 size^2) a base texel's, pdf(l) = D(n.h) n.h / (4 v.h) = D(n.h) / 4 as
// v = n; the +1 is Karis's bias, which hides the low sample count. The samples are the same in
// every texel's tangent frame, so their local directions, weights and lods are computed once
// per level.
CubeMap prefilter_ggx(const CubeLevel& base, int levels, int samples) {
    CubeMap out;
    levels = std::max(levels, 1);
    samples = std::max(samples, 1);
    out.levels.push_back(base);
    if (!level_usable(base)) {
        for (int i = 1; i < levels; ++i) out.levels.push_back(CubeLevel{});
        return out;
    }
    const CubeMap source = build_mip_chain(base, 64);
    const double omega_p = 4.0 * kPiD / (6.0 * double(base.size) * double(base.size));
    struct Sample {
        float lx, ly, lz;  // l in the tangent frame (n = +z)
        float weight;      // n.l
        float lod;
    };
    std::vector<Sample> kept;
    for (int level = 1; level < levels; ++level) {
        const int size = std::max(1, base.size >> level);
        const double roughness = roughness_for_level(level, levels);
        const double alpha = roughness * roughness;
        const double alpha2 = std::max(alpha * alpha, 1e-14);
        kept.clear();
        for (int k = 0; k < samples; ++k) {
            double e1, e2, h[3];
            hammersley(uint32_t(k), uint32_t(samples), e1, e2);
            ggx_half_vector(e1, e2, alpha2, h);
            const double n_dot_h = h[2];
            const double n_dot_l = 2.0 * n_dot_h * n_dot_h - 1.0;
            if (!(n_dot_l > 0.0)) continue;
            const double d = n_dot_h * n_dot_h * (alpha2 - 1.0) + 1.0;
            const double pdf = alpha2 / (kPiD * d * d) / 4.0;
            const double omega_s = 1.0 / (double(samples) * pdf);
            const double lod = std::max(0.0, 0.5 * std::log2(omega_s / omega_p) + 1.0);
            kept.push_back(
                {float(2.0 * n_dot_h * h[0]), float(2.0 * n_dot_h * h[1]), float(n_dot_l), float(n_dot_l), float(lod)});
        }
        CubeLevel dst;
        dst.size = size;
        for (int f = 0; f < kCubeFaces; ++f) {
            dst.face[f].assign(size_t(size) * size * 3, 0.0f);
            for (int y = 0; y < size; ++y)
                for (int x = 0; x < size; ++x) {
                    const glm::vec3 n = cube_texel_direction(f, size, x, y);
                    // Tangent frame about n (any will do: the sample set is not rotationally
                    // symmetric, but its error is far below a texel).
                    const glm::vec3 up = std::fabs(n.z) < 0.999f ? glm::vec3(0, 0, 1) : glm::vec3(1, 0, 0);
                    glm::vec3 tx(up.y * n.z - up.z * n.y, up.z * n.x - up.x * n.z, up.x * n.y - up.y * n.x);
                    tx *= 1.0f / std::sqrt(dot3(tx, tx));
                    const glm::vec3 ty(n.y * tx.z - n.z * tx.y, n.z * tx.x - n.x * tx.z, n.x * tx.y - n.y * tx.x);
                    double sum[3] = {0, 0, 0}, weight = 0;
                    for (const Sample& sm : kept) {
                        const glm::vec3 l = tx * sm.lx + ty * sm.ly + n * sm.lz;
                        const glm::vec3 c = sample_cube_lod(source, l, sm.lod);
                        sum[0] += double(c.x) * sm.weight;
                        sum[1] += double(c.y) * sm.weight;
                        sum[2] += double(c.z) * sm.weight;
                        weight += sm.weight;
                    }
                    float* texel = dst.face[f].data() + (size_t(y) * size + x) * 3;
                    for (int c = 0; c < 3; ++c) texel[c] = weight > 0.0 ? float(sum[c] / weight) : 0.0f;
                }
        }
        out.levels.push_back(std::move(dst));
    }
    return out;
}

// c_i = sum_texels L Y_i(dir) dOmega, real SH basis (Ramamoorthi & Hanrahan 2001, eq. 3),
// accumulated in double.
SH9 project_sh9(const CubeLevel& level) {
    SH9 sh;
    if (!level_usable(level)) return sh;
    double acc[9][3] = {};
    const int size = level.size;
    for (int f = 0; f < kCubeFaces; ++f)
        for (int y = 0; y < size; ++y)
            for (int x = 0; x < size; ++x) {
                const glm::vec3 d = cube_texel_direction(f, size, x, y);
                const double dx = d.x, dy = d.y, dz = d.z;
                const double w = cube_texel_solid_angle(size, x, y);
                const double basis[9] = {kY0,
                                         kY1 * dy,
                                         kY1 * dz,
                                         kY1 * dx,
                                         kY2 * dx * dy,
                                         kY2 * dy * dz,
                                         kY20 * (3.0 * dz * dz - 1.0),
                                         kY2 * dx * dz,
                                         kY22 * (dx * dx - dy * dy)};
                const float* t = level.face[f].data() + (size_t(y) * size + x) * 3;
                for (int i = 0; i < 9; ++i)
                    for (int c = 0; c < 3; ++c) acc[i][c] += double(t[c]) * basis[i] * w;
            }
    for (int i = 0; i < 9; ++i) sh.c[i] = glm::vec3(float(acc[i][0]), float(acc[i][1]), float(acc[i][2]));
    return sh;
}

// E(n) = sum_lm A_l c_lm Y_lm(n) (Ramamoorthi & Hanrahan 2001, eq. 12), clamped at 0 per
// channel (the truncated series rings slightly below 0 opposite a bright hemisphere).
// n is a unit vector. Summed in coefficient order, the basis polynomials first.
glm::vec3 sh9_irradiance(const SH9& sh, glm::vec3 n) {
    const float* k = probe_detail::kShIrradiance;
    const float x = n.x, y = n.y, z = n.z;
    const float b[9] = {k[0],
                        k[1] * y,
                        k[1] * z,
                        k[1] * x,
                        k[2] * (x * y),
                        k[2] * (y * z),
                        k[3] * (3.0f * (z * z) - 1.0f),
                        k[2] * (x * z),
                        k[4] * (x * x - y * y)};
    float e[3];
    for (int c = 0; c < 3; ++c) {
        float acc = sh.c[0][c] * b[0];
        for (int i = 1; i < 9; ++i) acc = acc + sh.c[size_t(i)][c] * b[i];
        e[c] = acc > 0.0f ? acc : 0.0f;
    }
    return {e[0], e[1], e[2]};
}

// Karis 2013: for n = +z, v = (sqrt(1 - n.v^2), 0, n.v) and GGX half vectors h,
// integral f_CT n.l = F0 scale + bias with
//   scale = mean (1 - F_c) G_vis, bias = mean F_c G_vis, F_c = (1 - v.h)^5,
//   G_vis = V 4 n.l v.h / n.h   (pdf(l) = D n.h / (4 v.h), f_CT = D V F),
// V the spec's height-correlated Smith-GGX (v_smith_ggx_correlated), a = R^2 without the
// punctual floor (importance sampling integrates a sharp lobe fine). 1024 samples per entry;
// each entry is clamped to [0, 1] and scale + bias to at most 1 (the white furnace; the
// estimate can overshoot by its sampling error).
const EnvBrdfLut& env_brdf_lut() {
    static const EnvBrdfLut lut = [] {
        constexpr int kSize = 32, kSamples = 1024;
        EnvBrdfLut t;
        t.size = kSize;
        t.scale_bias.resize(size_t(kSize) * kSize);
        for (int j = 0; j < kSize; ++j) {
            const double roughness = (j + 0.5) / kSize;
            const double alpha = roughness * roughness;
            const double alpha2 = alpha * alpha;
            for (int i = 0; i < kSize; ++i) {
                const double n_dot_v = (i + 0.5) / kSize;
                const double v[3] = {std::sqrt(1.0 - n_dot_v * n_dot_v), 0.0, n_dot_v};
                double scale = 0, bias = 0;
                for (int k = 0; k < kSamples; ++k) {
                    double e1, e2, h[3];
                    hammersley(uint32_t(k), kSamples, e1, e2);
                    ggx_half_vector(e1, e2, alpha2, h);
                    const double v_dot_h = v[0] * h[0] + v[1] * h[1] + v[2] * h[2];
                    const double n_dot_l = 2.0 * v_dot_h * h[2] - v[2];
                    if (!(n_dot_l > 0.0) || !(v_dot_h > 0.0)) continue;
                    const double n_dot_h = h[2];
                    const double lambda_v = n_dot_l * std::sqrt(n_dot_v * n_dot_v * (1.0 - alpha2) + alpha2);
                    const double lambda_l = n_dot_v * std::sqrt(n_dot_l * n_dot_l * (1.0 - alpha2) + alpha2);
                    const double vis = 0.5 / (lambda_v + lambda_l);
                    const double g_vis = vis * 4.0 * n_dot_l * v_dot_h / n_dot_h;
                    const double x = 1.0 - v_dot_h;
                    const double fc = x * x * x * x * x;
                    scale += (1.0 - fc) * g_vis;
                    bias += fc * g_vis;
                }
                scale = std::clamp(scale / kSamples, 0.0, 1.0);
                bias = std::clamp(bias / kSamples, 0.0, 1.0);
                if (scale + bias > 1.0) {
                    const double s = 1.0 / (scale + bias);
                    scale *= s, bias *= s;
                }
                t.scale_bias[size_t(j) * kSize + i] = glm::vec2(float(scale), float(bias));
            }
        }
        return t;
    }();
    return lut;
}

// Bilinear in (n.v, R), entries at (i + 0.5) / size, clamped to the table (NaN: the first
// entry). An empty table falls back to env_brdf_analytic.
glm::vec2 env_brdf_split_sum(const EnvBrdfLut& lut, float n_dot_v, float roughness) {
    const int size = lut.size;
    if (size <= 0 || lut.scale_bias.size() < size_t(size) * size) return env_brdf_analytic(n_dot_v, roughness);
    const float fsize = float(size), last = float(size - 1);
    float u = n_dot_v * fsize - 0.5f, v = roughness * fsize - 0.5f;
    u = u > 0.0f ? (u < last ? u : last) : 0.0f;
    v = v > 0.0f ? (v < last ? v : last) : 0.0f;
    const float u0 = std::floor(u), v0 = std::floor(v);
    const float fx = u - u0, fy = v - v0;
    const int i0 = int(u0), j0 = int(v0);
    const int i1 = i0 + 1 < size ? i0 + 1 : size - 1, j1 = j0 + 1 < size ? j0 + 1 : size - 1;
    const glm::vec2 e00 = lut.scale_bias[size_t(j0) * size + i0], e10 = lut.scale_bias[size_t(j0) * size + i1];
    const glm::vec2 e01 = lut.scale_bias[size_t(j1) * size + i0], e11 = lut.scale_bias[size_t(j1) * size + i1];
    const float gx = 1.0f - fx, gy = 1.0f - fy;
    const float s = (e00.x * gx + e10.x * fx) * gy + (e01.x * gx + e11.x * fx) * fy;
    const float b = (e00.y * gx + e10.y * fx) * gy + (e01.y * gx + e11.y * fx) * fy;
    return {s, b};
}

// Karis 2014 (EnvBRDFApprox): r = R c0 + c1, c0 = (-1, -0.0275, -0.572, 0.022),
// c1 = (1, 0.0425, 1.04, -0.04); a004 = min(r.x^2, 2^(-9.28 n.v)) r.x + r.y;
// (scale, bias) = (-1.04, 1.04) a004 + r.zw. n.v and R clamped to [0, 1] (NaN: 0); the fit's
// small negative values (grazing n.v at R near 0) clamped to 0.
glm::vec2 env_brdf_analytic(float n_dot_v, float roughness) {
    const float nv = n_dot_v > 0.0f ? (n_dot_v < 1.0f ? n_dot_v : 1.0f) : 0.0f;
    const float rr = roughness > 0.0f ? (roughness < 1.0f ? roughness : 1.0f) : 0.0f;
    const float rx = rr * -1.0f + 1.0f;
    const float ry = rr * -0.0275f + 0.0425f;
    const float rz = rr * -0.572f + 1.04f;
    const float rw = rr * 0.022f + -0.04f;
    const float e = std::exp2(-9.28f * nv);
    const float rx2 = rx * rx;
    const float a004 = (rx2 < e ? rx2 : e) * rx + ry;
    const float s = -1.04f * a004 + rz;
    const float b = 1.04f * a004 + rw;
    return {s > 0.0f ? s : 0.0f, b > 0.0f ? b : 0.0f};
}

// Lagarde & Zanuttini 2012: for p inside the box, t = the smallest distance along r to a
// face plane on r's side, and the probe is sampled along p + t r - position (normalized).
// r unchanged when parallax is off, the box has no volume, p is outside (or NaN), or the
// corrected vector has no direction.
glm::vec3 box_corrected_direction(const ProbeBox& box, glm::vec3 p, glm::vec3 r) {
    const glm::vec3 lo = box.box_min, hi = box.box_max;
    const bool volume = hi.x > lo.x && hi.y > lo.y && hi.z > lo.z;
    const bool inside = p.x >= lo.x && p.x <= hi.x && p.y >= lo.y && p.y <= hi.y && p.z >= lo.z && p.z <= hi.z;
    if (!box.parallax || !volume || !inside) return r;
    constexpr float inf = std::numeric_limits<float>::infinity();
    const float tx = r.x > 0.0f ? (hi.x - p.x) / r.x : (r.x < 0.0f ? (lo.x - p.x) / r.x : inf);
    const float ty = r.y > 0.0f ? (hi.y - p.y) / r.y : (r.y < 0.0f ? (lo.y - p.y) / r.y : inf);
    const float tz = r.z > 0.0f ? (hi.z - p.z) / r.z : (r.z < 0.0f ? (lo.z - p.z) / r.z : inf);
    float t = tx < ty ? tx : ty;
    t = t < tz ? t : tz;
    const glm::vec3 d((p.x + r.x * t) - box.position.x, (p.y + r.y * t) - box.position.y,
                      (p.z + r.z * t) - box.position.z);
    const float length2 = dot3(d, d);
    if (!(length2 > unit_vectors::kMinLength2 && length2 <= std::numeric_limits<float>::max())) return r;
    const float inv = 1.0f / std::sqrt(length2);
    return {d.x * inv, d.y * inv, d.z * inv};
}

// Spec "probe", per point: unit n, v (shade.cpp's fallbacks); n.v = max(n.v, kMinNdotV);
// r = reflect(-v, n) = 2 (n.v) n - v (the unclamped n.v); the probe's box correction at the
// world position; lod = lod_for_roughness(R); then
//   r, g, b += k_d C E(n) / pi + k_s L_pre(r', lod) (F0 scale + bias),  F0 = 0.08 S.
// A missing chain or SH adds nothing for its term; SplitSum without a table uses env_brdf_lut().
void probe_lighting_batch_reference(const ProbeView& probe, const ProbeInputs& in, float* r, float* g, float* b) {
    const CubeMap* chain = probe.specular;
    const int levels = chain ? int(chain->levels.size()) : 0;
    const EnvBrdfLut* lut = probe.env_brdf == EnvBrdfMode::SplitSum ? (probe.lut ? probe.lut : &env_brdf_lut())
                                                                    : nullptr;
    for (size_t k = 0; k < in.count; ++k) {
        glm::vec3 n, v;
        unit_normal_and_view(in, k, n, v);
        const float n_dot_v_raw = dot3(n, v);
        const float n_dot_v = n_dot_v_raw > kMinNdotV ? n_dot_v_raw : kMinNdotV;
        const glm::vec3 color(in.cr[k], in.cg[k], in.cb[k]);
        float acc_r = r[k], acc_g = g[k], acc_b = b[k];
        if (probe.irradiance) {
            const glm::vec3 e = sh9_irradiance(*probe.irradiance, n);
            acc_r = acc_r + (in.k_d * color.x) * e.x / kPi;
            acc_g = acc_g + (in.k_d * color.y) * e.y / kPi;
            acc_b = acc_b + (in.k_d * color.z) * e.z / kPi;
        }
        if (levels > 0) {
            const float two_nv = 2.0f * n_dot_v_raw;
            const glm::vec3 refl(two_nv * n.x - v.x, two_nv * n.y - v.y, two_nv * n.z - v.z);
            const glm::vec3 p(in.wx[k], in.wy[k], in.wz[k]);
            const glm::vec3 dir = box_corrected_direction(probe.box, p, refl);
            const float roughness_raw = in.roughness[k];
            const float roughness = roughness_raw > 0.0f ? (roughness_raw < 1.0f ? roughness_raw : 1.0f) : 0.0f;
            const glm::vec3 l = sample_cube_lod(*chain, dir, lod_for_roughness(roughness, levels));
            const glm::vec2 sb = lut ? env_brdf_split_sum(*lut, n_dot_v, roughness)
                                     : env_brdf_analytic(n_dot_v, roughness);
            const float f0 = 0.08f * in.specular[k];  // UE4 convention (spec 2.3)
            const float env = f0 * sb.x + sb.y;
            const float ks_env = in.k_s * env;
            acc_r = acc_r + l.x * ks_env;
            acc_g = acc_g + l.y * ks_env;
            acc_b = acc_b + l.z * ks_env;
        }
        r[k] = acc_r, g[k] = acc_g, b[k] = acc_b;
    }
}

}  // namespace wc
