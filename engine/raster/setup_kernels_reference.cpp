// The scalar reference of the batch setup (setup_kernels.h): the per-triangle setup.
#include "engine/raster/setup_kernels.h"

namespace wc {

void setup_projected_batch_reference(const SetupBatch& batch, int width, int height, SetupTriangle* out,
                                     uint8_t* kept) {
    for (uint32_t k = 0; k < batch.count; ++k)
        kept[k] = setup_projected_triangle(*batch.v[k][0], *batch.v[k][1], *batch.v[k][2], width, height,
                                           batch.cull_back[k] ? CullMode::Back : CullMode::None, batch.source[k],
                                           out[k]);
}

}  // namespace wc
