#include "engine/pipeline/renderer_impl.h"

#include "engine/core/error.h"
#include "wetcloth/material/brdf.h"  // kPi

#include <glm/gtc/matrix_inverse.hpp>
#include <glm/gtc/matrix_transform.hpp>

#include <algorithm>
#include <string>

namespace wc {

using pipeline_detail::Clock;
using pipeline_detail::kTrianglesPerChunk;
using pipeline_detail::ms_since;

Renderer::Impl::Impl(const Scene& s) : scene(s) {
    vertices.resize(scene.instances.size());
    instance_first_triangle.resize(scene.instances.size() + 1, 0);
    for (size_t i = 0; i < scene.instances.size(); ++i) {
        const Mesh& mesh = scene.meshes[scene.instances[i].mesh];
        instance_first_triangle[i + 1] = instance_first_triangle[i] + uint32_t(mesh.indices.size() / 3);
    }
    triangle_count = instance_first_triangle.back();
    uint32_t chunk_count = (triangle_count + kTrianglesPerChunk - 1) / kTrianglesPerChunk;
    chunks.resize(chunk_count);
    for (uint32_t c = 0; c < chunk_count; ++c) {
        chunks[c].first_triangle = c * kTrianglesPerChunk;
        chunks[c].triangle_count = std::min(kTrianglesPerChunk, triangle_count - c * kTrianglesPerChunk);
    }
}

Renderer::Renderer(const Scene& scene) : impl_(std::make_unique<Impl>(scene)) {}
Renderer::~Renderer() = default;

void Renderer::set_probes(std::vector<ProbeView> probes, std::vector<int> instance_probe) {
    if (instance_probe.size() != impl_->scene.instances.size())
        fail("set_probes: " + std::to_string(instance_probe.size()) + " instance entries for " +
             std::to_string(impl_->scene.instances.size()) + " instances");
    for (int p : instance_probe)
        if (p < -1 || p >= int(probes.size())) fail("set_probes: probe index " + std::to_string(p) + " out of range");
    impl_->probes = std::move(probes);
    impl_->instance_probe = std::move(instance_probe);
}

FrameSetup make_frame_setup(const Scene& scene, int width, int height) {
    FrameSetup f;
    float aspect = float(width) / float(height);
    Camera camera = scene.camera.present ? scene.camera : frame_scene_bounds(scene, aspect);
    f.camera_world = camera.world;
    f.view = glm::inverse(camera.world);
    // The image's own aspect, as the peer does (a glTF aspectRatio that differs would stretch).
    f.proj = camera.zfar > camera.znear ? glm::perspective(camera.yfov, aspect, camera.znear, camera.zfar)
                                        : glm::infinitePerspective(camera.yfov, aspect, camera.znear);
    f.view_proj = f.proj * f.view;
    f.camera_position = glm::vec3(camera.world[3]);

    AnalyticLighting& lighting = f.lighting;
    lighting.ambient_radiance = scene.ambient_radiance;
    for (const DirectionalLight& light : scene.lights) {
        if (lighting.light_count == kMaxDirectionalLights) break;
        lighting.to_light[lighting.light_count] = light.to_light;
        lighting.irradiance[lighting.light_count] = light.irradiance;
        ++lighting.light_count;
    }
    if (scene.lights.empty()) {
        // A file without lights (most asset files) gets a documented default: a sun from above
        // the camera's right shoulder, and a sky-like ambient unless the file sets one.
        glm::vec3 right = glm::vec3(camera.world[0]), up = glm::vec3(camera.world[1]),
                  back = glm::vec3(camera.world[2]);
        lighting.light_count = 1;
        lighting.to_light[0] = glm::normalize(0.35f * right + 0.8f * up + 0.5f * back);
        lighting.irradiance[0] = glm::vec3(3.0f, 2.91f, 2.76f);
        if (scene.ambient_radiance == glm::vec3(0.0f)) lighting.ambient_radiance = glm::vec3(0.18f, 0.2f, 0.24f);
    }
    return f;
}

void Renderer::Impl::prepare_frame() {
    const FrameSetup setup = make_frame_setup(scene, settings.width, settings.height);
    view_proj = setup.view_proj;
    camera_position = setup.camera_position;
    proj_y = setup.proj[1][1];
    // glm::perspective's far plane from the matrix (proj[2][2] = -(f + n) / (f - n), proj[3][2] =
    // -2 f n / (f - n)); infinitePerspective has proj[2][2] = -1: no far plane.
    zfar = setup.proj[2][2] > -1.0f ? setup.proj[3][2] / (setup.proj[2][2] + 1.0f) : 0.0f;
    lighting = setup.lighting;
    direct_lighting = lighting;
    direct_lighting.ambient_radiance = glm::vec3(0.0f);

    wet_frames.assign(scene.materials.size(), WetFrame{});
    for (size_t m = 0; m < scene.materials.size(); ++m)
        if (scene.materials[m].wet) wet_frames[m] = make_wet_frame(scene.materials[m].wet_params, settings.time);

    tiles_x = (settings.width + kTileSize - 1) / kTileSize;
    tiles_y = (settings.height + kTileSize - 1) / kTileSize;
    // Guard band in NDC units: kGuardBandPixels from the centre on each axis.
    guard_x = std::max(1.0f, kGuardBandPixels / (0.5f * float(settings.width)));
    guard_y = std::max(1.0f, kGuardBandPixels / (0.5f * float(settings.height)));
    // The kernel path, once per frame: every stage calls through these tables.
    shade = &pipeline_detail::shade_kernels(settings.kernels);
    tile = &tile_kernels(settings.kernels);
}

void Renderer::Impl::use_threads(int requested) {
    const int threads = requested > 0 ? requested : default_concurrency();
    if (arena && arena->threads() == threads) return;
    // Kept for the renderer's life: a new arena every frame would churn TBB's worker pool.
    arena.reset();
    arena = std::make_unique<ThreadArena>(threads);
}

// The frame's size, constants and kernels, and every per-thread tally and the profile reset.
void Renderer::Impl::begin_frame(Frame& frame) {
    frame.width = settings.width;
    frame.height = settings.height;
    frame.exposure = scene.exposure;
    const size_t values = size_t(settings.width) * settings.height * 3;
    // Only the output asked for exists: an 8-bit frame has no float framebuffer.
    if (settings.output == FrameOutput::Srgb8) {
        std::vector<float>().swap(frame.rgb);
        frame.srgb8.resize(values);
    } else {
        std::vector<uint8_t>().swap(frame.srgb8);
        frame.rgb.resize(values);
    }
    prepare_frame();
    for (TileScratch& s : scratch) {
        s.counters = FrameCounters{};
        s.shade->filled_material = -1;  // the scene's materials may have changed between frames
        s.raster_ms = s.gather_ms = s.shade_ms = s.write_ms = s.rain_ms = s.profile_ms = 0;
        s.rain = RainTileCounts{};
        s.texture_ms = s.mask_noise_ms = s.threshold_noise_ms = s.brdf_ms = s.probe_ms = 0;
    }
    FrameProfile& prof = frame.profile;
    prof = FrameProfile{};
    if (settings.profile) {
        prof.blocks_x = (settings.width + kBlockSize - 1) / kBlockSize;
        prof.blocks_y = (settings.height + kBlockSize - 1) / kBlockSize;
        prof.blocks.assign(size_t(prof.blocks_x) * prof.blocks_y, BlockCost{});
    }
    frame.timings = FrameTimings{};
}

// vertex -> triangle setup and binning (per chunk) -> merge -> tiles, each stage timed.
void Renderer::Impl::run_stages(Frame& frame) {
    FrameTimings& tm = frame.timings;
    auto t = Clock::now();
    vertex_stage();
    tm.vertex_ms = ms_since(t);
    t = Clock::now();
    parallel_for(size_t(0), chunks.size(), [&](size_t c) { triangle_stage(chunks[c]); });
    tm.setup_bin_ms = ms_since(t);
    t = Clock::now();
    merge_bins(tm);
    tm.merge_ms = ms_since(t);
    t = Clock::now();
    rain_stage();
    rain_stats.generate_ms = ms_since(t);
    t = Clock::now();
    parallel_for(0, tiles_x * tiles_y, [&](int tile) { tile_stage(tile, frame); });
    tm.tiles_ms = ms_since(t);
}

// The frame's streaks (README "Rain"), their radiance, and their tiles' lists. Serial: the
// streaks' ids, which fix the blending order at every pixel, are their generation order.
void Renderer::Impl::rain_stage() {
    rain_stats = RainStats{};
    rain_tile_list.clear();
    rain.clear();
    const RainParams& params = scene.rain;
    if (!params.enabled) return;
    rain_stats.enabled = true;
    // A drop refracts light from a wide cone of the scene (Garg and Nayar 2006), so its radiance
    // is taken as that of a white Lambertian surface under the frame's lights (ambient plus each
    // light's irradiance / pi), times the scene's brightness.
    glm::vec3 radiance = lighting.ambient_radiance;
    for (int k = 0; k < lighting.light_count; ++k) radiance += lighting.irradiance[k] * (1.0f / kPi);
    radiance *= float(params.brightness);
    rain_color[0] = radiance.r, rain_color[1] = radiance.g, rain_color[2] = radiance.b;
    const float brightest = std::max({radiance.r, radiance.g, radiance.b});
    RainView rv;
    rv.view_proj = view_proj;
    rv.camera_position = camera_position;
    rv.proj_y = proj_y;
    rv.zfar = zfar;
    rv.width = settings.width;
    rv.height = settings.height;
    rv.seconds = settings.rain_seconds.value_or(settings.time);
    // A streak whose most opaque pixel would move a colour by under 1/256 (after exposure: about
    // one 8-bit step at mid grey) is generated and counted but not drawn. Most of a view's drops
    // are far, faint ones (the frustum's volume grows with depth cubed): at the defaults this
    // keeps the drops within about 8 m and cuts the blending by an order of magnitude.
    const float visible = brightest * scene.exposure;
    rv.min_alpha = visible > 0.0f ? float(1.0 / 256.0) / visible : 2.0f;
    RainGenCounts gc;
    try {
        generate_rain(params, rv, rain, gc);
    } catch (const Error& e) {
        // The cap depends on this frame's view, so it is refused here, naming the scene's file.
        fail(scene.source + ": " + e.what());
    }
    bin_rain(rain, tiles_x, tiles_y, rain_tile_offsets, rain_tile_list);
    rain_stats.cells = gc.cells;
    rain_stats.generated = gc.generated;
    rain_stats.drawn = rain.size();
    rain_stats.bin_entries = rain_tile_list.size();
}

// The chunks' and threads' counters, thread times and profile parts into the frame.
void Renderer::Impl::sum_frame(Frame& frame) {
    FrameCounters total;
    for (const Chunk& c : chunks) total += c.counters;
    FrameTimings& tm = frame.timings;
    FrameProfile& prof = frame.profile;
    for (const TileScratch& s : scratch) {
        total += s.counters;
        tm.raster_thread_ms += s.raster_ms;
        tm.gather_thread_ms += s.gather_ms;
        tm.shade_thread_ms += s.shade_ms;
        tm.write_thread_ms += s.write_ms;
        tm.profile_thread_ms += s.profile_ms;
        rain_stats.pixels += s.rain.pixels;
        rain_stats.blend_thread_ms += s.rain_ms;
        prof.texture_ms += s.texture_ms;
        prof.mask_noise_ms += s.mask_noise_ms;
        prof.threshold_noise_ms += s.threshold_noise_ms;
        prof.brdf_ms += s.brdf_ms;
        prof.probe_ms += s.probe_ms;
    }
    for (const InstanceVertices& v : vertices) total.noise_evaluations += v.has_static ? v.gather.size() : 0;
    frame.counters = total;
}

void Renderer::render(const RenderSettings& settings, Frame& frame) {
    validate_settings(settings);
    Impl& im = *impl_;
    const auto frame_start = Clock::now();
    im.use_threads(settings.threads);
    im.settings = settings;
    im.begin_frame(frame);
    im.arena->execute([&] { im.run_stages(frame); });
    im.sum_frame(frame);
    frame.timings.total_ms = ms_since(frame_start);
}

const RainStats& Renderer::rain_stats() const { return impl_->rain_stats; }
const RainStreaks& Renderer::rain_streaks() const { return impl_->rain; }

const std::vector<uint8_t>& Renderer::render_srgb8(RenderSettings settings, Frame& frame) {
    settings.output = FrameOutput::Srgb8;
    render(settings, frame);
    return frame.srgb8;
}

}  // namespace wc
