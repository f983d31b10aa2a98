#include "engine/image/image_io.h"

#include "engine/core/error.h"
#include "engine/core/parallel.h"
#include "engine/core/staged_file.h"
#include "wetcloth/material/colour.h"

#include <OpenImageIO/imageio.h>

#include <algorithm>
#include <cmath>
#include <filesystem>

namespace wc {

namespace {
namespace fs = std::filesystem;
}  // namespace

namespace {

void write_pixels(const std::string& path, const std::string& file, int width, int height, const OIIO::TypeDesc& type,
                  const void* pixels) {
    auto out = OIIO::ImageOutput::create(path);
    if (!out) fail(path + ": cannot write images of this type (" + OIIO::geterror() + ")");
    OIIO::ImageSpec spec(width, height, 3, type);
    if (type == OIIO::TypeDesc::FLOAT) {
        spec.attribute("compression", "zip");
        // OpenEXR files otherwise carry the time of writing (capDate): the same frame must give
        // the same bytes, so the date is a fixed one. (The 8-bit PNG carries no date.)
        spec.attribute("DateTime", "1970:01:01 00:00:00");
    }
    if (!out->open(file, spec) || !out->write_image(type, pixels) || !out->close())
        fail(path + ": cannot write image (" + out->geterror() + ")");
}

}  // namespace

void check_image_path(const std::string& path) {
    if (path.empty()) fail("an output file name is empty");
    if (fs::is_directory(path)) fail(path + ": is a folder, not an image file");
    auto out = OIIO::ImageOutput::create(path);
    if (!out) fail(path + ": cannot write images of this type (use .png or .exr)");
}

StagedImage::StagedImage(std::string path) : path_(std::move(path)), temp_(staged_path(path_)) {}

StagedImage::~StagedImage() {
    if (written_) {
        std::error_code ignored;
        fs::remove(temp_, ignored);
    }
}

void StagedImage::write_srgb(const Frame& frame) {
    std::vector<unsigned char> bytes = frame_to_srgb8(frame);
    written_ = true;
    write_pixels(path_, temp_, frame.width, frame.height, OIIO::TypeDesc::UINT8, bytes.data());
}

void StagedImage::write_linear(const Frame& frame) {
    if (frame.rgb.empty() && !frame.srgb8.empty())
        fail(path_ + ": the frame was rendered for an 8-bit output and has no linear framebuffer");
    std::vector<float> linear(frame.rgb.size());
    for (size_t i = 0; i < linear.size(); ++i) linear[i] = frame.rgb[i] * frame.exposure;
    written_ = true;
    write_pixels(path_, temp_, frame.width, frame.height, OIIO::TypeDesc::FLOAT, linear.data());
}

void StagedImage::commit() {
    std::error_code ec;
    fs::rename(temp_, path_, ec);
    if (ec) fail(path_ + ": cannot write image (" + ec.message() + ")");  // the destructor removes temp_
    written_ = false;
}

std::vector<unsigned char> frame_to_srgb8(const Frame& frame) {
    // An 8-bit frame (FrameOutput::Srgb8) already holds these bytes, encoded by its tiles.
    if (frame.rgb.empty() && !frame.srgb8.empty()) return frame.srgb8;
    std::vector<unsigned char> bytes(frame.rgb.size());
    // Exact table search per value (no pow), in row chunks over the cores: the resolve stage of
    // a frame was a third of its time with one pow per channel on one thread.
    const size_t row = size_t(frame.width) * 3, rows = row ? frame.rgb.size() / row : 0;
    parallel_for_ranges(0, rows, 16, [&](size_t begin, size_t end) {
        srgb8_encode_batch(frame.rgb.data() + begin * row, frame.exposure, bytes.data() + begin * row,
                           (end - begin) * row);
    });
    const size_t done = rows * row;  // a frame whose rgb is not whole rows (never from the renderer)
    srgb8_encode_batch(frame.rgb.data() + done, frame.exposure, bytes.data() + done, frame.rgb.size() - done);
    return bytes;
}

void write_srgb_image(const std::string& path, const Frame& frame) {
    StagedImage image(path);
    image.write_srgb(frame);
    image.commit();
}

void write_linear_image(const std::string& path, const Frame& frame) {
    StagedImage image(path);
    image.write_linear(frame);
    image.commit();
}

void write_rgb8_image(const std::string& path, int width, int height, const std::vector<unsigned char>& rgb) {
    if (width < 1 || height < 1 || rgb.size() != size_t(width) * size_t(height) * 3)
        fail(path + ": " + std::to_string(rgb.size()) + " bytes are not a " + std::to_string(width) + "x" +
             std::to_string(height) + " RGB image");
    const std::string temp = staged_path(path);
    try {
        write_pixels(path, temp, width, height, OIIO::TypeDesc::UINT8, rgb.data());
    } catch (...) {
        std::error_code ignored;
        fs::remove(temp, ignored);
        throw;
    }
    rename_into_place(temp, path);
}

ImageRGB read_image_rgb(const std::string& path) {
    auto in = OIIO::ImageInput::open(path);
    if (!in) fail(path + ": cannot read image (" + OIIO::geterror() + ")");
    const OIIO::ImageSpec& spec = in->spec();
    ImageRGB image;
    image.width = spec.width;
    image.height = spec.height;
    std::vector<float> all(size_t(spec.width) * spec.height * spec.nchannels);
    if (!in->read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::FLOAT, all.data()))
        fail(path + ": cannot read image (" + in->geterror() + ")");
    image.rgb.resize(size_t(spec.width) * spec.height * 3);
    for (size_t p = 0; p < size_t(spec.width) * spec.height; ++p)
        for (int c = 0; c < 3; ++c) image.rgb[3 * p + c] = all[p * spec.nchannels + std::min(c, spec.nchannels - 1)];
    return image;
}

}  // namespace wc
