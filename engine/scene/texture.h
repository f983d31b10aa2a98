// Textures: decoded to linear RGBA float with a box-filtered mip chain, sampled with
// trilinear filtering whose level comes from the 2x2 quad's uv derivatives.
#pragma once

#include <glm/mat3x3.hpp>
#include <glm/vec2.hpp>
#include <glm/vec4.hpp>

#include <cstddef>
#include <string>
#include <vector>

namespace wc {

enum class WrapMode { Repeat, ClampToEdge, MirroredRepeat };

struct Texture {
    struct Level {
        int width = 0, height = 0;
        std::vector<glm::vec4> texels;  // linear RGBA, row-major, top row first
    };
    std::string name;
    std::vector<Level> levels;  // level 0 is full resolution, then halved down to 1x1
};

// A material's reference to a texture: sampler state and KHR_texture_transform.
struct TextureRef {
    int texture = -1;  // index into Scene::textures; -1 = none
    WrapMode wrap_s = WrapMode::Repeat, wrap_t = WrapMode::Repeat;
    bool nearest = false;       // glTF NEAREST mag/min filters: point sampling, level 0
    glm::mat3 transform{1.0f};  // KHR_texture_transform as a 3x3 on (u, v, 1)
};

// Builds the mip chain of a texture whose level 0 is filled in.
void build_mip_chain(Texture& texture);

// Makes a Texture from 8-bit RGBA pixels (sRGB-encoded colour when `srgb`, else linear data).
Texture texture_from_rgba8(std::string name, int width, int height, const unsigned char* rgba, bool srgb);

// Samples `texture` at uv with screen-space derivatives (for the LOD). Applies ref.transform.
glm::vec4 sample_texture(const Texture& texture, const TextureRef& ref, glm::vec2 uv, glm::vec2 duv_dx,
                         glm::vec2 duv_dy);

// Batch form over SoA arrays: multiplies r, g, b in place by the sampled colour (the base
// colour factor is already in r, g, b).
void sample_texture_batch(const Texture& texture, const TextureRef& ref, size_t n, const float* u, const float* v,
                          const float* dudx, const float* dvdx, const float* dudy, const float* dvdy, float* r,
                          float* g, float* b);

}  // namespace wc
