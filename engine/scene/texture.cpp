#include "engine/scene/texture.h"

#include "engine/core/error.h"

#include <glm/mat2x2.hpp>
#include <glm/vec3.hpp>

#include <algorithm>
#include <array>
#include <cmath>

namespace wc {

namespace {

// The exact sRGB decoding curve (IEC 61966-2-1), evaluated in double once per byte value.
const std::array<float, 256>& srgb_to_linear_table() {
    static const std::array<float, 256> table = [] {
        std::array<float, 256> t{};
        for (int i = 0; i < 256; ++i) {
            const double c = i / 255.0;
            t[i] = static_cast<float>(c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4));
        }
        return t;
    }();
    return table;
}

// Taps of the exact box filter that halves `src` texels into `dst` (each destination texel
// averages the source interval it covers, so odd sizes get a fractional third tap).
struct Taps {
    int first = 0, count = 0;
    float weight[3] = {0, 0, 0};
};

std::vector<Taps> box_taps(int src, int dst) {
    std::vector<Taps> taps(static_cast<size_t>(dst));
    const double scale = static_cast<double>(src) / dst;
    for (int i = 0; i < dst; ++i) {
        const double lo = i * scale, hi = (i + 1) * scale;
        Taps& t = taps[static_cast<size_t>(i)];
        t.first = static_cast<int>(std::floor(lo));
        const int last = std::min(src - 1, static_cast<int>(std::ceil(hi)) - 1);
        for (int s = t.first; s <= last && t.count < 3; ++s) {
            const double overlap = std::min(hi, s + 1.0) - std::max(lo, static_cast<double>(s));
            t.weight[t.count++] = static_cast<float>(overlap / (hi - lo));
        }
    }
    return taps;
}

Texture::Level halve(const Texture::Level& src) {
    Texture::Level dst;
    dst.width = std::max(1, src.width / 2);
    dst.height = std::max(1, src.height / 2);
    const std::vector<Taps> tx = box_taps(src.width, dst.width), ty = box_taps(src.height, dst.height);
    // Horizontal pass into a src.height x dst.width buffer, then the vertical pass.
    std::vector<glm::vec4> rows(static_cast<size_t>(src.height) * dst.width);
    for (int y = 0; y < src.height; ++y) {
        const glm::vec4* in = &src.texels[static_cast<size_t>(y) * src.width];
        for (int x = 0; x < dst.width; ++x) {
            const Taps& t = tx[static_cast<size_t>(x)];
            glm::vec4 sum(0.0f);
            for (int k = 0; k < t.count; ++k) sum += t.weight[k] * in[t.first + k];
            rows[static_cast<size_t>(y) * dst.width + x] = sum;
        }
    }
    dst.texels.resize(static_cast<size_t>(dst.width) * dst.height);
    for (int y = 0; y < dst.height; ++y) {
        const Taps& t = ty[static_cast<size_t>(y)];
        for (int x = 0; x < dst.width; ++x) {
            glm::vec4 sum(0.0f);
            for (int k = 0; k < t.count; ++k)
                sum += t.weight[k] * rows[static_cast<size_t>(t.first + k) * dst.width + x];
            dst.texels[static_cast<size_t>(y) * dst.width + x] = sum;
        }
    }
    return dst;
}

// Brings a coordinate into one period of its wrap mode before it is scaled to texels, so no
// float beyond int range is ever converted. NaN and infinity become 0.
float reduce(float u, WrapMode mode) {
    if (!std::isfinite(u)) return 0.0f;
    switch (mode) {
        case WrapMode::Repeat: return u - std::floor(u);
        case WrapMode::MirroredRepeat: return u - 2.0f * std::floor(u * 0.5f);
        case WrapMode::ClampToEdge: return std::clamp(u, -1.0f, 2.0f);
    }
    return 0.0f;
}

int wrap_index(int i, int n, WrapMode mode) {
    switch (mode) {
        case WrapMode::Repeat: {
            const int m = i % n;
            return m < 0 ? m + n : m;
        }
        case WrapMode::MirroredRepeat: {
            int m = i % (2 * n);
            if (m < 0) m += 2 * n;
            return m < n ? m : 2 * n - 1 - m;
        }
        case WrapMode::ClampToEdge: return std::clamp(i, 0, n - 1);
    }
    return 0;
}

inline const glm::vec4& texel(const Texture::Level& level, int x, int y) {
    return level.texels[static_cast<size_t>(y) * static_cast<size_t>(level.width) + static_cast<size_t>(x)];
}

// Texel centres at (i + 0.5) / size; `u`, `v` already reduced by `reduce`.
glm::vec4 bilinear(const Texture::Level& level, const TextureRef& ref, float u, float v) {
    const float x = u * static_cast<float>(level.width) - 0.5f;
    const float y = v * static_cast<float>(level.height) - 0.5f;
    const float fx0 = std::floor(x), fy0 = std::floor(y);
    const float fx = x - fx0, fy = y - fy0;
    const int x0 = static_cast<int>(fx0), y0 = static_cast<int>(fy0);
    const int xa = wrap_index(x0, level.width, ref.wrap_s), xb = wrap_index(x0 + 1, level.width, ref.wrap_s);
    const int ya = wrap_index(y0, level.height, ref.wrap_t), yb = wrap_index(y0 + 1, level.height, ref.wrap_t);
    const glm::vec4 top = texel(level, xa, ya) * (1.0f - fx) + texel(level, xb, ya) * fx;
    const glm::vec4 bottom = texel(level, xa, yb) * (1.0f - fx) + texel(level, xb, yb) * fx;
    return top * (1.0f - fy) + bottom * fy;
}

glm::vec4 point(const Texture::Level& level, const TextureRef& ref, float u, float v) {
    const int x = static_cast<int>(std::floor(u * static_cast<float>(level.width)));
    const int y = static_cast<int>(std::floor(v * static_cast<float>(level.height)));
    return texel(level, wrap_index(x, level.width, ref.wrap_s), wrap_index(y, level.height, ref.wrap_t));
}

}  // namespace

void build_mip_chain(Texture& texture) {
    if (texture.levels.empty()) return;
    texture.levels.resize(1);
    const Texture::Level& base = texture.levels[0];
    if (base.width < 1 || base.height < 1 ||
        base.texels.size() != static_cast<size_t>(base.width) * static_cast<size_t>(base.height)) {
        fail("texture '" + texture.name + "': level 0 is " + std::to_string(base.width) + "x" +
             std::to_string(base.height) + " with " + std::to_string(base.texels.size()) + " texels");
    }
    while (texture.levels.back().width > 1 || texture.levels.back().height > 1) {
        Texture::Level next = halve(texture.levels.back());
        texture.levels.push_back(std::move(next));
    }
}

Texture texture_from_rgba8(std::string name, int width, int height, const unsigned char* rgba, bool srgb) {
    if (width < 1 || height < 1) {
        fail("texture '" + name + "': bad size " + std::to_string(width) + "x" + std::to_string(height));
    }
    const std::array<float, 256>& decode = srgb_to_linear_table();
    Texture texture;
    texture.name = std::move(name);
    Texture::Level level;
    level.width = width;
    level.height = height;
    const size_t n = static_cast<size_t>(width) * static_cast<size_t>(height);
    level.texels.resize(n);
    for (size_t i = 0; i < n; ++i) {
        const unsigned char* p = rgba + 4 * i;
        // Alpha is linear coverage in glTF whatever the colour encoding.
        level.texels[i] = srgb ? glm::vec4(decode[p[0]], decode[p[1]], decode[p[2]], p[3] / 255.0f)
                               : glm::vec4(p[0] / 255.0f, p[1] / 255.0f, p[2] / 255.0f, p[3] / 255.0f);
    }
    texture.levels.push_back(std::move(level));
    build_mip_chain(texture);
    return texture;
}

glm::vec4 sample_texture(const Texture& texture, const TextureRef& ref, glm::vec2 uv, glm::vec2 duv_dx,
                         glm::vec2 duv_dy) {
    if (texture.levels.empty()) return glm::vec4(1.0f);
    const glm::vec3 t = ref.transform * glm::vec3(uv, 1.0f);
    const float u = reduce(t.x, ref.wrap_s), v = reduce(t.y, ref.wrap_t);
    const Texture::Level& base = texture.levels[0];
    if (ref.nearest) return point(base, ref, u, v);

    const glm::mat2 linear(ref.transform);
    const glm::vec2 size(static_cast<float>(base.width), static_cast<float>(base.height));
    const float rho = std::max(glm::length(linear * duv_dx * size), glm::length(linear * duv_dy * size));
    const float max_level = static_cast<float>(texture.levels.size() - 1);
    // rho = 0 gives -inf and NaN fails the comparison: both land on level 0.
    float lod = rho > 0.0f ? std::log2(rho) : 0.0f;
    lod = lod > 0.0f ? std::min(lod, max_level) : 0.0f;
    const int l0 = static_cast<int>(lod);
    const float f = lod - static_cast<float>(l0);
    const glm::vec4 a = bilinear(texture.levels[static_cast<size_t>(l0)], ref, u, v);
    if (f <= 0.0f || l0 + 1 >= static_cast<int>(texture.levels.size())) return a;
    const glm::vec4 b = bilinear(texture.levels[static_cast<size_t>(l0) + 1], ref, u, v);
    return a * (1.0f - f) + b * f;
}

void sample_texture_batch(const Texture& texture, const TextureRef& ref, size_t n, const float* u, const float* v,
                          const float* dudx, const float* dvdx, const float* dudy, const float* dvdy, float* r,
                          float* g, float* b) {
    for (size_t i = 0; i < n; ++i) {
        const glm::vec4 c = sample_texture(texture, ref, {u[i], v[i]}, {dudx[i], dvdx[i]}, {dudy[i], dvdy[i]});
        r[i] *= c.r;
        g[i] *= c.g;
        b[i] *= c.b;
    }
}

}  // namespace wc
