// Error metrics (engine/image/image_compare.h) on cases with known answers.
#include "engine/image/image_compare.h"
#include "engine/image/image_io.h"
#include "tests/support.h"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <random>

namespace {

wc::CompareImage random_image(int w, int h, unsigned seed, int lo = 10, int hi = 240) {
    wc::CompareImage im;
    im.name = "random" + std::to_string(seed);
    im.width = w;
    im.height = h;
    std::mt19937 rng(seed);
    std::uniform_int_distribution<int> d(lo, hi);
    im.srgb8.resize(size_t(w) * h * 3);
    for (auto& v : im.srgb8) v = (unsigned char)d(rng);
    return im;
}

wc::CompareImage constant_image(int w, int h, unsigned char value) {
    wc::CompareImage im;
    im.name = "constant" + std::to_string(value);
    im.width = w;
    im.height = h;
    im.srgb8.assign(size_t(w) * h * 3, value);
    return im;
}

}  // namespace

TEST_CASE("identical images: rms 0 and PSNR infinite and SSIM 1", "[compare]") {
    const wc::CompareImage a = random_image(37, 23, 1);
    const wc::ImageMetrics m = wc::compare_images(a, a);
    CHECK(m.rms == 0.0);
    CHECK(m.max == 0.0);
    CHECK(std::isinf(m.psnr));
    CHECK(m.psnr > 0);
    CHECK(m.ssim == Approx(1.0).margin(1e-12));
    CHECK(wc::format_metrics(m) == "rms=0 psnr=inf max=0 ssim=1");
    CHECK(wc::format_metrics_json(m, "a.png", "b.png").find("\"psnr\": Infinity") != std::string::npos);
}

TEST_CASE("a constant offset of 5 levels gives rms 5/255 and PSNR 20 log10(51)", "[compare]") {
    wc::CompareImage a = random_image(64, 40, 2), b = a;
    for (auto& v : b.srgb8) v = (unsigned char)(v + 5);
    const wc::ImageMetrics m = wc::compare_images(a, b);
    CHECK(m.rms == Approx(5.0 / 255.0).epsilon(1e-6));
    CHECK(m.max == Approx(5.0 / 255.0).epsilon(1e-5));               // OIIO keeps it in float
    CHECK(m.psnr == Approx(20.0 * std::log10(51.0)).epsilon(1e-9));  // 34.151 dB
    CHECK(m.psnr == Approx(20.0 * std::log10(1.0 / m.rms)).epsilon(1e-6));
    // An offset keeps the structure: SSIM just under 1 (the luminance term only).
    CHECK(m.ssim < 1.0);
    CHECK(m.ssim > 0.99);
    CHECK_FALSE(m.has_linear);
}

TEST_CASE("SSIM of two constant images is the luminance term (2ab + C1) / (a^2 + b^2 + C1)", "[compare]") {
    const double a = 100, b = 140, c1 = (0.01 * 255) * (0.01 * 255);
    for (int size : {32, 6}) {  // the Gaussian 'valid' map, and one whole-image window
        INFO(size << " px");
        const double ssim =
            wc::ssim_srgb8(size, size, constant_image(size, size, 100).srgb8, constant_image(size, size, 140).srgb8);
        CHECK(ssim == Approx((2 * a * b + c1) / (a * a + b * b + c1)).epsilon(1e-9));
    }
}

TEST_CASE("SSIM is symmetric and below 1 for noise and falls as noise grows", "[compare]") {
    const wc::CompareImage a = random_image(80, 60, 3, 60, 190);
    double previous = 1.0;
    for (int amplitude : {4, 16, 48}) {
        wc::CompareImage b = a;
        std::mt19937 rng(amplitude);
        std::uniform_int_distribution<int> d(-amplitude, amplitude);
        for (auto& v : b.srgb8) v = (unsigned char)std::clamp(int(v) + d(rng), 0, 255);
        const double ab = wc::ssim_srgb8(80, 60, a.srgb8, b.srgb8), ba = wc::ssim_srgb8(80, 60, b.srgb8, a.srgb8);
        INFO("noise amplitude " << amplitude << ": SSIM " << ab);
        CHECK(ab == Approx(ba).epsilon(1e-12));
        CHECK(ab < previous);
        CHECK(ab > -1.0);
        previous = ab;
    }
    CHECK(previous < 0.9);
}

TEST_CASE("images of different sizes are refused naming the second", "[compare]") {
    wc::CompareImage a = random_image(16, 16, 4), b = random_image(16, 15, 5);
    b.name = "other.png";
    REQUIRE_THROWS_WITH(wc::compare_images(a, b),
                        Catch::Contains("other.png") && Catch::Contains("16x15") && Catch::Contains("16x16"));
}

TEST_CASE("frames and their PNG and EXR files compare alike; linear metrics for linear inputs", "[compare]") {
    wc::Frame f;
    f.width = 24;
    f.height = 16;
    f.exposure = 1.5f;
    std::mt19937 rng(6);
    std::uniform_real_distribution<float> d(0.0f, 0.8f);
    f.rgb.resize(size_t(24) * 16 * 3);
    for (float& v : f.rgb) v = d(rng);
    wc::Frame g = f;
    for (float& v : g.rgb) v *= 1.1f;
    const std::string dir = wc::test::temp_dir("compare");
    const std::string fp = dir + "/f.png", fe = dir + "/f.exr", gp = dir + "/g.png", ge = dir + "/g.exr";
    wc::write_srgb_image(fp, f);
    wc::write_linear_image(fe, f);
    wc::write_srgb_image(gp, g);
    wc::write_linear_image(ge, g);
    const wc::ImageMetrics frames =
        wc::compare_images(wc::compare_image_from_frame(f), wc::compare_image_from_frame(g));
    const wc::ImageMetrics pngs = wc::compare_images(wc::load_compare_image(fp), wc::load_compare_image(gp));
    const wc::ImageMetrics exrs = wc::compare_images(wc::load_compare_image(fe), wc::load_compare_image(ge));
    CHECK(pngs.psnr == frames.psnr);
    CHECK(exrs.psnr == frames.psnr);
    CHECK(pngs.ssim == frames.ssim);
    CHECK_FALSE(pngs.has_linear);
    REQUIRE(exrs.has_linear);
    REQUIRE(frames.has_linear);
    CHECK(exrs.linear_rms == Approx(frames.linear_rms).epsilon(1e-6));
    CHECK(frames.linear_max > 0.0);
    CHECK(frames.linear_max <= 0.1 * 0.8 * 1.5 + 1e-6);
    // A PNG against an EXR of the same frame: the same 8-bit values.
    CHECK(std::isinf(wc::compare_images(wc::load_compare_image(fp), wc::load_compare_image(fe)).psnr));
    REQUIRE_THROWS_WITH(wc::load_compare_image(dir + "/missing.png"), Catch::StartsWith(dir + "/missing.png"));
    std::filesystem::remove_all(dir);
}
