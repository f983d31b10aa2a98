// Whole-frame tests: the bench scene's wet share grows with t, wet pixels are darker, frames are
// identical for any thread count, and the frame matches the independent llvmpipe peer.
#include "engine/gltf/gltf_loader.h"
#include "engine/image/image_io.h"
#include "engine/pipeline/pipeline.h"
#include "engine/scene/scene.h"
#include "tests/support.h"

#include <catch2/catch.hpp>

#include <cmath>
#include <cstring>
#include <glm/gtc/matrix_transform.hpp>

namespace {

using wc::test::render;  // tests/support.h

double psnr_8bit(const std::vector<unsigned char>& a, const std::vector<float>& b_unit) {
    REQUIRE(a.size() == b_unit.size());
    double se = 0.0;
    for (size_t i = 0; i < a.size(); ++i) {
        double d = double(a[i]) - std::round(double(b_unit[i]) * 255.0);
        se += d * d;
    }
    double mse = se / double(a.size());
    return mse == 0.0 ? 99.0 : 10.0 * std::log10(255.0 * 255.0 / mse);
}

float luminance(const float* rgb) { return 0.2126f * rgb[0] + 0.7152f * rgb[1] + 0.0722f * rgb[2]; }

}  // namespace

TEST_CASE("bench scene: the wet share of cloth pixels rises with t and wet is darker", "[render][bench]") {
    wc::Scene scene = wc::load_gltf(wc::test::shared_path("bench/drape.gltf"));
    double previous = -1.0;
    const double times[] = {0.0, 0.3, 0.6};
    const double low[] = {0.002, 0.40, 0.80}, high[] = {0.10, 0.75, 0.995};
    for (int i = 0; i < 3; ++i) {
        wc::Frame frame = render(scene, 640, 360, times[i]);
        const wc::FrameCounters& c = frame.counters;
        REQUIRE(c.wet_material_pixels > 50000);
        double share = double(c.wet_pixels) / double(c.wet_material_pixels);
        WARN("t = " << times[i] << ": wet share of visible cloth pixels " << share);
        REQUIRE(share > previous);
        REQUIRE(share > low[i]);
        REQUIRE(share < high[i]);
        previous = share;

        // Wet pixels (M > 0 in the wetmask view) are darker on average than dry cloth pixels.
        wc::Frame mask = render(scene, 640, 360, times[i], 2, wc::ShadingMode::WetMask);
        double wet_sum = 0, dry_sum = 0;
        size_t wet_n = 0, dry_n = 0;
        for (size_t p = 0; p < size_t(640) * 360; ++p) {
            bool cloth_wet = mask.rgb[3 * p] == 1.0f;
            bool cloth_dry = mask.rgb[3 * p] == 0.0f && mask.rgb[3 * p + 1] == 0.0f && frame.rgb[3 * p] > 0.3f;
            if (cloth_wet) wet_sum += luminance(&frame.rgb[3 * p]), ++wet_n;
            if (cloth_dry) dry_sum += luminance(&frame.rgb[3 * p]), ++dry_n;
        }
        REQUIRE(wet_n > 100);
        REQUIRE(dry_n > 100);
        WARN("t = " << times[i] << ": mean luminance wet " << wet_sum / wet_n << " dry " << dry_sum / dry_n);
        REQUIRE(wet_sum / wet_n < 0.9 * (dry_sum / dry_n));
    }
}

TEST_CASE("frames are bit-identical for 1 and 2 and 7 threads", "[render][determinism]") {
    wc::Scene bench = wc::load_gltf(wc::test::shared_path("bench/drape.gltf"));
    wc::Scene builtin = wc::make_default_scene();
    for (const wc::Scene* scene : {&bench, &builtin}) {
        wc::Frame one = render(*scene, 421, 237, 0.45, 1);
        for (int threads : {2, 7}) {
            wc::Frame other = render(*scene, 421, 237, 0.45, threads);
            INFO(scene->source << " with " << threads << " threads");
            REQUIRE(other.rgb.size() == one.rgb.size());
            REQUIRE(std::memcmp(other.rgb.data(), one.rgb.data(), one.rgb.size() * sizeof(float)) == 0);
            REQUIRE(wc::frame_to_srgb8(other) == wc::frame_to_srgb8(one));
            REQUIRE(other.counters.shaded_pixels == one.counters.shaded_pixels);
            REQUIRE(other.counters.covered_pixels == one.counters.covered_pixels);
            REQUIRE(other.counters.helper_pixels == one.counters.helper_pixels);
        }
    }
}

TEST_CASE("an 8-bit frame is the linear frame's sRGB bytes, with no float framebuffer", "[render][srgb8]") {
    wc::Scene bench = wc::load_gltf(wc::test::shared_path("bench/drape.gltf"));
    wc::Scene builtin = wc::make_default_scene();
    builtin.exposure = 1.7f;  // the tiles apply the exposure as frame_to_srgb8 does
    for (const wc::Scene* scene : {&bench, &builtin})
        for (wc::ShadingMode mode : {wc::ShadingMode::Analytic, wc::ShadingMode::WetMask})
            for (wc::KernelPath kernels : {wc::KernelPath::Simd, wc::KernelPath::Reference}) {
                wc::Renderer renderer(*scene);
                wc::RenderSettings settings;
                settings.width = 333, settings.height = 201, settings.mode = mode, settings.kernels = kernels;
                wc::Frame linear, eight;
                renderer.render(settings, linear);
                const std::vector<unsigned char> expected = wc::frame_to_srgb8(linear);
                for (int threads : {1, 2, 7}) {
                    INFO(scene->source << " mode " << wc::shading_mode_name(mode) << " kernels "
                                       << wc::kernel_path_name(kernels) << " threads " << threads);
                    settings.threads = threads;
                    const std::vector<uint8_t>& bytes = renderer.render_srgb8(settings, eight);
                    REQUIRE(eight.rgb.empty());
                    REQUIRE(bytes == expected);
                    REQUIRE(wc::frame_to_srgb8(eight) == expected);
                    REQUIRE(eight.counters.framebuffer_bytes == uint64_t(333) * 201 * 3);
                    REQUIRE(eight.counters.shaded_pixels == linear.counters.shaded_pixels);
                }
                // Back to linear: the float framebuffer again, and no stale bytes.
                settings.output = wc::FrameOutput::Linear;
                renderer.render(settings, eight);
                REQUIRE(eight.srgb8.empty());
                REQUIRE(wc::frame_to_srgb8(eight) == expected);
            }
}

TEST_CASE("helper lanes only where a material reads derivatives: none on the bench", "[render][counters]") {
    wc::Scene bench = wc::load_gltf(wc::test::shared_path("bench/drape.gltf"));
    wc::Renderer renderer(bench);
    wc::RenderSettings settings;
    settings.width = 320, settings.height = 180;
    wc::Frame plain, filtered;
    renderer.render(settings, plain);
    settings.quality.mask_filter = true;  // the print-edge filter reads the uv derivatives of wet pixels
    renderer.render(settings, filtered);
    REQUIRE(plain.counters.shaded_pixels == filtered.counters.shaded_pixels);
    REQUIRE(plain.counters.helper_pixels == 0);
    REQUIRE(filtered.counters.helper_pixels > 0);
    REQUIRE((filtered.counters.wet_material_pixels + filtered.counters.helper_pixels) % 4 == 0);
}

TEST_CASE("bench frame matches the llvmpipe peer at PSNR >= 40 dB", "[render][peer]") {
    wc::Scene scene = wc::load_gltf(wc::test::shared_path("bench/drape.gltf"));
    for (const char* t : {"0", "0.3", "0.6"}) {
        wc::Frame frame = render(scene, 1280, 720, std::stod(t));
        wc::ImageRGB peer = wc::read_image_rgb(wc::test::data_path(std::string("peer/analytic_t") + t + ".png"));
        REQUIRE(peer.width == 1280);
        REQUIRE(peer.height == 720);
        double psnr = psnr_8bit(wc::frame_to_srgb8(frame), peer.rgb);
        WARN("t = " << t << ": PSNR against the llvmpipe peer " << psnr << " dB");
        REQUIRE(psnr >= 40.0);
    }
}

TEST_CASE("counters add up and every pixel is finite", "[render][counters]") {
    wc::Scene scene = wc::load_gltf(wc::test::shared_path("bench/drape.gltf"));
    wc::Frame frame = render(scene, 333, 201, 0.3);
    const wc::FrameCounters& c = frame.counters;
    REQUIRE(c.triangles_in == 73728 + 2);
    REQUIRE(c.shaded_pixels <= size_t(333) * 201);
    REQUIRE(c.covered_pixels >= c.shaded_pixels);
    REQUIRE(c.shaded_pixels > 30000);
    REQUIRE(c.triangles_setup + c.triangles_culled >= c.triangles_in - c.triangles_nonfinite);
    for (float v : frame.rgb) REQUIRE(std::isfinite(v));
}

TEST_CASE("the built-in scene renders wet prints without any file", "[render][default]") {
    wc::Scene scene = wc::make_default_scene();
    REQUIRE(scene.source == "<built-in>");
    wc::Frame frame = render(scene, 320, 180, scene.time.value_or(0.3));
    REQUIRE(frame.counters.wet_material_pixels > 5000);
    REQUIRE(frame.counters.wet_pixels > frame.counters.wet_material_pixels / 5);
    REQUIRE(frame.counters.wet_pixels < frame.counters.wet_material_pixels);
    for (float v : frame.rgb) REQUIRE(std::isfinite(v));
}

TEST_CASE("a camera inside the scene clips at the near plane without NaN", "[render][clip]") {
    wc::Scene scene = wc::load_gltf(wc::test::shared_path("bench/drape.gltf"));
    // Camera just above the cloth looking across it: triangles cross the near plane and reach
    // far outside the guard band.
    scene.camera.world = glm::inverse(
        glm::lookAt(glm::vec3(0.0f, 0.1f, 0.9f), glm::vec3(0.0f, 0.3f, -1.0f), glm::vec3(0.0f, 1.0f, 0.0f)));
    wc::Frame frame = render(scene, 256, 144, 0.3);
    REQUIRE(frame.counters.triangles_clipped > 0);
    REQUIRE(frame.counters.shaded_pixels > 256 * 144 / 2);
    for (float v : frame.rgb) REQUIRE(std::isfinite(v));
}

TEST_CASE("a profiled frame has the unprofiled bits and its blocks add up to the frame", "[render][profile]") {
    wc::Scene scene = wc::load_gltf(wc::test::shared_path("bench/drape.gltf"));
    for (wc::KernelPath kernels : {wc::KernelPath::Simd, wc::KernelPath::Reference}) {
        wc::Renderer renderer(scene);
        wc::RenderSettings settings;
        settings.width = 333;
        settings.height = 201;
        settings.threads = 2;
        settings.kernels = kernels;
        wc::Frame plain, profiled;
        renderer.render(settings, plain);
        settings.profile = true;
        renderer.render(settings, profiled);
        REQUIRE(plain.profile.blocks.empty());
        REQUIRE(std::memcmp(plain.rgb.data(), profiled.rgb.data(), plain.rgb.size() * sizeof(float)) == 0);
        const wc::FrameProfile& p = profiled.profile;
        REQUIRE(p.blocks_x == 42);
        REQUIRE(p.blocks_y == 26);
        REQUIRE(p.blocks.size() == size_t(42 * 26));
        uint64_t covered = 0, shaded = 0, helper = 0, wet = 0;
        double time_ms = 0.0;
        for (const wc::BlockCost& b : p.blocks) {
            covered += b.covered, shaded += b.shaded, helper += b.helper, wet += b.wet;
            time_ms += b.time_ns * 1e-6;
            REQUIRE(b.shaded <= 64);
        }
        const wc::FrameCounters& c = profiled.counters;
        REQUIRE(covered == c.covered_pixels);
        REQUIRE(shaded == c.shaded_pixels);
        REQUIRE(helper == c.helper_pixels);
        REQUIRE(wet == c.wet_pixels);
        REQUIRE(c == plain.counters);
        // Every timed part of the tile stage lands in some block.
        const wc::FrameTimings& t = profiled.timings;
        const double tile_ms = t.raster_thread_ms + t.gather_thread_ms + t.shade_thread_ms + t.write_thread_ms;
        REQUIRE(time_ms == Approx(tile_ms).epsilon(0.01));
        const double parts = p.texture_ms + p.mask_noise_ms + p.threshold_noise_ms + p.brdf_ms + p.probe_ms;
        REQUIRE(parts <= t.shade_thread_ms * 1.0001);
        REQUIRE(p.mask_noise_ms > 0.0);
        REQUIRE(p.threshold_noise_ms > 0.0);
        // Deterministic counters of the frame: (O + 2) noise evaluations per wet-material pixel,
        // every pixel written once as float RGB.
        REQUIRE(c.noise_evaluations == c.wet_material_pixels * 4);
        REQUIRE(c.framebuffer_bytes == uint64_t(333) * 201 * 12);
    }
}
