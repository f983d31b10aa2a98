// The view's input scripts (apps/view/view_script.h).
#include "apps/view/view_script.h"

#include "engine/core/error.h"

#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <fstream>
#include <sstream>

namespace wc::app {

namespace {

struct LineParser {
    std::string where;  // "FILE line N"
    std::istringstream words;
    int mouse_x = 0, mouse_y = 0;

    [[noreturn]] void bad(const std::string& what) const { fail(where + ": " + what); }

    int64_t integer(const char* what, int64_t lo, int64_t hi) {
        std::string w;
        if (!(words >> w)) bad(std::string("expected ") + what);
        char* end = nullptr;
        errno = 0;
        const long long v = std::strtoll(w.c_str(), &end, 10);
        if (end == w.c_str() || *end != '\0' || errno == ERANGE || v < lo || v > hi)
            bad(std::string(what) + " '" + w + "': expected an integer " + std::to_string(lo) + ".." +
                std::to_string(hi));
        return v;
    }

    uint8_t button() {
        std::string w;
        if (!(words >> w) || w == "left") return SDL_BUTTON_LEFT;
        if (w == "middle") return SDL_BUTTON_MIDDLE;
        if (w == "right") return SDL_BUTTON_RIGHT;
        bad("button '" + w + "': expected left, middle or right");
    }

    SDL_Event mouse_button(bool down, int x, int y, uint8_t b) {
        SDL_Event e{};
        e.type = down ? SDL_MOUSEBUTTONDOWN : SDL_MOUSEBUTTONUP;
        e.button.button = b;
        e.button.state = down ? SDL_PRESSED : SDL_RELEASED;
        e.button.clicks = 1;
        e.button.x = mouse_x = x;
        e.button.y = mouse_y = y;
        return e;
    }

    SDL_Event motion(int x, int y, uint32_t state) {
        SDL_Event e{};
        e.type = SDL_MOUSEMOTION;
        e.motion.state = state;
        e.motion.x = x;
        e.motion.y = y;
        e.motion.xrel = x - mouse_x;
        e.motion.yrel = y - mouse_y;
        mouse_x = x;
        mouse_y = y;
        return e;
    }

    void key(std::vector<SDL_Event>& out) {
        std::string name;
        if (!(words >> name)) bad("expected a key name after 'key'");
        uint16_t mod = KMOD_NONE;
        std::string base = name;
        if (base.rfind("shift+", 0) == 0) {
            mod = KMOD_LSHIFT;
            base = base.substr(6);
        }
        // Punctuation by name as well as by character ("period" or ".").
        static const std::pair<const char*, const char*> aliases[] = {
            {"period", "."}, {"comma", ","}, {"leftbracket", "["}, {"rightbracket", "]"},
            {"equals", "="}, {"minus", "-"}, {"plus", "+"}};
        for (const auto& [alias, key] : aliases)
            if (base == alias) base = key;
        const SDL_Keycode sym = SDL_GetKeyFromName(base.c_str());
        if (sym == SDLK_UNKNOWN) bad("key '" + name + "': not an SDL key name (a, 1, space, period, ., left, ...)");
        for (bool down : {true, false}) {
            SDL_Event e{};
            e.type = down ? SDL_KEYDOWN : SDL_KEYUP;
            e.key.state = down ? SDL_PRESSED : SDL_RELEASED;
            e.key.keysym.sym = sym;
            e.key.keysym.mod = mod;
            out.push_back(e);
        }
    }

    void event(std::vector<SDL_Event>& out) {
        std::string kind;
        if (!(words >> kind)) bad("expected an event after the time");
        constexpr int64_t kPos = 1 << 20;
        if (kind == "key") {
            key(out);
        } else if (kind == "press" || kind == "release") {
            const int x = int(integer("X", -kPos, kPos)), y = int(integer("Y", -kPos, kPos));
            out.push_back(mouse_button(kind == "press", x, y, button()));
        } else if (kind == "move") {
            const int x = int(integer("X", -kPos, kPos)), y = int(integer("Y", -kPos, kPos));
            out.push_back(motion(x, y, (words >> std::ws).eof() ? 0u : SDL_BUTTON(button())));
        } else if (kind == "drag") {
            const int dx = int(integer("DX", -kPos, kPos)), dy = int(integer("DY", -kPos, kPos));
            const uint8_t b = button();
            out.push_back(mouse_button(true, mouse_x, mouse_y, b));
            out.push_back(motion(mouse_x + dx, mouse_y + dy, SDL_BUTTON(b)));
            out.push_back(mouse_button(false, mouse_x, mouse_y, b));
        } else if (kind == "wheel") {
            SDL_Event e{};
            e.type = SDL_MOUSEWHEEL;
            e.wheel.y = int(integer("N", -1000, 1000));
            e.wheel.preciseY = float(e.wheel.y);
            e.wheel.direction = SDL_MOUSEWHEEL_NORMAL;
            out.push_back(e);
        } else if (kind == "resize") {
            SDL_Event e{};
            e.type = script_resize_event();
            const int w = int(integer("W", 1, 8192)), h = int(integer("H", 1, 8192));
            e.user.code = w * kResizeCodeBase + h;
            out.push_back(e);
        } else if (kind == "close") {
            SDL_Event e{};
            e.type = SDL_WINDOWEVENT;
            e.window.event = SDL_WINDOWEVENT_CLOSE;
            out.push_back(e);
        } else {
            bad("unknown event '" + kind + "' (key, press, release, move, drag, wheel, resize, close)");
        }
        std::string rest;
        if (words >> rest) bad("unexpected '" + rest + "' at the end of the line");
    }
};

}  // namespace

uint32_t script_resize_event() {
    static const uint32_t type = SDL_RegisterEvents(1);
    return type;
}

std::vector<ScriptEvent> load_script(const std::string& path) {
    std::ifstream file(path);
    if (!file) fail(path + ": cannot read the script (--script)");
    std::vector<ScriptEvent> events;
    std::string line;
    LineParser p;
    for (int number = 1; std::getline(file, line); ++number) {
        line = line.substr(0, line.find('#'));
        p.where = path + " line " + std::to_string(number);
        p.words = std::istringstream(line);
        std::string when;
        if (!(p.words >> when)) continue;
        ScriptEvent e;
        if (when == "at")
            e.timed = true;
        else if (when != "frame")
            p.bad("'" + when + "': a line starts with 'frame N' or 'at MS'");
        e.when = p.integer(e.timed ? "MS" : "N", 0, int64_t(1) << 40);
        p.event(e.events);
        events.push_back(std::move(e));
    }
    if (file.bad()) fail(path + ": cannot read the script (--script)");
    // Same-time events keep their file order.
    std::stable_sort(events.begin(), events.end(), [](const ScriptEvent& a, const ScriptEvent& b) {
        return a.timed != b.timed ? !a.timed : a.when < b.when;
    });
    return events;
}

namespace {

void push_all(std::vector<SDL_Event> events, uint32_t window_id) {
    for (SDL_Event& e : events) {
        switch (e.type) {
            case SDL_KEYDOWN:
            case SDL_KEYUP: e.key.windowID = window_id; break;
            case SDL_MOUSEBUTTONDOWN:
            case SDL_MOUSEBUTTONUP: e.button.windowID = window_id; break;
            case SDL_MOUSEMOTION: e.motion.windowID = window_id; break;
            case SDL_MOUSEWHEEL: e.wheel.windowID = window_id; break;
            case SDL_WINDOWEVENT: e.window.windowID = window_id; break;
            default:
                if (e.type >= SDL_USEREVENT) e.user.windowID = window_id;
                break;
        }
        e.common.timestamp = SDL_GetTicks();
        SDL_PushEvent(&e);
    }
}

}  // namespace

void ScriptPlayer::start(uint32_t window_id) {
    window_id_ = window_id;
    start_ms_ = SDL_GetTicks();
    next_timed_ = size_t(std::find_if(events_.begin(), events_.end(), [](const ScriptEvent& e) { return e.timed; }) -
                         events_.begin());
    if (next_timed_ < events_.size())
        timer_ = SDL_AddTimer(uint32_t(std::max<int64_t>(events_[next_timed_].when, 1)), on_timer, this);
}

// On SDL's timer thread: pushes the due "at" events and returns the delay to the next one (0:
// none left, the timer stops). SDL_PushEvent is thread-safe; nothing else is shared.
uint32_t ScriptPlayer::on_timer(uint32_t, void* self) {
    auto* p = static_cast<ScriptPlayer*>(self);
    const int64_t now = int64_t(SDL_GetTicks() - p->start_ms_);
    while (p->next_timed_ < p->events_.size() && p->events_[p->next_timed_].when <= now)
        push_all(p->events_[p->next_timed_++].events, p->window_id_);
    if (p->next_timed_ == p->events_.size()) return 0;
    return uint32_t(std::max<int64_t>(p->events_[p->next_timed_].when - now, 1));
}

void ScriptPlayer::push_frame_events(int64_t frame) {
    for (const ScriptEvent& e : events_)
        if (!e.timed && e.when == frame) push_all(e.events, window_id_);
}

}  // namespace wc::app
