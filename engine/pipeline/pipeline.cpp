#include "engine/pipeline/pipeline.h"

#include "engine/core/error.h"
#include "engine/core/named_values.h"
#include "engine/raster/raster.h"
#include "engine/raster/tile_kernels.h"
#include "wetcloth/material/brdf.h"
#include "wetcloth/material/noise_simd.h"
#include "wetcloth/material/probe.h"
#include "wetcloth/material/probe_simd.h"
#include "wetcloth/material/shade.h"
#include "wetcloth/material/shade_simd.h"
#include "wetcloth/material/wet_mask.h"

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
#include <chrono>
#include <cmath>
#include <cstddef>
#include <cstring>
#include <type_traits>

namespace wc {

const char* shading_mode_name(ShadingMode mode) {
    switch (mode) {
        case ShadingMode::Analytic: return "analytic";
        case ShadingMode::WetMask: return "wetmask";
        case ShadingMode::Probe: return "probe";
    }
    return "?";
}

const char* kernel_path_name(KernelPath path) { return path == KernelPath::Simd ? "simd" : "reference"; }

bool parse_kernel_path(const std::string& text, KernelPath& path) {
    const KernelPath all[] = {KernelPath::Simd, KernelPath::Reference};
    return parse_named(text, all, kernel_path_name, path);
}

bool parse_shading_mode(const std::string& text, ShadingMode& mode) {
    const ShadingMode all[] = {ShadingMode::Analytic, ShadingMode::WetMask, ShadingMode::Probe};
    return parse_named(text, all, shading_mode_name, mode);
}

void validate_settings(const RenderSettings& s) {
    if (s.width < 1 || s.height < 1 || s.width > kMaxImageSide || s.height > kMaxImageSide)
        fail("image size " + std::to_string(s.width) + "x" + std::to_string(s.height) + " is outside 1x1.." +
             std::to_string(kMaxImageSide) + "x" + std::to_string(kMaxImageSide));
    if (!std::isfinite(s.time) || s.time < 0.0) fail("time must be a finite number >= 0");
    if (s.threads < 0) fail("threads must be >= 0 (0: all cores)");
    if (s.wet_shading_rate != 1 && s.wet_shading_rate != 2) fail("wet shading rate must be 1 or 2");
    if (s.static_per_vertex && s.wet_shading_rate != 1)
        fail("the static term per vertex applies to the per-pixel mask only (wet shading rate 1)");
}

namespace {

// Source triangles are processed in chunks of this many; each chunk owns its setup output and
// bin entries, which are merged in chunk order so binning does not depend on scheduling.
constexpr uint32_t kTrianglesPerChunk = 2048;

using Clock = std::chrono::steady_clock;
double ms_since(Clock::time_point start) {
    return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

// Per-vertex outcodes, computed once by the vertex stage.
enum : uint16_t {
    kOutRight = 1, kOutLeft = 2, kOutTop = 4, kOutBottom = 8, kOutNear = 16, kOutFar = 32,  // frustum
    kOutGuard = 64,      // outside the guard band: needs clipping
    kOutNonFinite = 128  // NaN or Inf position
};
constexpr uint16_t kFrustumBits = kOutRight | kOutLeft | kOutTop | kOutBottom | kOutNear | kOutFar;
constexpr uint16_t kClipBits = kOutNear | kOutFar | kOutGuard;

struct InstanceVertices {
    std::vector<glm::vec4> clip;
    std::vector<GatherVertex> gather;  // what the gather interpolates, one record per vertex
    std::vector<ScreenVertex> screen;  // valid where the outcode has no kClipBits
    std::vector<uint16_t> outcode;
    bool has_static = false;  // gather[].st holds the static term (wet mesh, static_per_vertex)
    // What the tile stage asks per triangle, looked up once per instance and frame.
    const uint32_t* indices = nullptr;  // the mesh's triangle list
    int material = -1, probe = -1;      // probe: Renderer::Impl::probe_of
    bool derivatives = false, needs_uv = false, needs_position = false;
};

struct BinnedTriangle {
    // Left uninitialized: setup fills every field, and value-initializing (zeroing 192 bytes
    // with `rep stos` per emplace_back) was most of the triangle stage's own time.
    BinnedTriangle() {}
    SetupTriangle setup;
    uint32_t instance;
    uint32_t mesh_triangle;
};
// Bins hold pointers to the setup, which the raster kernel takes; the gather gets the whole
// record back from them (the first member of a standard-layout struct shares its address).
static_assert(std::is_standard_layout_v<BinnedTriangle> && offsetof(BinnedTriangle, setup) == 0);
const BinnedTriangle& binned(const SetupTriangle* setup) { return *reinterpret_cast<const BinnedTriangle*>(setup); }

struct Chunk {
    uint32_t first_triangle = 0, triangle_count = 0;
    std::vector<BinnedTriangle> triangles;
    std::vector<std::pair<uint32_t, uint32_t>> bins;  // (tile, index in triangles), triangle order
    FrameCounters counters;
};

// Per-thread scratch of the tile stage, sized once for a full tile.
struct TileScratch {
    alignas(64) float depth[kTilePixels];
    alignas(64) uint32_t ids[kTilePixels];  // index into the tile's bin list, or kNoTriangle
    // The tile's shaded colours (block-major, as ids): batches land here, and one pass per tile
    // writes them and the background into the framebuffer's rows.
    alignas(64) float color_r[kTilePixels], color_g[kTilePixels], color_b[kTilePixels];
    std::vector<uint8_t> seen;              // per bin entry: owns at least one visible pixel
    std::unique_ptr<GatherBatch> batch = std::make_unique<GatherBatch>();
    int batch_material = -1;
    // Shading inputs and outputs beside the gathered attributes.
    struct Shade {
        alignas(64) float br[GatherBatch::kCapacity + GatherBatch::kPad], bg[GatherBatch::kCapacity + GatherBatch::kPad],
            bb[GatherBatch::kCapacity + GatherBatch::kPad];
        alignas(64) float r[GatherBatch::kCapacity + GatherBatch::kPad], g[GatherBatch::kCapacity + GatherBatch::kPad],
            b[GatherBatch::kCapacity + GatherBatch::kPad], mask[GatherBatch::kCapacity + GatherBatch::kPad];
        // br, bg, bb hold material filled_material's constant base colour up to filled_count
        // (-1: a texture wrote them).
        int filled_material = -1;
        uint32_t filled_count = 0;
    };
    std::unique_ptr<Shade> shade = std::make_unique<Shade>();
    // Probe mode and profiling: the surface the shading kernel leaves for the probe pass, the
    // world positions it needs, and the mask's parts when they are timed apart.
    struct Extra {
        static constexpr uint32_t kSize = GatherBatch::kCapacity + GatherBatch::kPad;
        alignas(64) float cr[kSize], cg[kSize], cb[kSize], roughness[kSize], specular[kSize];
        alignas(64) float wx[kSize], wy[kSize], wz[kSize];
        alignas(64) float D[kSize], w[kSize], M[kSize];
        // Quad shading rate: the quads' first pixels (their mask inputs) and each pixel's quad.
        alignas(64) float qu[kSize], qv[kSize], qpx[kSize], qpy[kSize], qpz[kSize];
        alignas(64) float qdudx[kSize], qdvdx[kSize], qdudy[kSize], qdvdy[kSize], qM[kSize];
        uint16_t quad_of[kSize];
    };
    std::unique_ptr<Extra> extra = std::make_unique<Extra>();
    int batch_probe = -1;
    // Quad shading rate: per tile quad, the batch stamp that last saw it and its entry.
    uint32_t quad_stamp[kTilePixels / 4] = {};
    uint16_t quad_entry[kTilePixels / 4] = {};
    uint32_t stamp = 0;
    // Profiling (RenderSettings::profile): per-block tallies of the current tile.
    uint32_t block_triangles[kBlocksPerTile * kBlocksPerTile];
    uint32_t block_covered[kBlocksPerTile * kBlocksPerTile];
    uint32_t block_helpers[kBlocksPerTile * kBlocksPerTile];
    FrameCounters counters;
    double raster_ms = 0, gather_ms = 0, shade_ms = 0, write_ms = 0;
    double texture_ms = 0, mask_noise_ms = 0, threshold_noise_ms = 0, brdf_ms = 0, probe_ms = 0;
};

}  // namespace

struct Renderer::Impl {
    const Scene& scene;
    std::vector<InstanceVertices> vertices;
    std::vector<uint32_t> instance_first_triangle;  // prefix sum of triangle counts
    uint32_t triangle_count = 0;
    std::vector<Chunk> chunks;
    std::vector<uint32_t> tile_offsets, tile_fill;
    std::vector<const SetupTriangle*> tile_triangles;  // per tile, submission order
    tbb::enumerable_thread_specific<TileScratch> scratch;
    std::unique_ptr<tbb::global_control> allow_threads;
    std::unique_ptr<tbb::task_arena> arena;
    int arena_threads = -1;
    std::vector<ProbeView> probes;
    std::vector<int> instance_probe;  // per instance, or empty

    // Per-frame constants.
    RenderSettings settings;
    glm::mat4 view_proj{1.0f};
    glm::vec3 camera_position{0.0f};
    AnalyticLighting lighting;
    AnalyticLighting direct_lighting;  // probe batches: the probe's irradiance replaces L_a
    std::vector<WetFrame> wet_frames;  // per material
    int tiles_x = 0, tiles_y = 0;
    float guard_x = 1.0f, guard_y = 1.0f;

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

    void prepare_frame();
    void vertex_stage();
    void triangle_stage(Chunk& chunk);
    void merge_bins();
    void tile_stage(int tile, Frame& frame);
    void flush_batch(TileScratch& s, const TileRegion& region, Frame& frame);
    void profile_tile_raster(TileScratch& s, const TileRegion& region, double raster_ms, Frame& frame) const;
    void spread_over_tile(const TileRegion& region, double ms, Frame& frame) const;

    // The probe a pixel of this instance samples: probe mode, a wet material (dry materials
    // keep the analytic ambient: README "Reflection probes"), an assigned probe. Else -1.
    int probe_of(uint32_t instance, int material) const {
        if (settings.mode != ShadingMode::Probe || instance_probe.empty() || !scene.materials[material].wet) return -1;
        return instance_probe[instance];
    }
};

Renderer::Renderer(const Scene& scene) : impl_(std::make_unique<Impl>(scene)) {}
Renderer::~Renderer() = default;

void Renderer::set_probes(std::vector<ProbeView> probes, std::vector<int> instance_probe) {
    if (instance_probe.size() != impl_->scene.instances.size())
        fail("set_probes: " + std::to_string(instance_probe.size()) + " instance entries for " +
             std::to_string(impl_->scene.instances.size()) + " instances");
    for (int p : instance_probe)
        if (p < -1 || p >= int(probes.size())) fail("set_probes: probe index " + std::to_string(p) + " out of range");
    impl_->probes = std::move(probes);
    impl_->instance_probe = std::move(instance_probe);
}

FrameSetup make_frame_setup(const Scene& scene, int width, int height) {
    FrameSetup f;
    float aspect = float(width) / float(height);
    Camera camera = scene.camera.present ? scene.camera : frame_scene_bounds(scene, aspect);
    f.camera_world = camera.world;
    f.view = glm::inverse(camera.world);
    // The image's own aspect, as the peer does (a glTF aspectRatio that differs would stretch).
    f.proj = camera.zfar > camera.znear ? glm::perspective(camera.yfov, aspect, camera.znear, camera.zfar)
                                        : glm::infinitePerspective(camera.yfov, aspect, camera.znear);
    f.view_proj = f.proj * f.view;
    f.camera_position = glm::vec3(camera.world[3]);

    AnalyticLighting& lighting = f.lighting;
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
    return f;
}

void Renderer::Impl::prepare_frame() {
    const FrameSetup setup = make_frame_setup(scene, settings.width, settings.height);
    view_proj = setup.view_proj;
    camera_position = setup.camera_position;
    lighting = setup.lighting;
    direct_lighting = lighting;
    direct_lighting.ambient_radiance = glm::vec3(0.0f);

    wet_frames.assign(scene.materials.size(), WetFrame{});
    for (size_t m = 0; m < scene.materials.size(); ++m)
        if (scene.materials[m].wet) wet_frames[m] = make_wet_frame(scene.materials[m].wet_params, settings.time);

    tiles_x = (settings.width + kTileSize - 1) / kTileSize;
    tiles_y = (settings.height + kTileSize - 1) / kTileSize;
    // Guard band in NDC units: kGuardBandPixels from the centre on each axis.
    guard_x = std::max(1.0f, kGuardBandPixels / (0.5f * float(settings.width)));
    guard_y = std::max(1.0f, kGuardBandPixels / (0.5f * float(settings.height)));
}

void Renderer::Impl::vertex_stage() {
    tbb::parallel_for(size_t(0), scene.instances.size(), [&](size_t i) {
        const Instance& inst = scene.instances[i];
        const Mesh& mesh = scene.meshes[inst.mesh];
        InstanceVertices& out = vertices[i];
        size_t n = mesh.positions.size();
        out.clip.resize(n);
        out.gather.resize(n);
        out.screen.resize(n);
        out.outcode.resize(n);
        const Material& material = scene.materials[mesh.material];
        out.has_static = settings.static_per_vertex && material.wet;
        out.indices = mesh.indices.data();
        out.material = mesh.material;
        out.probe = probe_of(uint32_t(i), mesh.material);
        out.derivatives = material.base_color.texture >= 0 || (settings.quality.mask_filter && material.wet);
        out.needs_uv = material.base_color.texture >= 0 || material.wet;
        out.needs_position = material.wet;
        bool posed = !mesh.posed_positions.empty();
        glm::mat4 world = posed ? glm::mat4(1.0f) : inst.world;
        const glm::mat3 world_normal_matrix = glm::mat3(normal_matrix(world));
        const std::vector<glm::vec3>& pos = posed ? mesh.posed_positions : mesh.positions;
        const std::vector<glm::vec3>& nrm = posed ? mesh.posed_normals : mesh.normals;
        tbb::parallel_for(tbb::blocked_range<size_t>(0, n, 4096), [&](const tbb::blocked_range<size_t>& r) {
            for (size_t k = r.begin(); k < r.end(); ++k) {
                glm::vec4 wp = world * glm::vec4(pos[k], 1.0f);
                glm::vec4 c = view_proj * wp;
                out.clip[k] = c;
                GatherVertex& gv = out.gather[k];
                const glm::vec3 wn = world_normal_matrix * nrm[k];
                gv.u = mesh.uvs[k].x, gv.v = mesh.uvs[k].y;
                for (int e = 0; e < 3; ++e) gv.p[e] = mesh.positions[k][e], gv.n[e] = wn[e], gv.wp[e] = wp[e];
                // Object-space p, as the per-pixel term reads it (spec "Inputs").
                gv.st = out.has_static ? static_term(material.wet_params, mesh.positions[k]) : 0.0f;
                uint16_t code = 0;
                // A NaN or Inf anywhere the shading reads (position, normal, uv) drops the
                // vertex's triangles; they are counted, and the rest of the frame renders.
                const glm::vec3& n = wn;
                const glm::vec2& uv = mesh.uvs[k];
                const glm::vec3& p = mesh.positions[k];
                const float sum = (c.x + c.y + c.z + c.w) + (n.x + n.y + n.z) + (uv.x + uv.y) + (p.x + p.y + p.z);
                if (!std::isfinite(sum) &&
                    !(std::isfinite(c.x) && std::isfinite(c.y) && std::isfinite(c.z) && std::isfinite(c.w) &&
                      std::isfinite(n.x) && std::isfinite(n.y) && std::isfinite(n.z) && std::isfinite(uv.x) &&
                      std::isfinite(uv.y) && std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z))) {
                    out.outcode[k] = kOutNonFinite;
                    continue;
                }
                code |= c.x > c.w ? kOutRight : 0;
                code |= c.x < -c.w ? kOutLeft : 0;
                code |= c.y > c.w ? kOutTop : 0;
                code |= c.y < -c.w ? kOutBottom : 0;
                code |= c.z < -c.w ? kOutNear : 0;
                code |= c.z > c.w ? kOutFar : 0;
                if (!(std::fabs(c.x) <= guard_x * c.w && std::fabs(c.y) <= guard_y * c.w)) code |= kOutGuard;
                if (!(code & kClipBits) && !project_vertex(c, settings.width, settings.height, out.screen[k]))
                    code |= kOutGuard;
                out.outcode[k] = code;
            }
        });
    });
}

void Renderer::Impl::triangle_stage(Chunk& chunk) {
    chunk.triangles.clear();
    chunk.bins.clear();
    chunk.counters = FrameCounters{};
    FrameCounters& cnt = chunk.counters;
    const int width = settings.width, height = settings.height;
    uint32_t instance = uint32_t(std::upper_bound(instance_first_triangle.begin(), instance_first_triangle.end(),
                                                  chunk.first_triangle) -
                                 instance_first_triangle.begin()) -
                        1;
    std::array<ClipVertex, kMaxClipVertices> poly;
    for (uint32_t g = chunk.first_triangle; g < chunk.first_triangle + chunk.triangle_count; ++g) {
        while (g >= instance_first_triangle[instance + 1]) ++instance;
        const Mesh& mesh = scene.meshes[scene.instances[instance].mesh];
        const Material& material = scene.materials[mesh.material];
        uint32_t t = g - instance_first_triangle[instance];
        const InstanceVertices& iv = vertices[instance];
        const uint32_t i0 = mesh.indices[3 * t], i1 = mesh.indices[3 * t + 1], i2 = mesh.indices[3 * t + 2];
        ++cnt.triangles_in;
        const uint16_t o0 = iv.outcode[i0], o1 = iv.outcode[i1], o2 = iv.outcode[i2];
        if ((o0 | o1 | o2) & kOutNonFinite) {
            ++cnt.triangles_nonfinite;
            continue;
        }
        if (o0 & o1 & o2 & kFrustumBits) {  // all three outside one frustum plane
            ++cnt.triangles_culled;
            continue;
        }
        const CullMode cull = material.double_sided ? CullMode::None : CullMode::Back;
        auto bin = [&](BinnedTriangle& bt) {
            bt.instance = instance;
            bt.mesh_triangle = t;
            uint32_t index = uint32_t(&bt - chunk.triangles.data());
            ++cnt.triangles_setup;
            int tx0 = bt.setup.min_x / kTileSize, tx1 = bt.setup.max_x / kTileSize;
            int ty0 = bt.setup.min_y / kTileSize, ty1 = bt.setup.max_y / kTileSize;
            for (int ty = ty0; ty <= ty1; ++ty)
                for (int tx = tx0; tx <= tx1; ++tx) chunk.bins.emplace_back(uint32_t(ty * tiles_x + tx), index);
        };
        if (!((o0 | o1 | o2) & kClipBits)) {
            BinnedTriangle& bt = chunk.triangles.emplace_back();
            if (setup_projected_triangle(iv.screen[i0], iv.screen[i1], iv.screen[i2], width, height, cull, g,
                                         bt.setup)) {
                bin(bt);
            } else {
                chunk.triangles.pop_back();
                ++cnt.triangles_culled;
            }
            continue;
        }
        std::array<glm::vec4, 3> clip = {iv.clip[i0], iv.clip[i1], iv.clip[i2]};
        double extent = 0.0, depth = 0.0;
        for (const glm::vec4& c : clip) {
            extent = std::max({extent, std::fabs(double(c.x)), std::fabs(double(c.y))});
            depth = std::max(depth, std::fabs(double(c.w)));
        }
        if (!(extent <= kMaxClipRatio * depth)) {
            ++cnt.triangles_out_of_range;
            continue;
        }
        ++cnt.triangles_clipped;
        int count = clip_triangle(clip, guard_x, guard_y, poly);
        bool any = false;
        for (int i = 1; i + 1 < count; ++i) {
            BinnedTriangle& bt = chunk.triangles.emplace_back();
            if (setup_triangle(poly[0], poly[i], poly[i + 1], width, height, cull, g, bt.setup)) {
                bin(bt);
                any = true;
            } else {
                chunk.triangles.pop_back();
            }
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
    tile_fill.assign(tile_offsets.begin(), tile_offsets.end() - 1);
    for (const Chunk& c : chunks)  // chunk order, then triangle order: submission order per tile
        for (const auto& [tile, index] : c.bins) tile_triangles[tile_fill[tile]++] = &c.triangles[index].setup;
}

void Renderer::Impl::tile_stage(int tile, Frame& frame) {
    TileScratch& s = scratch.local();
    const bool simd = settings.kernels == KernelPath::Simd;
    const int tx = tile % tiles_x, ty = tile / tiles_x;
    TileRegion region{tx * kTileSize, ty * kTileSize, 0, 0};
    region.width = std::min(kTileSize, settings.width - region.x0);
    region.height = std::min(kTileSize, settings.height - region.y0);
    const uint32_t begin = tile_offsets[tile], count = tile_offsets[tile + 1] - begin;
    const SetupTriangle* const* bin = tile_triangles.data() + begin;  // data(): the list may be empty

    // Visibility: depth (far plane) and triangle ids, then every binned triangle.
    auto start = Clock::now();
    std::fill_n(s.depth, kTilePixels, 1.0f);
    std::fill_n(s.ids, kTilePixels, kNoTriangle);
    RasterCounts rc;
    const bool profile = settings.profile;
    if (profile) {
        std::fill_n(s.block_triangles, kBlocksPerTile * kBlocksPerTile, 0u);
        std::fill_n(s.block_covered, kBlocksPerTile * kBlocksPerTile, 0u);
        rc.block_triangles = s.block_triangles;
        rc.block_covered = s.block_covered;
    }
    if (simd)
        raster_triangles_simd(bin, count, region, s.depth, s.ids, rc);
    else
        for (uint32_t k = 0; k < count; ++k) raster_triangle_reference(*bin[k], k, region, s.depth, s.ids, rc);
    s.counters.tiles_touched += count > 0;
    s.counters.blocks_touched += rc.blocks;
    s.counters.covered_pixels += rc.covered;
    s.seen.assign(count, 0);
    for (int p = 0; p < kTilePixels; ++p)
        if (s.ids[p] != kNoTriangle) s.seen[s.ids[p]] = 1;
    const double raster_ms = ms_since(start);
    s.raster_ms += raster_ms;
    if (profile) profile_tile_raster(s, region, raster_ms, frame);

    // Gather the visible pixels of each triangle that owns some, batched per material.
    GatherCounts gc;
    if (profile) {
        std::fill_n(s.block_helpers, kBlocksPerTile * kBlocksPerTile, 0u);
        gc.block_helpers = s.block_helpers;
    }
    const auto gather_start = Clock::now();
    const double flushed_before = s.shade_ms + s.write_ms;
    GatherBatch& batch = *s.batch;
    batch.count = 0;
    s.batch_material = -1;
    s.batch_probe = -1;
    for (uint32_t k = 0; k < count; ++k) {
        if (!s.seen[k]) continue;
        const BinnedTriangle& bt = binned(bin[k]);
        const InstanceVertices& iv = vertices[bt.instance];
        if (iv.material != s.batch_material || iv.probe != s.batch_probe ||
            batch.count + bounds_pixels_in_tile(bt.setup, region) > GatherBatch::kCapacity) {
            flush_batch(s, region, frame);
            s.batch_material = iv.material;
            s.batch_probe = iv.probe;
        }
        GatherTriangle g;
        g.setup = &bt.setup;
        const uint32_t* idx = iv.indices + 3 * size_t(bt.mesh_triangle);
        for (int v = 0; v < 3; ++v) g.vertex[v] = &iv.gather[idx[v]];
        g.normal_sign = bt.setup.back_facing ? -1.0f : 1.0f;  // glTF: back faces use -n
        g.camera[0] = camera_position.x, g.camera[1] = camera_position.y, g.camera[2] = camera_position.z;
        g.has_static = iv.has_static;
        g.derivatives = iv.derivatives;
        g.needs_uv = iv.needs_uv;
        g.needs_position = iv.needs_position;
        if (simd)
            gather_triangle_simd(g, k, region, s.ids, batch, gc);
        else
            gather_triangle_reference(g, k, region, s.ids, batch, gc);
    }
    flush_batch(s, region, frame);
    // Flushes inside the loop are shading and writing time, timed there.
    const double gather_ms = ms_since(gather_start) - (s.shade_ms + s.write_ms - flushed_before);
    s.gather_ms += gather_ms;
    s.counters.helper_pixels += gc.helpers;
    if (profile) {
        // Gather time spread over the tile's visible pixels.
        uint32_t visible = 0;
        for (int p = 0; p < kTilePixels; ++p) visible += s.ids[p] != kNoTriangle;
        const float ns = visible ? float(gather_ms * 1e6 / visible) : 0.0f;
        for (int b = 0; b < kBlocksPerTile * kBlocksPerTile; ++b) {
            const int bx = b % kBlocksPerTile, by = b / kBlocksPerTile;
            if (bx * kBlockSize >= region.width || by * kBlockSize >= region.height) continue;
            uint32_t owned = 0;
            for (int p = 0; p < 64; ++p) owned += s.ids[b * 64 + p] != kNoTriangle;
            BlockCost& cost = frame.profile.blocks[size_t((region.y0 >> 3) + by) * frame.profile.blocks_x + (region.x0 >> 3) + bx];
            cost.helper += s.block_helpers[b];
            cost.time_ns += ns * float(owned);
        }
        if (visible == 0) spread_over_tile(region, gather_ms, frame);
    }

    // The tile's colours into the framebuffer, and where nothing was drawn the flat ambient
    // colour: one pass over the tile's rows.
    auto w_start = Clock::now();
    const float background[3] = {lighting.ambient_radiance.r, lighting.ambient_radiance.g,
                                 lighting.ambient_radiance.b};
    if (simd)
        resolve_tile_simd(region, s.ids, s.color_r, s.color_g, s.color_b, background, frame.rgb.data(), settings.width);
    else
        resolve_tile_reference(region, s.ids, s.color_r, s.color_g, s.color_b, background, frame.rgb.data(),
                               settings.width);
    s.counters.framebuffer_bytes += uint64_t(region.width) * region.height * 3 * sizeof(float);
    const double resolve_ms = ms_since(w_start);
    s.write_ms += resolve_ms;
    if (profile) spread_over_tile(region, resolve_ms, frame);
}

void Renderer::Impl::profile_tile_raster(TileScratch& s, const TileRegion& region, double raster_ms,
                                         Frame& frame) const {
    // The tile's raster time spread over its blocks in proportion to the triangles whose
    // bounds each block lies in (the unit of the rasterizer's block work).
    uint64_t total = 0;
    for (int b = 0; b < kBlocksPerTile * kBlocksPerTile; ++b) total += s.block_triangles[b];
    const double ns_per_triangle = total ? raster_ms * 1e6 / double(total) : 0.0;
    for (int b = 0; b < kBlocksPerTile * kBlocksPerTile; ++b) {
        const int bx = b % kBlocksPerTile, by = b / kBlocksPerTile;
        if (bx * kBlockSize >= region.width || by * kBlockSize >= region.height) continue;
        BlockCost& cost = frame.profile.blocks[size_t((region.y0 >> 3) + by) * frame.profile.blocks_x + (region.x0 >> 3) + bx];
        cost.triangles += s.block_triangles[b];
        cost.covered += s.block_covered[b];
        cost.time_ns += float(ns_per_triangle * s.block_triangles[b]);
    }
    if (total == 0) spread_over_tile(region, raster_ms, frame);
}

void Renderer::Impl::spread_over_tile(const TileRegion& region, double ms, Frame& frame) const {
    // Work with no pixel or triangle to charge (clearing an empty tile): evenly over its blocks.
    const int bw = (region.width + kBlockSize - 1) / kBlockSize, bh = (region.height + kBlockSize - 1) / kBlockSize;
    const float ns = float(ms * 1e6 / double(bw * bh));
    for (int by = 0; by < bh; ++by)
        for (int bx = 0; bx < bw; ++bx)
            frame.profile.blocks[size_t((region.y0 >> 3) + by) * frame.profile.blocks_x + (region.x0 >> 3) + bx].time_ns += ns;
}

void Renderer::Impl::flush_batch(TileScratch& s, const TileRegion& region, Frame& frame) {
    GatherBatch& b = *s.batch;
    const uint32_t n = b.count;
    if (n == 0 || s.batch_material < 0) {
        b.count = 0;
        return;
    }
    const bool simd = settings.kernels == KernelPath::Simd;
    const bool profile = settings.profile;
    const auto start = Clock::now();
    auto lap = start;
    auto split = [&lap](double& into) {  // profiled frames: time since the last split
        const auto now = Clock::now();
        into += std::chrono::duration<double, std::milli>(now - lap).count();
        lap = now;
    };
    TileScratch::Shade& sh = *s.shade;
    TileScratch::Extra& ex = *s.extra;
    const Material& mat = scene.materials[s.batch_material];
    if (mat.base_color.texture >= 0) {
        std::fill_n(sh.br, n, mat.base_color_factor.r);
        std::fill_n(sh.bg, n, mat.base_color_factor.g);
        std::fill_n(sh.bb, n, mat.base_color_factor.b);
        sample_texture_batch(scene.textures[mat.base_color.texture], mat.base_color, n, b.u, b.v, b.dudx, b.dvdx,
                             b.dudy, b.dvdy, sh.br, sh.bg, sh.bb);
        s.counters.texel_fetches += uint64_t(n) * (mat.base_color.nearest ? 1 : 8);  // trilinear: 2 x 4
        sh.filled_material = -1;
    } else if (sh.filled_material != s.batch_material || sh.filled_count < n) {
        // An untextured base colour is one constant: the planes keep it from the last batch of
        // the same material (most tiles hold one), filling only what that batch did not.
        const uint32_t from = sh.filled_material == s.batch_material ? sh.filled_count : 0;
        std::fill(sh.br + from, sh.br + n, mat.base_color_factor.r);
        std::fill(sh.bg + from, sh.bg + n, mat.base_color_factor.g);
        std::fill(sh.bb + from, sh.bb + n, mat.base_color_factor.b);
        sh.filled_material = s.batch_material;
        sh.filled_count = n;
    }
    if (profile) split(s.texture_ms);
    ShadeInputs in;
    in.count = n;
    in.u = b.u, in.v = b.v;
    in.px = b.px, in.py = b.py, in.pz = b.pz;
    in.nx = b.nx, in.ny = b.ny, in.nz = b.nz;
    in.vx = b.vx, in.vy = b.vy, in.vz = b.vz;
    in.br = sh.br, in.bg = sh.bg, in.bb = sh.bb;
    ShadeOutputs out{sh.r, sh.g, sh.b, sh.mask};
    const int probe = s.batch_probe;
    if (probe >= 0) {
        out.cr = ex.cr, out.cg = ex.cg, out.cb = ex.cb;
        out.roughness = ex.roughness, out.specular = ex.specular;
    }
    const AnalyticLighting& light = probe >= 0 ? direct_lighting : lighting;
    in.quality = settings.quality;
    const bool filter = settings.quality.mask_filter && mat.wet;
    if (filter) in.dudx = b.dudx, in.dvdx = b.dvdx, in.dudy = b.dudy, in.dvdy = b.dvdy;
    if (mat.wet) {
        const WetParams& params = mat.wet_params;
        const WetFrame& wf = wet_frames[s.batch_material];
        const uint64_t noise_per_point =
            uint64_t(params.mask_octaves) * (filter ? 3 : 1) + (settings.static_per_vertex ? 1 : 2);
        if (settings.static_per_vertex) {
            // The static term from the vertices: D and the moving term per pixel, then w and M.
            if (simd)
                mask_D_batch_simd(params, b.u, b.v, ex.D, n);
            else
                for (uint32_t k = 0; k < n; ++k) ex.D[k] = mask_D(params, glm::vec2(b.u[k], b.v[k]));
            if (profile) split(s.mask_noise_ms);
            if (simd)
                moving_term_batch_simd(params, wf, b.px, b.py, b.pz, ex.w, n);
            else
                for (uint32_t k = 0; k < n; ++k) ex.w[k] = moving_term(params, wf, glm::vec3(b.px[k], b.py[k], b.pz[k]));
            for (uint32_t k = 0; k < n; ++k) {
                const float w = mask_threshold(wf.time, ex.w[k], b.st[k]);
                ex.M[k] = filter ? mask_M_filtered(params, glm::vec2(b.u[k], b.v[k]), glm::vec2(b.dudx[k], b.dvdx[k]),
                                                   glm::vec2(b.dudy[k], b.dvdy[k]), w)
                                 : mask_M(ex.D[k], w);
            }
            if (profile) split(s.threshold_noise_ms);
            in.mask = ex.M;
        } else if (settings.wet_shading_rate == 2) {
            // The mask once per 2x2 quad: gather each quad's first pixel, evaluate there, share.
            const uint32_t stamp = ++s.stamp;
            uint32_t quads = 0;
            for (uint32_t k = 0; k < n; ++k) {
                const uint32_t p = b.pixel[k];
                const int block = int(p >> 6), lx = (block % kBlocksPerTile) * kBlockSize + int(p & 7),
                          ly = (block / kBlocksPerTile) * kBlockSize + int((p >> 3) & 7);
                const int q = (ly >> 1) * (kTileSize / 2) + (lx >> 1);
                if (s.quad_stamp[q] != stamp) {
                    s.quad_stamp[q] = stamp;
                    s.quad_entry[q] = uint16_t(quads);
                    ex.qu[quads] = b.u[k], ex.qv[quads] = b.v[k];
                    ex.qpx[quads] = b.px[k], ex.qpy[quads] = b.py[k], ex.qpz[quads] = b.pz[k];
                    if (filter) {
                        ex.qdudx[quads] = b.dudx[k], ex.qdvdx[quads] = b.dvdx[k];
                        ex.qdudy[quads] = b.dudy[k], ex.qdvdy[quads] = b.dvdy[k];
                    }
                    ++quads;
                }
                ex.quad_of[k] = s.quad_entry[q];
            }
            const auto mask_start = Clock::now();
            if (filter && simd)
                mask_M_filtered_batch_simd(params, wf, ex.qu, ex.qv, ex.qdudx, ex.qdvdx, ex.qdudy, ex.qdvdy, ex.qpx,
                                      ex.qpy, ex.qpz, ex.qM, quads);
            else if (simd)
                mask_M_batch_simd(params, wf, ex.qu, ex.qv, ex.qpx, ex.qpy, ex.qpz, ex.qM, quads);
            else
                for (uint32_t k = 0; k < quads; ++k) {
                    const glm::vec3 p(ex.qpx[k], ex.qpy[k], ex.qpz[k]);
                    const glm::vec2 uv(ex.qu[k], ex.qv[k]);
                    const float w = mask_threshold(wf.time, moving_term(params, wf, p), static_term(params, p));
                    ex.qM[k] = filter ? mask_M_filtered(params, uv, glm::vec2(ex.qdudx[k], ex.qdvdx[k]),
                                                        glm::vec2(ex.qdudy[k], ex.qdvdy[k]), w)
                                      : mask_M(mask_D(params, uv), w);
                }
            for (uint32_t k = 0; k < n; ++k) ex.M[k] = ex.qM[ex.quad_of[k]];
            in.mask = ex.M;
            if (profile) {
                // One fused mask kernel here: charged to the mask noise stage.
                s.mask_noise_ms += ms_since(mask_start);
                lap = Clock::now();
            }
            s.counters.noise_evaluations += uint64_t(quads) * noise_per_point;
        } else if (profile && filter) {
            // The filtered mask is one fused kernel (three D evaluations and the threshold):
            // charged to the mask noise stage.
            if (simd)
                mask_M_filtered_batch_simd(params, wf, b.u, b.v, b.dudx, b.dvdx, b.dudy, b.dvdy, b.px, b.py, b.pz, ex.M, n);
            else
                for (uint32_t k = 0; k < n; ++k) {
                    const glm::vec3 p(b.px[k], b.py[k], b.pz[k]);
                    const float w = mask_threshold(wf.time, moving_term(params, wf, p), static_term(params, p));
                    ex.M[k] = mask_M_filtered(params, glm::vec2(b.u[k], b.v[k]), glm::vec2(b.dudx[k], b.dvdx[k]),
                                              glm::vec2(b.dudy[k], b.dvdy[k]), w);
                }
            split(s.mask_noise_ms);
            in.mask = ex.M;
        } else if (profile) {
            // The mask's two noise stages timed apart, then the BRDF from the given M.
            if (simd) {
                mask_D_batch_simd(params, b.u, b.v, ex.D, n);
                split(s.mask_noise_ms);
                mask_threshold_batch_simd(params, wf, b.px, b.py, b.pz, ex.w, n);
            } else {
                for (uint32_t k = 0; k < n; ++k) ex.D[k] = mask_D(params, glm::vec2(b.u[k], b.v[k]));
                split(s.mask_noise_ms);
                for (uint32_t k = 0; k < n; ++k) {
                    const glm::vec3 p(b.px[k], b.py[k], b.pz[k]);
                    ex.w[k] = mask_threshold(wf.time, moving_term(params, wf, p), static_term(params, p));
                }
            }
            for (uint32_t k = 0; k < n; ++k) ex.M[k] = mask_M(ex.D[k], ex.w[k]);
            split(s.threshold_noise_ms);
            in.mask = ex.M;
        }
        if (simd)
            shade_wet_batch_simd(params, wf, light, in, out);
        else
            shade_wet_batch_reference(params, wf, light, in, out);
        s.counters.wet_material_pixels += n;
        if (settings.wet_shading_rate == 1) s.counters.noise_evaluations += uint64_t(n) * noise_per_point;
        for (uint32_t k = 0; k < n; ++k) s.counters.wet_pixels += sh.mask[k] > 0.0f;
    } else {
        DryParams dry{mat.roughness, mat.specular, 1.0f, 1.0f};
        if (simd)
            shade_dry_batch_simd(dry, light, in, out);
        else
            shade_dry_batch_reference(dry, light, in, out);
    }
    if (profile) split(s.brdf_ms);
    if (probe >= 0) {
        // World positions back from the view vectors (v = camera - p).
        for (uint32_t k = 0; k < n; ++k) {
            ex.wx[k] = camera_position.x - b.vx[k];
            ex.wy[k] = camera_position.y - b.vy[k];
            ex.wz[k] = camera_position.z - b.vz[k];
        }
        ProbeInputs pin;
        pin.count = n;
        pin.wx = ex.wx, pin.wy = ex.wy, pin.wz = ex.wz;
        pin.nx = b.nx, pin.ny = b.ny, pin.nz = b.nz;
        pin.vx = b.vx, pin.vy = b.vy, pin.vz = b.vz;
        pin.cr = ex.cr, pin.cg = ex.cg, pin.cb = ex.cb;
        pin.roughness = ex.roughness, pin.specular = ex.specular;
        pin.k_d = mat.wet ? mat.wet_params.k_d : 1.0f;
        pin.k_s = mat.wet ? mat.wet_params.k_s : 1.0f;
        if (simd)
            probe_lighting_batch_simd(probes[probe], pin, sh.r, sh.g, sh.b);
        else
            probe_lighting_batch_reference(probes[probe], pin, sh.r, sh.g, sh.b);
        s.counters.probe_pixels += n;
        // Trilinear cube sample (8 texels) plus the split-sum table's bilinear lookup (4).
        s.counters.texel_fetches += uint64_t(n) * (probes[probe].env_brdf == EnvBrdfMode::SplitSum ? 12 : 8);
        if (profile) split(s.probe_ms);
    }
    s.counters.shaded_pixels += n;
    const double shade_ms = ms_since(start);
    s.shade_ms += shade_ms;

    auto w_start = Clock::now();
    if (settings.mode == ShadingMode::WetMask) {
        for (uint32_t k = 0; k < n; ++k) {
            const uint32_t p = b.pixel[k];
            const float m = mat.wet ? sh.mask[k] : 0.0f;
            s.color_r[p] = m > 0.0f ? 1.0f : 0.0f;
            s.color_g[p] = m;
            s.color_b[p] = 0.0f;
        }
    } else {
        for (uint32_t k = 0; k < n; ++k) {
            const uint32_t p = b.pixel[k];
            s.color_r[p] = sh.r[k];
            s.color_g[p] = sh.g[k];
            s.color_b[p] = sh.b[k];
        }
    }
    const double write_ms = ms_since(w_start);
    s.write_ms += write_ms;
    if (profile) {
        // The batch's shading and writing time, split evenly over its pixels.
        const float ns = float((shade_ms + write_ms) * 1e6 / double(n));
        for (uint32_t k = 0; k < n; ++k) {
            const uint32_t p = b.pixel[k];
            const int block = int(p >> 6);
            BlockCost& cost = frame.profile.blocks[size_t((region.y0 >> 3) + block / kBlocksPerTile) * frame.profile.blocks_x +
                                                   (region.x0 >> 3) + block % kBlocksPerTile];
            cost.time_ns += ns;
            ++cost.shaded;
            cost.wet += mat.wet && sh.mask[k] > 0.0f;
        }
    }
    b.count = 0;
}

void Renderer::render(const RenderSettings& settings, Frame& frame) {
    validate_settings(settings);
    Impl& im = *impl_;
    auto frame_start = Clock::now();
    int threads = settings.threads > 0 ? settings.threads : tbb::info::default_concurrency();
    if (!im.arena || im.arena_threads != threads) {
        // TBB caps workers at the core count unless told otherwise; a user asking for more
        // threads (oversubscription, or the determinism tests) gets them. Kept for the
        // renderer's life: changing the limit every frame would churn TBB's worker pool.
        im.allow_threads.reset();
        if (threads > tbb::info::default_concurrency())
            im.allow_threads =
                std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism, size_t(threads));
        im.arena = std::make_unique<tbb::task_arena>(threads);
        im.arena_threads = threads;
    }
    im.settings = settings;
    frame.width = settings.width;
    frame.height = settings.height;
    frame.exposure = im.scene.exposure;
    frame.rgb.resize(size_t(settings.width) * settings.height * 3);
    im.prepare_frame();
    for (TileScratch& s : im.scratch) {
        s.counters = FrameCounters{};
        s.shade->filled_material = -1;  // the scene's materials may have changed between frames
        s.raster_ms = s.gather_ms = s.shade_ms = s.write_ms = 0;
        s.texture_ms = s.mask_noise_ms = s.threshold_noise_ms = s.brdf_ms = s.probe_ms = 0;
    }
    FrameProfile& prof = frame.profile;
    prof = FrameProfile{};
    if (settings.profile) {
        prof.blocks_x = (settings.width + kBlockSize - 1) / kBlockSize;
        prof.blocks_y = (settings.height + kBlockSize - 1) / kBlockSize;
        prof.blocks.assign(size_t(prof.blocks_x) * prof.blocks_y, BlockCost{});
    }
    FrameTimings& tm = frame.timings;
    tm = FrameTimings{};
    im.arena->execute([&] {
        auto t = Clock::now();
        im.vertex_stage();
        tm.vertex_ms = ms_since(t);
        t = Clock::now();
        tbb::parallel_for(size_t(0), im.chunks.size(), [&](size_t c) { im.triangle_stage(im.chunks[c]); });
        tm.setup_bin_ms = ms_since(t);
        t = Clock::now();
        im.merge_bins();
        tm.merge_ms = ms_since(t);
        t = Clock::now();
        tbb::parallel_for(0, im.tiles_x * im.tiles_y, [&](int tile) { im.tile_stage(tile, frame); });
        tm.tiles_ms = ms_since(t);
    });
    FrameCounters total;
    auto add = [&total](const FrameCounters& c) {
        total.triangles_in += c.triangles_in;
        total.triangles_nonfinite += c.triangles_nonfinite;
        total.triangles_culled += c.triangles_culled;
        total.triangles_clipped += c.triangles_clipped;
        total.triangles_out_of_range += c.triangles_out_of_range;
        total.triangles_setup += c.triangles_setup;
        total.tiles_touched += c.tiles_touched;
        total.blocks_touched += c.blocks_touched;
        total.covered_pixels += c.covered_pixels;
        total.shaded_pixels += c.shaded_pixels;
        total.helper_pixels += c.helper_pixels;
        total.wet_material_pixels += c.wet_material_pixels;
        total.wet_pixels += c.wet_pixels;
        total.probe_pixels += c.probe_pixels;
        total.noise_evaluations += c.noise_evaluations;
        total.texel_fetches += c.texel_fetches;
        total.framebuffer_bytes += c.framebuffer_bytes;
    };
    for (const Chunk& c : im.chunks) {
        add(c.counters);
        total.bin_entries += c.bins.size();
    }
    for (const TileScratch& s : im.scratch) {
        add(s.counters);
        tm.raster_thread_ms += s.raster_ms;
        tm.gather_thread_ms += s.gather_ms;
        tm.shade_thread_ms += s.shade_ms;
        tm.write_thread_ms += s.write_ms;
        prof.texture_ms += s.texture_ms;
        prof.mask_noise_ms += s.mask_noise_ms;
        prof.threshold_noise_ms += s.threshold_noise_ms;
        prof.brdf_ms += s.brdf_ms;
        prof.probe_ms += s.probe_ms;
    }
    for (const InstanceVertices& v : im.vertices) total.noise_evaluations += v.has_static ? v.gather.size() : 0;
    frame.counters = total;
    tm.total_ms = ms_since(frame_start);
}

}  // namespace wc
