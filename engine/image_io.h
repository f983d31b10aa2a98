// Image output through OpenImageIO: 8-bit sRGB PNG and linear float EXR. Files are written to a
// temporary name and renamed, so a failure never leaves a partial output file behind.
#pragma once

#include "engine/pipeline.h"

#include <string>
#include <vector>

namespace wc {

// 8-bit sRGB of the frame's linear radiance x exposure (clamped, exact sRGB curve, rounded).
std::vector<unsigned char> frame_to_srgb8(const Frame& frame);

// Writes the frame as 8-bit sRGB (PNG, or any 8-bit format OIIO knows by the extension).
void write_srgb_image(const std::string& path, const Frame& frame);

// Writes linear radiance x exposure as 32-bit float RGB (EXR).
void write_linear_image(const std::string& path, const Frame& frame);

// Reads an image as float RGB in its stored encoding (no colour conversion); for tests and tools.
struct ImageRGB {
    int width = 0, height = 0;
    std::vector<float> rgb;
};
ImageRGB read_image_rgb(const std::string& path);

}  // namespace wc
