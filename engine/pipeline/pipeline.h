// The frame pipeline: vertex -> clip/setup -> bin -> per-tile raster and depth (visibility) ->
// shade each visible pixel once in 2x2 quads, batched per material -> resolve.
// One header for the renderer's users: its settings (settings.h) and the renderer (renderer.h).
// The stages live beside them: front_end.cpp (vertex, triangle setup and binning, merge),
// tile_stage.cpp (raster, gather, resolve), batch_shading.cpp (a batch's shading) and
// block_costs.cpp (the profile's per-block charges), sharing renderer_impl.h.
#pragma once

#include "engine/pipeline/renderer.h"
#include "engine/pipeline/settings.h"
