// Ken Perlin's Improved Noise (SIGGRAPH 2002, and his Java reference ImprovedNoise), spec
// "Noise". Each step keeps the order of operations of his reference, so the double path gives
// his published values and the float path is the bit-exact model for the SIMD kernels.
//
// Non-finite input: a NaN or infinite coordinate makes noise3, noise3_double and noise3_lattice
// return 0 (the value at a lattice point) and split_lattice return {0, 0}: converting such a
// value to an integer would be undefined behaviour.
// Huge input: a float with |x| >= 2^24 (a double with |x| >= 2^53) is an integer, so its
// fraction is 0 and only floor(x) mod 256 matters. It is first wrapped with fmod(x, 256), which
// is exact, so the result is the mathematical one and no integer conversion overflows.
#include "wetcloth/material/noise.h"

#include <algorithm>
#include <cmath>

namespace wc {

// 16 entries a line: entry i is on line i / 16.
// clang-format off
const uint8_t kPerlinPermutation[256] = {
    151, 160, 137,  91,  90,  15, 131,  13, 201,  95,  96,  53, 194, 233,   7, 225,
    140,  36, 103,  30,  69, 142,   8,  99,  37, 240,  21,  10,  23, 190,   6, 148,
    247, 120, 234,  75,   0,  26, 197,  62,  94, 252, 219, 203, 117,  35,  11,  32,
     57, 177,  33,  88, 237, 149,  56,  87, 174,  20, 125, 136, 171, 168,  68, 175,
     74, 165,  71, 134, 139,  48,  27, 166,  77, 146, 158, 231,  83, 111, 229, 122,
     60, 211, 133, 230, 220, 105,  92,  41,  55,  46, 245,  40, 244, 102, 143,  54,
     65,  25,  63, 161,   1, 216,  80,  73, 209,  76, 132, 187, 208,  89,  18, 169,
    200, 196, 135, 130, 116, 188, 159,  86, 164, 100, 109, 198, 173, 186,   3,  64,
     52, 217, 226, 250, 124, 123,   5, 202,  38, 147, 118, 126, 255,  82,  85, 212,
    207, 206,  59, 227,  47,  16,  58,  17, 182, 189,  28,  42, 223, 183, 170, 213,
    119, 248, 152,   2,  44, 154, 163,  70, 221, 153, 101, 155, 167,  43, 172,   9,
    129,  22,  39, 253,  19,  98, 108, 110,  79, 113, 224, 232, 178, 185, 112, 104,
    218, 246,  97, 228, 251,  34, 242, 193, 238, 210, 144,  12, 191, 179, 162, 241,
     81,  51, 145, 235, 249,  14, 239, 107,  49, 192, 214,  31, 181, 199, 106, 157,
    184,  84, 204, 176, 115, 121,  50,  45, 127,   4, 150, 254, 138, 236, 205,  93,
    222, 114,  67,  29,  24,  72, 243, 141, 128, 195,  78,  66, 215,  61, 156, 180,
};
// clang-format on

namespace {

// Perlin's grad(hash, x, y, z) = (h&1 ? -u : u) + (h&2 ? -v : v), with u = h<8 ? x : y and
// v = h<4 ? y : (h==12 || h==14 ? x : z), h = hash & 15, written as the dot product with the
// gradient (kGradX, kGradY, kGradZ)[h]: the 12 cube edges, then (1,1,0), (0,-1,1), (-1,1,0),
// (0,-1,-1) again for h = 12..15. Multiplying by 0 or +-1 is exact, so the value equals his
// (up to the sign of a zero result), with no branch: a table lookup in SIMD.
constexpr float kGradX[16] = {1, -1, 1, -1, 1, -1, 1, -1, 0, 0, 0, 0, 1, 0, -1, 0};
constexpr float kGradY[16] = {1, 1, -1, -1, 0, 0, 0, 0, 1, -1, 1, -1, 1, -1, 1, -1};
constexpr float kGradZ[16] = {0, 0, 0, 0, 1, 1, -1, -1, 1, 1, -1, -1, 0, 1, 0, -1};

inline int perm(int i) { return kPerlinPermutation[i & 255]; }

template <class Real>
inline Real grad(int hash, Real x, Real y, Real z) {
    const int h = hash & 15;
    return Real(kGradX[h]) * x + Real(kGradY[h]) * y + Real(kGradZ[h]) * z;
}

// 6t^5 - 15t^4 + 10t^3, in Perlin's Horner form.
template <class Real>
inline Real fade(Real t) {
    return t * t * t * (t * (t * Real(6) - Real(15)) + Real(10));
}

template <class Real>
inline Real lerp(Real t, Real a, Real b) {
    return a + t * (b - a);
}

// The body of Perlin's noise(): cell corner (X, Y, Z), each in [0, 255], and the fractions
// x, y, z in [0, 1] inside that cell.
template <class Real>
Real improved_noise(int X, int Y, int Z, Real x, Real y, Real z) {
    const Real u = fade(x), v = fade(y), w = fade(z);
    const int A = perm(X) + Y, AA = perm(A) + Z, AB = perm(A + 1) + Z;
    const int B = perm(X + 1) + Y, BA = perm(B) + Z, BB = perm(B + 1) + Z;
    const Real one(1);
    return lerp(w,
                lerp(v, lerp(u, grad(perm(AA), x, y, z), grad(perm(BA), x - one, y, z)),
                     lerp(u, grad(perm(AB), x, y - one, z), grad(perm(BB), x - one, y - one, z))),
                lerp(v, lerp(u, grad(perm(AA + 1), x, y, z - one), grad(perm(BA + 1), x - one, y, z - one)),
                     lerp(u, grad(perm(AB + 1), x, y - one, z - one), grad(perm(BB + 1), x - one, y - one, z - one))));
}

// floor(x) (as a lattice index, only its value mod 2^32 kept) and x - floor(x), computed in
// float. False for NaN or infinity.
inline bool floor_split(float x, uint32_t& index, float& frac) {
    if (!(std::fabs(x) < 0x1p24f)) {
        if (!std::isfinite(x)) return false;
        x = std::fmod(x, 256.0f);
    }
    const float fl = std::floor(x);
    index = static_cast<uint32_t>(static_cast<int32_t>(fl));
    frac = x - fl;
    return true;
}

inline bool floor_split(double x, uint32_t& index, double& frac) {
    if (!(std::fabs(x) < 0x1p53)) {
        if (!std::isfinite(x)) return false;
        x = std::fmod(x, 256.0);
    }
    const double fl = std::floor(x);
    index = static_cast<uint32_t>(static_cast<int64_t>(fl));
    frac = x - fl;
    return true;
}

}  // namespace

float noise3_lattice(int32_t ix, int32_t iy, int32_t iz, float x, float y, float z) {
    uint32_t X, Y, Z;
    float fx, fy, fz;
    if (!floor_split(x, X, fx) || !floor_split(y, Y, fy) || !floor_split(z, Z, fz)) return 0.0f;
    // Unsigned addition wraps mod 2^32, a multiple of 256, so & 255 gives (floor + offset) mod 256.
    X = (X + static_cast<uint32_t>(ix)) & 255u;
    Y = (Y + static_cast<uint32_t>(iy)) & 255u;
    Z = (Z + static_cast<uint32_t>(iz)) & 255u;
    return improved_noise<float>(static_cast<int>(X), static_cast<int>(Y), static_cast<int>(Z), fx, fy, fz);
}

float noise3(float x, float y, float z) { return noise3_lattice(0, 0, 0, x, y, z); }

double noise3_double(double x, double y, double z) {
    uint32_t X, Y, Z;
    double fx, fy, fz;
    if (!floor_split(x, X, fx) || !floor_split(y, Y, fy) || !floor_split(z, Z, fz)) return 0.0;
    return improved_noise<double>(static_cast<int>(X & 255u), static_cast<int>(Y & 255u), static_cast<int>(Z & 255u),
                                  fx, fy, fz);
}

LatticeSplit split_lattice(double x) {
    if (!std::isfinite(x)) return {0, 0.0f};
    const double fl = std::floor(x);
    // fmod of an integer-valued double is exact and in (-256, 256): no int64 overflow for any x.
    int32_t i = static_cast<int32_t>(std::fmod(fl, 256.0));
    if (i < 0) i += 256;
    float frac = static_cast<float>(x - fl);
    // x just below an integer: the fraction rounds up to 1.0f; that point is the next lattice
    // plane, so keep frac in [0, 1).
    if (frac >= 1.0f) {
        frac = 0.0f;
        i = (i + 1) & 255;
    }
    return {i, frac};
}

float n01(float noise_value) { return std::clamp(0.5f + 0.5f * noise_value, 0.0f, 1.0f); }

double n01_double(double noise_value) { return std::clamp(0.5 + 0.5 * noise_value, 0.0, 1.0); }

void noise3_batch_reference(const float* x, const float* y, const float* z, float* out, size_t n) {
    for (size_t k = 0; k < n; ++k) out[k] = noise3(x[k], y[k], z[k]);
}

}  // namespace wc
