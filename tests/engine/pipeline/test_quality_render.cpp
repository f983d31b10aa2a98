// The quality options through the whole frame (README "Quality options"): each changes only
// what it says, profiling never changes the image, and the options meant to cut aliasing bring
// the frame closer to the supersampled reference.
#include "engine/core/error.h"
#include "engine/image/image_compare.h"
#include "engine/image/image_io.h"
#include "engine/pipeline/pipeline.h"
#include "engine/reference/reference.h"
#include "engine/scene/scene.h"
#include "tests/support.h"

#include <catch2/catch.hpp>

#include <cstring>

namespace {

struct Options {
    bool fast_smith = false, mask_filter = false;
    int rate = 1;
    bool static_per_vertex = false;
    bool profile = false;
    wc::KernelPath kernels = wc::KernelPath::Simd;
    wc::ShadingMode mode = wc::ShadingMode::Analytic;
};

wc::Frame render(const wc::Scene& scene, int width, int height, const Options& o) {
    wc::Renderer renderer(scene);
    wc::RenderSettings settings;
    settings.width = width;
    settings.height = height;
    settings.threads = 2;
    settings.time = 0.3;
    settings.kernels = o.kernels;
    settings.mode = o.mode;
    settings.profile = o.profile;
    settings.quality.fast_smith = o.fast_smith;
    settings.quality.mask_filter = o.mask_filter;
    settings.wet_shading_rate = o.rate;
    settings.static_per_vertex = o.static_per_vertex;
    wc::Frame frame;
    renderer.render(settings, frame);
    return frame;
}

bool same_bits(const wc::Frame& a, const wc::Frame& b) {
    return a.rgb.size() == b.rgb.size() && std::memcmp(a.rgb.data(), b.rgb.data(), a.rgb.size() * sizeof(float)) == 0;
}

}  // namespace

TEST_CASE("quality options: profiling keeps the bits of every combination", "[quality][profile]") {
    const wc::Scene scene = wc::make_default_scene(48);
    for (wc::KernelPath kernels : {wc::KernelPath::Simd, wc::KernelPath::Reference})
        for (int combo = 0; combo < 12; ++combo) {
            Options o;
            o.kernels = kernels;
            o.fast_smith = combo & 1;
            o.mask_filter = combo & 2;
            o.rate = (combo & 12) == 4 ? 2 : 1;
            o.static_per_vertex = combo & 8;
            const wc::Frame plain = render(scene, 160, 96, o);
            o.profile = true;
            const wc::Frame profiled = render(scene, 160, 96, o);
            INFO("kernels " << wc::kernel_path_name(kernels) << " combination " << combo);
            REQUIRE(same_bits(plain, profiled));
            REQUIRE(plain.counters == profiled.counters);
        }
}

TEST_CASE("quality options: the quad rate shares the mask within quads and cuts noise work", "[quality]") {
    const wc::Scene scene = wc::make_default_scene(48);
    Options o;
    o.mode = wc::ShadingMode::WetMask;
    const wc::Frame per_pixel = render(scene, 200, 120, o);
    o.rate = 2;
    const wc::Frame per_quad = render(scene, 200, 120, o);
    REQUIRE(per_quad.counters.shaded_pixels == per_pixel.counters.shaded_pixels);
    REQUIRE(per_quad.counters.noise_evaluations < per_pixel.counters.noise_evaluations);
    REQUIRE(per_quad.counters.noise_evaluations * 2 < per_pixel.counters.noise_evaluations);
    // Wet-mask view: green = M. Within a quad, pixels of one material batch share one M, so
    // at most as many distinct M values per quad as the per-pixel frame has; and the images
    // differ (the mask is not constant over quads).
    REQUIRE_FALSE(same_bits(per_pixel, per_quad));
    size_t quads_uniform = 0, quads = 0;
    for (int y = 0; y + 1 < 120; y += 2)
        for (int x = 0; x + 1 < 200; x += 2) {
            auto m = [&](int dx, int dy) { return per_quad.rgb[(size_t(y + dy) * 200 + x + dx) * 3 + 1]; };
            ++quads;
            quads_uniform += m(0, 0) == m(1, 0) && m(0, 0) == m(0, 1) && m(0, 0) == m(1, 1);
        }
    REQUIRE(double(quads_uniform) / double(quads) > 0.9);
}

TEST_CASE("quality options: fast Smith changes only the specular and stays close", "[quality]") {
    const wc::Scene scene = wc::make_default_scene(48);
    Options o;
    const wc::Frame exact = render(scene, 160, 96, o);
    o.fast_smith = true;
    const wc::Frame fast = render(scene, 160, 96, o);
    REQUIRE_FALSE(same_bits(exact, fast));
    const double psnr = wc::psnr_srgb8(wc::frame_to_srgb8(exact), wc::frame_to_srgb8(fast));
    INFO("fast Smith vs exact: " << psnr << " dB");
    REQUIRE(psnr > 35.0);
}

TEST_CASE("quality options: the print-edge filter brings the frame closer to the reference", "[quality][reference]") {
    const wc::Scene scene = wc::make_default_scene();
    const int w = 192, h = 108;
    wc::ReferenceSettings rs;
    rs.width = w;
    rs.height = h;
    rs.time = 0.3;
    rs.samples_per_side = 6;
    wc::Frame reference;
    wc::render_reference(scene, rs, reference);
    const std::vector<unsigned char> ref8 = wc::frame_to_srgb8(reference);
    Options o;
    const double hard = wc::psnr_srgb8(ref8, wc::frame_to_srgb8(render(scene, w, h, o)));
    o.mask_filter = true;
    const double filtered = wc::psnr_srgb8(ref8, wc::frame_to_srgb8(render(scene, w, h, o)));
    INFO("PSNR vs reference: hard edge " << hard << " dB, filtered " << filtered << " dB");
    REQUIRE(filtered > hard);
}

TEST_CASE("quality options: the static term per vertex is interpolated and close to per pixel", "[quality]") {
    const wc::Scene scene = wc::make_default_scene(48);
    Options o;
    const wc::Frame per_pixel = render(scene, 200, 120, o);
    o.static_per_vertex = true;
    const wc::Frame per_vertex = render(scene, 200, 120, o);
    o.kernels = wc::KernelPath::Reference;
    const wc::Frame per_vertex_reference = render(scene, 200, 120, o);
    REQUIRE_FALSE(same_bits(per_pixel, per_vertex));
    // The SIMD and scalar paths compute the same D, moving term and w from the same
    // interpolated static term: the same mask, so the same wet share.
    REQUIRE(per_vertex.counters.wet_pixels == per_vertex_reference.counters.wet_pixels);
    // One noise evaluation per vertex of the wet mesh instead of one per wet pixel.
    const uint64_t cloth_vertices = 49 * 49;
    REQUIRE(per_vertex.counters.noise_evaluations ==
            per_pixel.counters.noise_evaluations - per_pixel.counters.wet_material_pixels + cloth_vertices);
    const double psnr = wc::psnr_srgb8(wc::frame_to_srgb8(per_pixel), wc::frame_to_srgb8(per_vertex));
    INFO("static term per vertex vs per pixel: " << psnr << " dB");
    REQUIRE(psnr > 30.0);
    wc::RenderSettings bad;
    bad.static_per_vertex = true;
    bad.wet_shading_rate = 2;
    REQUIRE_THROWS_AS(wc::validate_settings(bad), wc::Error);
}
