// Triangle setup across triangles: the cull tests, bounds and planes of several unclipped
// triangles per vector (Highway, one double lane per triangle), as Masked Occlusion Culling's
// RasterizeTriangleBatch and OpenSWR's BinTrianglesImpl set up a SIMD width of triangles at
// once. The scalar tail per kept triangle only stores its fields. The reference twin is
// setup_projected_triangle per triangle (raster.h): both give the same bits.
#pragma once

#include "engine/raster/raster.h"

#include <cstddef>
#include <cstdint>

namespace wc {

// At most this many triangles per call.
inline constexpr uint32_t kSetupBatch = 64;

// One batch of unclipped triangles: triangle k has the screen vertices v[k][0..2] and is culled
// when back-facing if cull_back[k]. For each k, kept[k] says whether setup_projected_triangle
// keeps it, and when it does, out[k] holds the same fields (source: source[k]).
struct SetupBatch {
    const ScreenVertex* v[kSetupBatch][3];
    uint8_t cull_back[kSetupBatch];
    uint32_t source[kSetupBatch];
    uint32_t count = 0;
};
void setup_projected_batch_reference(const SetupBatch& batch, int width, int height, SetupTriangle* out, uint8_t* kept);
void setup_projected_batch_simd(const SetupBatch& batch, int width, int height, SetupTriangle* out, uint8_t* kept);

// Copies `bytes` bytes of set-up records from a staging buffer to the frame's record array, both
// aligned to kRecordAlign, the bytes visible to other threads once the call returns and they are
// published (a task's end). The SIMD twin writes with non-temporal stores: the frame's records
// (14 MB on the bench) are read again only in the tile stage, so bringing each destination line
// into the cache first (a read for ownership, which another core may hold) is wasted; at 2 threads
// that was most of the front end's time (perf/README "Micro-triangles, step 8"). The reference is
// memcpy.
inline constexpr size_t kRecordAlign = 64;
void stream_records_reference(void* dst, const void* src, size_t bytes);
void stream_records_simd(void* dst, const void* src, size_t bytes);

}  // namespace wc
