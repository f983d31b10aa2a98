// Highway versions of the tile kernels, compiled once per SIMD target (foreach_target) and
// chosen at run time. They evaluate the scalar references' float formulas in the same order
// (no FMA: -ffp-contract=off, and Mul/Add rather than MulAdd), so both give the same bits.
#include "engine/raster/tile_kernels.h"
#include "engine/raster/tile_kernels_internal.h"

#include <cfloat>
#include <cstdlib>
#include <cstring>

#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "engine/raster/tile_kernels.cpp"
#include <hwy/foreach_target.h>  // IWYU pragma: keep
#include <hwy/cache_control.h>
#include <hwy/highway.h>

HWY_BEFORE_NAMESPACE();
namespace wc {
namespace HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

// Mask bits of one vector of lanes, as the low bits of a uint64. The bits are read back with the
// width StoreMaskBits wrote: a wider load spanning that store and older bytes defeats store
// forwarding and stalls (it did, once per gathered vector).
template <class D, class M>
HWY_INLINE uint64_t mask_bits(D d, M m) {
    constexpr size_t kBytes = (hn::MaxLanes(D()) + 7) / 8;
    uint8_t bytes[8];
    hn::StoreMaskBits(d, m, bytes);
    uint64_t bits = 0;
    std::memcpy(&bits, bytes, kBytes);
    const size_t n = hn::Lanes(d);
    return n >= 64 ? bits : bits & ((uint64_t(1) << n) - 1);
}

// Compress(iota + base, m) for the pack loops: the lanes of m's set bits, in order, each lane's
// index plus base; `bits` is mask_bits(m). On the x86 targets without AVX-512 and on NEON the
// indices come from a static table (detail::CompressTable); Compress is the same lanes elsewhere
// (AVX-512's vpcompressd, SVE's compact).
template <class DI>
HWY_INLINE hn::Vec<DI> CompressedIota(DI di, hn::Mask<DI> m, uint64_t bits, int32_t base) {
#if HWY_TARGET == HWY_AVX2 || HWY_TARGET == HWY_SSE4 || HWY_TARGET == HWY_SSSE3 || HWY_TARGET == HWY_NEON
    constexpr size_t kLanes = hn::MaxLanes(DI());
    static_assert(kLanes == 8 || kLanes == 4);
    const uint32_t packed = kLanes == 8 ? detail::kCompress8.packed[bits] : detail::kCompress4.packed[bits];
    const hn::RebindToUnsigned<DI> du;
    const auto fields = hn::Set(du, packed) >> hn::ShiftLeft<2>(hn::Iota(du, 0));
    return hn::Add(hn::BitCast(di, hn::And(fields, hn::Set(du, uint32_t(kLanes - 1)))), hn::Set(di, base));
#else
    (void)bits;
    return hn::Compress(hn::Add(hn::Iota(di, 0), hn::Set(di, base)), m);
#endif
}

// A triangle's depth plane and id. Scalars, broadcast where used (the broadcasts are loop
// invariants of the inlined loops): SVE vectors are sizeless and cannot be struct members.
struct DepthPlane {
    float z0, z_dx, z_dy;
    int32_t id;
};

// One of the three edges' per-lane steps (SVE vectors cannot be array elements either).
template <class V>
HWY_INLINE V EdgeStep(int k, V step0, V step1, V step2) {
    if (k == 0) return step0;
    return k == 1 ? step1 : step2;
}

// The end of both raster paths for one vector of a block (pixels j ..): counts the covered
// lanes `m`, then the depth test (LESS, z >= -1) at z = (z0 + z_dx fx) + z_dy fy, fx and fy the
// lanes' offsets from the triangle's corner, stores depth and id where it passes.
template <class DI, class DF>
HWY_INLINE void DepthTestVector(DI di, DF df, const DepthPlane& plane, hn::Mask<DI> m, hn::Vec<DI> fx_int,
                                hn::Vec<DI> fy_int, float* dblock, float* iblock, size_t j, int block,
                                RasterCounts& counts) {
    const size_t covered = hn::CountTrue(di, m);
    counts.covered += covered;
    if (counts.block_covered) counts.block_covered[block] += uint32_t(covered);
    const auto fx = hn::ConvertTo(df, fx_int), fy = hn::ConvertTo(df, fy_int);
    const auto z = hn::Add(hn::Add(hn::Set(df, plane.z0), hn::Mul(hn::Set(df, plane.z_dx), fx)),
                           hn::Mul(hn::Set(df, plane.z_dy), fy));
    const auto old = hn::LoadU(df, dblock + j);
    const auto pass = hn::And(hn::RebindMask(df, m), hn::And(hn::Lt(z, old), hn::Ge(z, hn::Set(df, -1.0f))));
    hn::StoreU(hn::IfThenElse(pass, z, old), df, dblock + j);
    hn::StoreU(hn::IfThenElse(pass, hn::BitCast(df, hn::Set(di, plane.id)), hn::LoadU(df, iblock + j)), df, iblock + j);
}

HWY_INLINE void RasterTriangle(const SetupTriangle& tri, uint32_t id, const TileRegion& tile, float* depth,
                               uint32_t* ids, RasterCounts& counts) {
    const hn::ScalableTag<int32_t> di;
    const hn::ScalableTag<float> df;
    const size_t N = hn::Lanes(di);
    const detail::LocalBounds lb = detail::local_bounds(tri, tile);
    if (lb.empty()) return;
    const auto iota = hn::Iota(di, 0);
    const auto seven = hn::Set(di, 7);
    const DepthPlane plane{tri.z0, tri.z_dx, tri.z_dy, int32_t(id)};
    constexpr int64_t kInt32Safe = int64_t(1) << 27;  // 14 steps of this stay inside int32
    // Per edge, a x + b y at each lane's column and row within its vector; a vector starting at
    // block pixel j adds a (j & 7) + b (j >> 3) (j & 7 is 0 for 8+ lanes, so columns stay < 8).
    const auto lane_col = hn::And(iota, seven), lane_row = hn::ShiftRight<3>(iota);
    const auto edge_step = [&](int k) {
        return hn::Add(hn::Mul(hn::Set(di, int32_t(std::clamp<int64_t>(tri.a[k], -kInt32Safe, kInt32Safe))), lane_col),
                       hn::Mul(hn::Set(di, int32_t(std::clamp<int64_t>(tri.b[k], -kInt32Safe, kInt32Safe))), lane_row));
    };
    const auto step0 = edge_step(0), step1 = edge_step(1), step2 = edge_step(2);
    // A small triangle (every edge at most 16 pixels along x and y: the bench cloth's are ~3)
    // has |E| < 2^26 anywhere in the blocks it touches, so each block evaluates all three edges
    // per pixel in int32 without the per-edge accept / reject classification, whose branches
    // cost more than the vector compares they save on so few pixels.
    constexpr int64_t kSmallEdge = int64_t(16) * kSubpixelOne * kSubpixelOne;
    bool small = true;
    for (int k = 0; k < 3; ++k) small &= std::llabs(tri.a[k]) <= kSmallEdge && std::llabs(tri.b[k]) <= kSmallEdge;
    if (small && N >= 8) {
        // Vectors of whole rows (AVX2: one, AVX-512: two): a vector's columns are the block's,
        // so per block the column mask and the depth plane's x part (z0 + z_dx fx) are computed
        // once, and each next vector steps the edges, the row and fy by N / 8 rows with one add
        // each. The same integers and the same float expressions as the generic loop below.
        const int rows_per_vector = int(N / 8);
        const auto edge_row_step = [&](int k) { return hn::Set(di, int32_t(tri.b[k]) * rows_per_vector); };
        const auto rstep0 = edge_row_step(0), rstep1 = edge_row_step(1), rstep2 = edge_row_step(2);
        const auto row_step = hn::Set(di, rows_per_vector);
        const auto fy_step = hn::Set(df, float(rows_per_vector));
        const auto minus_one = hn::Set(di, -1);
        const auto z_dx = hn::Set(df, plane.z_dx), z_dy = hn::Set(df, plane.z_dy), z_lo = hn::Set(df, -1.0f);
        const auto id_v = hn::BitCast(df, hn::Set(di, plane.id));
        for (int by = lb.ly0 >> 3; by <= lb.ly1 >> 3; ++by) {
            const int row_first = std::max(lb.ly0 - by * kBlockSize, 0);
            const int row_last = std::min(lb.ly1 - by * kBlockSize, kBlockSize - 1);
            const int j_first = row_first * 8 / int(N) * int(N), j_end = row_last * 8 + 8;
            const auto r0 = hn::Set(di, lb.ly0 - by * kBlockSize - 1), r1 = hn::Set(di, lb.ly1 - by * kBlockSize + 1);
            const int Y0 = tile.y0 + by * kBlockSize;
            const auto row_start = hn::Add(lane_row, hn::Set(di, j_first >> 3));
            const auto fy_start = hn::ConvertTo(df, hn::Add(hn::Set(di, Y0 - tri.min_y), row_start));
            for (int bx = lb.lx0 >> 3; bx <= lb.lx1 >> 3; ++bx) {
                const int X0 = tile.x0 + bx * kBlockSize;
                const int block = by * kBlocksPerTile + bx;
                ++counts.blocks;
                if (counts.block_triangles) ++counts.block_triangles[block];
                const auto columns = hn::And(hn::Gt(lane_col, hn::Set(di, lb.lx0 - bx * kBlockSize - 1)),
                                             hn::Lt(lane_col, hn::Set(di, lb.lx1 - bx * kBlockSize + 1)));
                const auto fx = hn::ConvertTo(df, hn::Add(hn::Set(di, X0 - tri.min_x), lane_col));
                const auto zx = hn::Add(hn::Set(df, plane.z0), hn::Mul(z_dx, fx));
                const auto edge_start = [&](int k, hn::Vec<decltype(di)> step) {
                    const int32_t e0 = int32_t(tri.a[k] * X0 + tri.b[k] * Y0 + tri.c[k]);
                    return hn::Add(hn::Set(di, e0 + int32_t(tri.b[k]) * (j_first >> 3)), step);
                };
                auto e0 = edge_start(0, step0), e1 = edge_start(1, step1), e2 = edge_start(2, step2);
                auto row = row_start;
                auto fy = fy_start;
                float* dblock = depth + block * 64;
                float* iblock = reinterpret_cast<float*>(ids) + block * 64;
                size_t covered = 0;
                // Not unrolled: GCC unrolls the (at most 8) vectors fully and computes every
                // vector's addresses before the first, more than the loop itself costs here.
#pragma GCC unroll 1
                for (int j = j_first; j < j_end; j += int(N)) {
                    // All three edges >= 0 exactly when their OR has no sign bit.
                    auto m = hn::And(columns, hn::Gt(hn::Or(hn::Or(e0, e1), e2), minus_one));
                    if (N > 8) m = hn::And(m, hn::And(hn::Gt(row, r0), hn::Lt(row, r1)));
                    covered += hn::CountTrue(di, m);
                    const auto z = hn::Add(zx, hn::Mul(z_dy, fy));
                    const auto old = hn::LoadU(df, dblock + j);
                    const auto pass = hn::And(hn::RebindMask(df, m), hn::And(hn::Lt(z, old), hn::Ge(z, z_lo)));
                    hn::StoreU(hn::IfThenElse(pass, z, old), df, dblock + j);
                    hn::StoreU(hn::IfThenElse(pass, id_v, hn::LoadU(df, iblock + j)), df, iblock + j);
                    e0 = hn::Add(e0, rstep0), e1 = hn::Add(e1, rstep1), e2 = hn::Add(e2, rstep2);
                    row = hn::Add(row, row_step);
                    fy = hn::Add(fy, fy_step);
                }
                counts.covered += covered;
                if (counts.block_covered) counts.block_covered[block] += uint32_t(covered);
            }
        }
        return;
    }
    if (small) {
        // No data-dependent branch per block or vector either: an empty block or vector costs a
        // masked update that changes nothing, cheaper than the mispredictions of skipping it.
        for (int by = lb.ly0 >> 3; by <= lb.ly1 >> 3; ++by) {
            const size_t row_first = size_t(std::max(lb.ly0 - by * kBlockSize, 0));
            const size_t row_last = size_t(std::min(lb.ly1 - by * kBlockSize, kBlockSize - 1));
            const auto r0 = hn::Set(di, lb.ly0 - by * kBlockSize - 1), r1 = hn::Set(di, lb.ly1 - by * kBlockSize + 1);
            const int Y0 = tile.y0 + by * kBlockSize;
            const auto oy = hn::Set(di, Y0 - tri.min_y);
            for (int bx = lb.lx0 >> 3; bx <= lb.lx1 >> 3; ++bx) {
                const int X0 = tile.x0 + bx * kBlockSize;
                const int block = by * kBlocksPerTile + bx;
                ++counts.blocks;
                if (counts.block_triangles) ++counts.block_triangles[block];
                const auto c0 = hn::Set(di, lb.lx0 - bx * kBlockSize - 1),
                           c1 = hn::Set(di, lb.lx1 - bx * kBlockSize + 1);
                const auto ox = hn::Set(di, X0 - tri.min_x);
                int32_t e0[3];
                for (int k = 0; k < 3; ++k) e0[k] = int32_t(tri.a[k] * X0 + tri.b[k] * Y0 + tri.c[k]);
                float* dblock = depth + block * 64;
                float* iblock = reinterpret_cast<float*>(ids) + block * 64;
                for (size_t j = row_first * 8 / N * N; j < row_last * 8 + 8; j += N) {
                    const auto p = hn::Add(iota, hn::Set(di, int32_t(j)));
                    const auto col = hn::And(p, seven), row = hn::ShiftRight<3>(p);
                    auto m =
                        hn::And(hn::And(hn::Gt(col, c0), hn::Lt(col, c1)), hn::And(hn::Gt(row, r0), hn::Lt(row, r1)));
                    for (int k = 0; k < 3; ++k) {
                        const int32_t start =
                            e0[k] + int32_t(tri.a[k]) * int32_t(j & 7) + int32_t(tri.b[k]) * int32_t(j >> 3);
                        m = hn::And(
                            m, hn::Gt(hn::Add(hn::Set(di, start), EdgeStep(k, step0, step1, step2)), hn::Set(di, -1)));
                    }
                    DepthTestVector(di, df, plane, m, hn::Add(ox, col), hn::Add(oy, row), dblock, iblock, j, block,
                                    counts);
                }
            }
        }
        return;
    }
    for (int by = lb.ly0 >> 3; by <= lb.ly1 >> 3; ++by)
        for (int bx = lb.lx0 >> 3; bx <= lb.lx1 >> 3; ++bx) {
            const int X0 = tile.x0 + bx * kBlockSize, Y0 = tile.y0 + by * kBlockSize;
            ++counts.blocks;
            if (counts.block_triangles) ++counts.block_triangles[by * kBlocksPerTile + bx];
            // Per edge: reject, accept, or evaluate per pixel in int32 (exact: the edge crosses the
            // block, so its values span less than 14 steps).
            int64_t e0[3];
            bool partial[3];
            bool rejected = false, wide = false;
            for (int k = 0; k < 3; ++k) {
                int64_t a = tri.a[k], b = tri.b[k];
                e0[k] = a * X0 + b * Y0 + tri.c[k];
                int64_t lo = e0[k] + std::min<int64_t>(0, 7 * a) + std::min<int64_t>(0, 7 * b);
                int64_t hi = e0[k] + std::max<int64_t>(0, 7 * a) + std::max<int64_t>(0, 7 * b);
                rejected |= hi < 0;
                partial[k] = lo < 0;
                wide |= partial[k] && (std::llabs(a) > kInt32Safe || std::llabs(b) > kInt32Safe);
            }
            if (rejected) continue;
            uint64_t wide_mask = ~uint64_t(0);
            if (wide) wide_mask = block_coverage(tri, X0, Y0);  // huge triangle's edge: int64 reference
            // Highway 1.0 has only Gt/Lt for integers: the bounds are widened by one.
            const auto c0 = hn::Set(di, lb.lx0 - bx * kBlockSize - 1), c1 = hn::Set(di, lb.lx1 - bx * kBlockSize + 1);
            const auto r0 = hn::Set(di, lb.ly0 - by * kBlockSize - 1), r1 = hn::Set(di, lb.ly1 - by * kBlockSize + 1);
            const auto ox = hn::Set(di, X0 - tri.min_x), oy = hn::Set(di, Y0 - tri.min_y);
            float* dblock = depth + (by * kBlocksPerTile + bx) * 64;
            float* iblock = reinterpret_cast<float*>(ids) + (by * kBlocksPerTile + bx) * 64;
            // Only the vectors holding the bounds' rows of this block.
            const size_t row_first = size_t(std::max(lb.ly0 - by * kBlockSize, 0));
            const size_t row_last = size_t(std::min(lb.ly1 - by * kBlockSize, kBlockSize - 1));
            for (size_t j = row_first * 8 / N * N; j < row_last * 8 + 8; j += N) {
                const auto p = hn::Add(iota, hn::Set(di, int32_t(j)));
                const auto col = hn::And(p, seven), row = hn::ShiftRight<3>(p);
                auto m = hn::And(hn::And(hn::Gt(col, c0), hn::Lt(col, c1)), hn::And(hn::Gt(row, r0), hn::Lt(row, r1)));
                if (wide) {
                    uint8_t bits[8];
                    const uint64_t lanes = wide_mask >> j;
                    std::memcpy(bits, &lanes, 8);
                    m = hn::And(m, hn::LoadMaskBits(di, bits));
                } else {
                    for (int k = 0; k < 3; ++k) {
                        if (!partial[k]) continue;
                        const int64_t start = e0[k] + tri.a[k] * int64_t(j & 7) + tri.b[k] * int64_t(j >> 3);
                        const auto e = hn::Add(hn::Set(di, int32_t(start)), EdgeStep(k, step0, step1, step2));
                        m = hn::And(m, hn::Gt(e, hn::Set(di, -1)));
                    }
                }
                DepthTestVector(di, df, plane, m, hn::Add(ox, col), hn::Add(oy, row), dblock, iblock, j,
                                by * kBlocksPerTile + bx, counts);
            }
        }
}

void RasterTriangles(const SetupTriangle* const* tris, uint32_t count, const TileRegion& tile, float* depth,
                     uint32_t* ids, RasterCounts& counts) {
    constexpr uint32_t kAhead = 8;
    for (uint32_t k = 0; k < count; ++k) {
        if (k + kAhead < count) {
            const char* next = reinterpret_cast<const char*>(tris[k + kAhead]);
            for (size_t line = 0; line < sizeof(SetupTriangle); line += 64) hwy::Prefetch(next + line);
        }
        RasterTriangle(*tris[k], k, tile, depth, ids, counts);
    }
}

// Perspective-correct source barycentrics, the vector twin of pixel_bary.
template <class DF, class VF>
HWY_INLINE void VecBary(DF df, const SetupTriangle& t, VF fx, VF fy, VF& b0, VF& b1, VF& b2) {
    const auto l1 =
        hn::Add(hn::Add(hn::Set(df, t.l1_0), hn::Mul(hn::Set(df, t.l1_dx), fx)), hn::Mul(hn::Set(df, t.l1_dy), fy));
    const auto l2 =
        hn::Add(hn::Add(hn::Set(df, t.l2_0), hn::Mul(hn::Set(df, t.l2_dx), fx)), hn::Mul(hn::Set(df, t.l2_dy), fy));
    const auto l0 = hn::Sub(hn::Sub(hn::Set(df, 1.0f), l1), l2);
    const auto q0 = hn::Mul(l0, hn::Set(df, t.inv_w[0]));
    const auto q1 = hn::Mul(l1, hn::Set(df, t.inv_w[1]));
    const auto q2 = hn::Mul(l2, hn::Set(df, t.inv_w[2]));
    const auto s = hn::Add(hn::Add(q0, q1), q2);
    const auto ok = hn::Gt(hn::Abs(s), hn::Set(df, FLT_MIN));
    const auto r = hn::Div(hn::Set(df, 1.0f), s);
    b0 = hn::IfThenElse(ok, hn::Mul(q0, r), l0);
    b1 = hn::IfThenElse(ok, hn::Mul(q1, r), l1);
    b2 = hn::IfThenElse(ok, hn::Mul(q2, r), l2);
    if (t.clipped) {
        const glm::vec3* S = t.source_bary;
        const auto c0 = hn::Add(hn::Add(hn::Mul(b0, hn::Set(df, S[0].x)), hn::Mul(b1, hn::Set(df, S[1].x))),
                                hn::Mul(b2, hn::Set(df, S[2].x)));
        const auto c1 = hn::Add(hn::Add(hn::Mul(b0, hn::Set(df, S[0].y)), hn::Mul(b1, hn::Set(df, S[1].y))),
                                hn::Mul(b2, hn::Set(df, S[2].y)));
        const auto c2 = hn::Add(hn::Add(hn::Mul(b0, hn::Set(df, S[0].z)), hn::Mul(b1, hn::Set(df, S[1].z))),
                                hn::Mul(b2, hn::Set(df, S[2].z)));
        b0 = c0, b1 = c1, b2 = c2;
    }
}

template <class DF, class VF>
HWY_INLINE VF VecLerp3(DF df, VF b0, VF b1, VF b2, float a0, float a1, float a2) {
    return hn::Add(hn::Add(hn::Mul(b0, hn::Set(df, a0)), hn::Mul(b1, hn::Set(df, a1))), hn::Mul(b2, hn::Set(df, a2)));
}

// Two passes: first the visible pixels' indices are packed into batch.pixel (per block, so the
// helper tally sees each block's mask), then the attributes are evaluated over that packed list
// in full vectors. A triangle of a few pixels spread over several blocks and rows then costs one
// vector of interpolation rather than one per row pair and block it touches.
void GatherTriangle(const wc::GatherTriangle& g, uint32_t id, const TileRegion& tile, const uint32_t* ids,
                    GatherBatch& batch, GatherCounts& counts) {
    const hn::ScalableTag<int32_t> di;
    const hn::ScalableTag<float> df;
    const size_t N = hn::Lanes(di);
    const SetupTriangle& t = *g.setup;
    const detail::LocalBounds lb = detail::local_bounds(t, tile);
    if (lb.empty()) return;
    const auto iota = hn::Iota(di, 0);
    const auto id_v = hn::Set(di, int32_t(id));
    const uint32_t first = batch.count;
    int32_t* pixel = reinterpret_cast<int32_t*>(batch.pixel);
    uint32_t end = first;
    // The first N packed indices are also kept in a register: reloading them from the batch
    // would read one vector spanning several just-written ones, which store forwarding cannot
    // serve (a stall of tens of cycles on a triangle of a few pixels).
    auto packed = hn::Zero(di);
    const auto lane_mask = hn::Set(di, int32_t(N - 1));
    for (int by = lb.ly0 >> 3; by <= lb.ly1 >> 3; ++by)
        for (int bx = lb.lx0 >> 3; bx <= lb.lx1 >> 3; ++bx) {
            const int block = by * kBlocksPerTile + bx;
            const int32_t* iblock = reinterpret_cast<const int32_t*>(ids) + block * 64;
            uint64_t visible = 0;
            const size_t row_first = size_t(std::max(lb.ly0 - by * kBlockSize, 0));
            const size_t row_last = size_t(std::min(lb.ly1 - by * kBlockSize, kBlockSize - 1));
            for (size_t j = row_first * 8 / N * N; j < row_last * 8 + 8; j += N) {
                // No branch on an empty vector: mispredicting it costs more than the no-op store.
                const auto m = hn::Eq(hn::LoadU(di, iblock + j), id_v);
                const uint64_t bits = mask_bits(di, m);
                visible |= bits << j;
                // The register form of Compress and a full-vector store: AVX-512's compress-to-memory
                // is microcoded and slow on Zen 4. The batch is padded for the lanes past the count.
                const auto run = CompressedIota(di, m, bits, int32_t(block * 64 + j));
                hn::StoreU(run, di, pixel + end);
                // Lanes from (end - first) on take the run, rotated to start there.
                const auto filled = hn::Set(di, int32_t(end - first));
                const auto rotated =
                    hn::TableLookupLanes(run, hn::IndicesFromVec(di, hn::And(hn::Sub(iota, filled), lane_mask)));
                packed = hn::IfThenElse(hn::Gt(iota, hn::Sub(filled, hn::Set(di, 1))), rotated, packed);
                end += uint32_t(hn::CountTrue(di, m));
            }
            const int n = std::popcount(visible);
            counts.shaded += n;
            if (g.derivatives) detail::count_helpers(visible, n, block, counts);
        }
    batch.count = end;
    if (end == first) return;
    // The packed pixels' offsets from the triangle's corner (the reference's fx, fy: exact
    // integers, so the same floats). Lanes past `end` compute on stale indices into the padding.
    const auto seven = hn::Set(di, 7);
    const auto one = hn::Set(df, 1.0f);
    const auto ox = hn::Set(di, tile.x0 - t.min_x), oy = hn::Set(di, tile.y0 - t.min_y);
    for (uint32_t k = first; k < end; k += uint32_t(N)) {
        const auto p = end - first <= N ? packed : hn::LoadU(di, pixel + k);
        const auto block = hn::ShiftRight<6>(p);
        const auto lx = hn::Add(hn::ShiftLeft<3>(hn::And(block, seven)), hn::And(p, seven));
        const auto ly = hn::Add(hn::ShiftLeft<3>(hn::ShiftRight<3>(block)), hn::And(hn::ShiftRight<3>(p), seven));
        const auto fx = hn::ConvertTo(df, hn::Add(ox, lx));
        const auto fy = hn::ConvertTo(df, hn::Add(oy, ly));
        hn::Vec<decltype(df)> b0, b1, b2;
        VecBary(df, t, fx, fy, b0, b1, b2);
        const GatherVertex &A = *g.vertex[0], &B = *g.vertex[1], &C = *g.vertex[2];
        const auto u = VecLerp3(df, b0, b1, b2, A.u, B.u, C.u);
        const auto v = VecLerp3(df, b0, b1, b2, A.v, B.v, C.v);
        if (g.needs_uv) {
            hn::StoreU(u, df, batch.u + k);
            hn::StoreU(v, df, batch.v + k);
        }
        if (g.has_static) hn::StoreU(VecLerp3(df, b0, b1, b2, A.st, B.st, C.st), df, batch.st + k);
        if (g.needs_position) {
            hn::StoreU(VecLerp3(df, b0, b1, b2, A.p[0], B.p[0], C.p[0]), df, batch.px + k);
            hn::StoreU(VecLerp3(df, b0, b1, b2, A.p[1], B.p[1], C.p[1]), df, batch.py + k);
            hn::StoreU(VecLerp3(df, b0, b1, b2, A.p[2], B.p[2], C.p[2]), df, batch.pz + k);
        }
        const auto sign = hn::Set(df, g.normal_sign);
        hn::StoreU(hn::Mul(sign, VecLerp3(df, b0, b1, b2, A.n[0], B.n[0], C.n[0])), df, batch.nx + k);
        hn::StoreU(hn::Mul(sign, VecLerp3(df, b0, b1, b2, A.n[1], B.n[1], C.n[1])), df, batch.ny + k);
        hn::StoreU(hn::Mul(sign, VecLerp3(df, b0, b1, b2, A.n[2], B.n[2], C.n[2])), df, batch.nz + k);
        hn::StoreU(hn::Sub(hn::Set(df, g.camera[0]), VecLerp3(df, b0, b1, b2, A.wp[0], B.wp[0], C.wp[0])), df,
                   batch.vx + k);
        hn::StoreU(hn::Sub(hn::Set(df, g.camera[1]), VecLerp3(df, b0, b1, b2, A.wp[1], B.wp[1], C.wp[1])), df,
                   batch.vy + k);
        hn::StoreU(hn::Sub(hn::Set(df, g.camera[2]), VecLerp3(df, b0, b1, b2, A.wp[2], B.wp[2], C.wp[2])), df,
                   batch.vz + k);
        if (g.derivatives) {
            hn::Vec<decltype(df)> x0, x1, x2, y0, y1, y2;
            VecBary(df, t, hn::Add(fx, one), fy, x0, x1, x2);
            VecBary(df, t, fx, hn::Add(fy, one), y0, y1, y2);
            hn::StoreU(hn::Sub(VecLerp3(df, x0, x1, x2, A.u, B.u, C.u), u), df, batch.dudx + k);
            hn::StoreU(hn::Sub(VecLerp3(df, x0, x1, x2, A.v, B.v, C.v), v), df, batch.dvdx + k);
            hn::StoreU(hn::Sub(VecLerp3(df, y0, y1, y2, A.u, B.u, C.u), u), df, batch.dudy + k);
            hn::StoreU(hn::Sub(VecLerp3(df, y0, y1, y2, A.v, B.v, C.v), v), df, batch.dvdy + k);
        }
    }
}

// One vector of a tile row from block-major planes, starting at plane index p: up to 8 lanes
// lie in one block row; 16 (AVX-512) are two blocks' rows, 64 entries apart.
template <class D, typename T>
HWY_INLINE hn::Vec<D> LoadTileRow(D d, const T* plane, int p) {
    if constexpr (hn::MaxLanes(D()) <= 8) {
        return hn::LoadU(d, plane + p);
    }
#if HWY_TARGET != HWY_SCALAR  // no Combine there (and never more than one lane)
    else {
        const hn::Half<D> dh;
        return hn::Combine(d, hn::LoadU(dh, plane + p + 64), hn::LoadU(dh, plane + p));
    }
#endif
}

// One vector of a tile row blended with the background where nothing was drawn, interleaved
// into the framebuffer row at `out`.
template <class DF>
HWY_INLINE void ResolveRowVector(DF df, const uint32_t* ids, const float* r, const float* g, const float* b, int p,
                                 const float background[3], float* out) {
    const hn::RebindToSigned<DF> di;
    const auto drawn_ids = LoadTileRow(di, reinterpret_cast<const int32_t*>(ids), p);
    const auto empty = hn::RebindMask(df, hn::Eq(drawn_ids, hn::Set(di, int32_t(kNoTriangle))));
    hn::StoreInterleaved3(hn::IfThenElse(empty, hn::Set(df, background[0]), LoadTileRow(df, r, p)),
                          hn::IfThenElse(empty, hn::Set(df, background[1]), LoadTileRow(df, g, p)),
                          hn::IfThenElse(empty, hn::Set(df, background[2]), LoadTileRow(df, b, p)), df, out);
}

// The tile resolves' walk over the rows of a framebuffer `frame_width` pixels wide, 3 values
// a pixel: one interleaved store per vector into each row, 16 pixels (two blocks' rows) where
// vectors hold 16 lanes of `Lane`, then 8 or fewer, then single pixels for the row's tail.
// vector(d, p, out) resolves the vector of tile pixels from index p, pixel(p, out) one pixel.
template <typename Lane, typename T, class Vector, class Pixel>
HWY_INLINE void ResolveRows(const TileRegion& tile, T* frame, int frame_width, const Vector& vector,
                            const Pixel& pixel) {
    const hn::CappedTag<Lane, 16> d16;  // 16 lanes on AVX-512 and on SVE of 512 bits or more
    const hn::CappedTag<Lane, 8> d8;
    const int N = int(hn::Lanes(d8));
    for (int ly = 0; ly < tile.height; ++ly) {
        T* row = frame + (size_t(tile.y0 + ly) * size_t(frame_width) + size_t(tile.x0)) * 3;
        int lx = 0;
        // MaxLanes is a bound: SVE's vectors may hold fewer lanes at run time (4 at 128 bits).
        if constexpr (hn::MaxLanes(hn::CappedTag<Lane, 16>()) == 16)
            for (; hn::Lanes(d16) == 16 && lx + 16 <= tile.width; lx += 16)  // lx a multiple of 16: two whole blocks
                vector(d16, tile_pixel_index(lx, ly), row + 3 * lx);
        for (; lx + N <= tile.width; lx += N) vector(d8, tile_pixel_index(lx, ly), row + 3 * lx);
        for (; lx < tile.width; ++lx) pixel(tile_pixel_index(lx, ly), row + 3 * lx);
    }
}

// The float framebuffer's resolve: ResolveRowVector over the rows.
void ResolveTile(const TileRegion& tile, const uint32_t* ids, const float* r, const float* g, const float* b,
                 const float background[3], float* frame_rgb, int frame_width) {
    ResolveRows<float>(
        tile, frame_rgb, frame_width,
        [&](auto d, int p, float* out) { ResolveRowVector(d, ids, r, g, b, p, background, out); },
        [&](int p, float* out) { detail::resolve_pixel(ids, r, g, b, p, background, out); });
}

// 8-bit sRGB of x, the lanes of srgb8_encode_batch: one gather of the bucket words
// (material/colour.h), whose step is compared on the low bits of x's pattern. With the table in
// L1 (6.5 KiB) the gather beats per-lane scalar loads on this host's Zen 4 (bench, 1 thread: the
// tiles' write time 2.14 -> 1.99 ms); with the old 128 KiB table it did not (perf/README
// "Micro-triangles", steps 6 and 8). Highway's SSE4 and NEON gathers are per-lane loads.
template <class DF>
HWY_INLINE hn::Vec<hn::RebindToSigned<DF>> EncodeSrgb8(DF df, hn::Vec<DF> x, const int32_t* words) {
    const hn::RebindToSigned<DF> di;
    const auto bits = hn::BitCast(di, x);
    const auto inside = hn::RebindMask(di, hn::And(hn::Gt(x, hn::Zero(df)), hn::Lt(x, hn::Set(df, 1.0f))));
    const auto bucket =
        hn::ShiftRight<kSrgb8BucketShift>(hn::Max(hn::Sub(bits, hn::Set(di, kSrgb8BucketBase)), hn::Zero(di)));
    const auto word = hn::GatherIndex(di, words, hn::IfThenElseZero(inside, bucket));
    const auto low_mask = hn::Set(di, (int32_t(1) << kSrgb8BucketShift) - 1);
    // low >= step's low bits, as Gt against one less (Highway 1.0 has no integer Ge).
    const auto stepped = hn::Gt(hn::And(bits, low_mask), hn::Sub(hn::And(word, hn::Set(di, 0x1ffff)), hn::Set(di, 1)));
    const auto value = hn::Add(hn::ShiftRight<17>(word), hn::IfThenElseZero(stepped, hn::Set(di, 1)));
    const auto saturated = hn::IfThenElseZero(hn::RebindMask(di, hn::Ge(x, hn::Set(df, 1.0f))), hn::Set(di, 255));
    return hn::IfThenElse(inside, value, saturated);
}

// One vector of a tile row resolved (ResolveRowVector's blend), scaled and encoded, interleaved
// into the RGB8 row at `out`.
template <class DF>
HWY_INLINE void ResolveRowVectorSrgb8(DF df, const uint32_t* ids, const float* r, const float* g, const float* b, int p,
                                      const float background[3], float scale, const int32_t* words, uint8_t* out) {
    const hn::RebindToSigned<DF> di;
    const hn::Rebind<uint8_t, DF> d8;
    const auto drawn_ids = LoadTileRow(di, reinterpret_cast<const int32_t*>(ids), p);
    const auto empty = hn::RebindMask(df, hn::Eq(drawn_ids, hn::Set(di, int32_t(kNoTriangle))));
    const auto s = hn::Set(df, scale);
    const auto cr = hn::Mul(hn::IfThenElse(empty, hn::Set(df, background[0]), LoadTileRow(df, r, p)), s);
    const auto cg = hn::Mul(hn::IfThenElse(empty, hn::Set(df, background[1]), LoadTileRow(df, g, p)), s);
    const auto cb = hn::Mul(hn::IfThenElse(empty, hn::Set(df, background[2]), LoadTileRow(df, b, p)), s);
    hn::StoreInterleaved3(hn::DemoteTo(d8, EncodeSrgb8(df, cr, words)), hn::DemoteTo(d8, EncodeSrgb8(df, cg, words)),
                          hn::DemoteTo(d8, EncodeSrgb8(df, cb, words)), d8, out);
}

// ResolveTile's row walk with the 8-bit encoding.
void ResolveTileSrgb8(const TileRegion& tile, const uint32_t* ids, const float* r, const float* g, const float* b,
                      const float background[3], float scale, uint8_t* frame_srgb8, int frame_width) {
    const int32_t* words = srgb8_bucket_words();
    ResolveRows<float>(
        tile, frame_srgb8, frame_width,
        [&](auto d, int p, uint8_t* out) { ResolveRowVectorSrgb8(d, ids, r, g, b, p, background, scale, words, out); },
        [&](int p, uint8_t* out) { detail::resolve_pixel_srgb8(ids, r, g, b, p, background, scale, out); });
}

// MarkVisible's reference loop over a vector of pixels whose ids are not all one.
HWY_INLINE void MarkEach(const uint32_t* ids, size_t n, uint32_t count, uint8_t* seen) {
    for (size_t i = 0; i < n; ++i) seen[std::min(ids[i], count)] = 1;
}

// One test a vector: where all its pixels hold one id (a large triangle, or nothing drawn: most
// of a frame's vectors) one store marks it, else each pixel stores as the reference does.
void MarkVisible(const uint32_t* ids, uint32_t count, uint8_t* seen) {
    const hn::ScalableTag<uint32_t> du;
    const size_t N = hn::Lanes(du);
    size_t p = 0;
    for (; p + N <= size_t(kTilePixels); p += N) {
        const uint32_t first = ids[p];
        if (hn::AllTrue(du, hn::Eq(hn::LoadU(du, ids + p), hn::Set(du, first))))
            seen[std::min(first, count)] = 1;
        else
            MarkEach(ids + p, N, count, seen);
    }
    MarkEach(ids + p, size_t(kTilePixels) - p, count, seen);
}

// A batch's colours x scale as packed 8-bit sRGB words (EncodeSrgb8 per channel), a whole
// vector at a time and the tail under a mask: nothing past n is read or written.
void EncodeSrgb8Words(const float* r, const float* g, const float* b, float scale, uint32_t n, uint32_t* out) {
    const hn::ScalableTag<float> df;
    const hn::RebindToSigned<decltype(df)> di;
    const size_t N = hn::Lanes(df);
    const int32_t* words = srgb8_bucket_words();
    const auto s = hn::Set(df, scale);
    const auto pack = [&](hn::Vec<decltype(df)> cr, hn::Vec<decltype(df)> cg, hn::Vec<decltype(df)> cb) {
        return hn::Or(EncodeSrgb8(df, hn::Mul(cr, s), words),
                      hn::Or(hn::ShiftLeft<8>(EncodeSrgb8(df, hn::Mul(cg, s), words)),
                             hn::ShiftLeft<16>(EncodeSrgb8(df, hn::Mul(cb, s), words))));
    };
    int32_t* o = reinterpret_cast<int32_t*>(out);
    size_t k = 0;
    for (; k + N <= n; k += N)
        hn::StoreU(pack(hn::LoadU(df, r + k), hn::LoadU(df, g + k), hn::LoadU(df, b + k)), di, o + k);
    if (k < n) {
        const auto m = hn::FirstN(df, n - k);
        const auto word =
            pack(hn::MaskedLoad(m, df, r + k), hn::MaskedLoad(m, df, g + k), hn::MaskedLoad(m, df, b + k));
        hn::BlendedStore(word, hn::RebindMask(di, m), di, o + k);
    }
}

// One vector of a tile row of packed words (the background's where nothing was drawn),
// interleaved into the RGB8 row at `out`.
template <class DI>
HWY_INLINE void ResolveRowVectorPacked(DI di, const uint32_t* ids, const uint32_t* words, int p, uint32_t background,
                                       uint8_t* out) {
    const hn::Rebind<uint8_t, DI> d8;
    const auto drawn_ids = LoadTileRow(di, reinterpret_cast<const int32_t*>(ids), p);
    const auto empty = hn::Eq(drawn_ids, hn::Set(di, int32_t(kNoTriangle)));
    const auto w = hn::IfThenElse(empty, hn::Set(di, int32_t(background)),
                                  LoadTileRow(di, reinterpret_cast<const int32_t*>(words), p));
    const auto byte = hn::Set(di, 0xff);
    hn::StoreInterleaved3(hn::DemoteTo(d8, hn::And(w, byte)), hn::DemoteTo(d8, hn::And(hn::ShiftRight<8>(w), byte)),
                          hn::DemoteTo(d8, hn::ShiftRight<16>(w)), d8, out);
}

// ResolveTile's row walk over the tile's packed words.
void ResolveTilePacked(const TileRegion& tile, const uint32_t* ids, const uint32_t* words, uint32_t background,
                       uint8_t* frame_srgb8, int frame_width) {
    ResolveRows<int32_t>(
        tile, frame_srgb8, frame_width,
        [&](auto d, int p, uint8_t* out) { ResolveRowVectorPacked(d, ids, words, p, background, out); },
        [&](int p, uint8_t* out) { detail::resolve_pixel_packed(ids, words, p, background, out); });
}

}  // namespace HWY_NAMESPACE
}  // namespace wc
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace wc {
HWY_EXPORT(RasterTriangles);
HWY_EXPORT(GatherTriangle);
HWY_EXPORT(ResolveTile);
HWY_EXPORT(ResolveTileSrgb8);
HWY_EXPORT(EncodeSrgb8Words);
HWY_EXPORT(MarkVisible);

void mark_visible_simd(const uint32_t* ids, uint32_t count, uint8_t* seen) {
    HWY_DYNAMIC_DISPATCH(MarkVisible)(ids, count, seen);
}
HWY_EXPORT(ResolveTilePacked);

void encode_srgb8_words_simd(const float* r, const float* g, const float* b, float scale, uint32_t n, uint32_t* out) {
    HWY_DYNAMIC_DISPATCH(EncodeSrgb8Words)(r, g, b, scale, n, out);
}

void resolve_tile_packed_simd(const TileRegion& tile, const uint32_t* ids, const uint32_t* words, uint32_t background,
                              uint8_t* frame_srgb8, int frame_width) {
    HWY_DYNAMIC_DISPATCH(ResolveTilePacked)(tile, ids, words, background, frame_srgb8, frame_width);
}

void resolve_tile_srgb8_simd(const TileRegion& tile, const uint32_t* ids, const float* r, const float* g,
                             const float* b, const float background[3], float scale, uint8_t* frame_srgb8,
                             int frame_width) {
    HWY_DYNAMIC_DISPATCH(ResolveTileSrgb8)(tile, ids, r, g, b, background, scale, frame_srgb8, frame_width);
}

void resolve_tile_simd(const TileRegion& tile, const uint32_t* ids, const float* r, const float* g, const float* b,
                       const float background[3], float* frame_rgb, int frame_width) {
    HWY_DYNAMIC_DISPATCH(ResolveTile)(tile, ids, r, g, b, background, frame_rgb, frame_width);
}

void raster_triangles_simd(const SetupTriangle* const* tris, uint32_t count, const TileRegion& tile, float* depth,
                           uint32_t* ids, RasterCounts& counts) {
    HWY_DYNAMIC_DISPATCH(RasterTriangles)(tris, count, tile, depth, ids, counts);
}

void gather_triangle_simd(const GatherTriangle& g, uint32_t id, const TileRegion& tile, const uint32_t* ids,
                          GatherBatch& batch, GatherCounts& counts) {
    HWY_DYNAMIC_DISPATCH(GatherTriangle)(g, id, tile, ids, batch, counts);
}

// Before the first dispatch the table's entry is Highway's initializer, which chooses the
// target and calls it: still the right function, once.
GatherTriangleFn gather_triangle_simd_target() { return &HWY_DYNAMIC_DISPATCH(GatherTriangle); }
}  // namespace wc
#endif
