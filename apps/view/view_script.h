// The view's input scripts (--script FILE): timed key and mouse events, pushed into SDL's event
// queue as if a user had made them, so they go through the same handler. The format (README
// "wetcloth view"), one event per line, '#' starts a comment:
//
//   frame N EVENT     handled before frame N (0 = the first) is drawn
//   at MS EVENT       pushed MS milliseconds after the first frame starts, from SDL's timer
//                     thread: it can arrive in the middle of a frame
//
// EVENT is one of: key NAME (an SDL key name: a, 1, space, period, left, right, ...; a press
// and a release; shift+NAME holds shift), press X Y [left|middle|right], release X Y [BUTTON],
// move X Y [BUTTON] (motion to X, Y with BUTTON held, relative to the last position),
// drag DX DY [BUTTON] (press at the last mouse position, move by DX, DY, release), wheel N (N notches,
// positive towards the scene), resize W H (the window resized to W x H, as a user dragging its
// border would), close (the window's close button).
#pragma once

#include <SDL.h>

#include <cstdint>
#include <string>
#include <vector>

namespace wc::app {

struct ScriptEvent {
    bool timed = false;             // "at MS": pushed by the timer; else "frame N"
    int64_t when = 0;               // frame index or milliseconds
    std::vector<SDL_Event> events;  // what it pushes, in order (window ids filled when pushed)
};

// The event type of a scripted resize: an SDL user event, code = width x kResizeCodeBase + height.
uint32_t script_resize_event();
inline constexpr int kResizeCodeBase = 16384;

// Parses a script; wc::Error("FILE line N: ...") on any malformed line. Needs SDL's video
// subsystem (its key names).
std::vector<ScriptEvent> load_script(const std::string& path);

// Plays a script: due frame events on each frame, timed ones from an SDL timer. The timer
// thread reads the player: it must outlive SDL_Quit, which joins that thread.
class ScriptPlayer {
public:
    ScriptPlayer() = default;
    ScriptPlayer(const ScriptPlayer&) = delete;
    ScriptPlayer& operator=(const ScriptPlayer&) = delete;
    void load(std::vector<ScriptEvent> events) { events_ = std::move(events); }
    void start(uint32_t window_id);         // arms the timer for the "at" events
    void push_frame_events(int64_t frame);  // pushes the "frame N" events for this frame

private:
    static uint32_t on_timer(uint32_t interval, void* self);
    std::vector<ScriptEvent> events_;
    uint32_t window_id_ = 0;
    uint32_t start_ms_ = 0;
    size_t next_timed_ = 0;
    SDL_TimerID timer_ = 0;
};

}  // namespace wc::app
