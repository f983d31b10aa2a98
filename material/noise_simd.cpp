// SIMD Perlin Improved Noise (spec "Noise") and the rainprint mask kernels (paper 2.1-2.2),
// compiled once per instruction-set target (Highway foreach_target) and chosen at run time.
//
// Every kernel evaluates the scalar float reference of noise.cpp operation for operation
// (fade in Perlin's Horner form, lerp as a + t (b - a), no contraction: -ffp-contract=off),
// so the bits agree; what differs per target is only how Perlin's permutation is looked up:
//
// - AVX3_DL (Ice Lake, Zen 4: AVX-512 VBMI): the 256-byte table lives in four registers and
//   64 lookups are two byte permutes (vpermi2b) and a blend. A cell's 14 lookups are done on
//   bytes laid out four to a 32-bit lane, 16 cells per vector: 4 permute rounds per 16 cells.
//   Byte arithmetic wraps mod 256, which is exactly Perlin's `& 255`.
// - AVX3 (Skylake-X: AVX-512 without VBMI): the same layout, each byte round done with word
//   permutes (vpermi2w) over the table read as 128 little-endian byte pairs.
// - AVX2, SSE4, SSSE3 (and NEON, SVE, ... when built for them): no byte permute reaches 256
//   entries (pshufb has 16, a 256-bit gather costs ~8 cycles on Zen 4), so the integer hash
//   runs on the scalar units, in blocks, from tables that fold two of Perlin's lookups into
//   one load (noise_simd_tables.h), while the vectors do the floats. The last lookup returns
//   a gradient code, so a corner's gradient is two selects and two sign flips.
// - SCALAR (Highway's fallback: the x86-64 SSE2 baseline; 1.0.3 has no SSE2 target): the
//   reference's arithmetic one point at a time, with the pair-table hash and a floor that
//   needs no libm call.
#include "wetcloth/material/noise_simd.h"

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <cstring>

#include "wetcloth/material/noise.h"
#include "wetcloth/material/noise_simd_tables.h"

#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "wetcloth/material/noise_simd.cpp"
#include <hwy/foreach_target.h>  // IWYU pragma: keep
#include <hwy/highway.h>

// Which permutation lookup this target uses (see the top of the file).
#undef WC_NOISE_LOOKUP
#if HWY_TARGET == HWY_AVX3_DL
#define WC_NOISE_LOOKUP 2  // in registers, byte permutes
#elif HWY_TARGET == HWY_AVX3
#define WC_NOISE_LOOKUP 1  // in registers, word permutes
#elif HWY_TARGET == HWY_SCALAR
#define WC_NOISE_LOOKUP 0  // one point at a time
#else
#define WC_NOISE_LOOKUP 3  // scalar hash in blocks, vector floats
#endif

HWY_BEFORE_NAMESPACE();
namespace wc {
namespace HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;
namespace nsd = ::wc::noise_simd_detail;

// Integer lattice offset added to floor(x) before the wrap (noise3_lattice).
struct Lattice {
    int32_t x, y, z;
};

// Samples per block: the scalar-hash path's buffers, the mask kernels' scratch.
constexpr size_t kChunk = 256;

const char* LookupName() {
#if WC_NOISE_LOOKUP == 2
    return "byte permutes in registers (vpermi2b)";
#elif WC_NOISE_LOOKUP == 1
    return "word permutes in registers (vpermi2w)";
#elif WC_NOISE_LOOKUP == 0
    return "scalar hash from pair tables, scalar floats";
#else
    return "scalar hash from pair tables, vector floats";
#endif
}

#if WC_NOISE_LOOKUP != 0

// noise.cpp's fade: 6t^5 - 15t^4 + 10t^3 as t t t (t (t 6 - 15) + 10), in that order.
template <class DF, class VF>
HWY_INLINE VF Fade(DF df, VF t) {
    const VF inner =
        hn::Add(hn::Mul(t, hn::Sub(hn::Mul(t, hn::Set(df, 6.0f)), hn::Set(df, 15.0f))), hn::Set(df, 10.0f));
    return hn::Mul(hn::Mul(hn::Mul(t, t), t), inner);
}

// noise.cpp's lerp: a + t (b - a).
template <class VF>
HWY_INLINE VF Lerp(VF t, VF a, VF b) {
    return hn::Add(a, hn::Mul(t, hn::Sub(b, a)));
}

// floor(x) as a 32-bit lattice index, keeping only its value mod 256 meaningful: exact for
// |x| < 2^31; beyond that x is a multiple of 256 (its ulp is >= 256), so any result that is
// 0 mod 256 is right, and x86's cvtt returns 0x80000000 (also for NaN). The reference reaches
// the same index through fmod(x, 256) for |x| >= 2^24. On x86 the bare cvtt is taken raw:
// Highway 1.0.3 has no conversion without its saturation fix-up (three more instructions),
// and the portable form below (that conversion, then zeroing) makes noise3 about 8% and the
// mask slice about 18% slower on AVX-512 (docs/porting.md, "Float-to-int conversion").
#if HWY_ARCH_X86
template <size_t N>
HWY_INLINE hn::Vec128<int32_t, N> FloorIndex(hn::Vec128<float, N> fl) {
    return hn::Vec128<int32_t, N>{_mm_cvttps_epi32(fl.raw)};
}
#if HWY_TARGET <= HWY_AVX2
HWY_INLINE hn::Vec256<int32_t> FloorIndex(hn::Vec256<float> fl) {
    return hn::Vec256<int32_t>{_mm256_cvttps_epi32(fl.raw)};
}
#endif
#if HWY_TARGET <= HWY_AVX3
HWY_INLINE hn::Vec512<int32_t> FloorIndex(hn::Vec512<float> fl) {
    return hn::Vec512<int32_t>{_mm512_cvttps_epi32(fl.raw)};
}
#endif
#else
// Elsewhere conversion saturates (2^31 -> 0x7fffffff, which is 255 mod 256): zero those lanes.
template <class VF>
HWY_INLINE auto FloorIndex(VF fl) {
    const hn::DFromV<VF> df;
    const hn::RebindToSigned<decltype(df)> di;
    return hn::IfThenElseZero(hn::RebindMask(di, hn::Lt(hn::Abs(fl), hn::Set(df, 2147483648.0f))),
                              hn::ConvertTo(di, fl));
}
#endif

// The reference returns 0 for a NaN or infinite coordinate. Here such a coordinate gives a
// NaN fraction (inf - inf, NaN - NaN), every lerp of it is NaN, and finite input never gives
// NaN: so "NaN result -> 0" is the same rule.
template <class VF>
HWY_INLINE VF ZeroIfNaN(VF r) {
    return hn::IfThenElseZero(hn::Eq(r, r), r);
}

#endif  // WC_NOISE_LOOKUP != 0

#if WC_NOISE_LOOKUP == 1 || WC_NOISE_LOOKUP == 2
// ---------------------------------------------------------------------------------------------
// In-register path (AVX-512): 16 cells per vector.

using DF = hn::Full512<float>;
using DI = hn::Full512<int32_t>;
using DU = hn::Full512<uint32_t>;
using D8 = hn::Full512<uint8_t>;
using VF = hn::Vec512<float>;
using VI = hn::Vec512<int32_t>;
using VU = hn::Vec512<uint32_t>;
using V8 = hn::Vec512<uint8_t>;

struct ByteTable {
    __m512i t0, t1, t2, t3;  // bytes 0-63, 64-127, 128-191, 192-255
};

struct RegTables {
    ByteTable perm;   // P
    ByteTable perm2;  // P[P[i]] (z = 0 slice)
    __m512 gx, gy, gz;
    V8 rep0;     // pshufb pattern: byte 0 of each 32-bit lane into all four of its bytes
    V8 rep0011;  // bytes 0, 0, 1, 1 of each lane
    V8 k0100;    // adds 0, 1, 0, 1 to a lane's bytes
    V8 k0101;    // adds 1 to every byte
};

HWY_INLINE ByteTable LoadByteTable(const uint8_t* bytes) {
    return {_mm512_load_si512(bytes), _mm512_load_si512(bytes + 64), _mm512_load_si512(bytes + 128),
            _mm512_load_si512(bytes + 192)};
}

HWY_INLINE RegTables LoadRegTables() {
    const nsd::NoiseTables& t = nsd::noise_tables();
    const D8 d8;
    const DU du;
    alignas(16) static constexpr uint8_t kRep0[16] = {0, 0, 0, 0, 4, 4, 4, 4, 8, 8, 8, 8, 12, 12, 12, 12};
    alignas(16) static constexpr uint8_t kRep0011[16] = {0, 0, 1, 1, 4, 4, 5, 5, 8, 8, 9, 9, 12, 12, 13, 13};
    RegTables r;
    r.perm = LoadByteTable(t.perm);
    r.perm2 = LoadByteTable(t.perm2);
    r.gx = _mm512_load_ps(t.grad_x);
    r.gy = _mm512_load_ps(t.grad_y);
    r.gz = _mm512_load_ps(t.grad_z);
    r.rep0 = hn::LoadDup128(d8, kRep0);
    r.rep0011 = hn::LoadDup128(d8, kRep0011);
    r.k0100 = hn::BitCast(d8, hn::Set(du, 0x01000100u));
    r.k0101 = hn::BitCast(d8, hn::Set(du, 0x01010101u));
    return r;
}

// P[i] for each of the 64 bytes i of idx.
HWY_INLINE V8 Lookup(const ByteTable& t, V8 idx) {
#if WC_NOISE_LOOKUP == 2
    // vpermi2b picks from 128 bytes by the low 7 bits; bit 7 picks the table half.
    const __m512i lo = _mm512_permutex2var_epi8(t.t0, idx.raw, t.t1);
    const __m512i hi = _mm512_permutex2var_epi8(t.t2, idx.raw, t.t3);
    return V8{_mm512_mask_blend_epi8(_mm512_movepi8_mask(idx.raw), lo, hi)};
#else
    // The table as 128 words W[j] = P[2j] | P[2j+1] << 8: vpermi2w picks among 64 words by
    // j & 63, bit 7 of i picks the half, and bit 0 of i the byte within the word.
    const __m512i low_byte = _mm512_set1_epi16(0x00FF);
    const __m512i bit7 = _mm512_set1_epi16(0x0080);
    const __m512i one = _mm512_set1_epi16(1);
    const auto half = [&](__m512i i) {  // i: 16-bit lanes holding 0..255
        const __m512i j = _mm512_srli_epi16(i, 1);
        const __m512i lo = _mm512_permutex2var_epi16(t.t0, j, t.t1);
        const __m512i hi = _mm512_permutex2var_epi16(t.t2, j, t.t3);
        const __m512i w = _mm512_mask_blend_epi16(_mm512_test_epi16_mask(i, bit7), lo, hi);
        return _mm512_srlv_epi16(w, _mm512_slli_epi16(_mm512_and_si512(i, one), 3));
    };
    const __m512i even = half(_mm512_and_si512(idx.raw, low_byte));
    const __m512i odd = half(_mm512_srli_epi16(idx.raw, 8));
    return V8{_mm512_or_si512(_mm512_and_si512(even, low_byte), _mm512_slli_epi16(odd, 8))};
#endif
}

// Perlin's grad(h, x, y, z) = gx x + gy y + gz z with (gx, gy, gz) = his 16 gradients, looked up
// by the low 4 bits of each lane (vpermps ignores the rest). Exact like the reference's
// (gx x + gy y) + gz z: each product is +-x, +-y, +-z or a zero, so the fused steps round once
// each, at the same sums.
HWY_INLINE VF Grad(const RegTables& t, VU h, VF x, VF y, VF z) {
    const VF gx{_mm512_permutexvar_ps(h.raw, t.gx)};
    const VF gy{_mm512_permutexvar_ps(h.raw, t.gy)};
    const VF gz{_mm512_permutexvar_ps(h.raw, t.gz)};
    return hn::MulAdd(gz, z, hn::MulAdd(gy, y, hn::Mul(gx, x)));
}

HWY_INLINE VF Grad2(const RegTables& t, VU h, VF x, VF y) {
    const VF gx{_mm512_permutexvar_ps(h.raw, t.gx)};
    const VF gy{_mm512_permutexvar_ps(h.raw, t.gy)};
    return hn::MulAdd(gy, y, hn::Mul(gx, x));
}

// [P[X], P[X+1], ...] then [A, A+1, B, B+1] with A = P[X] + Y, B = P[X+1] + Y, as bytes of
// each cell's 32-bit lane.
HWY_INLINE V8 CellAB(const RegTables& t, V8 X, V8 Y) {
    const V8 l1 = Lookup(t.perm, hn::Add(hn::TableLookupBytes(X, t.rep0), t.k0100));
    return hn::Add(hn::TableLookupBytes(l1, t.rep0011), hn::Add(hn::TableLookupBytes(Y, t.rep0), t.k0100));
}

// The corner hashes of 16 cells (noise.cpp improved_noise's p[...] chain with the lattice
// offset of noise3_lattice), and the fractions: pass A of a block.
HWY_INLINE void Hash3Vec(const RegTables& t, VF x, VF y, VF z, VI ox, VI oy, VI oz, VF& fx, VF& fy, VF& fz, VU& ha,
                         VU& hb) {
    const D8 d8;
    const DU du;
    const VF flx = hn::Floor(x), fly = hn::Floor(y), flz = hn::Floor(z);
    fx = hn::Sub(x, flx), fy = hn::Sub(y, fly), fz = hn::Sub(z, flz);
    const V8 X = hn::BitCast(d8, hn::Add(FloorIndex(flx), ox));
    const V8 Y = hn::BitCast(d8, hn::Add(FloorIndex(fly), oy));
    const V8 Z = hn::BitCast(d8, hn::Add(FloorIndex(flz), oz));
    // [P[A], P[A+1], P[B], P[B+1]] + Z = [AA, AB, BA, BB]; the corner hashes are P of those
    // (z = 0 corners) and P of those + 1 (z = 1 corners).
    const V8 l3 = hn::Add(Lookup(t.perm, CellAB(t, X, Y)), hn::TableLookupBytes(Z, t.rep0));
    ha = hn::BitCast(du, Lookup(t.perm, l3));                    // h000 h010 h100 h110
    hb = hn::BitCast(du, Lookup(t.perm, hn::Add(l3, t.k0101)));  // h001 h011 h101 h111
}

// Pass B: fade, gradients and lerps of 16 cells from their fractions and hashes.
HWY_INLINE VF Blend3Vec(const RegTables& t, VF fx, VF fy, VF fz, VU ha, VU hb) {
    const DF df;
    const VF one = hn::Set(df, 1.0f);
    const VF x1 = hn::Sub(fx, one), y1 = hn::Sub(fy, one), z1 = hn::Sub(fz, one);
    const VF u = Fade(df, fx), v = Fade(df, fy), w = Fade(df, fz);
    const VF g000 = Grad(t, ha, fx, fy, fz);
    const VF g010 = Grad(t, hn::ShiftRight<8>(ha), fx, y1, fz);
    const VF g100 = Grad(t, hn::ShiftRight<16>(ha), x1, fy, fz);
    const VF g110 = Grad(t, hn::ShiftRight<24>(ha), x1, y1, fz);
    const VF g001 = Grad(t, hb, fx, fy, z1);
    const VF g011 = Grad(t, hn::ShiftRight<8>(hb), fx, y1, z1);
    const VF g101 = Grad(t, hn::ShiftRight<16>(hb), x1, fy, z1);
    const VF g111 = Grad(t, hn::ShiftRight<24>(hb), x1, y1, z1);
    const VF r =
        Lerp(w, Lerp(v, Lerp(u, g000, g100), Lerp(u, g010, g110)), Lerp(v, Lerp(u, g001, g101), Lerp(u, g011, g111)));
    return ZeroIfNaN(r);
}

HWY_INLINE void Hash2Vec(const RegTables& t, VF x, VF y, VF& fx, VF& fy, VU& h) {
    const D8 d8;
    const DU du;
    const VF flx = hn::Floor(x), fly = hn::Floor(y);
    fx = hn::Sub(x, flx), fy = hn::Sub(y, fly);
    const V8 X = hn::BitCast(d8, FloorIndex(flx));
    const V8 Y = hn::BitCast(d8, FloorIndex(fly));
    h = hn::BitCast(du, Lookup(t.perm2, CellAB(t, X, Y)));  // h00 h01 h10 h11
}

// noise3(x, y, 0): fz = 0, so w = fade(0) = 0 and the reference's last lerp returns its first
// argument; the z = 0 corner hashes are P[P[A]] etc. (Z = 0): one lookup in P o P.
HWY_INLINE VF Blend2Vec(const RegTables& t, VF fx, VF fy, VU h) {
    const DF df;
    const VF one = hn::Set(df, 1.0f);
    const VF x1 = hn::Sub(fx, one), y1 = hn::Sub(fy, one);
    const VF u = Fade(df, fx), v = Fade(df, fy);
    const VF g00 = Grad2(t, h, fx, fy);
    const VF g01 = Grad2(t, hn::ShiftRight<8>(h), fx, y1);
    const VF g10 = Grad2(t, hn::ShiftRight<16>(h), x1, fy);
    const VF g11 = Grad2(t, hn::ShiftRight<24>(h), x1, y1);
    return ZeroIfNaN(Lerp(v, Lerp(u, g00, g10), Lerp(u, g01, g11)));
}

// A block in two passes over L1 buffers. One pass doing everything would have a ~80-cycle
// dependency chain (floor, three rounds of byte permutes, the gradient permutes, three lerp
// levels) with ~80 vector operations waiting on it per 16 cells: they fill the scheduler and
// the next cells cannot start. Split, each pass's chains are short and the blocks overlap.
template <bool kThree>
HWY_INLINE void NoiseBlock(const RegTables& t, const float* HWY_RESTRICT x, const float* HWY_RESTRICT y,
                           const float* HWY_RESTRICT z, float* HWY_RESTRICT out, size_t m, VI ox, VI oy, VI oz) {
    const DF df;
    const DU du;
    constexpr size_t N = 16;
    HWY_ALIGN float FX[kChunk], FY[kChunk], FZ[kChunk];
    HWY_ALIGN uint32_t HA[kChunk], HB[kChunk];
    for (size_t k = 0; k < m; k += N) {
        VF fx, fy, fz;
        VU ha, hb;
        if (kThree) {
            Hash3Vec(t, hn::LoadU(df, x + k), hn::LoadU(df, y + k), hn::LoadU(df, z + k), ox, oy, oz, fx, fy, fz, ha,
                     hb);
            hn::Store(fz, df, FZ + k);
            hn::Store(hb, du, HB + k);
        } else {
            Hash2Vec(t, hn::LoadU(df, x + k), hn::LoadU(df, y + k), fx, fy, ha);
        }
        hn::Store(fx, df, FX + k);
        hn::Store(fy, df, FY + k);
        hn::Store(ha, du, HA + k);
    }
    for (size_t k = 0; k < m; k += N) {
        const VF r = kThree ? Blend3Vec(t, hn::Load(df, FX + k), hn::Load(df, FY + k), hn::Load(df, FZ + k),
                                        hn::Load(du, HA + k), hn::Load(du, HB + k))
                            : Blend2Vec(t, hn::Load(df, FX + k), hn::Load(df, FY + k), hn::Load(du, HA + k));
        hn::StoreU(r, df, out + k);
    }
}

template <bool kThree>
HWY_INLINE void NoiseRun(const float* HWY_RESTRICT x, const float* HWY_RESTRICT y, const float* HWY_RESTRICT z,
                         float* HWY_RESTRICT out, size_t n, Lattice off) {
    const DI di;
    constexpr size_t N = 16;
    const RegTables t = LoadRegTables();
    const VI ox = hn::Set(di, off.x), oy = hn::Set(di, off.y), oz = hn::Set(di, off.z);
    for (size_t base = 0; base < n; base += kChunk) {
        const size_t m = std::min(kChunk, n - base);
        if (m % N == 0) {
            NoiseBlock<kThree>(t, x + base, y + base, kThree ? z + base : nullptr, out + base, m, ox, oy, oz);
            continue;
        }
        // The last block, zero-padded to whole vectors.
        HWY_ALIGN float bx[kChunk], by[kChunk], bz[kChunk], bo[kChunk];
        const size_t mv = (m + N - 1) / N * N;
        std::fill(bx, bx + mv, 0.0f);
        std::fill(by, by + mv, 0.0f);
        std::fill(bz, bz + mv, 0.0f);
        std::memcpy(bx, x + base, m * sizeof(float));
        std::memcpy(by, y + base, m * sizeof(float));
        if (kThree) std::memcpy(bz, z + base, m * sizeof(float));
        NoiseBlock<kThree>(t, bx, by, bz, bo, mv, ox, oy, oz);
        std::memcpy(out + base, bo, m * sizeof(float));
    }
}

void Noise3Run(const float* HWY_RESTRICT x, const float* HWY_RESTRICT y, const float* HWY_RESTRICT z,
               float* HWY_RESTRICT out, size_t n, Lattice off) {
    NoiseRun<true>(x, y, z, out, n, off);
}

void Noise2Run(const float* HWY_RESTRICT x, const float* HWY_RESTRICT y, float* HWY_RESTRICT out, size_t n) {
    NoiseRun<false>(x, y, nullptr, out, n, Lattice{0, 0, 0});
}

#elif WC_NOISE_LOOKUP == 3
// ---------------------------------------------------------------------------------------------
// Scalar-hash path: per block, (1) vectors split the coordinates into lattice indices, (2) the
// scalar units hash each cell with the pair tables, (3) vectors do fade, gradients and lerps.

// IfNegativeThenElse looking at the sign bit only. (Highway 1.0.3's SSSE3 version uses the
// whole lane as the mask, so broadcast the sign first there.)
template <class VF, class VU>
HWY_INLINE VF IfSignThenElse(VU sel, VF yes, VF no) {
    const hn::DFromV<VF> df;
#if HWY_TARGET == HWY_SSSE3
    const hn::RebindToSigned<decltype(df)> di;
    return hn::IfThenElse(hn::MaskFromVec(hn::BitCast(df, hn::BroadcastSignBit(hn::BitCast(di, sel)))), yes, no);
#else
    return hn::IfNegativeThenElse(hn::BitCast(df, sel), yes, no);
#endif
}

// Gradient of the corner whose gradient code (noise_simd_tables.h) is byte kByte of each lane
// of w: (code & 32 ? -u : u) + (code & 16 ? -v : v), u = code & 128 ? y : x,
// v = code & 64 ? z : y. Each successive 1-bit shift brings the next code bit to the sign bit
// (selects look at the sign bit only; the sign flips keep it alone).
template <int kByte, class DF, class VU, class VF>
HWY_INLINE VF GradCode(DF df, VU w, VF x, VF y, VF z) {
    const hn::RebindToUnsigned<DF> du;
    const VU sign = hn::Set(du, 0x80000000u);
    const VU m_u = hn::ShiftLeft<24 - 8 * kByte>(w);
    const VF u = IfSignThenElse(m_u, y, x);
    const VU m_v = hn::ShiftLeft<1>(m_u);
    const VF v = IfSignThenElse(m_v, z, y);
    const VU m_su = hn::ShiftLeft<1>(m_v);
    const VU m_sv = hn::ShiftLeft<1>(m_su);
    return hn::Add(hn::Xor(u, hn::BitCast(df, hn::And(m_su, sign))), hn::Xor(v, hn::BitCast(df, hn::And(m_sv, sign))));
}

// The same on the z = 0 slice: v = z is 0 there, and +-u + 0 = +-u.
template <int kByte, class DF, class VU, class VF>
HWY_INLINE VF GradCode2(DF df, VU w, VF x, VF y) {
    const hn::RebindToUnsigned<DF> du;
    const VU sign = hn::Set(du, 0x80000000u);
    const VU m_u = hn::ShiftLeft<24 - 8 * kByte>(w);
    const VF u = IfSignThenElse(m_u, y, x);
    const VU m_v = hn::ShiftLeft<1>(m_u);
    const VF v = IfSignThenElse(m_v, hn::Zero(df), y);
    const VU m_su = hn::ShiftLeft<1>(m_v);
    const VU m_sv = hn::ShiftLeft<1>(m_su);
    return hn::Add(hn::Xor(u, hn::BitCast(df, hn::And(m_su, sign))), hn::Xor(v, hn::BitCast(df, hn::And(m_sv, sign))));
}

// Stage 1: for each coordinate c of the block, the fraction c - floor(c) (for stage 3) and
// the index (floor(c) + offset) & 255; for y and z the index is replicated into both 16-bit
// halves (I | I << 16) for the packed pair-table sums of stage 2.
template <class DF>
HWY_INLINE void SplitBlock(DF df, const float* HWY_RESTRICT c, size_t count, int32_t offset, bool pair,
                           float* HWY_RESTRICT frac, uint32_t* HWY_RESTRICT index) {
    const hn::RebindToSigned<DF> di;
    const hn::RebindToUnsigned<DF> du;
    const size_t N = hn::Lanes(df);
    const auto off = hn::Set(di, offset);
    const auto mask = hn::Set(du, 255u);
    for (size_t k = 0; k < count; k += N) {
        const auto v = hn::LoadU(df, c + k);
        const auto fl = hn::Floor(v);
        hn::Store(hn::Sub(v, fl), df, frac + k);
        auto i = hn::And(hn::BitCast(du, hn::Add(FloorIndex(fl), off)), mask);
        if (pair) i = hn::Or(i, hn::ShiftLeft<16>(i));
        hn::Store(i, du, index + k);
    }
}

// Stage 2 for one block of cells: Perlin's hash, p[p[p[X] + Y] + Z] and its seven
// neighbours, written as two words of gradient codes per cell:
// lo = codes of corners 000 001 010 011, hi = codes of 100 101 110 111 (byte order).
HWY_INLINE void HashCells3(const uint32_t* HWY_RESTRICT X, const uint32_t* HWY_RESTRICT Y2,
                           const uint32_t* HWY_RESTRICT Z2, size_t count, uint32_t* HWY_RESTRICT lo,
                           uint32_t* HWY_RESTRICT hi) {
    const nsd::NoiseTables& t = nsd::noise_tables();
    const auto cell = [&](size_t k) {
        const uint32_t ab = t.pair16[X[k]] + Y2[k];         // A | B << 16
        const uint32_t a = t.pair16[ab & 0xFFFFu] + Z2[k];  // AA | AB << 16
        const uint32_t b = t.pair16[ab >> 16] + Z2[k];      // BA | BB << 16
        lo[k] = t.code_pair[a & 0xFFFFu] | t.code_pair_high[a >> 16];
        hi[k] = t.code_pair[b & 0xFFFFu] | t.code_pair_high[b >> 16];
    };
    // Two cells per iteration (count is a multiple of the lane count, hence even): the
    // load ports are the limit, and this trims loop overhead around them.
    for (size_t k = 0; k < count; k += 2) {
        cell(k);
        cell(k + 1);
    }
}

// The z = 0 slice: codes of corners 00 01 10 11, from P[P[A]], P[P[A+1]], P[P[B]], P[P[B+1]].
HWY_INLINE void HashCells2(const uint32_t* HWY_RESTRICT X, const uint32_t* HWY_RESTRICT Y2, size_t count,
                           uint32_t* HWY_RESTRICT h) {
    const nsd::NoiseTables& t = nsd::noise_tables();
    for (size_t k = 0; k < count; ++k) {
        const uint32_t ab = t.pair16[X[k]] + Y2[k];
        h[k] = t.code_pair2[ab & 0xFFFFu] | t.code_pair2_high[ab >> 16];
    }
}

// Runs body(x, y, z, out, count) over blocks of at most kChunk samples whose count is a
// multiple of the lane count: a short last block is copied into zero-padded buffers.
template <class DF, class Body>
HWY_INLINE void ForBlocks(DF df, const float* x, const float* y, const float* z, float* out, size_t n, Body&& body) {
    const size_t N = hn::Lanes(df);
    for (size_t base = 0; base < n; base += kChunk) {
        const size_t m = std::min(kChunk, n - base);
        if (m % N == 0) {
            body(x + base, y + base, z ? z + base : nullptr, out + base, m);
            continue;
        }
        HWY_ALIGN float bx[kChunk], by[kChunk], bz[kChunk], bo[kChunk];
        const size_t mv = (m + N - 1) / N * N;
        std::fill(bx, bx + mv, 0.0f);
        std::fill(by, by + mv, 0.0f);
        std::fill(bz, bz + mv, 0.0f);
        std::memcpy(bx, x + base, m * sizeof(float));
        std::memcpy(by, y + base, m * sizeof(float));
        if (z) std::memcpy(bz, z + base, m * sizeof(float));
        body(bx, by, z ? bz : nullptr, bo, mv);
        std::memcpy(out + base, bo, m * sizeof(float));
    }
}

void Noise3Run(const float* HWY_RESTRICT x, const float* HWY_RESTRICT y, const float* HWY_RESTRICT z,
               float* HWY_RESTRICT out, size_t n, Lattice off) {
    const hn::ScalableTag<float> df;
    const hn::RebindToUnsigned<decltype(df)> du;
    using VF = hn::Vec<decltype(df)>;
    const size_t N = hn::Lanes(df);
    ForBlocks(df, x, y, z, out, n, [&](const float* bx, const float* by, const float* bz, float* bo, size_t m) {
        HWY_ALIGN uint32_t X[kChunk], Y2[kChunk], Z2[kChunk], lo[kChunk], hi[kChunk];
        HWY_ALIGN float FX[kChunk], FY[kChunk], FZ[kChunk];
        SplitBlock(df, bx, m, off.x, false, FX, X);
        SplitBlock(df, by, m, off.y, true, FY, Y2);
        SplitBlock(df, bz, m, off.z, true, FZ, Z2);
        // Software-pipelined: the scalar units hash the next vector's cells while
        // the vector units blend this one (the two are independent, so the core
        // overlaps the load-bound hash with the float work).
        HashCells3(X, Y2, Z2, N, lo, hi);
        const VF one = hn::Set(df, 1.0f);
        for (size_t k = 0; k < m; k += N) {
            if (k + N < m) HashCells3(X + k + N, Y2 + k + N, Z2 + k + N, N, lo + k + N, hi + k + N);
            const VF fx = hn::Load(df, FX + k), fy = hn::Load(df, FY + k), fz = hn::Load(df, FZ + k);
            const VF x1 = hn::Sub(fx, one), y1 = hn::Sub(fy, one), z1 = hn::Sub(fz, one);
            const VF u = Fade(df, fx), v = Fade(df, fy), w = Fade(df, fz);
            const auto wl = hn::Load(du, lo + k), wh = hn::Load(du, hi + k);
            // Each x-pair is lerped as soon as both corners exist (fewer live
            // registers: SSE4 has 16).
            const VF l00 = Lerp(u, GradCode<0>(df, wl, fx, fy, fz), GradCode<0>(df, wh, x1, fy, fz));
            const VF l10 = Lerp(u, GradCode<2>(df, wl, fx, y1, fz), GradCode<2>(df, wh, x1, y1, fz));
            const VF l0 = Lerp(v, l00, l10);
            const VF l01 = Lerp(u, GradCode<1>(df, wl, fx, fy, z1), GradCode<1>(df, wh, x1, fy, z1));
            const VF l11 = Lerp(u, GradCode<3>(df, wl, fx, y1, z1), GradCode<3>(df, wh, x1, y1, z1));
            const VF r = Lerp(w, l0, Lerp(v, l01, l11));
            hn::StoreU(ZeroIfNaN(r), df, bo + k);
        }
    });
}

void Noise2Run(const float* HWY_RESTRICT x, const float* HWY_RESTRICT y, float* HWY_RESTRICT out, size_t n) {
    const hn::ScalableTag<float> df;
    const hn::RebindToUnsigned<decltype(df)> du;
    using VF = hn::Vec<decltype(df)>;
    const size_t N = hn::Lanes(df);
    ForBlocks(df, x, y, nullptr, out, n, [&](const float* bx, const float* by, const float*, float* bo, size_t m) {
        HWY_ALIGN uint32_t X[kChunk], Y2[kChunk], h[kChunk];
        HWY_ALIGN float FX[kChunk], FY[kChunk];
        SplitBlock(df, bx, m, 0, false, FX, X);
        SplitBlock(df, by, m, 0, true, FY, Y2);
        HashCells2(X, Y2, N, h);
        const VF one = hn::Set(df, 1.0f);
        for (size_t k = 0; k < m; k += N) {
            if (k + N < m) HashCells2(X + k + N, Y2 + k + N, N, h + k + N);
            const VF fx = hn::Load(df, FX + k), fy = hn::Load(df, FY + k);
            const VF x1 = hn::Sub(fx, one), y1 = hn::Sub(fy, one);
            const VF u = Fade(df, fx), v = Fade(df, fy);
            const auto wh = hn::Load(du, h + k);
            const VF g00 = GradCode2<0>(df, wh, fx, fy);
            const VF g01 = GradCode2<1>(df, wh, fx, y1);
            const VF g10 = GradCode2<2>(df, wh, x1, fy);
            const VF g11 = GradCode2<3>(df, wh, x1, y1);
            hn::StoreU(ZeroIfNaN(Lerp(v, Lerp(u, g00, g10), Lerp(u, g01, g11))), df, bo + k);
        }
    });
}

#else  // WC_NOISE_LOOKUP == 0
// ---------------------------------------------------------------------------------------------
// SCALAR (Highway's fallback, compiled for the x86-64 baseline: SSE2, no roundss, so the
// reference's std::floor is a libm call): one point at a time, the reference's float
// arithmetic with a truncation-based floor and the pair-table hash of the block path.

// floor(x) mod 2^32 and x - floor(x); false for NaN or infinity (the reference returns 0).
// |x| < 2^31: truncate, and step down for a negative non-integer (exact: |x| < 2^24 has its
// integer part in float, and beyond that x is an integer). |x| >= 2^31: x is a multiple of
// 256, so index 0 mod 256 and fraction 0. (-0 gives the fraction +0 - ... = -0 where the
// reference gets +0: a zero's sign only.)
HWY_INLINE bool SplitScalar(float x, uint32_t& index, float& frac) {
    if (std::fabs(x) < 2147483648.0f) {
        const int32_t t = static_cast<int32_t>(x);
        // Without a branch: random signs would mispredict half the time.
        const int32_t below = static_cast<float>(t) > x;
        index = static_cast<uint32_t>(t - below);
        frac = x - static_cast<float>(t - below);
        return true;
    }
    index = 0;
    frac = 0.0f;
    return std::fabs(x) <= 3.4028234663852886e38f;  // finite
}

HWY_INLINE float FadeScalar(float t) { return t * t * t * (t * (t * 6.0f - 15.0f) + 10.0f); }
HWY_INLINE float LerpScalar(float t, float a, float b) { return a + t * (b - a); }
HWY_INLINE float GradScalar(const nsd::NoiseTables& t, uint32_t h, float x, float y, float z) {
    h &= 15u;
    return t.grad_x[h] * x + t.grad_y[h] * y + t.grad_z[h] * z;
}

HWY_INLINE float NoiseScalar(const nsd::NoiseTables& t, float x, float y, float z, Lattice off) {
    uint32_t X, Y, Z;
    float fx, fy, fz;
    if (!SplitScalar(x, X, fx) || !SplitScalar(y, Y, fy) || !SplitScalar(z, Z, fz)) return 0.0f;
    X = (X + static_cast<uint32_t>(off.x)) & 255u;
    Y = (Y + static_cast<uint32_t>(off.y)) & 255u;
    Z = (Z + static_cast<uint32_t>(off.z)) & 255u;
    const uint32_t ab = t.pair16[X] + (Y | Y << 16);            // A | B << 16
    const uint32_t a = t.pair16[ab & 0xFFFFu] + (Z | Z << 16);  // AA | AB << 16
    const uint32_t b = t.pair16[ab >> 16] + (Z | Z << 16);      // BA | BB << 16
    // P[AA] | P[AA+1] << 16 etc.: each load gives a z = 0 corner and its z = 1 neighbour.
    const uint32_t haa = t.pair16[a & 0xFFFFu], hab = t.pair16[a >> 16];
    const uint32_t hba = t.pair16[b & 0xFFFFu], hbb = t.pair16[b >> 16];
    const float u = FadeScalar(fx), v = FadeScalar(fy), w = FadeScalar(fz);
    const float x1 = fx - 1.0f, y1 = fy - 1.0f, z1 = fz - 1.0f;
    return LerpScalar(
        w,
        LerpScalar(v, LerpScalar(u, GradScalar(t, haa, fx, fy, fz), GradScalar(t, hba, x1, fy, fz)),
                   LerpScalar(u, GradScalar(t, hab, fx, y1, fz), GradScalar(t, hbb, x1, y1, fz))),
        LerpScalar(v, LerpScalar(u, GradScalar(t, haa >> 16, fx, fy, z1), GradScalar(t, hba >> 16, x1, fy, z1)),
                   LerpScalar(u, GradScalar(t, hab >> 16, fx, y1, z1), GradScalar(t, hbb >> 16, x1, y1, z1))));
}

void Noise3Run(const float* HWY_RESTRICT x, const float* HWY_RESTRICT y, const float* HWY_RESTRICT z,
               float* HWY_RESTRICT out, size_t n, Lattice off) {
    const nsd::NoiseTables& t = nsd::noise_tables();
    for (size_t k = 0; k < n; ++k) out[k] = NoiseScalar(t, x[k], y[k], z[k], off);
}

// The slice through the same code with z = 0 (its weight fade(0) = 0 leaves the z = 1 half
// out of the result; not worth a separate path on the fallback).
void Noise2Run(const float* HWY_RESTRICT x, const float* HWY_RESTRICT y, float* HWY_RESTRICT out, size_t n) {
    const nsd::NoiseTables& t = nsd::noise_tables();
    for (size_t k = 0; k < n; ++k) out[k] = NoiseScalar(t, x[k], y[k], 0.0f, Lattice{0, 0, 0});
}

#endif  // WC_NOISE_LOOKUP

// ---------------------------------------------------------------------------------------------
// Mask kernels (every target): the noise above over block buffers, and the reference's float
// operations around it, in its order. Element-wise steps run as vectors over whole vectors and
// as scalars (the same IEEE operations) over the rest.

template <class VecOp, class ScalarOp>
HWY_INLINE void ElementWise(size_t n, VecOp&& vec_op, ScalarOp&& scalar_op) {
    const hn::ScalableTag<float> df;
    const size_t N = hn::Lanes(df);
    size_t k = 0;
    for (; k + N <= n; k += N) vec_op(df, k);
    for (; k < n; ++k) scalar_op(k);
}

// n01 = clamp(0.5 + 0.5 noise, 0, 1), in place.
HWY_INLINE void N01InPlace(float* HWY_RESTRICT v, size_t m) {
    ElementWise(
        m,
        [&](auto df, size_t k) {
            const auto r = hn::Add(hn::Set(df, 0.5f), hn::Mul(hn::Set(df, 0.5f), hn::LoadU(df, v + k)));
            hn::StoreU(hn::Min(hn::Max(r, hn::Zero(df)), hn::Set(df, 1.0f)), df, v + k);
        },
        [&](size_t k) { v[k] = n01(v[k]); });
}

// out = scale * c + offset for a block (offset 0 for the unshifted terms).
HWY_INLINE void ScaleOffset(const float* HWY_RESTRICT c, float scale, float offset, bool add, float* HWY_RESTRICT out,
                            size_t m) {
    ElementWise(
        m,
        [&](auto df, size_t k) {
            auto r = hn::Mul(hn::Set(df, scale), hn::LoadU(df, c + k));
            if (add) r = hn::Add(r, hn::Set(df, offset));
            hn::StoreU(r, df, out + k);
        },
        [&](size_t k) { out[k] = add ? scale * c[k] + offset : scale * c[k]; });
}

// Spec 2.1, as wet_mask.cpp's mask_D, for one block of at most kChunk points.
HWY_INLINE void MaskDBlock(const WetParams& params, const float* HWY_RESTRICT u, const float* HWY_RESTRICT v,
                           float* HWY_RESTRICT out, size_t m) {
    HWY_ALIGN float xs[kChunk], ys[kChunk], nv[kChunk];
    std::fill(out, out + m, 0.0f);  // the reference's sum starts at 0.0f
    float amplitude = 1.0f;
    for (int o = 0; o < params.mask_octaves; ++o) {
        const float frequency = params.mask_frequency * std::ldexp(1.0f, o);
        ScaleOffset(u, frequency, 0.0f, false, xs, m);
        ScaleOffset(v, frequency, 0.0f, false, ys, m);
        Noise2Run(xs, ys, nv, m);
        const float a = amplitude;
        ElementWise(
            m,
            [&](auto df, size_t k) {
                hn::StoreU(hn::Add(hn::LoadU(df, out + k), hn::Mul(hn::Set(df, a), hn::Load(df, nv + k))), df, out + k);
            },
            [&](size_t k) { out[k] = out[k] + a * nv[k]; });
        amplitude *= params.mask_gain;
    }
    N01InPlace(out, m);  // clamp(0.5 + 0.5 sum, 0, 1)
}

// Paper 2.2 first bracket, as moving_term: n01(noise3_lattice(I, F_a p + f)) with the frame's
// split time offset (integer part I, fraction f).
HWY_INLINE void MovingBlock(const WetParams& params, const WetFrame& frame, const float* HWY_RESTRICT px,
                            const float* HWY_RESTRICT py, const float* HWY_RESTRICT pz, float* HWY_RESTRICT out,
                            size_t m) {
    HWY_ALIGN float xs[kChunk], ys[kChunk], zs[kChunk];
    const float fa = params.anim_frequency;
    ScaleOffset(px, fa, frame.offset_f[0], true, xs, m);
    ScaleOffset(py, fa, frame.offset_f[1], true, ys, m);
    ScaleOffset(pz, fa, frame.offset_f[2], true, zs, m);
    Noise3Run(xs, ys, zs, out, m, Lattice{frame.offset_i[0], frame.offset_i[1], frame.offset_i[2]});
    N01InPlace(out, m);
}

// Paper 2.2 second bracket, as static_term: n01(noise3(F_a p))^f. f == 2 squares (within 1 ulp
// of powf, see noise_simd.h); any other f calls powf per lane, as the reference does.
HWY_INLINE void StaticBlock(const WetParams& params, const float* HWY_RESTRICT px, const float* HWY_RESTRICT py,
                            const float* HWY_RESTRICT pz, float* HWY_RESTRICT out, size_t m) {
    HWY_ALIGN float xs[kChunk], ys[kChunk], zs[kChunk];
    const float fa = params.anim_frequency;
    ScaleOffset(px, fa, 0.0f, false, xs, m);
    ScaleOffset(py, fa, 0.0f, false, ys, m);
    ScaleOffset(pz, fa, 0.0f, false, zs, m);
    Noise3Run(xs, ys, zs, out, m, Lattice{0, 0, 0});
    N01InPlace(out, m);
    const float f = params.f;
    if (f == 2.0f) {
        ElementWise(
            m,
            [&](auto df, size_t k) {
                const auto s = hn::LoadU(df, out + k);
                hn::StoreU(hn::Mul(s, s), df, out + k);
            },
            [&](size_t k) { out[k] = out[k] * out[k]; });
    } else {
        for (size_t k = 0; k < m; ++k) out[k] = std::pow(out[k], f);
    }
}

// w_P(t) = (t + moving) - static (paper 2.2), as mask_threshold.
HWY_INLINE void ThresholdBlock(const WetParams& params, const WetFrame& frame, const float* HWY_RESTRICT px,
                               const float* HWY_RESTRICT py, const float* HWY_RESTRICT pz, float* HWY_RESTRICT out,
                               size_t m) {
    HWY_ALIGN float st[kChunk];
    MovingBlock(params, frame, px, py, pz, out, m);
    StaticBlock(params, px, py, pz, st, m);
    const float t = frame.time;
    ElementWise(
        m,
        [&](auto df, size_t k) {
            hn::StoreU(hn::Sub(hn::Add(hn::Set(df, t), hn::LoadU(df, out + k)), hn::Load(df, st + k)), df, out + k);
        },
        [&](size_t k) { out[k] = mask_threshold(t, out[k], st[k]); });
}

// M = 1 - D where 0 <= D <= w, else 0 (paper 2.1), as mask_M.
HWY_INLINE void MaskMBlock(const WetParams& params, const WetFrame& frame, const float* HWY_RESTRICT u,
                           const float* HWY_RESTRICT v, const float* HWY_RESTRICT px, const float* HWY_RESTRICT py,
                           const float* HWY_RESTRICT pz, float* HWY_RESTRICT out, size_t m) {
    HWY_ALIGN float d[kChunk];
    MaskDBlock(params, u, v, d, m);
    ThresholdBlock(params, frame, px, py, pz, out, m);
    ElementWise(
        m,
        [&](auto df, size_t k) {
            const auto D = hn::Load(df, d + k);
            const auto w = hn::LoadU(df, out + k);
            const auto wet = hn::And(hn::Ge(D, hn::Zero(df)), hn::Le(D, w));
            hn::StoreU(hn::IfThenElseZero(wet, hn::Sub(hn::Set(df, 1.0f), D)), df, out + k);
        },
        [&](size_t k) { out[k] = mask_M(d[k], out[k]); });
}

// M with the print edge box-filtered over the pixel footprint, as wet_mask.cpp's
// mask_M_filtered: D at uv, uv + duv/dx and uv + duv/dy, fw = |D_x - D| + |D_y - D| (0 where
// an offset uv is not finite), then the box filter of the step, or the hard step where fw is
// not in (0, FLT_MAX].
HWY_INLINE void MaskMFilteredBlock(const WetParams& params, const WetFrame& frame, const float* HWY_RESTRICT u,
                                   const float* HWY_RESTRICT v, const float* HWY_RESTRICT dudx,
                                   const float* HWY_RESTRICT dvdx, const float* HWY_RESTRICT dudy,
                                   const float* HWY_RESTRICT dvdy, const float* HWY_RESTRICT px,
                                   const float* HWY_RESTRICT py, const float* HWY_RESTRICT pz, float* HWY_RESTRICT out,
                                   size_t m) {
    HWY_ALIGN float d[kChunk], d_x[kChunk], d_y[kChunk], ou[kChunk], ov[kChunk];
    MaskDBlock(params, u, v, d, m);
    // uv + duv along one screen axis, then D there.
    const auto offset_d = [&](const float* HWY_RESTRICT du, const float* HWY_RESTRICT dv, float* HWY_RESTRICT dst) {
        ElementWise(
            m,
            [&](auto df, size_t k) {
                hn::Store(hn::Add(hn::LoadU(df, u + k), hn::LoadU(df, du + k)), df, ou + k);
                hn::Store(hn::Add(hn::LoadU(df, v + k), hn::LoadU(df, dv + k)), df, ov + k);
            },
            [&](size_t k) { ou[k] = u[k] + du[k], ov[k] = v[k] + dv[k]; });
        MaskDBlock(params, ou, ov, dst, m);
    };
    offset_d(dudx, dvdx, d_x);
    offset_d(dudy, dvdy, d_y);
    ThresholdBlock(params, frame, px, py, pz, out, m);
    ElementWise(
        m,
        [&](auto df, size_t k) {
            const auto zero = hn::Zero(df), one = hn::Set(df, 1.0f);
            const auto D = hn::Load(df, d + k);
            const auto w = hn::LoadU(df, out + k);
            const auto u0 = hn::LoadU(df, u + k), v0 = hn::LoadU(df, v + k);
            const auto finite = hn::And(hn::And(hn::IsFinite(hn::Add(u0, hn::LoadU(df, dudx + k))),
                                                hn::IsFinite(hn::Add(v0, hn::LoadU(df, dvdx + k)))),
                                        hn::And(hn::IsFinite(hn::Add(u0, hn::LoadU(df, dudy + k))),
                                                hn::IsFinite(hn::Add(v0, hn::LoadU(df, dvdy + k)))));
            const auto fw = hn::IfThenElseZero(finite, hn::Add(hn::Abs(hn::Sub(hn::Load(df, d_x + k), D)),
                                                               hn::Abs(hn::Sub(hn::Load(df, d_y + k), D))));
            const auto filter = hn::And(hn::Gt(fw, zero), hn::Le(fw, hn::Set(df, FLT_MAX)));
            // Lanes without a footprint divide by 0 here; the select drops them.
            const auto x = hn::Add(hn::Div(hn::Sub(w, D), fw), hn::Set(df, 0.5f));
            const auto coverage = hn::IfThenElse(hn::Ge(x, one), one, hn::IfThenElseZero(hn::Gt(x, zero), x));
            const auto in_range = hn::Ge(D, zero);
            const auto filtered = hn::IfThenElseZero(in_range, hn::Mul(hn::Sub(one, D), coverage));
            const auto hard = hn::IfThenElseZero(hn::And(in_range, hn::Le(D, w)), hn::Sub(one, D));
            hn::StoreU(hn::IfThenElse(filter, filtered, hard), df, out + k);
        },
        [&](size_t k) {
            float fw = 0.0f;
            if (std::isfinite(u[k] + dudx[k]) && std::isfinite(v[k] + dvdx[k]) && std::isfinite(u[k] + dudy[k]) &&
                std::isfinite(v[k] + dvdy[k]))
                fw = std::fabs(d_x[k] - d[k]) + std::fabs(d_y[k] - d[k]);
            out[k] = mask_M_filtered(d[k], fw, out[k]);
        });
}

void MaskFilteredBatch(const WetParams& params, const WetFrame& frame, const float* u, const float* v,
                       const float* dudx, const float* dvdx, const float* dudy, const float* dvdy, const float* px,
                       const float* py, const float* pz, float* out, size_t n) {
    for (size_t base = 0; base < n; base += kChunk) {
        const size_t m = std::min(kChunk, n - base);
        MaskMFilteredBlock(params, frame, u + base, v + base, dudx + base, dvdx + base, dudy + base, dvdy + base,
                           px + base, py + base, pz + base, out + base, m);
    }
}

// Exported entry points: whole batches, block by block.
void Noise3Batch(const float* x, const float* y, const float* z, float* out, size_t n, int32_t ix, int32_t iy,
                 int32_t iz) {
    Noise3Run(x, y, z, out, n, Lattice{ix, iy, iz});
}

void Noise2Batch(const float* x, const float* y, float* out, size_t n) { Noise2Run(x, y, out, n); }

enum class MaskKernel { kD, kMoving, kStatic, kThreshold, kM };

void MaskBatch(int kernel, const WetParams& params, const WetFrame& frame, const float* u, const float* v,
               const float* px, const float* py, const float* pz, float* out, size_t n) {
    // Unused inputs are null; offset only the ones in use (null + k is undefined).
    const auto at = [](const float* p, size_t k) { return p ? p + k : p; };
    for (size_t base = 0; base < n; base += kChunk) {
        const size_t m = std::min(kChunk, n - base);
        const float *bu = at(u, base), *bv = at(v, base);
        const float *bx = at(px, base), *by = at(py, base), *bz = at(pz, base);
        float* bo = out + base;
        switch (static_cast<MaskKernel>(kernel)) {
            case MaskKernel::kD: MaskDBlock(params, bu, bv, bo, m); break;
            case MaskKernel::kMoving: MovingBlock(params, frame, bx, by, bz, bo, m); break;
            case MaskKernel::kStatic: StaticBlock(params, bx, by, bz, bo, m); break;
            case MaskKernel::kThreshold: ThresholdBlock(params, frame, bx, by, bz, bo, m); break;
            case MaskKernel::kM: MaskMBlock(params, frame, bu, bv, bx, by, bz, bo, m); break;
        }
    }
}

}  // namespace HWY_NAMESPACE
}  // namespace wc
HWY_AFTER_NAMESPACE();

#if HWY_ONCE

namespace wc {

HWY_EXPORT(Noise3Batch);
HWY_EXPORT(Noise2Batch);
HWY_EXPORT(MaskBatch);
HWY_EXPORT(MaskFilteredBatch);
HWY_EXPORT(LookupName);

namespace noise_simd_detail {

uint8_t gradient_code(int h) {
    static constexpr int kRemap[16] = {0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 0, 9, 1, 11};
    const int r = kRemap[h & 15];
    return static_cast<uint8_t>((r >= 8 ? 0x80 : 0) | (r >= 4 ? 0x40 : 0) | ((r & 1) ? 0x20 : 0) |
                                ((r & 2) ? 0x10 : 0));
}

const NoiseTables& noise_tables() {
    static const NoiseTables tables = [] {
        // The gradients of noise.cpp (kGradX/Y/Z): the 12 cube edges, then h = 12..15.
        static constexpr float kGradX[16] = {1, -1, 1, -1, 1, -1, 1, -1, 0, 0, 0, 0, 1, 0, -1, 0};
        static constexpr float kGradY[16] = {1, 1, -1, -1, 0, 0, 0, 0, 1, -1, 1, -1, 1, -1, 1, -1};
        static constexpr float kGradZ[16] = {0, 0, 0, 0, 1, 1, -1, -1, 1, 1, -1, -1, 0, 1, 0, -1};
        NoiseTables t{};
        const auto P = [](int i) { return static_cast<uint32_t>(kPerlinPermutation[i & 255]); };
        for (int i = 0; i < 256; ++i) {
            t.perm[i] = static_cast<uint8_t>(P(i));
            t.perm2[i] = static_cast<uint8_t>(P(static_cast<int>(P(i))));
        }
        for (int i = 0; i < 512; ++i) {
            t.pair16[i] = P(i) | P(i + 1) << 16;
            t.code_pair[i] = static_cast<uint16_t>(gradient_code(static_cast<int>(P(i))) |
                                                   gradient_code(static_cast<int>(P(i + 1))) << 8);
            t.code_pair2[i] = static_cast<uint16_t>(gradient_code(static_cast<int>(t.perm2[i & 255])) |
                                                    gradient_code(static_cast<int>(t.perm2[(i + 1) & 255])) << 8);
            t.code_pair_high[i] = static_cast<uint32_t>(t.code_pair[i]) << 16;
            t.code_pair2_high[i] = static_cast<uint32_t>(t.code_pair2[i]) << 16;
        }
        for (int h = 0; h < 16; ++h) {
            t.grad_x[h] = kGradX[h];
            t.grad_y[h] = kGradY[h];
            t.grad_z[h] = kGradZ[h];
        }
        return t;
    }();
    return tables;
}

}  // namespace noise_simd_detail

void noise3_batch_simd(const float* x, const float* y, const float* z, float* out, size_t n) {
    HWY_DYNAMIC_DISPATCH(Noise3Batch)(x, y, z, out, n, 0, 0, 0);
}

void noise3_lattice_batch_simd(int32_t ix, int32_t iy, int32_t iz, const float* x, const float* y, const float* z,
                               float* out, size_t n) {
    HWY_DYNAMIC_DISPATCH(Noise3Batch)(x, y, z, out, n, ix, iy, iz);
}

void noise2_slice_simd(const float* x, const float* y, float* out, size_t n) {
    HWY_DYNAMIC_DISPATCH(Noise2Batch)(x, y, out, n);
}

namespace {
// Kernel numbers of MaskBatch (its MaskKernel enum lives in the per-target namespaces).
enum : int { kMaskD = 0, kMoving = 1, kStatic = 2, kThreshold = 3, kMaskM = 4 };
const WetFrame kNoFrame{};
}  // namespace

void mask_D_batch_simd(const WetParams& params, const float* u, const float* v, float* out, size_t n) {
    HWY_DYNAMIC_DISPATCH(MaskBatch)(kMaskD, params, kNoFrame, u, v, nullptr, nullptr, nullptr, out, n);
}

void moving_term_batch_simd(const WetParams& params, const WetFrame& frame, const float* px, const float* py,
                            const float* pz, float* out, size_t n) {
    HWY_DYNAMIC_DISPATCH(MaskBatch)(kMoving, params, frame, nullptr, nullptr, px, py, pz, out, n);
}

void static_term_batch_simd(const WetParams& params, const float* px, const float* py, const float* pz, float* out,
                            size_t n) {
    HWY_DYNAMIC_DISPATCH(MaskBatch)(kStatic, params, kNoFrame, nullptr, nullptr, px, py, pz, out, n);
}

void mask_threshold_batch_simd(const WetParams& params, const WetFrame& frame, const float* px, const float* py,
                               const float* pz, float* out, size_t n) {
    HWY_DYNAMIC_DISPATCH(MaskBatch)(kThreshold, params, frame, nullptr, nullptr, px, py, pz, out, n);
}

void mask_M_batch_simd(const WetParams& params, const WetFrame& frame, const float* u, const float* v, const float* px,
                       const float* py, const float* pz, float* out, size_t n) {
    HWY_DYNAMIC_DISPATCH(MaskBatch)(kMaskM, params, frame, u, v, px, py, pz, out, n);
}

void mask_M_filtered_batch_simd(const WetParams& params, const WetFrame& frame, const float* u, const float* v,
                                const float* dudx, const float* dvdx, const float* dudy, const float* dvdy,
                                const float* px, const float* py, const float* pz, float* out, size_t n) {
    if (n == 0) return;
    HWY_DYNAMIC_DISPATCH(MaskFilteredBatch)(params, frame, u, v, dudx, dvdx, dudy, dvdy, px, py, pz, out, n);
}

const char* noise_lookup_name() { return HWY_DYNAMIC_DISPATCH(LookupName)(); }

}  // namespace wc

#endif  // HWY_ONCE
