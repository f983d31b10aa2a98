// The SIMD tile kernels against their scalar references, on every SIMD target this machine
// runs: visibility (depth and ids) and gathered batches must be bit-identical.
#include "engine/gltf/gltf_loader.h"
#include "engine/image/image_io.h"
#include "engine/pipeline/pipeline.h"
#include "engine/scene/scene.h"
#include "engine/raster/tile_kernels.h"
#include "engine/raster/tile_kernels_internal.h"
#include "tests/simd_targets.h"
#include "tests/srgb8_steps.h"
#include "tests/support.h"
#include "wetcloth/material/colour.h"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <memory>
#include <numeric>
#include <random>
#include <vector>

namespace {

using wc::test::for_each_target;

struct RandomTriangles {
    std::vector<wc::SetupTriangle> setup;
    std::vector<wc::GatherVertex> vertices;  // three per triangle
    std::vector<wc::GatherTriangle> gather;
};

// Random triangles over a 200x150 viewport: small ones, big ones, some reaching far outside,
// some clipped-looking (non-identity source barycentrics), front and back facing.
RandomTriangles make_triangles(int count, uint32_t seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> unit(0.0f, 1.0f);
    RandomTriangles out;
    out.setup.reserve(count);
    const int width = 200, height = 150;
    while (int(out.setup.size()) < count) {
        float cx = unit(rng) * 2.4f - 1.2f, cy = unit(rng) * 2.4f - 1.2f;
        float size = unit(rng) < 0.7f ? 0.05f * unit(rng) : 1.5f * unit(rng);
        wc::ClipVertex v[3];
        for (int i = 0; i < 3; ++i) {
            float w = 0.5f + 3.0f * unit(rng);
            float x = cx + size * (unit(rng) - 0.5f), y = cy + size * (unit(rng) - 0.5f);
            v[i].clip = glm::vec4(x * w, y * w, (unit(rng) * 1.8f - 0.9f) * w, w);
            v[i].source_bary = glm::vec3(0.0f);
            v[i].source_bary[i] = 1.0f;
        }
        if (unit(rng) < 0.2f) v[1].source_bary = glm::vec3(0.3f, 0.5f, 0.2f);
        wc::SetupTriangle t;
        if (!wc::setup_triangle(v[0], v[1], v[2], width, height, wc::CullMode::None, 0, t)) continue;
        out.setup.push_back(t);
    }
    out.gather.resize(out.setup.size());
    out.vertices.resize(3 * out.setup.size());
    for (size_t k = 0; k < out.setup.size(); ++k) {
        wc::GatherTriangle& g = out.gather[k];
        g.setup = &out.setup[k];
        for (int v = 0; v < 3; ++v) {
            wc::GatherVertex& gv = out.vertices[3 * k + v];
            gv.u = unit(rng) * 4.0f, gv.v = unit(rng) * 4.0f;
            for (int c = 0; c < 3; ++c) {
                gv.p[c] = unit(rng) * 2.0f - 1.0f;
                gv.n[c] = unit(rng) * 2.0f - 1.0f;
                gv.wp[c] = unit(rng) * 10.0f - 5.0f;
            }
            gv.st = unit(rng);
            g.vertex[v] = &gv;
        }
        g.normal_sign = k % 4 == 1 ? -1.0f : 1.0f;
        g.camera[0] = 0.5f, g.camera[1] = 2.0f, g.camera[2] = 7.0f;
        g.derivatives = k % 2 == 0;
        g.needs_uv = g.derivatives || k % 5 != 1;
        g.needs_position = k % 5 != 2;
        g.has_static = k % 3 == 0;
    }
    return out;
}

struct TileResult {
    std::vector<float> depth;
    std::vector<uint32_t> ids;
    wc::RasterCounts raster;
    // The profiler's per-block tallies, which raster fills when given them.
    std::vector<uint32_t> block_triangles = std::vector<uint32_t>(wc::kBlocksPerTile * wc::kBlocksPerTile, 0u);
    std::vector<uint32_t> block_covered = std::vector<uint32_t>(wc::kBlocksPerTile * wc::kBlocksPerTile, 0u);
    std::unique_ptr<wc::GatherBatch> batch = std::make_unique<wc::GatherBatch>();
    std::vector<std::unique_ptr<wc::GatherBatch>> full;  // batches that filled up, in order
    wc::GatherCounts gather;
};

// Rasterizes and gathers a tile. When the batch would overflow, the gathered pixels are moved to
// `flushed` (as the pipeline flushes), or when `flushed` is null, the batch to `full`.
TileResult run_tile(const RandomTriangles& tris, const wc::TileRegion& region, bool simd,
                    std::vector<uint32_t>* flushed = nullptr) {
    TileResult r;
    r.depth.assign(wc::kTilePixels, 1.0f);
    r.ids.assign(wc::kTilePixels, wc::kNoTriangle);
    r.raster.block_triangles = r.block_triangles.data();  // the buffers move with r
    r.raster.block_covered = r.block_covered.data();
    std::vector<const wc::SetupTriangle*> list;
    for (const wc::SetupTriangle& t : tris.setup) list.push_back(&t);
    if (simd)
        wc::raster_triangles_simd(list.data(), uint32_t(list.size()), region, r.depth.data(), r.ids.data(), r.raster);
    else
        for (uint32_t k = 0; k < list.size(); ++k)
            wc::raster_triangle_reference(*list[k], k, region, r.depth.data(), r.ids.data(), r.raster);
    const uint32_t count = uint32_t(tris.setup.size());
    for (uint32_t k = 0; k < count; ++k) {
        if (r.batch->count + wc::bounds_pixels_in_tile(tris.setup[k], region) > wc::GatherBatch::kCapacity) {
            if (flushed) {
                flushed->insert(flushed->end(), r.batch->pixel, r.batch->pixel + r.batch->count);
                r.batch->count = 0;
            } else {
                r.full.push_back(std::move(r.batch));
                r.batch = std::make_unique<wc::GatherBatch>();
            }
        }
        if (simd)
            wc::gather_triangle_simd(tris.gather[k], k, region, r.ids.data(), *r.batch, r.gather);
        else
            wc::gather_triangle_reference(tris.gather[k], k, region, r.ids.data(), *r.batch, r.gather);
    }
    return r;
}

bool same_bits(const float* a, const float* b, size_t n) { return std::memcmp(a, b, n * sizeof(float)) == 0; }

}  // namespace

TEST_CASE("SIMD visibility and gather equal the scalar references bit for bit on every target", "[kernels][simd]") {
    RandomTriangles tris = make_triangles(400, 99);
    // Whole tiles, and tiles cut by the image's right and bottom edges (odd sizes).
    const wc::TileRegion regions[] = {{0, 0, 64, 64},
                                      {64, 64, 64, 64},
                                      {128, 64, 64, 64},
                                      {192, 128, 8, 22},
                                      {128, 128, 61, 22}};
    for (const wc::TileRegion& region : regions) {
        TileResult ref = run_tile(tris, region, false);
        REQUIRE(ref.raster.covered > 0);
        // The per-block tallies add up to the tile's counts.
        REQUIRE(std::accumulate(ref.block_triangles.begin(), ref.block_triangles.end(), uint64_t(0)) ==
                ref.raster.blocks);
        REQUIRE(std::accumulate(ref.block_covered.begin(), ref.block_covered.end(), uint64_t(0)) == ref.raster.covered);
        for_each_target([&](const char*) {
            TileResult simd = run_tile(tris, region, true);
            REQUIRE(simd.raster.blocks == ref.raster.blocks);
            REQUIRE(simd.raster.covered == ref.raster.covered);
            REQUIRE(simd.block_triangles == ref.block_triangles);
            REQUIRE(simd.block_covered == ref.block_covered);
            REQUIRE(same_bits(simd.depth.data(), ref.depth.data(), wc::kTilePixels));
            REQUIRE(simd.ids == ref.ids);
            REQUIRE(simd.gather.shaded == ref.gather.shaded);
            REQUIRE(simd.gather.helpers == ref.gather.helpers);
            REQUIRE(simd.full.size() == ref.full.size());
            for (size_t i = 0; i <= ref.full.size(); ++i) {
                const wc::GatherBatch& a = i < simd.full.size() ? *simd.full[i] : *simd.batch;
                const wc::GatherBatch& b = i < ref.full.size() ? *ref.full[i] : *ref.batch;
                const uint32_t n = b.count;
                REQUIRE(a.count == n);
                REQUIRE(std::memcmp(a.pixel, b.pixel, n * sizeof(uint32_t)) == 0);
                for (auto field : {&wc::GatherBatch::nx, &wc::GatherBatch::ny, &wc::GatherBatch::nz,
                                   &wc::GatherBatch::vx, &wc::GatherBatch::vy, &wc::GatherBatch::vz})
                    REQUIRE(same_bits(a.*field, b.*field, n));
                // The other attributes are only written for triangles that ask for them; compare
                // those slots.
                for (uint32_t k = 0; k < n; ++k) {
                    uint32_t id = ref.ids[b.pixel[k]];
                    if (tris.gather[id].needs_uv)
                        REQUIRE((same_bits(&a.u[k], &b.u[k], 1) && same_bits(&a.v[k], &b.v[k], 1)));
                    if (tris.gather[id].needs_position)
                        REQUIRE((same_bits(&a.px[k], &b.px[k], 1) && same_bits(&a.py[k], &b.py[k], 1) &&
                                 same_bits(&a.pz[k], &b.pz[k], 1)));
                    if (tris.gather[id].has_static) REQUIRE(std::memcmp(&a.st[k], &b.st[k], 4) == 0);
                    if (!tris.gather[id].derivatives) continue;
                    REQUIRE(std::memcmp(&a.dudx[k], &b.dudx[k], 4) == 0);
                    REQUIRE(std::memcmp(&a.dvdy[k], &b.dvdy[k], 4) == 0);
                }
            }
        });
    }
}

TEST_CASE("the gather's compress tables list each mask's set lanes in order, then the others", "[kernels]") {
    // The pack loops of the 4- and 8-lane x86 targets take their compressed lanes from these
    // tables (detail::CompressTable); the gather test above checks them through whole tiles,
    // this one every mask.
    const auto check = [](const uint32_t* packed, int lanes) {
        for (uint32_t m = 0; m < (1u << lanes); ++m) {
            std::vector<uint32_t> expected;
            for (int i = 0; i < lanes; ++i)
                if ((m >> i) & 1) expected.push_back(uint32_t(i));
            for (int i = 0; i < lanes; ++i)
                if (!((m >> i) & 1)) expected.push_back(uint32_t(i));
            for (int f = 0; f < lanes; ++f) {
                INFO("mask " << m << " field " << f);
                REQUIRE(((packed[m] >> (4 * f)) & 0xfu) == expected[size_t(f)]);
            }
            if (lanes < 8) REQUIRE((packed[m] >> (4 * lanes)) == 0u);
        }
    };
    check(wc::detail::kCompress8.packed, 8);
    check(wc::detail::kCompress4.packed, 4);
}

TEST_CASE("each visible pixel is gathered exactly once and helpers complete 2x2 quads", "[kernels]") {
    RandomTriangles tris = make_triangles(300, 5);
    const wc::TileRegion region{64, 64, 64, 64};
    std::vector<uint32_t> pixels;
    TileResult r = run_tile(tris, region, false, &pixels);
    pixels.insert(pixels.end(), r.batch->pixel, r.batch->pixel + r.batch->count);
    std::vector<int> seen(wc::kTilePixels, 0);
    for (uint32_t p : pixels) ++seen[p];
    uint64_t visible = 0;
    for (int p = 0; p < wc::kTilePixels; ++p) {
        bool drawn = r.ids[p] != wc::kNoTriangle;
        visible += drawn;
        REQUIRE(seen[p] == (drawn ? 1 : 0));
    }
    REQUIRE(r.gather.shaded == visible);
    // Helpers complete the 2x2 quads of the triangles that read derivatives (every other one
    // here), and only theirs: counted by hand over the tile's quads.
    uint64_t helpers = 0, derivative_pixels = 0;
    for (int qy = 0; qy < 64; qy += 2)
        for (int qx = 0; qx < 64; qx += 2) {
            uint32_t lanes[4];
            for (int k = 0; k < 4; ++k) lanes[k] = r.ids[wc::tile_pixel_index(qx + (k & 1), qy + (k >> 1))];
            for (int k = 0; k < 4; ++k) {
                const uint32_t id = lanes[k];
                if (id == wc::kNoTriangle || !tris.gather[id].derivatives) continue;
                bool first = true;  // the quad's first lane of this triangle counts its helpers
                for (int j = 0; j < k; ++j) first &= lanes[j] != id;
                ++derivative_pixels;
                if (!first) continue;
                int owned = 0;
                for (int j = 0; j < 4; ++j) owned += lanes[j] == id;
                helpers += uint64_t(4 - owned);
            }
        }
    REQUIRE(derivative_pixels > 0);
    REQUIRE(r.gather.helpers == helpers);
    REQUIRE((derivative_pixels + r.gather.helpers) % 4 == 0);  // whole quads
    REQUIRE(r.raster.covered >= visible);
}

TEST_CASE("SIMD and reference pipelines give identical frames", "[kernels][render]") {
    wc::Scene scene = wc::load_gltf(wc::test::shared_path("bench/drape.gltf"));
    wc::Renderer renderer(scene);
    wc::RenderSettings settings;
    settings.width = 300;
    settings.height = 170;
    wc::Frame simd, reference;
    renderer.render(settings, simd);
    settings.kernels = wc::KernelPath::Reference;
    renderer.render(settings, reference);
    REQUIRE(simd.counters.shaded_pixels == reference.counters.shaded_pixels);
    REQUIRE(simd.counters.covered_pixels == reference.counters.covered_pixels);
    REQUIRE(simd.counters.helper_pixels == reference.counters.helper_pixels);
    // Tolerance: the tile kernels are bit-exact; the material's SIMD kernels are within the ULP
    // budget their own tests state, so the 8-bit images may differ by at most one code value.
    std::vector<unsigned char> a = wc::frame_to_srgb8(simd), b = wc::frame_to_srgb8(reference);
    int worst = 0;
    for (size_t i = 0; i < a.size(); ++i) worst = std::max(worst, std::abs(int(a[i]) - int(b[i])));
    REQUIRE(worst <= 1);
}

TEST_CASE("SIMD tile resolve writes the tile's rows exactly as the reference, and nothing else", "[kernels]") {
    std::mt19937 rng(11);
    std::uniform_real_distribution<float> unit(-2.0f, 2.0f);
    std::vector<uint32_t> ids(wc::kTilePixels);
    std::vector<float> r(wc::kTilePixels), g(wc::kTilePixels), b(wc::kTilePixels);
    for (int p = 0; p < wc::kTilePixels; ++p) {
        ids[p] = rng() % 3 == 0 ? wc::kNoTriangle : uint32_t(rng() % 50);
        r[p] = unit(rng), g[p] = unit(rng), b[p] = unit(rng);
    }
    const float background[3] = {0.18f, 0.2f, 0.24f};
    const int frame_width = 203, frame_height = 140;
    // A full tile, and edge tiles whose width is not a multiple of any vector length (27: the
    // 16-pixel, 8-pixel and scalar parts of a row).
    for (wc::TileRegion tile :
         {wc::TileRegion{64, 64, 64, 64}, wc::TileRegion{192, 128, 11, 12}, wc::TileRegion{64, 0, 27, 5},
          wc::TileRegion{128, 0, 64, 37}, wc::TileRegion{0, 64, 3, 1}}) {
        INFO("tile at " << tile.x0 << "," << tile.y0 << " size " << tile.width << "x" << tile.height);
        std::vector<float> expected(size_t(frame_width) * frame_height * 3, -7.0f);
        wc::resolve_tile_reference(tile, ids.data(), r.data(), g.data(), b.data(), background, expected.data(),
                                   frame_width);
        // The reference itself: drawn pixels carry their colour, the rest the background.
        const int p = wc::tile_pixel_index(tile.width - 1, tile.height - 1);
        const float* last = &expected[(size_t(tile.y0 + tile.height - 1) * frame_width + tile.x0 + tile.width - 1) * 3];
        REQUIRE(last[1] == (ids[p] == wc::kNoTriangle ? background[1] : g[p]));
        for_each_target([&](const char*) {
            std::vector<float> got(expected.size(), -7.0f);
            wc::resolve_tile_simd(tile, ids.data(), r.data(), g.data(), b.data(), background, got.data(), frame_width);
            REQUIRE(std::memcmp(got.data(), expected.data(), got.size() * sizeof(float)) == 0);
        });
        size_t untouched = 0;
        for (float x : expected) untouched += x == -7.0f;
        REQUIRE(untouched == expected.size() - size_t(tile.width) * tile.height * 3);
    }
}

namespace {

// What the 8-bit resolve tests encode: three colour planes of a tile (r, g, b) holding random
// values in and around [0, 1], every bit pattern in [0, 1], bucket starts of the table and their
// neighbours, the curve's steps and their neighbours, and special values; tile ids of which a
// quarter are empty; a background; and the frame the tiles are drawn into.
struct Srgb8Case {
    std::vector<float> rgb;
    std::vector<uint32_t> ids;
    const float *r, *g, *b;
    const float background[3] = {0.18f, 0.2f, 0.24f};
    static constexpr int frame_width = 203, frame_height = 140;
    // A full tile, and edge tiles whose width is not a multiple of any vector length.
    static constexpr wc::TileRegion tiles[] = {{64, 64, 64, 64}, {192, 128, 11, 12}, {64, 0, 27, 5}, {0, 64, 3, 1}};
    Srgb8Case() {
        std::mt19937 rng(23);
        std::uniform_real_distribution<float> unit(-0.1f, 1.3f);
        std::uniform_int_distribution<uint32_t> below_one(0, 0x3f800000u);  // every bit pattern in [0, 1]
        ids.assign(wc::kTilePixels, 0);
        rgb.assign(3 * size_t(wc::kTilePixels), 0.0f);
        const float specials[] = {0.0f,
                                  -0.0f,
                                  1.0f,
                                  -1.0f,
                                  0.0031308f,
                                  1e-38f,
                                  1e-45f,
                                  0.99999994f,
                                  1.0000001f,
                                  std::numeric_limits<float>::infinity(),
                                  -std::numeric_limits<float>::infinity(),
                                  std::numeric_limits<float>::quiet_NaN()};
        const std::vector<uint32_t> steps = wc::test::srgb8_steps();  // the curve's 255 steps
        for (size_t i = 0; i < rgb.size(); ++i) {
            const uint32_t pick = rng() % 5;
            if (pick == 0) {
                rgb[i] = unit(rng);
            } else if (pick == 1) {
                const uint32_t bits = below_one(rng);
                std::memcpy(&rgb[i], &bits, sizeof bits);
            } else if (pick == 2) {  // next to a bucket's start: where the table's words change
                const uint32_t bits = (below_one(rng) & ~uint32_t((1u << wc::kSrgb8BucketShift) - 1)) + (rng() % 3) - 1;
                std::memcpy(&rgb[i], &bits, sizeof bits);
            } else if (pick == 3) {  // a step of the curve or its neighbour below or above
                const uint32_t bits = steps[rng() % steps.size()] + (rng() % 3) - 1;
                std::memcpy(&rgb[i], &bits, sizeof bits);
            } else {
                rgb[i] = specials[rng() % (sizeof specials / sizeof specials[0])];
            }
        }
        for (int p = 0; p < wc::kTilePixels; ++p) ids[p] = rng() % 4 == 0 ? wc::kNoTriangle : uint32_t(rng() % 50);
        r = rgb.data();
        g = r + wc::kTilePixels;
        b = g + wc::kTilePixels;
    }
};

}  // namespace

TEST_CASE("the 8-bit tile resolve gives srgb8_encode_batch's bytes on every target, and nothing else", "[kernels]") {
    const Srgb8Case c;
    for (float scale : {1.0f, 0.73f, 2.5f})
        for (const wc::TileRegion& tile : c.tiles) {
            INFO("scale " << scale << " tile at " << tile.x0 << "," << tile.y0 << " size " << tile.width << "x"
                          << tile.height);
            // The definition: the float resolve, then frame_to_srgb8's encoding of each value.
            std::vector<float> linear(size_t(c.frame_width) * c.frame_height * 3, 0.0f);
            wc::resolve_tile_reference(tile, c.ids.data(), c.r, c.g, c.b, c.background, linear.data(), c.frame_width);
            std::vector<uint8_t> defined(linear.size());
            wc::srgb8_encode_batch(linear.data(), scale, defined.data(), linear.size());
            std::vector<uint8_t> expected(linear.size(), 77);
            wc::resolve_tile_srgb8_reference(tile, c.ids.data(), c.r, c.g, c.b, c.background, scale, expected.data(),
                                             c.frame_width);
            size_t written = 0;
            for (int ly = 0; ly < tile.height; ++ly) {
                const size_t row = (size_t(tile.y0 + ly) * c.frame_width + tile.x0) * 3;
                REQUIRE(std::memcmp(&expected[row], &defined[row], size_t(tile.width) * 3) == 0);
                for (size_t i = row; i < row + size_t(tile.width) * 3; ++i) written += expected[i] != 77;
            }
            // Outside the tile's rows nothing changed (77 is also a value inside: count those).
            size_t changed = 0;
            for (uint8_t v : expected) changed += v != 77;
            REQUIRE(changed == written);
            for_each_target([&](const char*) {
                std::vector<uint8_t> got(expected.size(), 77);
                wc::resolve_tile_srgb8_simd(tile, c.ids.data(), c.r, c.g, c.b, c.background, scale, got.data(),
                                            c.frame_width);
                REQUIRE(got == expected);
            });
        }
}

TEST_CASE("the packed 8-bit path gives the 8-bit tile resolve's bytes on every target, and nothing else", "[kernels]") {
    const Srgb8Case c;
    const uint32_t sentinel = 0xdeadbeefu;  // not a word: its top byte is set
    for (float scale : {1.0f, 0.73f, 2.5f}) {
        INFO("scale " << scale);
        // The words: each pixel's srgb8_encode_batch bytes. Counts that are not a multiple of any
        // vector length take the masked tail; nothing past the count is written.
        std::vector<uint32_t> words(wc::kTilePixels + 64, sentinel);
        wc::encode_srgb8_words_reference(c.r, c.g, c.b, scale, wc::kTilePixels, words.data());
        for (int p = 0; p < wc::kTilePixels; ++p) {
            const float rgb[3] = {c.r[p], c.g[p], c.b[p]};
            uint8_t bytes[3];
            wc::srgb8_encode_batch(rgb, scale, bytes, 3);
            REQUIRE(words[size_t(p)] == (uint32_t(bytes[0]) | uint32_t(bytes[1]) << 8 | uint32_t(bytes[2]) << 16));
        }
        REQUIRE(words[wc::kTilePixels] == sentinel);
        for_each_target([&](const char*) {
            for (uint32_t n : {uint32_t(wc::kTilePixels), 1u, 3u, 15u, 17u, 33u, 4093u}) {
                INFO("count " << n);
                std::vector<uint32_t> got(wc::kTilePixels + 64, sentinel);
                wc::encode_srgb8_words_simd(c.r, c.g, c.b, scale, n, got.data());
                REQUIRE(std::equal(got.begin(), got.begin() + n, words.begin()));
                REQUIRE(std::all_of(got.begin() + n, got.end(), [&](uint32_t w) { return w == sentinel; }));
            }
        });
        uint8_t back[3];
        wc::srgb8_encode_batch(c.background, scale, back, 3);
        const uint32_t background_word = wc::pack_srgb8(back);
        for (const wc::TileRegion& tile : c.tiles) {
            INFO("tile at " << tile.x0 << "," << tile.y0 << " size " << tile.width << "x" << tile.height);
            std::vector<uint8_t> expected(size_t(c.frame_width) * c.frame_height * 3, 77);
            wc::resolve_tile_srgb8_reference(tile, c.ids.data(), c.r, c.g, c.b, c.background, scale, expected.data(),
                                             c.frame_width);
            std::vector<uint8_t> packed(expected.size(), 77);
            wc::resolve_tile_packed_reference(tile, c.ids.data(), words.data(), background_word, packed.data(),
                                              c.frame_width);
            REQUIRE(packed == expected);
            for_each_target([&](const char*) {
                std::vector<uint8_t> got(expected.size(), 77);
                wc::resolve_tile_packed_simd(tile, c.ids.data(), words.data(), background_word, got.data(),
                                             c.frame_width);
                REQUIRE(got == expected);
            });
        }
    }
}

TEST_CASE("the visible-entry marks are the reference's on every target: exactly the ids the tile holds", "[kernels]") {
    std::mt19937 rng(31);
    const uint32_t count = 300;
    for (int plane = 0; plane < 40; ++plane) {
        // Runs of one id (long ones, as a large triangle draws, and single pixels), empty runs, and
        // two whole-tile planes: one triangle everywhere, nothing drawn.
        std::vector<uint32_t> ids(wc::kTilePixels);
        const uint32_t longest = plane % 3 == 0 ? 2 : plane % 3 == 1 ? 40 : 900;
        for (size_t p = 0; p < ids.size();) {
            const uint32_t id = rng() % 5 == 0 ? wc::kNoTriangle : uint32_t(rng() % count);
            for (uint32_t n = 1 + rng() % longest; n > 0 && p < ids.size(); --n) ids[p++] = id;
        }
        if (plane == 38) std::fill(ids.begin(), ids.end(), 17u);
        if (plane == 39) std::fill(ids.begin(), ids.end(), wc::kNoTriangle);
        INFO("plane " << plane);
        std::vector<uint8_t> expected(count + 1, 0);
        wc::mark_visible_reference(ids.data(), count, expected.data());
        for (uint32_t k = 0; k <= count; ++k) {
            const uint32_t id = k == count ? wc::kNoTriangle : k;
            REQUIRE(expected[k] == (std::find(ids.begin(), ids.end(), id) != ids.end() ? 1 : 0));
        }
        for_each_target([&](const char*) {
            std::vector<uint8_t> got(count + 1, 0);
            wc::mark_visible_simd(ids.data(), count, got.data());
            REQUIRE(got == expected);
        });
    }
}
