// Runs a program as a child process with a time limit and reports what it printed, how it ended,
// how long it took and its peak memory (wait4's ru_maxrss), for the hostile-input tests: each bad
// file must end the app with one error line, quickly and in bounded memory.
#pragma once

#include <string>
#include <vector>

namespace wc::hard {

struct RunResult {
    int exit_code = -1;      // when it exited
    int signal = 0;          // when a signal ended it
    bool timed_out = false;  // killed after the time limit
    std::string out, err;
    double seconds = 0.0;
    long max_rss_kb = 0;
};

// argv[0] is the program's path. stdin reads `stdin_text`. A child still running after
// `timeout_s` seconds is killed (SIGKILL).
RunResult run_process(const std::vector<std::string>& argv, const std::string& stdin_text, double timeout_s);

// Lines of `text` (without their newlines; a last line without one counts).
std::vector<std::string> lines_of(const std::string& text);

}  // namespace wc::hard
