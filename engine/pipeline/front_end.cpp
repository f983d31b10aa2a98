// The front end: the vertex stage (per instance, in parallel), triangle setup and binning (per
// chunk of source triangles, in parallel) and the merge of the chunks' bins in chunk order
// (README "Pipeline": vertex, clip/setup, bin).
#include "engine/pipeline/renderer_impl.h"

#include "engine/raster/clip.h"
#include "engine/raster/setup_kernels.h"
#include "engine/raster/vertex_kernels.h"

#include <glm/mat3x3.hpp>

#include <algorithm>
#include <array>
#include <cmath>

namespace wc {

using pipeline_detail::BinnedTriangle;

namespace {

// Enters a set-up triangle, record `index` of the chunk, in the bins of the tiles its bounds touch.
inline void bin_triangle(pipeline_detail::Chunk& chunk, BinnedTriangle& bt, uint32_t index, uint32_t instance,
                         uint32_t mesh_triangle, int tiles_x) {
    bt.instance = instance;
    bt.mesh_triangle = mesh_triangle;
    ++chunk.counters.triangles_setup;
    // The bounds are inside the viewport (setup culls what has no pixel centre there), so
    // non-negative: unsigned division by the tile size is a shift.
    const int tx0 = int(uint32_t(bt.setup.min_x) / kTileSize), tx1 = int(uint32_t(bt.setup.max_x) / kTileSize);
    const int ty0 = int(uint32_t(bt.setup.min_y) / kTileSize), ty1 = int(uint32_t(bt.setup.max_y) / kTileSize);
    if (tx0 == tx1 && ty0 == ty1) {  // all but a few percent of micro-triangles
        const uint32_t tile = uint32_t(ty0 * tiles_x + tx0);
        chunk.bins.emplace_back(tile, index);
        ++chunk.tile_start[tile];
        return;
    }
    for (int ty = ty0; ty <= ty1; ++ty)
        for (int tx = tx0; tx <= tx1; ++tx) {
            const uint32_t tile = uint32_t(ty * tiles_x + tx);
            chunk.bins.emplace_back(tile, index);
            ++chunk.tile_start[tile];
        }
}

}  // namespace

void Renderer::Impl::vertex_stage() {
    parallel_for(size_t(0), scene.instances.size(), [&](size_t i) {
        const Mesh& mesh = scene.meshes[scene.instances[i].mesh];
        InstanceVertices& out = vertices[i];
        const size_t n = mesh.positions.size();
        out.clip.resize(n);
        out.gather.resize(n);
        out.screen.resize(n);
        out.outcode.resize(n);
        // What the tile stage asks per triangle, looked up once per instance and frame.
        const Material& material = scene.materials[mesh.material];
        out.has_static = settings.static_per_vertex && material.wet;
        out.indices = mesh.indices.data();
        out.material = mesh.material;
        out.probe = probe_of(uint32_t(i), mesh.material);
        out.derivatives = material.base_color.texture >= 0 || (settings.quality.mask_filter && material.wet);
        out.needs_uv = material.base_color.texture >= 0 || material.wet;
        out.needs_position = material.wet;
        parallel_for_ranges(0, n, 4096, [&](size_t begin, size_t end) { transform_vertices(i, begin, end); });
    });
}

// Object -> world -> clip for vertices [begin, end) of one instance: the gather record, the
// outcode (clip.h) and, where no clipping is needed, the projected screen vertex, across vertices
// (vertex_kernels.h); then the static term where the material takes it per vertex.
void Renderer::Impl::transform_vertices(size_t instance, size_t begin, size_t end) {
    const Instance& inst = scene.instances[instance];
    const Mesh& mesh = scene.meshes[inst.mesh];
    const Material& material = scene.materials[mesh.material];
    InstanceVertices& out = vertices[instance];
    const bool posed = !mesh.posed_positions.empty();
    VertexTransform t;
    t.world = posed ? glm::mat4(1.0f) : inst.world;
    t.view_proj = view_proj;
    t.normal = glm::mat3(normal_matrix(t.world));
    t.guard_x = guard_x, t.guard_y = guard_y;
    t.width = settings.width, t.height = settings.height;
    VertexStreams s;
    s.positions = (posed ? mesh.posed_positions : mesh.positions).data();
    s.normals = (posed ? mesh.posed_normals : mesh.normals).data();
    s.uvs = mesh.uvs.data();
    s.object_positions = mesh.positions.data();  // object-space p, as the per-pixel term reads it (spec "Inputs")
    s.clip = out.clip.data(), s.gather = out.gather.data(), s.screen = out.screen.data();
    s.outcode = out.outcode.data();
    (settings.kernels == KernelPath::Simd ? transform_vertices_simd : transform_vertices_reference)(t, s, begin, end);
    if (out.has_static)
        for (size_t k = begin; k < end; ++k) out.gather[k].st = static_term(material.wet_params, mesh.positions[k]);
}

// What a group of source triangles (at most kSetupBatch) becomes: dropped (counted), one lane of
// the batch setup (unclipped), or clipped one at a time.
struct Renderer::Impl::TriangleGroup {
    enum Kind : uint8_t { Dropped, Batched, Clipped };
    uint32_t count = 0;
    uint32_t instance[kSetupBatch], mesh_triangle[kSetupBatch], slot[kSetupBatch];
    Kind kind[kSetupBatch];
    SetupBatch batch;
};

// The per-triangle tests that need no setup (non-finite vertex, outside one plane, clipping),
// for source triangles [g, g + group.count); the unclipped ones join the batch. Walked per run
// of one instance's triangles, so the instance's lookups (mesh, vertices, cull flag) and the
// counters stay out of the per-triangle loop.
void Renderer::Impl::classify_triangles(Chunk& chunk, uint32_t g, uint32_t& instance, TriangleGroup& group) {
    FrameCounters& cnt = chunk.counters;
    SetupBatch& b = group.batch;
    b.count = 0;
    uint64_t nonfinite = 0, culled = 0;
    const uint32_t end = g + group.count;
    for (uint32_t n = 0; g < end;) {
        while (g >= instance_first_triangle[instance + 1]) ++instance;
        const uint32_t first = instance_first_triangle[instance];
        const uint32_t run_end = std::min(end, instance_first_triangle[instance + 1]);
        const Mesh& mesh = scene.meshes[scene.instances[instance].mesh];
        const InstanceVertices& iv = vertices[instance];
        const uint32_t* indices = mesh.indices.data();
        const uint16_t* outcode = iv.outcode.data();
        const ScreenVertex* screen = iv.screen.data();
        const uint8_t cull_back = !scene.materials[mesh.material].double_sided;
        for (; g < run_end; ++n, ++g) {
            const uint32_t t = g - first;
            const uint32_t i0 = indices[3 * t], i1 = indices[3 * t + 1], i2 = indices[3 * t + 2];
            group.instance[n] = instance, group.mesh_triangle[n] = t, group.kind[n] = TriangleGroup::Dropped;
            const uint16_t o0 = outcode[i0], o1 = outcode[i1], o2 = outcode[i2];
            if ((o0 | o1 | o2) & kOutNonFinite) {
                ++nonfinite;
            } else if (outside_one_plane(o0, o1, o2)) {
                ++culled;
            } else if (needs_clipping(o0, o1, o2)) {
                group.kind[n] = TriangleGroup::Clipped;
            } else {
                group.kind[n] = TriangleGroup::Batched;
                group.slot[n] = b.count;
                b.v[b.count][0] = &screen[i0], b.v[b.count][1] = &screen[i1], b.v[b.count][2] = &screen[i2];
                b.cull_back[b.count] = cull_back;
                b.source[b.count] = g;
                ++b.count;
            }
        }
    }
    cnt.triangles_in += group.count;
    cnt.triangles_nonfinite += nonfinite;
    cnt.triangles_culled += culled;
}

// Source triangles in chunks of kSetupBatch: the tests per triangle, the setup of the unclipped
// ones across triangles (setup_kernels.h), then, in submission order, each kept triangle's bins
// and the clipped ones' fans. A group's kept records are staged and streamed into the chunk at
// its end (stream_records_simd), in the slots reserved for them before the clipped ones' fans.
void Renderer::Impl::triangle_stage(Chunk& chunk) {
    chunk.triangles.clear();
    chunk.bins.clear();
    chunk.tile_start.assign(size_t(tiles_x) * size_t(tiles_y), 0);
    chunk.counters = FrameCounters{};
    FrameCounters& cnt = chunk.counters;
    uint32_t instance = uint32_t(std::upper_bound(instance_first_triangle.begin(), instance_first_triangle.end(),
                                                  chunk.first_triangle) -
                                 instance_first_triangle.begin()) -
                        1;
    auto group = std::make_unique<TriangleGroup>();
    SetupTriangle setups[kSetupBatch];
    alignas(kRecordAlign) BinnedTriangle staged[kSetupBatch];
    uint8_t kept[kSetupBatch];
    const bool simd = settings.kernels == KernelPath::Simd;
    // Streamed only where other threads read the records (see stream_records_simd): on one
    // thread the lines come back from the core's own caches, and streaming them to memory was
    // slower (perf/README "Micro-triangles, step 8").
    const auto copy_records = simd && arena->threads() > 1 ? stream_records_simd : stream_records_reference;
    const uint32_t end = chunk.first_triangle + chunk.triangle_count;
    for (uint32_t g = chunk.first_triangle; g < end; g += group->count) {
        group->count = std::min(kSetupBatch, end - g);
        classify_triangles(chunk, g, instance, *group);
        (simd ? setup_projected_batch_simd : setup_projected_batch_reference)(group->batch, settings.width,
                                                                              settings.height, setups, kept);
        uint32_t kept_count = 0;
        for (uint32_t k = 0; k < group->batch.count; ++k) kept_count += kept[k];
        const uint32_t first_kept = uint32_t(chunk.triangles.size());
        chunk.triangles.resize(first_kept + kept_count);
        uint32_t staged_count = 0;
        for (uint32_t n = 0; n < group->count; ++n) {
            const uint32_t inst = group->instance[n], t = group->mesh_triangle[n];
            if (group->kind[n] == TriangleGroup::Clipped) {
                const InstanceVertices& iv = vertices[inst];
                const uint32_t* idx = iv.indices + 3 * size_t(t);
                const bool double_sided = scene.materials[iv.material].double_sided;
                clip_and_bin(chunk, {iv.clip[idx[0]], iv.clip[idx[1]], iv.clip[idx[2]]},
                             double_sided ? CullMode::None : CullMode::Back, g + n, inst, t);
            } else if (group->kind[n] == TriangleGroup::Batched) {
                const uint32_t slot = group->slot[n];
                if (!kept[slot]) {
                    ++cnt.triangles_culled;
                    continue;
                }
                BinnedTriangle& bt = staged[staged_count];
                bt.setup = setups[slot];
                bin_triangle(chunk, bt, first_kept + staged_count, inst, t, tiles_x);
                ++staged_count;
            }
        }
        if (staged_count > 0)
            copy_records(chunk.triangles.data() + first_kept, staged, staged_count * sizeof(BinnedTriangle));
    }
    cnt.bin_entries = chunk.bins.size();
}

// A triangle crossing the near or far plane or the guard band: refused when clipping cannot
// place it exactly (kMaxClipRatio), else clipped (Sutherland-Hodgman) and its fan set up.
void Renderer::Impl::clip_and_bin(Chunk& chunk, const std::array<glm::vec4, 3>& clip, CullMode cull, uint32_t source,
                                  uint32_t instance, uint32_t mesh_triangle) {
    FrameCounters& cnt = chunk.counters;
    if (!clip_in_range(clip)) {
        ++cnt.triangles_out_of_range;
        return;
    }
    ++cnt.triangles_clipped;
    std::array<ClipVertex, kMaxClipVertices> poly;
    const int count = clip_triangle(clip, guard_x, guard_y, poly);
    bool any = false;
    for (int i = 1; i + 1 < count; ++i) {
        BinnedTriangle& bt = chunk.triangles.emplace_back();
        if (setup_triangle(poly[0], poly[i], poly[i + 1], settings.width, settings.height, cull, source, bt.setup)) {
            bin_triangle(chunk, bt, uint32_t(chunk.triangles.size() - 1), instance, mesh_triangle, tiles_x);
            any = true;
        } else {
            chunk.triangles.pop_back();
        }
    }
    if (!any) ++cnt.triangles_culled;
}

// Submission order per tile: chunk order, then each chunk's bin order. The serial part is the
// prefix over (tile, chunk) of the chunks' counts, which turns them into each chunk's first slot
// in each tile's list; the chunks then fill their slots in parallel.
void Renderer::Impl::merge_bins(FrameTimings& tm) {
    const auto start = pipeline_detail::Clock::now();
    const size_t tile_count = size_t(tiles_x) * tiles_y;
    tile_offsets.resize(tile_count + 1);
    uint32_t total = 0;
    for (size_t t = 0; t < tile_count; ++t) {
        tile_offsets[t] = total;
        for (Chunk& c : chunks) {
            const uint32_t entries = c.tile_start[t];
            c.tile_start[t] = total;
            total += entries;
        }
    }
    tile_offsets[tile_count] = total;
    tile_triangles.resize(total);
    tm.merge_serial_ms = pipeline_detail::ms_since(start);
    parallel_for(size_t(0), chunks.size(), [&](size_t k) {
        Chunk& c = chunks[k];
        for (const auto& [tile, index] : c.bins) tile_triangles[c.tile_start[tile]++] = &c.triangles[index].setup;
    });
}

}  // namespace wc
