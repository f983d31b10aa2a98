// Reflection probes, the sampling half (spec "Lighting for the full mode (probe)"): cube-map
// addressing and filtering, the GGX-prefiltered mip chain, SH9 irradiance, the split-sum
// environment BRDF and the per-pixel probe lighting of a shading batch. Plain arrays and GLM
// only: a device build copies this with the rest of material/ and loads baked probes; the
// baking half (Embree) lives in engine/probe/probe.h.
#pragma once

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include <array>
#include <cstddef>
#include <vector>

namespace wc {

// Faces in OpenGL order (+X, -X, +Y, -Y, +Z, -Z) and OpenGL's face axes (the
// ARB_texture_cube_map table), so a probe written as six images reads as a GL cube map.
inline constexpr int kCubeFaces = 6;

// One mip level: six square faces of size x size linear RGB texels, rows top to bottom,
// texels interleaved (r, g, b). face[f][(y * size + x) * 3 + c].
struct CubeLevel {
    int size = 0;
    std::array<std::vector<float>, kCubeFaces> face;
};

// A cube map with its mip chain; level 0 is the sharpest. In a prefiltered probe, level i is
// the GGX-prefiltered radiance for perceptual roughness roughness_for_level(i, levels).
struct CubeMap {
    std::vector<CubeLevel> levels;
    size_t bytes() const;  // texel memory
};

// Direction (any length > 0) -> face and texture coordinates s, t in [0, 1] (OpenGL rules:
// the major axis picks the face; ties go to X, then Y).
void cube_face_st(glm::vec3 dir, int& face, float& s, float& t);
// The inverse: unit direction through (s, t) of a face.
glm::vec3 cube_face_direction(int face, float s, float t);
// Direction through the centre of texel (x, y) of a face of this size.
glm::vec3 cube_texel_direction(int face, int size, int x, int y);
// Solid angle of texel (x, y) of a face of this size (exact, via the area element of the
// cube, Driscoll's formula); the 6 size^2 texels sum to 4 pi.
float cube_texel_solid_angle(int size, int x, int y);

// Bilinear sample of one level along dir. Texel centres at (x + 0.5) / size; across a face
// edge the sample clamps to the edge texel (seams are not blended: stated, and below a texel).
glm::vec3 sample_cube_level(const CubeLevel& level, glm::vec3 dir);
// Trilinear: lod in [0, levels - 1], clamped; fractional lod blends two levels.
glm::vec3 sample_cube_lod(const CubeMap& map, glm::vec3 dir, float lod);

// Box-downsampled mip chain of a base level (2x2 averages), down to 1x1 or max_levels.
CubeMap build_mip_chain(const CubeLevel& base, int max_levels);

// Level <-> perceptual roughness: one level per roughness step, linear in R, level 0 = R 0
// (spec: "R = 0 samples the unfiltered probe"), the last level = R 1.
float roughness_for_level(int level, int levels);
float lod_for_roughness(float roughness, int levels);
// Levels of a prefiltered probe of this base size: down to a 4x4 face (or 1 level for tiny).
int prefilter_levels_for_size(int size);

// GGX-prefiltered mip chain (Karis 2013, "split sum", n = v = r assumption): level i is
// sum_k L(l_k) n.l_k / sum_k n.l_k over `samples` Hammersley GGX samples at roughness
// roughness_for_level(i), reading the source's mip chain at the lod of each sample's
// footprint (filtered importance sampling, Krivanek & Colbert 2008) so few samples suffice.
// Level 0 is a copy of base. Deterministic (no random numbers).
CubeMap prefilter_ggx(const CubeLevel& base, int levels, int samples);

// Spherical harmonics, 9 coefficients (bands 0..2) per colour channel.
struct SH9 {
    std::array<glm::vec3, 9> c{};
};
// Projects the radiance of a cube level (solid-angle weighted) onto SH9.
SH9 project_sh9(const CubeLevel& level);
// Irradiance E(n) = integral L(l) max(n.l, 0) dl from SH9 (Ramamoorthi & Hanrahan 2001,
// cosine-lobe convolution A0 = pi, A1 = 2 pi / 3, A2 = pi / 4); a constant L gives pi L.
glm::vec3 sh9_irradiance(const SH9& sh, glm::vec3 n);

// Environment BRDF, split sum (Karis 2013): integral f_CT n.l over the hemisphere for a white
// environment = F0 * scale + bias, tabulated over (n.v, R).
struct EnvBrdfLut {
    int size = 0;                       // size x size entries
    std::vector<glm::vec2> scale_bias;  // [row = R index][column = n.v index], both in [0, 1]
};
// The table, computed once per process (deterministic, Hammersley GGX samples, the spec's
// height-correlated Smith V), size 32; entries at n.v = (i + 0.5) / size, R = (j + 0.5) / size.
const EnvBrdfLut& env_brdf_lut();
// Bilinear lookup, clamped to the table.
glm::vec2 env_brdf_split_sum(const EnvBrdfLut& lut, float n_dot_v, float roughness);
// Karis 2014, "Physically Based Shading on Mobile": the analytic fit (no table fetch).
glm::vec2 env_brdf_analytic(float n_dot_v, float roughness);

enum class EnvBrdfMode { SplitSum, Analytic };

// Axis-aligned box of a probe, for parallax correction (Lagarde & Zanuttini 2012), and the
// point the cube map was captured from.
struct ProbeBox {
    glm::vec3 position{0.0f};
    glm::vec3 box_min{0.0f}, box_max{0.0f};
    bool parallax = true;  // false: directions are used as they are (an infinitely far probe)
};
// Where the ray from p along r leaves the box, seen from the probe's position (r unchanged
// when parallax is off or p is outside the box).
glm::vec3 box_corrected_direction(const ProbeBox& box, glm::vec3 p, glm::vec3 r);

// A probe ready for sampling.
struct ProbeView {
    const CubeMap* specular = nullptr;  // prefiltered chain
    const SH9* irradiance = nullptr;
    ProbeBox box;
    EnvBrdfMode env_brdf = EnvBrdfMode::SplitSum;
    const EnvBrdfLut* lut = nullptr;  // for SplitSum
};

// Per-point inputs of the probe pass, structure of arrays: world position, normal, vector to
// the viewer (need not be unit), and the surface the shading kernel wrote (C, R, S).
struct ProbeInputs {
    size_t count = 0;
    const float *wx = nullptr, *wy = nullptr, *wz = nullptr;
    const float *nx = nullptr, *ny = nullptr, *nz = nullptr;
    const float *vx = nullptr, *vy = nullptr, *vz = nullptr;
    const float *cr = nullptr, *cg = nullptr, *cb = nullptr;
    const float *roughness = nullptr, *specular = nullptr;
    float k_d = 1.0f, k_s = 1.0f;
};

// Spec "probe": adds, per point, k_d C E(n) / pi (diffuse from SH9) and
// k_s L_pre(box_corrected(reflect(-v, n)), lod(R)) (F0 scale + bias) (split sum, F0 = 0.08 S)
// to r, g, b. Scalar reference.
void probe_lighting_batch_reference(const ProbeView& probe, const ProbeInputs& in, float* r, float* g, float* b);

}  // namespace wc
