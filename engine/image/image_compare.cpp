// Error metrics between two images (engine/image/image_compare.h).
#include "engine/image/image_compare.h"

#include "engine/core/error.h"
#include "engine/image/image_io.h"
#include "wetcloth/material/colour.h"

#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>
#include <OpenImageIO/imageio.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>

namespace wc {

namespace {

OIIO::ImageBuf make_buffer(int width, int height, const float* rgb) {
    OIIO::ImageSpec spec(width, height, 3, OIIO::TypeDesc::FLOAT);
    OIIO::ImageBuf buf(spec);
    buf.set_pixels(OIIO::ROI::All(), OIIO::TypeDesc::FLOAT, rgb);
    return buf;
}

std::vector<float> unit_values(const std::vector<unsigned char>& bytes) {
    std::vector<float> out(bytes.size());
    for (size_t i = 0; i < bytes.size(); ++i) out[i] = float(bytes[i]) / 255.0f;
    return out;
}

std::vector<double> luma(int width, int height, const std::vector<unsigned char>& rgb) {
    std::vector<double> y(size_t(width) * height);
    for (size_t p = 0; p < y.size(); ++p) y[p] = 0.299 * rgb[3 * p] + 0.587 * rgb[3 * p + 1] + 0.114 * rgb[3 * p + 2];
    return y;
}

void check_sizes(const CompareImage& a, const CompareImage& b) {
    if (a.width != b.width || a.height != b.height)
        fail(b.name + ": size " + std::to_string(b.width) + "x" + std::to_string(b.height) + " differs from " + a.name +
             " (" + std::to_string(a.width) + "x" + std::to_string(a.height) + ")");
    if (a.srgb8.size() != size_t(a.width) * a.height * 3 || b.srgb8.size() != a.srgb8.size())
        fail(b.name + ": image data does not match its size");
}

std::string number(double x) {
    if (std::isinf(x)) return x > 0 ? "inf" : "-inf";
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.6g", x);
    return buf;
}

std::string json_number(double x) {
    if (std::isinf(x)) return x > 0 ? "Infinity" : "-Infinity";
    if (std::isnan(x)) return "NaN";
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.9g", x);
    return buf;
}

std::string json_string(const std::string& s) {
    std::string out = "\"";
    for (char c : s) {
        if (c == '"' || c == '\\') {
            out += '\\';
            out += c;
        } else if ((unsigned char)c < 0x20) {
            char buf[8];
            std::snprintf(buf, sizeof buf, "\\u%04x", c);
            out += buf;
        } else {
            out += c;
        }
    }
    return out + "\"";
}

}  // namespace

CompareImage compare_image_from_frame(const Frame& frame, std::string name) {
    CompareImage image;
    image.name = std::move(name);
    image.width = frame.width;
    image.height = frame.height;
    image.srgb8 = frame_to_srgb8(frame);
    image.linear.resize(frame.rgb.size());
    for (size_t i = 0; i < frame.rgb.size(); ++i) image.linear[i] = frame.rgb[i] * frame.exposure;
    return image;
}

CompareImage load_compare_image(const std::string& path) {
    auto in = OIIO::ImageInput::open(path);
    if (!in) fail(path + ": cannot read image (" + OIIO::geterror() + ")");
    const OIIO::ImageSpec& spec = in->spec();
    if (spec.width < 1 || spec.height < 1 || spec.nchannels < 1) fail(path + ": empty image");
    std::vector<float> all(size_t(spec.width) * spec.height * spec.nchannels);
    if (!in->read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::FLOAT, all.data()))
        fail(path + ": cannot read image (" + in->geterror() + ")");
    const bool linear = spec.format.is_floating_point();
    CompareImage image;
    image.name = path;
    image.width = spec.width;
    image.height = spec.height;
    const size_t pixels = size_t(spec.width) * spec.height;
    image.srgb8.resize(pixels * 3);
    if (linear) image.linear.resize(pixels * 3);
    for (size_t p = 0; p < pixels; ++p)
        for (int c = 0; c < 3; ++c) {
            const float x = all[p * spec.nchannels + std::min(c, spec.nchannels - 1)];
            if (linear) {
                image.linear[3 * p + c] = x;
                image.srgb8[3 * p + c] = (unsigned char)std::lrint(srgb_encode(x) * 255.0f);
            } else {
                image.srgb8[3 * p + c] = (unsigned char)std::lrint(std::clamp(x, 0.0f, 1.0f) * 255.0f);
            }
        }
    return image;
}

double psnr_srgb8(const std::vector<unsigned char>& a, const std::vector<unsigned char>& b) {
    if (a.size() != b.size() || a.empty()) fail("psnr: images of different sizes");
    double se = 0.0;
    for (size_t i = 0; i < a.size(); ++i) {
        const double d = double(a[i]) - double(b[i]);
        se += d * d;
    }
    if (se == 0.0) return std::numeric_limits<double>::infinity();
    return 10.0 * std::log10(255.0 * 255.0 / (se / double(a.size())));
}

double ssim_srgb8(int width, int height, const std::vector<unsigned char>& a, const std::vector<unsigned char>& b) {
    if (width < 1 || height < 1 || a.size() != size_t(width) * height * 3 || b.size() != a.size())
        fail("ssim: images of different sizes");
    const double c1 = (0.01 * 255.0) * (0.01 * 255.0), c2 = (0.03 * 255.0) * (0.03 * 255.0);
    const std::vector<double> x = luma(width, height, a), y = luma(width, height, b);
    auto ssim = [&](double mx, double my, double sxx, double syy, double sxy) {
        return ((2.0 * mx * my + c1) * (2.0 * sxy + c2)) / ((mx * mx + my * my + c1) * (sxx + syy + c2));
    };
    constexpr int kWindow = 11;
    if (width < kWindow || height < kWindow) {
        // One window over the whole image, uniform weights.
        const double n = double(x.size());
        double mx = 0, my = 0;
        for (size_t i = 0; i < x.size(); ++i) mx += x[i], my += y[i];
        mx /= n, my /= n;
        double sxx = 0, syy = 0, sxy = 0;
        for (size_t i = 0; i < x.size(); ++i) {
            sxx += (x[i] - mx) * (x[i] - mx);
            syy += (y[i] - my) * (y[i] - my);
            sxy += (x[i] - mx) * (y[i] - my);
        }
        return ssim(mx, my, sxx / n, syy / n, sxy / n);
    }
    // Gaussian weights, sigma 1.5, normalized to sum 1 (separable: w(i, j) = g(i) g(j)).
    double g[kWindow], total = 0.0;
    for (int i = 0; i < kWindow; ++i) {
        const int offset = i - kWindow / 2;  // from the window's centre
        const double d = offset;
        g[i] = std::exp(-d * d / (2.0 * 1.5 * 1.5));
        total += g[i];
    }
    for (double& w : g) w /= total;
    // Horizontal pass of the five moments, then vertical, over the 'valid' positions.
    const int ow = width - kWindow + 1, oh = height - kWindow + 1;
    std::vector<double> h[5];
    for (auto& v : h) v.assign(size_t(ow) * height, 0.0);
    for (int r = 0; r < height; ++r)
        for (int c = 0; c < ow; ++c) {
            double s[5] = {0, 0, 0, 0, 0};
            for (int k = 0; k < kWindow; ++k) {
                const size_t i = size_t(r) * width + c + k;
                const double xv = x[i], yv = y[i], w = g[k];
                s[0] += w * xv, s[1] += w * yv, s[2] += w * xv * xv, s[3] += w * yv * yv, s[4] += w * xv * yv;
            }
            for (int m = 0; m < 5; ++m) h[m][size_t(r) * ow + c] = s[m];
        }
    double sum = 0.0;
    for (int r = 0; r < oh; ++r)
        for (int c = 0; c < ow; ++c) {
            double s[5] = {0, 0, 0, 0, 0};
            for (int k = 0; k < kWindow; ++k)
                for (int m = 0; m < 5; ++m) s[m] += g[k] * h[m][size_t(r + k) * ow + c];
            sum += ssim(s[0], s[1], s[2] - s[0] * s[0], s[3] - s[1] * s[1], s[4] - s[0] * s[1]);
        }
    return sum / (double(ow) * oh);
}

ImageMetrics compare_images(const CompareImage& a, const CompareImage& b) {
    check_sizes(a, b);
    ImageMetrics m;
    m.width = a.width;
    m.height = a.height;
    {
        const std::vector<float> ua = unit_values(a.srgb8), ub = unit_values(b.srgb8);
        const OIIO::ImageBuf ba = make_buffer(a.width, a.height, ua.data()),
                             bb = make_buffer(b.width, b.height, ub.data());
        const OIIO::ImageBufAlgo::CompareResults r = OIIO::ImageBufAlgo::compare(ba, bb, 1.0f, 1.0f);
        if (r.error) fail(b.name + ": cannot compare with " + a.name + " (" + OIIO::geterror() + ")");
        m.rms = r.rms_error;
        m.max = r.maxerror;
        m.mean = r.meanerror;
    }
    m.psnr = psnr_srgb8(a.srgb8, b.srgb8);
    m.ssim = ssim_srgb8(a.width, a.height, a.srgb8, b.srgb8);
    if (!a.linear.empty() && !b.linear.empty()) {
        const OIIO::ImageBuf ba = make_buffer(a.width, a.height, a.linear.data()),
                             bb = make_buffer(b.width, b.height, b.linear.data());
        const OIIO::ImageBufAlgo::CompareResults r = OIIO::ImageBufAlgo::compare(ba, bb, 1e30f, 1e30f);
        if (r.error) fail(b.name + ": cannot compare with " + a.name + " (" + OIIO::geterror() + ")");
        m.has_linear = true;
        m.linear_rms = r.rms_error;
        m.linear_max = r.maxerror;
    }
    return m;
}

std::string format_metrics(const ImageMetrics& m) {
    std::string s =
        "rms=" + number(m.rms) + " psnr=" + number(m.psnr) + " max=" + number(m.max) + " ssim=" + number(m.ssim);
    if (m.has_linear) s += " linear_rms=" + number(m.linear_rms) + " linear_max=" + number(m.linear_max);
    return s;
}

std::string format_metrics_json(const ImageMetrics& m, const std::string& a, const std::string& b) {
    std::ostringstream s;
    s << "{\"a\": " << json_string(a) << ", \"b\": " << json_string(b) << ", \"width\": " << m.width
      << ", \"height\": " << m.height << ", \"rms\": " << json_number(m.rms) << ", \"psnr\": " << json_number(m.psnr)
      << ", \"max\": " << json_number(m.max) << ", \"mean\": " << json_number(m.mean)
      << ", \"ssim\": " << json_number(m.ssim);
    if (m.has_linear)
        s << ", \"linear_rms\": " << json_number(m.linear_rms) << ", \"linear_max\": " << json_number(m.linear_max);
    s << "}";
    return s.str();
}

}  // namespace wc
