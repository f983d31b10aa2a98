// wetcloth view's window: the frame loop, the controls and the HUD (README "wetcloth view").
// One thread draws and presents; every frame uses all the renderer's threads, and events are
// handled between frames, so a close request in the middle of a frame ends the loop once that
// frame is presented.
#define SDL_MAIN_HANDLED
#include "apps/view/view_camera.h"
#include "apps/view/view_command.h"
#include "apps/view/view_keys.h"
#include "apps/view/view_script.h"
#include "apps/view/view_text.h"

#include "engine/core/error.h"
#include "engine/image/image_io.h"
#include "engine/profile/budget.h"
#include "engine/profile/device.h"
#include "engine/profile/heatmap.h"
#include "engine/profile/host.h"
#include "engine/profile/profile.h"
#include "engine/raster/raster.h"
#include "wetcloth/material/simd_target.h"

#include <SDL.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <optional>
#include <thread>

namespace wc::app {

void check_view_options(const ViewOptions& o);  // view_command.cpp

namespace {

using Clock = std::chrono::steady_clock;

double ms_since(Clock::time_point start) {
    return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

// SDL's video and timer subsystems for the session's life. Made after the script player, so
// SDL_Quit (which joins the timer thread) runs before the player is destroyed.
// No DISPLAY and no WAYLAND_DISPLAY is no display (SDL would try them anyway, and Wayland's
// client library prints its own line); where it finds none SDL falls back to its offscreen
// driver, which shows nothing: also no display, unless SDL_VIDEODRIVER asked for it.
struct SdlVideo {
    SdlVideo() {
        const char* no_display = "view: no display (set DISPLAY or WAYLAND_DISPLAY, or run headless under xvfb-run -a)";
        const auto set = [](const char* name) { return SDL_getenv(name) && *SDL_getenv(name); };
        if (!set("SDL_VIDEODRIVER") && !set("DISPLAY") && !set("WAYLAND_DISPLAY")) fail(no_display);
        if (SDL_Init(SDL_INIT_VIDEO | SDL_INIT_TIMER) != 0) fail(std::string(no_display) + ": " + SDL_GetError());
        const std::string driver = SDL_GetCurrentVideoDriver() ? SDL_GetCurrentVideoDriver() : "";
        const char* asked = SDL_getenv("SDL_VIDEODRIVER");
        if ((driver == "offscreen" || driver == "dummy") && !(asked && driver == asked)) {
            SDL_Quit();
            fail(no_display);
        }
    }
    ~SdlVideo() { SDL_Quit(); }
    SdlVideo(const SdlVideo&) = delete;
    SdlVideo& operator=(const SdlVideo&) = delete;
};

struct SdlDestroy {
    void operator()(SDL_Window* w) const { SDL_DestroyWindow(w); }
    void operator()(SDL_Renderer* r) const { SDL_DestroyRenderer(r); }
    void operator()(SDL_Texture* t) const { SDL_DestroyTexture(t); }
};

// What the keys and the mouse change besides the camera.
struct Controls {
    double start_time = 0.3, speed = 0.1;
    bool playing = false, hud = true, help = false, cost = false, quit = false;
};

// The last frame's times (ms) and the smoothed rate, for the HUD.
struct LoopTimes {
    double render = 0, srgb = 0, overlay = 0, upload = 0, copy = 0, present = 0, interval = 0, fps = 0;
};

class ViewSession {
public:
    ViewSession(const ViewOptions& o, Prepared& p, std::optional<DeviceProfile> device, ScriptPlayer& player);
    int run();

private:
    void open_window();
    void resize_frame(int width, int height);
    void handle_events();
    void handle_key(const SDL_KeyboardEvent& key);
    void handle_mouse(const SDL_Event& e);
    void set_mode(ShadingMode mode);
    void draw_and_present();
    std::vector<std::string> hud_lines() const;
    std::string verdict_line() const;
    void print_summary(int64_t frames, double seconds) const;

    const ViewOptions& options_;
    Prepared& p_;
    Camera scene_camera_;  // the file's camera (or none), restored while the view is unmoved
    OrbitCamera camera_;
    Controls controls_;
    std::optional<DeviceProfile> device_;
    double host_ghz_ = 0.0;
    ScriptPlayer& player_;
    std::unique_ptr<SDL_Window, SdlDestroy> window_;
    std::unique_ptr<SDL_Renderer, SdlDestroy> renderer_;
    std::unique_ptr<SDL_Texture, SdlDestroy> texture_;
    std::string renderer_name_;
    Renderer frame_renderer_;
    Frame frame_;
    std::vector<unsigned char> srgb_;
    std::vector<unsigned char> shot_;  // the last presented frame, read back (--screenshot)
    int shot_width_ = 0, shot_height_ = 0;
    LoopTimes last_;
    std::vector<double> render_ms_, srgb_ms_, overlay_ms_, upload_ms_, copy_ms_, present_ms_, interval_ms_;
};

ViewSession::ViewSession(const ViewOptions& o, Prepared& p, std::optional<DeviceProfile> device, ScriptPlayer& player)
    : options_(o),
      p_(p),
      scene_camera_(p.scene.camera),
      device_(std::move(device)),
      player_(player),
      frame_renderer_(p.scene) {
    controls_.start_time = p.settings.time;
    controls_.speed = o.speed;
    controls_.playing = o.play;
    controls_.hud = !o.no_hud;
    controls_.cost = o.cost;
    camera_.reset(p.scene, float(p.settings.width) / float(p.settings.height));
    if (!o.orbit.empty()) camera_.set(parse_orbit(o.orbit));
    if (device_) host_ghz_ = host_clock_ghz(std::nullopt);
    attach_probes(p_, frame_renderer_);
    open_window();
}

void ViewSession::open_window() {
    const std::string title = "wetcloth view: " + p_.scene.source;
    window_.reset(SDL_CreateWindow(title.c_str(), SDL_WINDOWPOS_UNDEFINED, SDL_WINDOWPOS_UNDEFINED, p_.settings.width,
                                   p_.settings.height, SDL_WINDOW_RESIZABLE));
    if (!window_) fail(std::string("view: cannot open a window (SDL: ") + SDL_GetError() + ")");
    // Frame pacing: the display's (vsync) unless --fps caps it.
    const uint32_t flags = options_.fps > 0.0 ? 0u : uint32_t(SDL_RENDERER_PRESENTVSYNC);
    renderer_.reset(SDL_CreateRenderer(window_.get(), -1, flags));
    if (!renderer_) fail(std::string("view: cannot create an SDL renderer (SDL: ") + SDL_GetError() + ")");
    SDL_RendererInfo info{};
    if (SDL_GetRendererInfo(renderer_.get(), &info) == 0 && info.name) renderer_name_ = info.name;
    resize_frame(p_.settings.width, p_.settings.height);
}

void ViewSession::resize_frame(int width, int height) {
    p_.settings.width = std::clamp(width, 1, kMaxImageSide);
    p_.settings.height = std::clamp(height, 1, kMaxImageSide);
    // The 8-bit frame goes up as it is: RGB, 3 bytes a pixel, rows top to bottom.
    texture_.reset(SDL_CreateTexture(renderer_.get(), SDL_PIXELFORMAT_RGB24, SDL_TEXTUREACCESS_STREAMING,
                                     p_.settings.width, p_.settings.height));
    if (!texture_) fail(std::string("view: cannot create the frame texture (SDL: ") + SDL_GetError() + ")");
    if (!camera_.moved()) {
        p_.scene.camera = scene_camera_;
        camera_.reset(p_.scene, float(p_.settings.width) / float(p_.settings.height));
    }
}

void ViewSession::set_mode(ShadingMode mode) {
    p_.settings.mode = mode;
    if (mode != ShadingMode::Probe || !p_.instance_probe.empty()) return;
    // Probe mode's first use: bake what the current camera sees, at the current time.
    p_.scene.camera = camera_.moved() ? camera_.camera() : scene_camera_;
    setup_probes(p_, options_.scene, p_.settings.time);
    attach_probes(p_, frame_renderer_);
}

void ViewSession::handle_key(const SDL_KeyboardEvent& key) {
    RenderSettings& s = p_.settings;
    switch (key.keysym.sym) {
        case SDLK_ESCAPE: controls_.quit = true; break;
        case SDLK_h: controls_.help = !controls_.help; break;
        case SDLK_TAB: controls_.hud = !controls_.hud; break;
        case SDLK_c: controls_.cost = !controls_.cost; break;
        case SDLK_SPACE: controls_.playing = !controls_.playing; break;
        case SDLK_PERIOD: s.time += kTimeStep; break;
        case SDLK_COMMA: s.time = std::max(0.0, s.time - kTimeStep); break;
        case SDLK_r: s.time = controls_.start_time; break;
        case SDLK_RIGHTBRACKET: controls_.speed = std::min(kMaxSpeed, controls_.speed * 2.0); break;
        case SDLK_LEFTBRACKET: controls_.speed = std::max(kMinSpeed, controls_.speed / 2.0); break;
        case SDLK_1: set_mode(ShadingMode::Analytic); break;
        case SDLK_2: set_mode(ShadingMode::Probe); break;
        case SDLK_3: set_mode(ShadingMode::WetMask); break;
        case SDLK_f: s.quality.mask_filter = !s.quality.mask_filter; break;
        case SDLK_g: s.quality.fast_smith = !s.quality.fast_smith; break;
        case SDLK_w:  // the quad rate and the per-vertex static term exclude each other
            s.wet_shading_rate = s.wet_shading_rate == 1 ? 2 : 1;
            if (s.wet_shading_rate == 2) s.static_per_vertex = false;
            break;
        case SDLK_v:
            s.static_per_vertex = !s.static_per_vertex;
            if (s.static_per_vertex) s.wet_shading_rate = 1;
            break;
        case SDLK_k: s.kernels = s.kernels == KernelPath::Simd ? KernelPath::Reference : KernelPath::Simd; break;
        case SDLK_0:
        case SDLK_HOME:
            p_.scene.camera = scene_camera_;
            camera_.reset(p_.scene, float(s.width) / float(s.height));
            break;
        case SDLK_LEFT: camera_.rotate(kOrbitDegreesPerKey, 0.0f); break;
        case SDLK_RIGHT: camera_.rotate(-kOrbitDegreesPerKey, 0.0f); break;
        case SDLK_UP: camera_.rotate(0.0f, kOrbitDegreesPerKey); break;
        case SDLK_DOWN: camera_.rotate(0.0f, -kOrbitDegreesPerKey); break;
        case SDLK_EQUALS:
        case SDLK_PLUS:
        case SDLK_KP_PLUS: camera_.zoom(1.0f); break;
        case SDLK_MINUS:
        case SDLK_KP_MINUS: camera_.zoom(-1.0f); break;
        default: break;
    }
}

void ViewSession::handle_mouse(const SDL_Event& e) {
    if (e.type == SDL_MOUSEWHEEL) {
        const float notches = e.wheel.direction == SDL_MOUSEWHEEL_FLIPPED ? -float(e.wheel.y) : float(e.wheel.y);
        if (notches != 0.0f) camera_.zoom(notches);
        return;
    }
    if (e.type != SDL_MOUSEMOTION || (e.motion.xrel == 0 && e.motion.yrel == 0)) return;
    const uint32_t held = e.motion.state;
    const bool shift = (SDL_GetModState() & KMOD_SHIFT) != 0;
    if ((held & (SDL_BUTTON_RMASK | SDL_BUTTON_MMASK)) || ((held & SDL_BUTTON_LMASK) && shift))
        camera_.pan(float(e.motion.xrel), float(e.motion.yrel), p_.settings.height);
    else if (held & SDL_BUTTON_LMASK)
        // The scene turns with the cursor: dragging right moves the eye left, up raises it.
        camera_.rotate(-kOrbitDegreesPerPixel * float(e.motion.xrel), -kOrbitDegreesPerPixel * float(e.motion.yrel));
}

void ViewSession::handle_events() {
    SDL_Event e;
    while (SDL_PollEvent(&e)) {
        if (e.type == SDL_QUIT || (e.type == SDL_WINDOWEVENT && e.window.event == SDL_WINDOWEVENT_CLOSE)) {
            controls_.quit = true;
        } else if (e.type == SDL_WINDOWEVENT && e.window.event == SDL_WINDOWEVENT_SIZE_CHANGED) {
            int w = 0, h = 0;
            if (!options_.size_given && SDL_GetRendererOutputSize(renderer_.get(), &w, &h) == 0 && w > 0 && h > 0 &&
                (w != p_.settings.width || h != p_.settings.height))
                resize_frame(w, h);
        } else if (e.type == script_resize_event()) {
            SDL_SetWindowSize(window_.get(), e.user.code / kResizeCodeBase, e.user.code % kResizeCodeBase);
        } else if (e.type == SDL_KEYDOWN) {
            handle_key(e.key);
        } else {
            handle_mouse(e);
        }
    }
}

std::string fixed(double v, int digits) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.*f", digits, v);
    return buf;
}

// The live frame judged against the device as `wetcloth profile` judges a run (budget.h): its
// stages at this frame's size, threads and SIMD target.
std::string ViewSession::verdict_line() const {
    ProfileResult run;
    run.width = frame_.width;
    run.height = frame_.height;
    run.threads = p_.settings.threads > 0 ? p_.settings.threads : host_core_count();
    const SimdTarget target = active_simd_target();
    run.simd_target = target.name;
    run.simd_bits = target.vector_bits;
    run.stages = frame_stages(frame_, &frame_renderer_.rain_stats());
    const DeviceVerdict v = judge_device(*device_, run, host_ghz_, host_core_count());
    return device_->name + ": " + fixed(v.cycles_per_pixel, 1) + " of " + fixed(v.budget_cycles_per_pixel, 1) +
           " cycles/px, " + (v.fits ? "FITS" : "OVER BUDGET") + ", cut first: " + v.cut_first;
}

std::vector<std::string> ViewSession::hud_lines() const {
    const RenderSettings& s = p_.settings;
    const FrameCounters& c = frame_.counters;
    std::vector<std::string> lines;
    lines.push_back(std::to_string(frame_.width) + "x" + std::to_string(frame_.height) + "  " + fixed(last_.fps, 1) +
                    " fps  frame " + fixed(last_.interval, 1) + " ms  render " + fixed(last_.render, 1) + "  srgb " +
                    fixed(last_.srgb, 2) + "  upload " + fixed(last_.upload, 2) + "  copy " + fixed(last_.copy, 2) +
                    "  present " + fixed(last_.present, 2) + " ms");
    lines.push_back("t " + fixed(s.time, 3) + (controls_.playing ? "  playing " : "  paused ") +
                    fixed(controls_.speed, 3) + "/s  mode " + shading_mode_name(s.mode) + "  kernels " +
                    kernel_path_name(s.kernels) + " " + active_simd_target().name);
    lines.push_back(std::string("quality: mask-filter ") + (s.quality.mask_filter ? "on" : "off") + "  fast-smith " +
                    (s.quality.fast_smith ? "on" : "off") + "  wet-rate " + std::to_string(s.wet_shading_rate) +
                    "  static-per-vertex " + (s.static_per_vertex ? "on" : "off"));
    std::string stages = "ms:";
    for (const StageCost& st : frame_stages(frame_, &frame_renderer_.rain_stats())) {
        if (st.wall_ms <= 0.0 && st.name != "other") continue;
        std::string item = " " + st.name + " " + fixed(st.wall_ms, 2);
        if (stages.size() + item.size() > 64) {
            lines.push_back(stages);
            stages = "  ";
        }
        stages += item;
    }
    lines.push_back(stages);
    const double wet_share = c.wet_material_pixels ? 100.0 * double(c.wet_pixels) / double(c.wet_material_pixels) : 0;
    lines.push_back("px: shaded " + std::to_string(c.shaded_pixels) + "  helper " + std::to_string(c.helper_pixels) +
                    "  wet " + std::to_string(c.wet_pixels) + " (" + fixed(wet_share, 1) + "% of cloth)");
    if (device_) lines.push_back(verdict_line());
    if (controls_.cost) lines.push_back("cost overlay: ns per pixel per 8x8 block, viridis (dark: cheap)");
    lines.push_back("h: keys");
    return lines;
}

void ViewSession::draw_and_present() {
    RenderSettings& s = p_.settings;
    s.profile = controls_.cost;
    p_.scene.camera = camera_.moved() ? camera_.camera() : scene_camera_;
    auto start = Clock::now();
    // The tiles write the finished 8-bit frame (render_srgb8): no float framebuffer, no
    // conversion pass. It is copied because the overlays draw into it.
    const std::vector<uint8_t>& tile_bytes = frame_renderer_.render_srgb8(s, frame_);
    last_.render = ms_since(start);
    start = Clock::now();
    srgb_.assign(tile_bytes.begin(), tile_bytes.end());
    last_.srgb = ms_since(start);
    start = Clock::now();
    const Rgb8View view{srgb_.data(), frame_.width, frame_.height};
    if (controls_.cost)
        blend_heatmap(view, make_heatmap(frame_.profile, frame_.width, frame_.height, HeatmapField::Time), 160);
    const int scale = frame_.width >= 1000 ? 2 : 1;
    const int hud_height = controls_.hud ? draw_panel(view, 0, 0, hud_lines(), scale) : 0;
    if (controls_.help) {
        std::vector<std::string> lines = {"wetcloth view: keys and mouse"};
        for (const std::string& l : view_key_lines()) lines.push_back(l);
        draw_panel(view, 0, hud_height, lines, scale);
    }
    last_.overlay = ms_since(start);
    start = Clock::now();
    SDL_UpdateTexture(texture_.get(), nullptr, srgb_.data(), frame_.width * 3);
    last_.upload = ms_since(start);
    start = Clock::now();
    // The frame scaled to fit the window, centred (letterboxed) when --size fixes it.
    int ow = 0, oh = 0;
    SDL_GetRendererOutputSize(renderer_.get(), &ow, &oh);
    const double fit = std::min(double(ow) / frame_.width, double(oh) / frame_.height);
    const int dw = std::max(1, int(std::lround(frame_.width * fit))),
              dh = std::max(1, int(std::lround(frame_.height * fit)));
    const SDL_Rect dst{(ow - dw) / 2, (oh - dh) / 2, dw, dh};
    SDL_SetRenderDrawColor(renderer_.get(), 0, 0, 0, 255);
    SDL_RenderClear(renderer_.get());
    SDL_RenderCopy(renderer_.get(), texture_.get(), nullptr, &dst);
    last_.copy = ms_since(start);
    if (!options_.screenshot.empty()) {
        // Read back before the present (after it the back buffer is undefined): what the window
        // shows. Not part of the timed presentation.
        shot_.resize(size_t(ow) * size_t(oh) * 3);
        if (SDL_RenderReadPixels(renderer_.get(), nullptr, SDL_PIXELFORMAT_RGB24, shot_.data(), ow * 3) != 0)
            fail(options_.screenshot + ": cannot read the window back (SDL: " + SDL_GetError() + ")");
        shot_width_ = ow;
        shot_height_ = oh;
    }
    start = Clock::now();
    SDL_RenderPresent(renderer_.get());
    last_.present = ms_since(start);
}

void ViewSession::print_summary(int64_t frames, double seconds) const {
    const RenderSettings& s = p_.settings;
    std::printf("view: frames=%lld size=%dx%d t=%.17g speed=%g playing=%s mode=%s camera=%s orbit=%s\n",
                (long long)frames, s.width, s.height, s.time, controls_.speed, controls_.playing ? "yes" : "no",
                shading_mode_name(s.mode), camera_.moved() ? "moved" : "scene", format_orbit(camera_.orbit()).c_str());
    std::printf("view timing: fps=%.2f interval_ms=%.3f render_ms=%.3f srgb_ms=%.3f overlay_ms=%.3f upload_ms=%.3f "
                "copy_ms=%.3f present_ms=%.3f "
                "(medians; SDL video %s, renderer %s)\n",
                seconds > 0.0 ? double(frames) / seconds : 0.0, median_of(interval_ms_), median_of(render_ms_),
                median_of(srgb_ms_), median_of(overlay_ms_), median_of(upload_ms_), median_of(copy_ms_),
                median_of(present_ms_), SDL_GetCurrentVideoDriver(), renderer_name_.c_str());
    if (device_ && frames > 0) std::printf("view device %s\n", verdict_line().c_str());
}

int ViewSession::run() {
    player_.start(SDL_GetWindowID(window_.get()));
    const auto begin = Clock::now();
    auto previous = begin;
    int64_t n = 0;
    for (; options_.frames == 0 || n < options_.frames; ++n) {
        player_.push_frame_events(n);
        handle_events();
        if (controls_.quit) break;
        const auto frame_start = Clock::now();
        const double interval = std::chrono::duration<double, std::milli>(frame_start - previous).count();
        if (controls_.playing) p_.settings.time += controls_.speed * interval / 1000.0;
        if (n > 0) {
            interval_ms_.push_back(interval);
            last_.interval = interval;
            last_.fps = last_.fps > 0.0 ? 0.8 * last_.fps + 0.2 * 1000.0 / interval : 1000.0 / interval;
        }
        previous = frame_start;
        draw_and_present();
        render_ms_.push_back(last_.render);
        srgb_ms_.push_back(last_.srgb);
        overlay_ms_.push_back(last_.overlay);
        upload_ms_.push_back(last_.upload);
        copy_ms_.push_back(last_.copy);
        present_ms_.push_back(last_.present);
        if (options_.fps > 0.0)
            std::this_thread::sleep_until(frame_start + std::chrono::duration_cast<Clock::duration>(
                                                            std::chrono::duration<double>(1.0 / options_.fps)));
    }
    const double seconds = std::chrono::duration<double>(Clock::now() - begin).count();
    if (!options_.screenshot.empty() && !shot_.empty())
        write_rgb8_image(options_.screenshot, shot_width_, shot_height_, shot_);
    print_summary(n, seconds);
    return 0;
}

}  // namespace

int run_view(const ViewOptions& o) {
    check_view_options(o);
    std::optional<DeviceProfile> device;
    if (!o.device.empty()) device = load_device_profile(o.device);
    ScriptPlayer player;
    const SdlVideo sdl;  // no display: one line, exit 1, before the scene is loaded
    if (!o.script.empty()) player.load(load_script(o.script));
    Prepared p = prepare(o.scene);
    if (o.time) p.settings.time = *o.time;
    // The view plays t and holds the pose still: its rain falls on t (README "Rain").
    p.settings.rain_seconds.reset();
    // A device model renders as the device would: its SIMD width, and its cores up to the host's.
    std::optional<ScopedSimdTarget> simd;
    if (device) {
        simd.emplace(best_simd_target_up_to(device->simd_bits));
        if (o.scene.threads == 0) p.settings.threads = std::min(device->cores, host_core_count());
    }
    setup_probes(p, o.scene, p.settings.time);
    ViewSession session(o, p, std::move(device), player);
    return session.run();
}

}  // namespace wc::app
