// Error metrics between two images of the same size: the "error" axis of speed against error.
// Every metric is computed on the 8-bit sRGB-encoded images, the form a frame is
// shown and stored in (engine/image/image_io.h: exact sRGB curve, clamped, rounded), the same
// convention as the llvmpipe cross-check (tests/engine/test_render.cpp):
//
// - rms, max, mean: ImageBufAlgo::compare (OpenImageIO) over R, G, B of every pixel, with the
//   8-bit values scaled to [0, 1] (v / 255). rms = sqrt(mean of squared differences).
// - psnr = 10 log10(255^2 / MSE), MSE over the 8-bit values of all three channels: peak 255,
//   i.e. 20 log10(1 / rms). +inf for identical images.
// - ssim: mean SSIM (Wang, Bovik, Sheikh, Simoncelli, "Image quality assessment: from error
//   visibility to structural similarity", IEEE TIP 13(4), 2004) of the luma
//   Y = 0.299 R + 0.587 G + 0.114 B of the 8-bit values: 11x11 Gaussian window, sigma 1.5,
//   K1 = 0.01, K2 = 0.03, L = 255, averaged over the window positions inside the image (the
//   paper's 'valid' map; no downsampling). Images under 11 px a side: one window over the
//   whole image with uniform weights. 1 for identical images, symmetric in its arguments.
//
// When both images are linear (a Frame, or a float file such as EXR), the linear radiance x
// exposure is compared too (linear_rms, linear_max, through ImageBufAlgo::compare).
#pragma once

#include "engine/image/frame.h"

#include <string>
#include <vector>

namespace wc {

struct CompareImage {
    std::string name;  // for messages: the file, or a label
    int width = 0, height = 0;
    std::vector<unsigned char> srgb8;  // RGB, rows top to bottom
    std::vector<float> linear;         // RGB linear x exposure; empty when the source was 8-bit
};

// A frame as it would be written: frame_to_srgb8 and its linear radiance x exposure.
CompareImage compare_image_from_frame(const Frame& frame, std::string name = "frame");

// Reads an image file. Float formats (EXR, HDR...) are linear and encoded to sRGB here; integer
// formats (PNG...) are taken as sRGB-encoded (16-bit rounded to 8). One channel is grey; alpha
// is ignored. Throws wc::Error("<path>: ...").
CompareImage load_compare_image(const std::string& path);

struct ImageMetrics {
    int width = 0, height = 0;
    double rms = 0, max = 0, mean = 0;  // sRGB, scale [0, 1]
    double psnr = 0;                    // dB, peak 255 on the 8-bit values; +inf when identical
    double ssim = 1;
    bool has_linear = false;
    double linear_rms = 0, linear_max = 0;
};

// Throws wc::Error("<b.name>: size WxH differs from <a.name> (WxH)") on a size mismatch.
ImageMetrics compare_images(const CompareImage& a, const CompareImage& b);

// The pieces, on 8-bit RGB arrays of width x height pixels.
double psnr_srgb8(const std::vector<unsigned char>& a, const std::vector<unsigned char>& b);
double ssim_srgb8(int width, int height, const std::vector<unsigned char>& a, const std::vector<unsigned char>& b);

// One line: "rms=<x> psnr=<y> max=<z> ssim=<w>" (+ " linear_rms=... linear_max=..."), or the
// same as a JSON object (with "a", "b", "width", "height"; an infinite PSNR is written as
// Infinity, which Python's json reads).
std::string format_metrics(const ImageMetrics& m);
std::string format_metrics_json(const ImageMetrics& m, const std::string& a, const std::string& b);

}  // namespace wc
