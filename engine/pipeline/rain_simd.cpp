// Highway version of the rain tile kernel (rain.h), compiled once per SIMD target
// (foreach_target) and chosen at run time. It walks the same rows as rain_tile_reference
// (rain_rows.h) and does a row's pixels a block row at a time: the up to 8 pixels of a row in one
// 8x8 block are contiguous in the tile's block-major buffers, so they are one vector of lanes
// (two on 4-lane targets), masked to the span. Per lane it evaluates the reference's formulas in
// the same order (no FMA: -ffp-contract=off, Mul/Add rather than MulAdd; IEEE sqrt), so both give
// the same bits; streaks stay in list order, so every pixel blends them in the same order.
#include "engine/pipeline/rain.h"
#include "engine/pipeline/rain_rows.h"

#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "engine/pipeline/rain_simd.cpp"
#include <hwy/foreach_target.h>  // IWYU pragma: keep
#include <hwy/highway.h>

HWY_BEFORE_NAMESPACE();
namespace wc {
namespace HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

void RainTile(const RainStreaks& s, const uint32_t* list, uint32_t count, const TileRegion& tile, const float color[3],
              const float background[3], const float* depth, const float* block_max, uint32_t* ids, float* r, float* g,
              float* b, RainTileCounts& counts) {
    const hn::CappedTag<float, 8> df;
    const hn::RebindToSigned<decltype(df)> di;
    const hn::RebindToUnsigned<decltype(df)> du;
    // Lanes, not MaxLanes: an SVE vector may hold fewer lanes at run time than the cap (4 at 128 bits).
    const int lanes = int(hn::Lanes(df));
    const auto red = hn::Set(df, color[0]), green = hn::Set(df, color[1]), blue = hn::Set(df, color[2]);
    const auto back_r = hn::Set(df, background[0]), back_g = hn::Set(df, background[1]),
               back_b = hn::Set(df, background[2]);
    const auto zero = hn::Zero(df), one = hn::Set(df, 1.0f), half = hn::Set(df, 0.5f), minus_one = hn::Set(df, -1.0f);
    const auto no_triangle = hn::Set(du, kNoTriangle), over_background = hn::Set(du, kRainOverBackground);
    const auto iota = hn::Iota(di, 0);
    uint64_t blended = 0;
    rain_detail::walk_rain_rows(s, list, count, tile, block_max, [&](const rain_detail::StreakRow& q) {
        const auto x0 = hn::Set(df, q.x0), dx = hn::Set(df, q.dx), dy = hn::Set(df, q.dy);
        const auto inv_len2 = hn::Set(df, q.inv_len2), z0 = hn::Set(df, q.z0), dz = hn::Set(df, q.dz);
        const auto reach = hn::Set(df, q.reach), alpha = hn::Set(df, q.alpha), cy = hn::Set(df, q.cy);
        const auto cy_dy = hn::Mul(cy, dy), t_cy = cy;
        const int ly = q.y - tile.y0, lxlo = q.xlo - tile.x0, lxhi = q.xhi - tile.x0;
        for (int bx = lxlo >> 3; bx <= lxhi >> 3; ++bx) {
            const int row_base = ((ly >> 3) * kBlocksPerTile + bx) * 64 + (ly & 7) * 8;
            for (int off = 0; off < 8; off += lanes) {
                const int lx0 = bx * 8 + off;
                if (lx0 > lxhi || lx0 + lanes - 1 < lxlo) continue;
                const auto lx = hn::Add(iota, hn::Set(di, lx0));
                // lxlo <= lx <= lxhi (integer Gt only: this Highway has no integer Ge).
                const auto in_span =
                    hn::RebindMask(df, hn::And(hn::Gt(lx, hn::Set(di, lxlo - 1)), hn::Gt(hn::Set(di, lxhi + 1), lx)));
                // cx = (float(x) + 0.5f) - x0, x the absolute pixel column.
                const auto cx = hn::Sub(hn::Add(hn::ConvertTo(df, hn::Add(lx, hn::Set(di, tile.x0))), half), x0);
                const auto t = hn::Min(hn::Max(hn::Mul(hn::Add(hn::Mul(cx, dx), cy_dy), inv_len2), zero), one);
                const auto ex = hn::Sub(cx, hn::Mul(t, dx)), ey = hn::Sub(t_cy, hn::Mul(t, dy));
                const auto coverage = hn::Min(one, hn::Sub(reach, hn::Sqrt(hn::Add(hn::Mul(ex, ex), hn::Mul(ey, ey)))));
                const auto z = hn::Add(z0, hn::Mul(t, dz));
                const int p = row_base + off;
                const auto d = hn::LoadU(df, depth + p);
                const auto m =
                    hn::And(in_span, hn::And(hn::Gt(coverage, zero), hn::And(hn::Lt(z, d), hn::Ge(z, minus_one))));
                if (hn::AllFalse(df, m)) continue;
                const auto id = hn::LoadU(du, ids + p);
                const auto fresh = hn::And(hn::RebindMask(df, hn::Eq(id, no_triangle)), m);
                hn::StoreU(hn::IfThenElse(hn::RebindMask(du, fresh), over_background, id), du, ids + p);
                const auto pr = hn::IfThenElse(fresh, back_r, hn::LoadU(df, r + p));
                const auto pg = hn::IfThenElse(fresh, back_g, hn::LoadU(df, g + p));
                const auto pb = hn::IfThenElse(fresh, back_b, hn::LoadU(df, b + p));
                const auto a = hn::Mul(alpha, coverage);
                hn::StoreU(hn::IfThenElse(m, hn::Add(pr, hn::Mul(a, hn::Sub(red, pr))), hn::LoadU(df, r + p)), df,
                           r + p);
                hn::StoreU(hn::IfThenElse(m, hn::Add(pg, hn::Mul(a, hn::Sub(green, pg))), hn::LoadU(df, g + p)), df,
                           g + p);
                hn::StoreU(hn::IfThenElse(m, hn::Add(pb, hn::Mul(a, hn::Sub(blue, pb))), hn::LoadU(df, b + p)), df,
                           b + p);
                blended += hn::CountTrue(df, m);
            }
        }
    });
    counts.pixels += blended;
}

}  // namespace HWY_NAMESPACE
}  // namespace wc
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace wc {
HWY_EXPORT(RainTile);

void rain_tile_simd(const RainStreaks& streaks, const uint32_t* list, uint32_t count, const TileRegion& tile,
                    const float color[3], const float background[3], const float* depth, const float* block_max,
                    uint32_t* ids, float* r, float* g, float* b, RainTileCounts& counts) {
    HWY_DYNAMIC_DISPATCH(RainTile)
    (streaks, list, count, tile, color, background, depth, block_max, ids, r, g, b, counts);
}
}  // namespace wc
#endif
