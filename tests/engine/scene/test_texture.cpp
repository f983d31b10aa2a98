#include "engine/core/error.h"
#include "engine/scene/texture.h"

#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <vector>

using wc::Texture;
using wc::TextureRef;
using wc::WrapMode;

namespace {

// A texture whose level 0 holds the given RGBA floats, with its mip chain.
Texture make_texture(int w, int h, const std::vector<glm::vec4>& texels) {
    Texture t;
    t.name = "test";
    t.levels.push_back({w, h, texels});
    wc::build_mip_chain(t);
    return t;
}

// Texels whose red channel is the texel's x index and green its y index.
Texture index_texture(int w, int h) {
    std::vector<glm::vec4> texels;
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) texels.push_back({float(x), float(y), 0.0f, 1.0f});
    return make_texture(w, h, texels);
}

glm::vec4 at(const Texture& t, int level, int x, int y) {
    const Texture::Level& l = t.levels[size_t(level)];
    return l.texels[size_t(y * l.width + x)];
}

// Reference bilinear filter on one level with repeat wrapping, written independently of the
// sampler: texel centres at (i + 0.5) / size.
glm::vec4 reference_bilinear(const Texture& t, int level, float u, float v) {
    const Texture::Level& l = t.levels[size_t(level)];
    const float x = u * l.width - 0.5f, y = v * l.height - 0.5f;
    const int x0 = int(std::floor(x)), y0 = int(std::floor(y));
    const float fx = x - x0, fy = y - y0;
    auto w = [](int i, int n) { return ((i % n) + n) % n; };
    auto tex = [&](int xi, int yi) { return at(t, level, w(xi, l.width), w(yi, l.height)); };
    return (tex(x0, y0) * (1 - fx) + tex(x0 + 1, y0) * fx) * (1 - fy) +
           (tex(x0, y0 + 1) * (1 - fx) + tex(x0 + 1, y0 + 1) * fx) * fy;
}

void require_close(const glm::vec4& a, const glm::vec4& b, float eps = 1e-5f) {
    INFO("a = " << a.r << " " << a.g << " " << a.b << " " << a.a << ", b = " << b.r << " " << b.g << " " << b.b << " "
                << b.a);
    REQUIRE(std::fabs(a.r - b.r) <= eps);
    REQUIRE(std::fabs(a.g - b.g) <= eps);
    REQUIRE(std::fabs(a.b - b.b) <= eps);
    REQUIRE(std::fabs(a.a - b.a) <= eps);
}

const glm::vec2 kZero(0.0f);

}  // namespace

TEST_CASE("texture_from_rgba8 decodes sRGB colour with the exact curve and keeps alpha linear", "[texture]") {
    const unsigned char px[8] = {128, 10, 255, 128, 0, 200, 64, 255};
    const Texture srgb = wc::texture_from_rgba8("t", 2, 1, px, true);
    const glm::vec4 a = at(srgb, 0, 0, 0);
    REQUIRE(a.r == Approx(std::pow((128 / 255.0 + 0.055) / 1.055, 2.4)).epsilon(1e-6));  // 0.2158605
    REQUIRE(a.r == Approx(0.2158605).epsilon(1e-5));
    REQUIRE(a.g == Approx(10 / 255.0 / 12.92).epsilon(1e-6));  // linear segment below 0.04045
    REQUIRE(a.b == 1.0f);
    REQUIRE(a.a == Approx(128 / 255.0).epsilon(1e-6));
    REQUIRE(at(srgb, 0, 1, 0).r == 0.0f);

    const Texture data = wc::texture_from_rgba8("t", 2, 1, px, false);
    REQUIRE(at(data, 0, 0, 0).r == Approx(128 / 255.0).epsilon(1e-6));
    REQUIRE_THROWS_AS(wc::texture_from_rgba8("t", 0, 1, px, true), wc::Error);
}

TEST_CASE("mip chain of a 5x3 texture halves down to 1x1 and keeps the mean", "[texture]") {
    std::vector<glm::vec4> texels;
    double sum = 0;
    for (int i = 0; i < 15; ++i) {
        const float v = float((i * 7) % 11);
        texels.push_back({v, 1.0f, 0.0f, 1.0f});
        sum += v;
    }
    const Texture t = make_texture(5, 3, texels);
    REQUIRE(t.levels.size() == 3);
    REQUIRE(t.levels[1].width == 2);
    REQUIRE(t.levels[1].height == 1);
    REQUIRE(t.levels[2].width == 1);
    REQUIRE(t.levels[2].height == 1);
    // The exact box filter over odd sizes conserves the mean at every level.
    double mean1 = 0;
    for (const glm::vec4& c : t.levels[1].texels) mean1 += c.r;
    REQUIRE(mean1 / 2 == Approx(sum / 15).epsilon(1e-5));
    REQUIRE(t.levels[2].texels[0].r == Approx(sum / 15).epsilon(1e-5));
    REQUIRE(t.levels[2].texels[0].g == Approx(1.0f));

    // Other shapes: 1xN and powers of two.
    REQUIRE(make_texture(1, 7, std::vector<glm::vec4>(7, glm::vec4(1))).levels.size() == 3);  // 1x7, 1x3, 1x1
    REQUIRE(make_texture(8, 8, std::vector<glm::vec4>(64, glm::vec4(1))).levels.size() == 4);
    REQUIRE(make_texture(1, 1, {glm::vec4(1)}).levels.size() == 1);
}

TEST_CASE("an even mip level is the plain 2x2 average", "[texture]") {
    const Texture t = index_texture(4, 2);
    require_close(at(t, 1, 0, 0), {0.5f, 0.5f, 0.0f, 1.0f});
    require_close(at(t, 1, 1, 0), {2.5f, 0.5f, 0.0f, 1.0f});
}

TEST_CASE("trilinear sampling at LOD 0 equals bilinear on level 0", "[texture]") {
    const Texture t = index_texture(8, 4);
    const TextureRef ref;
    for (glm::vec2 uv :
         {glm::vec2(0.3f, 0.6f), glm::vec2(0.01f, 0.99f), glm::vec2(0.5f, 0.5f), glm::vec2(0.8125f, 0.375f)}) {
        // Zero derivatives and derivatives below one texel both select level 0.
        require_close(wc::sample_texture(t, ref, uv, kZero, kZero), reference_bilinear(t, 0, uv.x, uv.y));
        require_close(wc::sample_texture(t, ref, uv, {0.5f / 8, 0}, {0, 0.5f / 4}),
                      reference_bilinear(t, 0, uv.x, uv.y));
    }
    // A texel centre returns the texel exactly.
    require_close(wc::sample_texture(t, ref, {2.5f / 8, 1.5f / 4}, kZero, kZero), {2, 1, 0, 1});
}

TEST_CASE("the LOD follows the uv footprint and blends two levels", "[texture]") {
    const Texture t = index_texture(8, 8);
    const TextureRef ref;
    const glm::vec2 uv(0.4f, 0.7f);
    // One derivative of 2 texels: level 1 exactly.
    require_close(wc::sample_texture(t, ref, uv, {2.0f / 8, 0}, kZero), reference_bilinear(t, 1, uv.x, uv.y));
    // sqrt(2) * 2 texels: LOD 1.5, halfway between levels 1 and 2.
    const float d = std::sqrt(2.0f) * 2.0f / 8;
    const glm::vec4 mid = 0.5f * (reference_bilinear(t, 1, uv.x, uv.y) + reference_bilinear(t, 2, uv.x, uv.y));
    require_close(wc::sample_texture(t, ref, uv, kZero, {0, d}), mid, 1e-4f);
    // A huge footprint clamps to the last level (the mean).
    require_close(wc::sample_texture(t, ref, uv, {100.0f, 0}, kZero), at(t, 3, 0, 0));
}

TEST_CASE("wrap modes repeat, clamp and mirror", "[texture]") {
    const Texture t = index_texture(4, 1);
    TextureRef ref;
    ref.nearest = true;
    auto red = [&](float u) { return wc::sample_texture(t, ref, {u, 0.5f}, kZero, kZero).r; };

    ref.wrap_s = WrapMode::Repeat;
    REQUIRE(red(0.125f) == 0.0f);
    REQUIRE(red(1.125f) == 0.0f);
    REQUIRE(red(-0.125f) == 3.0f);
    REQUIRE(red(2.875f) == 3.0f);

    ref.wrap_s = WrapMode::ClampToEdge;
    REQUIRE(red(1.5f) == 3.0f);
    REQUIRE(red(-0.5f) == 0.0f);
    REQUIRE(red(0.375f) == 1.0f);

    ref.wrap_s = WrapMode::MirroredRepeat;
    REQUIRE(red(1.125f) == 3.0f);  // mirror image of 0.875
    REQUIRE(red(1.875f) == 0.0f);
    REQUIRE(red(-0.125f) == 0.0f);
    REQUIRE(red(2.125f) == 0.0f);

    // Bilinear at the seam: repeat mixes the last and first texels, clamp holds the edge.
    ref.nearest = false;
    ref.wrap_s = WrapMode::Repeat;
    REQUIRE(wc::sample_texture(t, ref, {0.0f, 0.5f}, kZero, kZero).r == Approx(1.5f));
    ref.wrap_s = WrapMode::ClampToEdge;
    REQUIRE(wc::sample_texture(t, ref, {0.0f, 0.5f}, kZero, kZero).r == Approx(0.0f));
    ref.wrap_s = WrapMode::MirroredRepeat;
    REQUIRE(wc::sample_texture(t, ref, {0.0f, 0.5f}, kZero, kZero).r == Approx(0.0f));
}

TEST_CASE("nearest sampling reads level 0 whatever the footprint", "[texture]") {
    const Texture t = index_texture(8, 8);
    TextureRef ref;
    ref.nearest = true;
    require_close(wc::sample_texture(t, ref, {0.3f, 0.6f}, {1.0f, 0}, {0, 1.0f}), {2, 4, 0, 1});
}

TEST_CASE("the texture transform applies to uv and to the footprint", "[texture]") {
    const Texture t = index_texture(8, 8);
    TextureRef scaled;
    scaled.transform = glm::mat3(2, 0, 0, 0, 2, 0, 0, 0, 1);  // KHR_texture_transform scale [2, 2]
    const TextureRef plain;
    const glm::vec2 uv(0.15f, 0.2f);
    require_close(wc::sample_texture(t, scaled, uv, kZero, kZero),
                  wc::sample_texture(t, plain, 2.0f * uv, kZero, kZero));
    // The footprint doubles with the scale: one texel becomes two, LOD 1.
    require_close(wc::sample_texture(t, scaled, uv, {1.0f / 8, 0}, kZero),
                  reference_bilinear(t, 1, 2 * uv.x, 2 * uv.y));
    // Offset (translation column).
    TextureRef shifted;
    shifted.transform = glm::mat3(1, 0, 0, 0, 1, 0, 0.25f, 0, 1);
    require_close(wc::sample_texture(t, shifted, uv, kZero, kZero),
                  wc::sample_texture(t, plain, uv + glm::vec2(0.25f, 0), kZero, kZero));
}

TEST_CASE("NaN and infinite uv or derivatives do not crash", "[texture]") {
    const Texture t = index_texture(4, 4);
    const float nan = std::numeric_limits<float>::quiet_NaN(), inf = std::numeric_limits<float>::infinity();
    for (WrapMode mode : {WrapMode::Repeat, WrapMode::ClampToEdge, WrapMode::MirroredRepeat}) {
        for (bool nearest : {false, true}) {
            TextureRef ref;
            ref.wrap_s = ref.wrap_t = mode;
            ref.nearest = nearest;
            const glm::vec4 origin = wc::sample_texture(t, ref, kZero, kZero, kZero);
            require_close(wc::sample_texture(t, ref, {nan, nan}, kZero, kZero), origin);
            require_close(wc::sample_texture(t, ref, {inf, -inf}, kZero, kZero), origin);
            const glm::vec4 c = wc::sample_texture(t, ref, {1e30f, -1e30f}, {nan, inf}, {inf, nan});
            REQUIRE(std::isfinite(c.r));
        }
    }
}

TEST_CASE("sample_texture_batch multiplies the factor by the scalar sample", "[texture]") {
    const Texture t = index_texture(8, 8);
    TextureRef ref;
    ref.wrap_t = WrapMode::MirroredRepeat;
    const size_t n = 5;
    const float u[n] = {0.1f, 0.5f, 0.9f, 1.3f, -0.2f}, v[n] = {0.2f, 0.4f, 0.6f, 1.7f, 0.3f};
    const float dudx[n] = {0, 0.1f, 0.3f, 0, 0}, dvdx[n] = {0, 0, 0.1f, 0, 0.2f};
    const float dudy[n] = {0, 0, 0.05f, 0.4f, 0}, dvdy[n] = {0, 0.1f, 0, 0, 0};
    float r[n], g[n], b[n];
    for (size_t i = 0; i < n; ++i) {
        r[i] = 0.5f;
        g[i] = 2.0f;
        b[i] = 1.0f;
    }
    wc::sample_texture_batch(t, ref, n, u, v, dudx, dvdx, dudy, dvdy, r, g, b);
    for (size_t i = 0; i < n; ++i) {
        const glm::vec4 c = wc::sample_texture(t, ref, {u[i], v[i]}, {dudx[i], dvdx[i]}, {dudy[i], dvdy[i]});
        REQUIRE(r[i] == 0.5f * c.r);
        REQUIRE(g[i] == 2.0f * c.g);
        REQUIRE(b[i] == 1.0f * c.b);
    }
}
