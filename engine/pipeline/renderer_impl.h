// The renderer's insides, shared by the files of its stages: renderer.cpp (the frame),
// front_end.cpp (vertex stage, triangle setup and binning, merge), tile_stage.cpp (raster,
// gather, resolve per tile), batch_shading.cpp (one shading batch) and block_costs.cpp (the
// profile's per-block charges). README "Pipeline" describes the stages.
#pragma once

#include "engine/core/parallel.h"
#include "engine/pipeline/renderer.h"
#include "engine/raster/raster.h"
#include "engine/raster/setup_kernels.h"
#include "engine/raster/tile_kernels.h"
#include "wetcloth/material/probe.h"
#include "wetcloth/material/shade.h"
#include "wetcloth/material/wet_mask.h"

#include <array>
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <type_traits>
#include <utility>
#include <vector>

namespace wc {

namespace pipeline_detail {

// Source triangles are processed in chunks of this many; each chunk owns its setup output and
// bin entries, which are merged in chunk order so binning does not depend on scheduling.
inline constexpr uint32_t kTrianglesPerChunk = 2048;

using Clock = std::chrono::steady_clock;
inline double ms_since(Clock::time_point start) {
    return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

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

// Aligned to whole cache lines for the streaming stores of the front end (stream_records_simd).
struct alignas(kRecordAlign) BinnedTriangle {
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
static_assert(sizeof(BinnedTriangle) % kRecordAlign == 0);
inline const BinnedTriangle& binned(const SetupTriangle* setup) {
    return *reinterpret_cast<const BinnedTriangle*>(setup);
}

struct Chunk {
    uint32_t first_triangle = 0, triangle_count = 0;
    std::vector<BinnedTriangle> triangles;
    std::vector<std::pair<uint32_t, uint32_t>> bins;  // (tile, index in triangles), triangle order
    // Per tile: the chunk's bin entries there (triangle stage), then its first slot in the tile's
    // list (merge_bins).
    std::vector<uint32_t> tile_start;
    FrameCounters counters;
};

// Per-thread scratch of the tile stage, sized once for a full tile.
struct TileScratch {
    alignas(64) float depth[kTilePixels];
    alignas(64) uint32_t ids[kTilePixels];  // index into the tile's bin list, or kNoTriangle
    // The tile's shaded colours (block-major, as ids): batches land here, and one pass per tile
    // writes them and the background into the framebuffer's rows.
    alignas(64) float color_r[kTilePixels], color_g[kTilePixels], color_b[kTilePixels];
    // The packed 8-bit path (Renderer::Impl::packed_tile): batches land as 8-bit sRGB words
    // instead, and the colour planes are not used.
    alignas(64) uint32_t words[kTilePixels];
    bool packed = false;
    std::vector<uint8_t> seen;  // per bin entry: owns at least one visible pixel (and a spare last one)
    std::unique_ptr<GatherBatch> batch = std::make_unique<GatherBatch>();
    int batch_material = -1;
    // Shading inputs and outputs beside the gathered attributes.
    struct Shade {
        alignas(64) float br[GatherBatch::kCapacity + GatherBatch::kPad],
            bg[GatherBatch::kCapacity + GatherBatch::kPad], bb[GatherBatch::kCapacity + GatherBatch::kPad];
        alignas(64) float r[GatherBatch::kCapacity + GatherBatch::kPad], g[GatherBatch::kCapacity + GatherBatch::kPad],
            b[GatherBatch::kCapacity + GatherBatch::kPad], mask[GatherBatch::kCapacity + GatherBatch::kPad];
        alignas(64) uint32_t words[GatherBatch::kCapacity];  // r, g, b encoded (the packed path)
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
    RainTileCounts rain;
    double raster_ms = 0, gather_ms = 0, shade_ms = 0, write_ms = 0, rain_ms = 0;
    double profile_ms = 0;  // the profile's own per-block charges (FrameTimings::profile_thread_ms)
    double texture_ms = 0, mask_noise_ms = 0, threshold_noise_ms = 0, brdf_ms = 0, probe_ms = 0;
};

// The per-pixel kernels of one kernel path (RenderSettings::kernels), one signature per kernel:
// chosen once per frame, called once per batch. The mask kernels are what a batch runs when the
// mask is evaluated apart from the BRDF (profiling, the quad rate, the static term per vertex).
struct ShadeKernels {
    void (*mask_D)(const WetParams&, const float* u, const float* v, float* out, size_t n);
    void (*moving_term)(const WetParams&, const WetFrame&, const float* px, const float* py, const float* pz,
                        float* out, size_t n);
    void (*mask_threshold)(const WetParams&, const WetFrame&, const float* px, const float* py, const float* pz,
                           float* out, size_t n);
    void (*mask_M)(const WetParams&, const WetFrame&, const float* u, const float* v, const float* px, const float* py,
                   const float* pz, float* out, size_t n);
    void (*mask_M_filtered)(const WetParams&, const WetFrame&, const float* u, const float* v, const float* dudx,
                            const float* dvdx, const float* dudy, const float* dvdy, const float* px, const float* py,
                            const float* pz, float* out, size_t n);
    void (*shade_wet)(const WetParams&, const WetFrame&, const AnalyticLighting&, const ShadeInputs&,
                      const ShadeOutputs&);
    void (*shade_dry)(const DryParams&, const AnalyticLighting&, const ShadeInputs&, const ShadeOutputs&);
    void (*probe_lighting)(const ProbeView&, const ProbeInputs&, float* r, float* g, float* b);
};
const ShadeKernels& shade_kernels(KernelPath path);  // batch_shading.cpp

// Profiled frames (RenderSettings::profile): charges the time since the last split to one part
// of the shading stage. Reads no clock when off.
struct SplitTimer {
    bool on;
    Clock::time_point lap;
    explicit SplitTimer(bool profile, Clock::time_point start) : on(profile), lap(start) {}
    void split(double& into) {
        if (!on) return;
        const auto now = Clock::now();
        into += std::chrono::duration<double, std::milli>(now - lap).count();
        lap = now;
    }
    void skip() {  // the time since the last split is charged to no part
        if (on) lap = Clock::now();
    }
};

// How a wet batch's mask M is evaluated (Renderer::Impl::mask_path).
enum class MaskPath {
    Fused,            // inside the wet shading kernel
    StaticPerVertex,  // D and the moving term per pixel, the static term from the vertices
    PerQuad,          // once per 2x2 quad (wet shading rate 2), shared by the quad's pixels
    Profiled,         // profiled: D and w_P(t) timed apart (the filtered mask: its fused kernel, timed)
};

}  // namespace pipeline_detail

struct Renderer::Impl {
    using InstanceVertices = pipeline_detail::InstanceVertices;
    using Chunk = pipeline_detail::Chunk;
    using TileScratch = pipeline_detail::TileScratch;
    using ShadeKernels = pipeline_detail::ShadeKernels;
    using SplitTimer = pipeline_detail::SplitTimer;
    using MaskPath = pipeline_detail::MaskPath;

    // The tile stage's kernels of one kernel path, chosen once per frame. The gather is a
    // member instantiated per kernel, so the per-triangle call inside it is direct.
    struct TileKernels {
        void (*raster_triangles)(const SetupTriangle* const* tris, uint32_t count, const TileRegion& tile, float* depth,
                                 uint32_t* ids, RasterCounts& counts);
        void (*mark_visible)(const uint32_t* ids, uint32_t count, uint8_t* seen);
        GatherTriangleFn (*gather_triangle)();  // the per-triangle gather
        void (*resolve_tile)(const TileRegion& tile, const uint32_t* ids, const float* r, const float* g,
                             const float* b, const float background[3], float* frame_rgb, int frame_width);
        void (*resolve_tile_srgb8)(const TileRegion& tile, const uint32_t* ids, const float* r, const float* g,
                                   const float* b, const float background[3], float scale, uint8_t* frame_srgb8,
                                   int frame_width);
        void (*encode_srgb8_words)(const float* r, const float* g, const float* b, float scale, uint32_t n,
                                   uint32_t* out);
        void (*resolve_tile_packed)(const TileRegion& tile, const uint32_t* ids, const uint32_t* words,
                                    uint32_t background, uint8_t* frame_srgb8, int frame_width);
    };
    static const TileKernels& tile_kernels(KernelPath path);  // tile_stage.cpp

    const Scene& scene;
    std::vector<InstanceVertices> vertices;
    std::vector<uint32_t> instance_first_triangle;  // prefix sum of triangle counts
    uint32_t triangle_count = 0;
    std::vector<Chunk> chunks;
    std::vector<uint32_t> tile_offsets;
    std::vector<const SetupTriangle*> tile_triangles;  // per tile, submission order
    PerThread<TileScratch> scratch;
    std::unique_ptr<ThreadArena> arena;
    std::vector<ProbeView> probes;
    std::vector<int> instance_probe;  // per instance, or empty
    // The frame's rain: its streaks, binned per tile (offsets tiles + 1 into the list), the
    // streaks' radiance, and what it did.
    RainStreaks rain;
    std::vector<uint32_t> rain_tile_offsets, rain_tile_list;
    float rain_color[3] = {0, 0, 0};
    RainStats rain_stats;

    // Per-frame constants.
    RenderSettings settings;
    glm::mat4 view_proj{1.0f};
    glm::vec3 camera_position{0.0f};
    float proj_y = 1.0f, zfar = 0.0f;  // the projection's 1 / tan(yfov / 2), far plane (0: infinite)
    AnalyticLighting lighting;
    AnalyticLighting direct_lighting;  // probe batches: the probe's irradiance replaces L_a
    std::vector<WetFrame> wet_frames;  // per material
    int tiles_x = 0, tiles_y = 0;
    float guard_x = 1.0f, guard_y = 1.0f;
    const ShadeKernels* shade = nullptr;  // settings.kernels' shading kernels
    const TileKernels* tile = nullptr;    // and its tile kernels

    explicit Impl(const Scene& s);

    // The frame (renderer.cpp).
    void use_threads(int threads);
    void prepare_frame();
    void begin_frame(Frame& frame);
    void run_stages(Frame& frame);
    void sum_frame(Frame& frame);

    // Front end (front_end.cpp).
    void vertex_stage();
    void transform_vertices(size_t instance, size_t begin, size_t end);
    struct TriangleGroup;
    void classify_triangles(Chunk& chunk, uint32_t first, uint32_t& instance, TriangleGroup& group);
    void triangle_stage(Chunk& chunk);
    void clip_and_bin(Chunk& chunk, const std::array<glm::vec4, 3>& clip, CullMode cull, uint32_t source,
                      uint32_t instance, uint32_t mesh_triangle);
    void merge_bins(FrameTimings& tm);
    void rain_stage();  // the frame's streaks, binned to tiles (renderer.cpp)

    // Tile stage (tile_stage.cpp).
    void tile_stage(int tile, Frame& frame);
    bool packed_tile(int tile_index) const;
    void raster_tile(TileScratch& s, const TileRegion& region, const SetupTriangle* const* bin, uint32_t count,
                     Frame& frame);
    void gather_tile(TileScratch& s, const TileRegion& region, const SetupTriangle* const* bin, uint32_t count,
                     Frame& frame);
    void gather_visible(TileScratch& s, const TileRegion& region, const SetupTriangle* const* bin, uint32_t count,
                        GatherTriangleFn gather, GatherCounts& gc, Frame& frame);
    void rain_tile(TileScratch& s, int tile_index, const TileRegion& region, Frame& frame);
    void resolve_tile(TileScratch& s, const TileRegion& region, Frame& frame);

    // One shading batch (batch_shading.cpp).
    void flush_batch(TileScratch& s, const TileRegion& region, Frame& frame);
    void fill_base_color(TileScratch& s, const Material& mat, uint32_t n);
    void shade_wet_batch(TileScratch& s, const Material& mat, const AnalyticLighting& light, ShadeInputs& in,
                         const ShadeOutputs& out, SplitTimer& timer);
    MaskPath mask_path() const;
    void mask_static_per_vertex(TileScratch& s, const WetParams& params, const WetFrame& wf, bool filter,
                                SplitTimer& timer);
    uint32_t mask_per_quad(TileScratch& s, const WetParams& params, const WetFrame& wf, bool filter, SplitTimer& timer);
    void mask_profiled(TileScratch& s, const WetParams& params, const WetFrame& wf, bool filter, SplitTimer& timer);
    void probe_light(TileScratch& s, const Material& mat);
    double write_batch(TileScratch& s, const Material& mat, float exposure);

    // The profile's per-block charges (block_costs.cpp).
    void profile_tile_raster(TileScratch& s, const TileRegion& region, double raster_ms, Frame& frame) const;
    void profile_tile_gather(TileScratch& s, const TileRegion& region, double gather_ms, Frame& frame) const;
    void profile_batch(TileScratch& s, const TileRegion& region, const Material& mat, double ms, Frame& frame) const;
    void spread_over_tile(const TileRegion& region, double ms, Frame& frame) const;
    // Runs one of the profile's per-block charges, its time kept apart from every stage's.
    template <class Charge>
    void charge_blocks(TileScratch& s, Charge&& charge) const {
        const auto start = pipeline_detail::Clock::now();
        charge();
        s.profile_ms += pipeline_detail::ms_since(start);
    }

    // The probe a pixel of this instance samples: probe mode, a wet material (dry materials
    // keep the analytic ambient: README "Reflection probes"), an assigned probe. Else -1.
    int probe_of(uint32_t instance, int material) const {
        if (settings.mode != ShadingMode::Probe || instance_probe.empty() || !scene.materials[material].wet) return -1;
        return instance_probe[instance];
    }
};

}  // namespace wc
