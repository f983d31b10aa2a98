#include "engine/pipeline.h"

#include "engine/error.h"
#include "engine/raster.h"
#include "material/brdf.h"
#include "material/shade.h"
#include "material/wet_mask.h"

#include <glm/gtc/matrix_inverse.hpp>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/mat3x3.hpp>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/global_control.h>
#include <tbb/info.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>

namespace wc {

const char* shading_mode_name(ShadingMode mode) {
    switch (mode) {
        case ShadingMode::Analytic: return "analytic";
        case ShadingMode::WetMask: return "wetmask";
    }
    return "?";
}

bool parse_shading_mode(const std::string& text, ShadingMode& mode) {
    for (ShadingMode m : {ShadingMode::Analytic, ShadingMode::WetMask})
        if (text == shading_mode_name(m)) {
            mode = m;
            return true;
        }
    return false;
}

void validate_settings(const RenderSettings& s) {
    if (s.width < 1 || s.height < 1 || s.width > kMaxImageSide || s.height > kMaxImageSide)
        fail("image size " + std::to_string(s.width) + "x" + std::to_string(s.height) + " is outside 1x1.." +
             std::to_string(kMaxImageSide) + "x" + std::to_string(kMaxImageSide));
    if (!std::isfinite(s.time) || s.time < 0.0) fail("time must be a finite number >= 0");
    if (s.threads < 0) fail("threads must be >= 0 (0: all cores)");
}

void make_materials_wet(Scene& scene, const std::vector<std::string>& names) {
    for (const std::string& name : names) {
        bool found = false;
        for (Material& m : scene.materials)
            if (name == "all" || m.name == name) {
                m.wet = true;
                found = true;
            }
        if (!found) fail("--wet " + name + ": no material of that name in " + scene.source);
    }
}

void apply_wet_overrides(Scene& scene, const std::vector<std::string>& assignments) {
    for (const std::string& a : assignments) {
        size_t eq = a.find('=');
        if (eq == std::string::npos || eq == 0) fail("--set " + a + ": expected NAME=VALUE");
        std::string name = a.substr(0, eq), value = a.substr(eq + 1);
        if (name == "time") {
            char* end = nullptr;
            double t = std::strtod(value.c_str(), &end);
            if (value.empty() || *end != '\0' || !std::isfinite(t) || t < 0.0)
                fail("--set " + a + ": time must be a finite number >= 0");
            scene.time = t;
            continue;
        }
        WetParams probe;  // validates the name and value even when no material is wet
        std::string problem = set_wet_param(probe, name, value);
        if (!problem.empty()) fail("--set " + a + ": " + problem);
        for (Material& m : scene.materials)
            if (m.wet) set_wet_param(m.wet_params, name, value);
    }
}

namespace {

// Source triangles are processed in chunks of this many; each chunk owns its setup output and
// bin entries, which are merged in chunk order so binning does not depend on scheduling.
constexpr uint32_t kTrianglesPerChunk = 2048;
constexpr int kTilePixels = kTileSize * kTileSize;

struct InstanceVertices {
    std::vector<glm::vec4> clip;
    std::vector<glm::vec3> world_position;
    std::vector<glm::vec3> world_normal;
};

struct BinnedTriangle {
    SetupTriangle setup;
    uint32_t instance;
    uint32_t mesh_triangle;
};

struct Chunk {
    uint32_t first_triangle = 0, triangle_count = 0;
    std::vector<BinnedTriangle> triangles;
    std::vector<std::pair<uint32_t, uint32_t>> bins;  // (tile, index in triangles), triangle order
    FrameCounters counters;
};

// Per-thread scratch of the tile stage, sized once for a full tile.
struct TileScratch {
    std::array<float, kTilePixels> depth;
    std::array<const BinnedTriangle*, kTilePixels> visible;
    // Shading batch, structure of arrays, grouped by material (counting sort).
    struct Batch {
        std::array<float, kTilePixels> u, v, px, py, pz, nx, ny, nz, vx, vy, vz, br, bg, bb;
        std::array<float, kTilePixels> dudx, dvdx, dudy, dvdy;
        std::array<float, kTilePixels> out_r, out_g, out_b, out_mask;
        std::array<uint32_t, kTilePixels> pixel;  // index in the tile
    };
    std::unique_ptr<Batch> batch = std::make_unique<Batch>();
    std::vector<uint32_t> material_count, material_offset, material_fill;
    FrameCounters counters;
};

}  // namespace

struct Renderer::Impl {
    const Scene& scene;
    std::vector<InstanceVertices> vertices;
    std::vector<uint32_t> instance_first_triangle;  // prefix sum of triangle counts
    uint32_t triangle_count = 0;
    std::vector<Chunk> chunks;
    std::vector<uint32_t> tile_offsets;
    std::vector<const BinnedTriangle*> tile_triangles;
    tbb::enumerable_thread_specific<TileScratch> scratch;
    std::unique_ptr<tbb::task_arena> arena;
    int arena_threads = -1;

    // Per-frame constants.
    glm::mat4 view_proj{1.0f};
    glm::vec3 camera_position{0.0f};
    AnalyticLighting lighting;
    std::vector<WetFrame> wet_frames;  // per material
    int tiles_x = 0, tiles_y = 0;

    explicit Impl(const Scene& s) : scene(s) {
        vertices.resize(scene.instances.size());
        instance_first_triangle.resize(scene.instances.size() + 1, 0);
        for (size_t i = 0; i < scene.instances.size(); ++i) {
            const Mesh& mesh = scene.meshes[scene.instances[i].mesh];
            instance_first_triangle[i + 1] = instance_first_triangle[i] + uint32_t(mesh.indices.size() / 3);
        }
        triangle_count = instance_first_triangle.back();
        uint32_t chunk_count = (triangle_count + kTrianglesPerChunk - 1) / kTrianglesPerChunk;
        chunks.resize(chunk_count);
        for (uint32_t c = 0; c < chunk_count; ++c) {
            chunks[c].first_triangle = c * kTrianglesPerChunk;
            chunks[c].triangle_count = std::min(kTrianglesPerChunk, triangle_count - c * kTrianglesPerChunk);
        }
    }

    void prepare_frame(const RenderSettings& settings);
    void vertex_stage();
    void triangle_stage(Chunk& chunk, int width, int height);
    void merge_bins();
    void tile_stage(int tile, const RenderSettings& settings, Frame& frame);
    void shade_tile(TileScratch& s, int tile_x0, int tile_y0, int tile_w, int tile_h, const RenderSettings& settings,
                    Frame& frame);
};

Renderer::Renderer(const Scene& scene) : impl_(std::make_unique<Impl>(scene)) {}
Renderer::~Renderer() = default;

void Renderer::Impl::prepare_frame(const RenderSettings& settings) {
    float aspect = float(settings.width) / float(settings.height);
    Camera camera = scene.camera.present ? scene.camera : frame_scene_bounds(scene, aspect);
    glm::mat4 view = glm::inverse(camera.world);
    // The image's own aspect, as the peer does (a glTF aspectRatio that differs would stretch).
    glm::mat4 proj = camera.zfar > camera.znear
                         ? glm::perspective(camera.yfov, aspect, camera.znear, camera.zfar)
                         : glm::infinitePerspective(camera.yfov, aspect, camera.znear);
    view_proj = proj * view;
    camera_position = glm::vec3(camera.world[3]);

    lighting = AnalyticLighting{};
    lighting.ambient_radiance = scene.ambient_radiance;
    for (const DirectionalLight& light : scene.lights) {
        if (lighting.light_count == kMaxDirectionalLights) break;
        lighting.to_light[lighting.light_count] = light.to_light;
        lighting.irradiance[lighting.light_count] = light.irradiance;
        ++lighting.light_count;
    }
    if (scene.lights.empty()) {
        // A file without lights (most asset files) gets a documented default: a sun from above
        // the camera's right shoulder, and a sky-like ambient unless the file sets one.
        glm::vec3 right = glm::vec3(camera.world[0]), up = glm::vec3(camera.world[1]),
                  back = glm::vec3(camera.world[2]);
        lighting.light_count = 1;
        lighting.to_light[0] = glm::normalize(0.35f * right + 0.8f * up + 0.5f * back);
        lighting.irradiance[0] = glm::vec3(3.0f, 2.91f, 2.76f);
        if (scene.ambient_radiance == glm::vec3(0.0f)) lighting.ambient_radiance = glm::vec3(0.18f, 0.2f, 0.24f);
    }

    wet_frames.assign(scene.materials.size(), WetFrame{});
    for (size_t m = 0; m < scene.materials.size(); ++m)
        if (scene.materials[m].wet) wet_frames[m] = make_wet_frame(scene.materials[m].wet_params, settings.time);

    tiles_x = (settings.width + kTileSize - 1) / kTileSize;
    tiles_y = (settings.height + kTileSize - 1) / kTileSize;
}

void Renderer::Impl::vertex_stage() {
    tbb::parallel_for(size_t(0), scene.instances.size(), [&](size_t i) {
        const Instance& inst = scene.instances[i];
        const Mesh& mesh = scene.meshes[inst.mesh];
        InstanceVertices& out = vertices[i];
        size_t n = mesh.positions.size();
        out.clip.resize(n);
        out.world_position.resize(n);
        out.world_normal.resize(n);
        bool posed = !mesh.posed_positions.empty();
        glm::mat4 world = posed ? glm::mat4(1.0f) : inst.world;
        glm::mat3 normal_matrix = glm::inverseTranspose(glm::mat3(world));
        const std::vector<glm::vec3>& pos = posed ? mesh.posed_positions : mesh.positions;
        const std::vector<glm::vec3>& nrm = posed ? mesh.posed_normals : mesh.normals;
        tbb::parallel_for(tbb::blocked_range<size_t>(0, n, 4096), [&](const tbb::blocked_range<size_t>& r) {
            for (size_t k = r.begin(); k < r.end(); ++k) {
                glm::vec4 wp = world * glm::vec4(pos[k], 1.0f);
                out.world_position[k] = glm::vec3(wp);
                out.clip[k] = view_proj * wp;
                out.world_normal[k] = normal_matrix * nrm[k];
            }
        });
    });
}

void Renderer::Impl::triangle_stage(Chunk& chunk, int width, int height) {
    chunk.triangles.clear();
    chunk.bins.clear();
    chunk.counters = FrameCounters{};
    FrameCounters& cnt = chunk.counters;
    // Guard band in NDC units: kGuardBandPixels from the centre on each axis.
    float guard_x = std::max(1.0f, kGuardBandPixels / (0.5f * float(width)));
    float guard_y = std::max(1.0f, kGuardBandPixels / (0.5f * float(height)));
    uint32_t instance = uint32_t(std::upper_bound(instance_first_triangle.begin(), instance_first_triangle.end(),
                                                  chunk.first_triangle) -
                                 instance_first_triangle.begin()) -
                        1;
    std::array<ClipVertex, kMaxClipVertices> poly;
    for (uint32_t g = chunk.first_triangle; g < chunk.first_triangle + chunk.triangle_count; ++g) {
        while (g >= instance_first_triangle[instance + 1]) ++instance;
        const Instance& inst = scene.instances[instance];
        const Mesh& mesh = scene.meshes[inst.mesh];
        const Material& material = scene.materials[mesh.material];
        uint32_t t = g - instance_first_triangle[instance];
        const InstanceVertices& iv = vertices[instance];
        std::array<glm::vec4, 3> clip = {iv.clip[mesh.indices[3 * t]], iv.clip[mesh.indices[3 * t + 1]],
                                         iv.clip[mesh.indices[3 * t + 2]]};
        ++cnt.triangles_in;
        bool finite = true;
        for (const glm::vec4& c : clip)
            finite &= std::isfinite(c.x) && std::isfinite(c.y) && std::isfinite(c.z) && std::isfinite(c.w);
        if (!finite) {
            ++cnt.triangles_nonfinite;
            continue;
        }
        if (outside_frustum(clip)) {
            ++cnt.triangles_culled;
            continue;
        }
        CullMode cull = material.double_sided ? CullMode::None : CullMode::Back;
        int count;
        if (needs_clipping(clip, guard_x, guard_y)) {
            ++cnt.triangles_clipped;
            count = clip_triangle(clip, guard_x, guard_y, poly);
        } else {
            count = 3;
            for (int i = 0; i < 3; ++i) {
                poly[i].clip = clip[i];
                poly[i].source_bary = glm::vec3(0.0f);
                poly[i].source_bary[i] = 1.0f;
            }
        }
        bool any = false;
        for (int i = 1; i + 1 < count; ++i) {
            BinnedTriangle bt;
            if (!setup_triangle(poly[0], poly[i], poly[i + 1], width, height, cull, g, bt.setup)) continue;
            any = true;
            bt.instance = instance;
            bt.mesh_triangle = t;
            uint32_t index = uint32_t(chunk.triangles.size());
            chunk.triangles.push_back(bt);
            ++cnt.triangles_setup;
            int tx0 = bt.setup.min_x / kTileSize, tx1 = bt.setup.max_x / kTileSize;
            int ty0 = bt.setup.min_y / kTileSize, ty1 = bt.setup.max_y / kTileSize;
            for (int ty = ty0; ty <= ty1; ++ty)
                for (int tx = tx0; tx <= tx1; ++tx) chunk.bins.emplace_back(uint32_t(ty * tiles_x + tx), index);
        }
        if (!any) ++cnt.triangles_culled;
    }
}

void Renderer::Impl::merge_bins() {
    size_t tile_count = size_t(tiles_x) * tiles_y;
    tile_offsets.assign(tile_count + 1, 0);
    for (const Chunk& c : chunks)
        for (const auto& [tile, index] : c.bins) ++tile_offsets[tile + 1];
    for (size_t t = 0; t < tile_count; ++t) tile_offsets[t + 1] += tile_offsets[t];
    tile_triangles.resize(tile_offsets.back());
    std::vector<uint32_t> fill(tile_offsets.begin(), tile_offsets.end() - 1);
    for (const Chunk& c : chunks)  // chunk order, then triangle order: submission order per tile
        for (const auto& [tile, index] : c.bins) tile_triangles[fill[tile]++] = &c.triangles[index];
}

void Renderer::Impl::tile_stage(int tile, const RenderSettings& settings, Frame& frame) {
    TileScratch& s = scratch.local();
    int tx = tile % tiles_x, ty = tile / tiles_x;
    int x0 = tx * kTileSize, y0 = ty * kTileSize;
    int tw = std::min(kTileSize, settings.width - x0), th = std::min(kTileSize, settings.height - y0);
    s.depth.fill(1.0f);  // the far plane: depth test LESS against NDC z <= 1
    s.visible.fill(nullptr);
    uint32_t begin = tile_offsets[tile], end = tile_offsets[tile + 1];
    if (begin != end) ++s.counters.tiles_touched;
    for (uint32_t k = begin; k < end; ++k) {
        const BinnedTriangle* bt = tile_triangles[k];
        const SetupTriangle& tri = bt->setup;
        int bx0 = std::max(tri.min_x, x0) - x0, bx1 = std::min(tri.max_x, x0 + tw - 1) - x0;
        int by0 = std::max(tri.min_y, y0) - y0, by1 = std::min(tri.max_y, y0 + th - 1) - y0;
        for (int by = by0 / kBlockSize; by <= by1 / kBlockSize; ++by)
            for (int bx = bx0 / kBlockSize; bx <= bx1 / kBlockSize; ++bx) {
                int px0 = x0 + bx * kBlockSize, py0 = y0 + by * kBlockSize;
                uint64_t mask = block_coverage(tri, px0, py0);
                ++s.counters.blocks_touched;
                while (mask) {
                    int bit = __builtin_ctzll(mask);
                    mask &= mask - 1;
                    int lx = bx * kBlockSize + (bit & 7), ly = by * kBlockSize + (bit >> 3);
                    if (lx >= tw || ly >= th) continue;
                    ++s.counters.covered_pixels;
                    float z = triangle_depth(tri, x0 + lx, y0 + ly);
                    int p = ly * kTileSize + lx;
                    if (z < s.depth[p] && z >= -1.0f) {
                        s.depth[p] = z;
                        s.visible[p] = bt;
                    }
                }
            }
    }
    shade_tile(s, x0, y0, tw, th, settings, frame);
}

void Renderer::Impl::shade_tile(TileScratch& s, int x0, int y0, int tw, int th, const RenderSettings& settings,
                                Frame& frame) {
    size_t material_count = scene.materials.size();
    s.material_count.assign(material_count, 0);
    for (int ly = 0; ly < th; ++ly)
        for (int lx = 0; lx < tw; ++lx)
            if (const BinnedTriangle* bt = s.visible[ly * kTileSize + lx])
                ++s.material_count[scene.meshes[scene.instances[bt->instance].mesh].material];
    s.material_offset.assign(material_count + 1, 0);
    for (size_t m = 0; m < material_count; ++m) s.material_offset[m + 1] = s.material_offset[m] + s.material_count[m];
    s.material_fill.assign(s.material_offset.begin(), s.material_offset.end() - 1);
    TileScratch::Batch& b = *s.batch;

    // Gather: walk 2x2 quads; for each triangle visible in a quad, interpolate its attributes at
    // all four lanes (helpers extrapolate the triangle's planes) to get uv derivatives.
    for (int qy = 0; qy < th; qy += 2)
        for (int qx = 0; qx < tw; qx += 2) {
            const BinnedTriangle* lanes[4];
            for (int l = 0; l < 4; ++l) {
                int lx = qx + (l & 1), ly = qy + (l >> 1);
                lanes[l] = (lx < tw && ly < th) ? s.visible[ly * kTileSize + lx] : nullptr;
            }
            for (int l = 0; l < 4; ++l) {
                const BinnedTriangle* bt = lanes[l];
                if (!bt) continue;
                bool first = true;
                for (int e = 0; e < l; ++e) first &= lanes[e] != bt;
                if (!first) continue;
                const Instance& inst = scene.instances[bt->instance];
                const Mesh& mesh = scene.meshes[inst.mesh];
                const InstanceVertices& iv = vertices[bt->instance];
                const uint32_t* idx = &mesh.indices[3 * bt->mesh_triangle];
                glm::vec2 uv[4];
                glm::vec3 bary[4];
                for (int q = 0; q < 4; ++q) {
                    glm::vec3 lambda = screen_barycentrics(bt->setup, x0 + qx + (q & 1), y0 + qy + (q >> 1));
                    bary[q] = source_barycentrics(bt->setup, lambda);
                    uv[q] = bary[q].x * mesh.uvs[idx[0]] + bary[q].y * mesh.uvs[idx[1]] + bary[q].z * mesh.uvs[idx[2]];
                    if (lanes[q] != bt) ++s.counters.helper_pixels;
                }
                // Coarse derivatives, one per quad, as GPUs compute them.
                glm::vec2 duv_dx = uv[1] - uv[0], duv_dy = uv[2] - uv[0];
                int material = mesh.material;
                const glm::vec4& factor = scene.materials[material].base_color_factor;
                for (int q = 0; q < 4; ++q) {
                    if (lanes[q] != bt) continue;
                    uint32_t slot = s.material_fill[material]++;
                    const glm::vec3& w = bary[q];
                    glm::vec3 p = w.x * mesh.positions[idx[0]] + w.y * mesh.positions[idx[1]] +
                                  w.z * mesh.positions[idx[2]];
                    glm::vec3 n = w.x * iv.world_normal[idx[0]] + w.y * iv.world_normal[idx[1]] +
                                  w.z * iv.world_normal[idx[2]];
                    if (bt->setup.back_facing) n = -n;  // glTF: back faces of double-sided use -n
                    glm::vec3 wp = w.x * iv.world_position[idx[0]] + w.y * iv.world_position[idx[1]] +
                                   w.z * iv.world_position[idx[2]];
                    glm::vec3 to_eye = camera_position - wp;
                    b.u[slot] = uv[q].x;
                    b.v[slot] = uv[q].y;
                    b.px[slot] = p.x, b.py[slot] = p.y, b.pz[slot] = p.z;
                    b.nx[slot] = n.x, b.ny[slot] = n.y, b.nz[slot] = n.z;
                    b.vx[slot] = to_eye.x, b.vy[slot] = to_eye.y, b.vz[slot] = to_eye.z;
                    b.br[slot] = factor.r, b.bg[slot] = factor.g, b.bb[slot] = factor.b;
                    b.dudx[slot] = duv_dx.x, b.dvdx[slot] = duv_dx.y;
                    b.dudy[slot] = duv_dy.x, b.dvdy[slot] = duv_dy.y;
                    b.pixel[slot] = uint32_t((qy + (q >> 1)) * kTileSize + qx + (q & 1));
                }
            }
        }

    // Shade each material's contiguous range with its batch kernel.
    for (size_t m = 0; m < material_count; ++m) {
        uint32_t first = s.material_offset[m], count = s.material_count[m];
        if (count == 0) continue;
        const Material& mat = scene.materials[m];
        if (mat.base_color.texture >= 0)
            sample_texture_batch(scene.textures[mat.base_color.texture], mat.base_color, count, &b.u[first],
                                 &b.v[first], &b.dudx[first], &b.dvdx[first], &b.dudy[first], &b.dvdy[first],
                                 &b.br[first], &b.bg[first], &b.bb[first]);
        ShadeInputs in;
        in.count = count;
        in.u = &b.u[first], in.v = &b.v[first];
        in.px = &b.px[first], in.py = &b.py[first], in.pz = &b.pz[first];
        in.nx = &b.nx[first], in.ny = &b.ny[first], in.nz = &b.nz[first];
        in.vx = &b.vx[first], in.vy = &b.vy[first], in.vz = &b.vz[first];
        in.br = &b.br[first], in.bg = &b.bg[first], in.bb = &b.bb[first];
        ShadeOutputs out{&b.out_r[first], &b.out_g[first], &b.out_b[first], &b.out_mask[first]};
        if (mat.wet) {
            shade_wet_batch(mat.wet_params, wet_frames[m], lighting, in, out);
            s.counters.wet_material_pixels += count;
            for (uint32_t k = 0; k < count; ++k) s.counters.wet_pixels += b.out_mask[first + k] > 0.0f;
        } else {
            DryParams dry{mat.roughness, mat.specular, 1.0f, 1.0f};
            shade_dry_batch(dry, lighting, in, out);
            std::fill_n(&b.out_mask[first], count, 0.0f);
        }
        s.counters.shaded_pixels += count;
    }

    // Write the tile: shaded pixels, and the flat ambient colour where nothing was drawn.
    const glm::vec3 background = lighting.ambient_radiance;
    for (int ly = 0; ly < th; ++ly) {
        float* row = &frame.rgb[(size_t(y0 + ly) * settings.width + x0) * 3];
        for (int lx = 0; lx < tw; ++lx) {
            row[3 * lx + 0] = background.r;
            row[3 * lx + 1] = background.g;
            row[3 * lx + 2] = background.b;
        }
    }
    uint32_t total = s.material_offset[material_count];
    for (uint32_t k = 0; k < total; ++k) {
        uint32_t p = b.pixel[k];
        float* px = &frame.rgb[(size_t(y0 + int(p / kTileSize)) * settings.width + x0 + int(p % kTileSize)) * 3];
        if (settings.mode == ShadingMode::WetMask) {
            px[0] = b.out_mask[k] > 0.0f ? 1.0f : 0.0f;
            px[1] = b.out_mask[k];
            px[2] = 0.0f;
        } else {
            px[0] = b.out_r[k];
            px[1] = b.out_g[k];
            px[2] = b.out_b[k];
        }
    }
}

void Renderer::render(const RenderSettings& settings, Frame& frame) {
    validate_settings(settings);
    Impl& im = *impl_;
    int threads = settings.threads > 0 ? settings.threads : tbb::info::default_concurrency();
    // TBB caps workers at the core count unless told otherwise; a user asking for more threads
    // (oversubscription, or the determinism tests) gets them.
    tbb::global_control allow(tbb::global_control::max_allowed_parallelism,
                              size_t(std::max(threads, tbb::info::default_concurrency())));
    if (!im.arena || im.arena_threads != threads) {
        im.arena = std::make_unique<tbb::task_arena>(threads);
        im.arena_threads = threads;
    }
    frame.width = settings.width;
    frame.height = settings.height;
    frame.exposure = im.scene.exposure;
    frame.rgb.resize(size_t(settings.width) * settings.height * 3);
    im.prepare_frame(settings);
    for (TileScratch& s : im.scratch) s.counters = FrameCounters{};
    im.arena->execute([&] {
        im.vertex_stage();
        tbb::parallel_for(size_t(0), im.chunks.size(),
                          [&](size_t c) { im.triangle_stage(im.chunks[c], settings.width, settings.height); });
        im.merge_bins();
        tbb::parallel_for(0, im.tiles_x * im.tiles_y, [&](int tile) { im.tile_stage(tile, settings, frame); });
    });
    FrameCounters total;
    auto add = [&total](const FrameCounters& c) {
        total.triangles_in += c.triangles_in;
        total.triangles_nonfinite += c.triangles_nonfinite;
        total.triangles_culled += c.triangles_culled;
        total.triangles_clipped += c.triangles_clipped;
        total.triangles_setup += c.triangles_setup;
        total.tiles_touched += c.tiles_touched;
        total.blocks_touched += c.blocks_touched;
        total.covered_pixels += c.covered_pixels;
        total.shaded_pixels += c.shaded_pixels;
        total.helper_pixels += c.helper_pixels;
        total.wet_material_pixels += c.wet_material_pixels;
        total.wet_pixels += c.wet_pixels;
    };
    for (const Chunk& c : im.chunks) {
        add(c.counters);
        total.bin_entries += c.bins.size();
    }
    for (const TileScratch& s : im.scratch) add(s.counters);
    frame.counters = total;
}

}  // namespace wc
