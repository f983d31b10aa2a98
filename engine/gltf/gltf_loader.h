// The glTF 2.0 loader (engine/gltf/gltf_loader.cpp lists what it accepts and what it refuses).
#pragma once

#include "engine/scene/scene.h"

#include <string>

namespace wc {

// Loads a .gltf or .glb file. Throws wc::Error("<path>: <problem>") on any bad input.
// Buffer and image URIs may only name files at or below the scene's folder, or data: URIs.
Scene load_gltf(const std::string& path);

}  // namespace wc
