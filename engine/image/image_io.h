// Image output through OpenImageIO: 8-bit sRGB PNG and linear float EXR. Files are written to a
// temporary name and renamed, so a failure never leaves a partial output file behind.
#pragma once

#include "engine/image/frame.h"

#include <string>
#include <vector>

namespace wc {

// 8-bit sRGB of the frame's linear radiance x exposure (clamped, exact sRGB curve, rounded); a
// frame rendered for an 8-bit output gives its own bytes (Frame::srgb8), which are the same.
std::vector<unsigned char> frame_to_srgb8(const Frame& frame);

// Throws wc::Error("<path>: ...") unless an image can be written there: OpenImageIO has a
// writer for the extension and the path is not a folder. Creates nothing.
void check_image_path(const std::string& path);

// An image written under a temporary name beside its target; commit() renames it into place.
// Destroyed uncommitted, it removes the temporary file, so a failure leaves nothing behind.
class StagedImage {
public:
    explicit StagedImage(std::string path);
    ~StagedImage();
    StagedImage(const StagedImage&) = delete;
    StagedImage& operator=(const StagedImage&) = delete;
    void write_srgb(const Frame& frame);    // 8-bit sRGB (PNG, or any 8-bit format OIIO knows)
    void write_linear(const Frame& frame);  // linear radiance x exposure, 32-bit float RGB (EXR)
    void commit();
    const std::string& path() const { return path_; }

private:
    std::string path_, temp_;
    bool written_ = false;
};

// Writes the frame as 8-bit sRGB, or as linear float; each through a StagedImage.
void write_srgb_image(const std::string& path, const Frame& frame);
void write_linear_image(const std::string& path, const Frame& frame);
// Writes 8-bit RGB bytes (interleaved, rows top to bottom, width x height x 3) as they are,
// staged and renamed into place like the frame writers: a screen capture, for instance.
void write_rgb8_image(const std::string& path, int width, int height, const std::vector<unsigned char>& rgb);

// Reads an image as float RGB in its stored encoding (no colour conversion); for tests and tools.
struct ImageRGB {
    int width = 0, height = 0;
    std::vector<float> rgb;
};
ImageRGB read_image_rgb(const std::string& path);

}  // namespace wc
