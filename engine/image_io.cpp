#include "engine/image_io.h"

#include "engine/error.h"
#include "material/brdf.h"

#include <OpenImageIO/imageio.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <unistd.h>

namespace wc {

namespace {

namespace fs = std::filesystem;

// Writes pixels to `path` through a temporary file in the same folder, renamed on success.
void write_atomically(const std::string& path, int width, int height, OIIO::TypeDesc type, const void* pixels) {
    fs::path target(path);
    std::string ext = target.extension().string();
    fs::path tmp = target.parent_path() / ("." + target.stem().string() + ".tmp" + std::to_string(::getpid()) + ext);
    auto out = OIIO::ImageOutput::create(path);
    if (!out) fail(path + ": cannot write images of this type (" + OIIO::geterror() + ")");
    OIIO::ImageSpec spec(width, height, 3, type);
    if (type == OIIO::TypeDesc::FLOAT) spec.attribute("compression", "zip");
    if (!out->open(tmp.string(), spec) || !out->write_image(type, pixels)) {
        std::string why = out->geterror();
        out.reset();
        std::error_code ec;
        fs::remove(tmp, ec);
        fail(path + ": cannot write image (" + why + ")");
    }
    out->close();
    std::error_code ec;
    fs::rename(tmp, target, ec);
    if (ec) {
        fs::remove(tmp, ec);
        fail(path + ": cannot write image (" + ec.message() + ")");
    }
}

}  // namespace

std::vector<unsigned char> frame_to_srgb8(const Frame& frame) {
    std::vector<unsigned char> bytes(frame.rgb.size());
    for (size_t i = 0; i < frame.rgb.size(); ++i)
        bytes[i] = (unsigned char)std::lrint(srgb_encode(frame.rgb[i] * frame.exposure) * 255.0f);
    return bytes;
}

void write_srgb_image(const std::string& path, const Frame& frame) {
    std::vector<unsigned char> bytes = frame_to_srgb8(frame);
    write_atomically(path, frame.width, frame.height, OIIO::TypeDesc::UINT8, bytes.data());
}

void write_linear_image(const std::string& path, const Frame& frame) {
    std::vector<float> linear(frame.rgb.size());
    for (size_t i = 0; i < linear.size(); ++i) linear[i] = frame.rgb[i] * frame.exposure;
    write_atomically(path, frame.width, frame.height, OIIO::TypeDesc::FLOAT, linear.data());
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
        for (int c = 0; c < 3; ++c)
            image.rgb[3 * p + c] = all[p * spec.nchannels + std::min(c, spec.nchannels - 1)];
    return image;
}

}  // namespace wc
