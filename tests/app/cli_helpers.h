// Helpers for the command-line tests: run the app, inspect its one-line messages, look at the
// files it left behind.
#pragma once

#include "engine/image/image_io.h"
#include "tests/support.h"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <array>
#include <atomic>
#include <cstdio>
#include <initializer_list>
#include <regex>
#include <sstream>
#include <string>
#include <sys/wait.h>
#include <thread>
#include <vector>

namespace wc::test::cli {

namespace fs = std::filesystem;

// Single-quotes a word for /bin/sh (run_app hands its argument string to the shell).
inline std::string q(const std::string& word) {
    std::string out = "'";
    for (char c : word) {
        if (c == '\'')
            out += "'\\''";
        else
            out += c;
    }
    return out + "'";
}

struct Result {
    int code = -1;
    std::string out;  // stdout + stderr
};

inline Result app(const std::string& args, const std::string& stdin_file = "") {
    Result r;
    r.code = run_app(args, &r.out, stdin_file);
    return r;
}

// Runs several app commands at once (each: arguments, optional stdin file), as run_app would run
// each: the app's start-up (it links a few hundred shared libraries) dominates these tests, and
// the commands are independent. No Catch assertions run off the main thread.
struct Command {
    std::string args;
    std::string stdin_file;
};

inline std::vector<Result> app_batch(const std::vector<Command>& commands) {
    std::vector<Result> results(commands.size());
    std::atomic<size_t> next{0};
    auto worker = [&] {
        for (size_t i; (i = next++) < commands.size();) {
            const Command& c = commands[i];
            std::string cmd = std::string("'") + WETCLOTH_APP_PATH + "' " + c.args;
            cmd += c.stdin_file.empty() ? " < /dev/null" : " < '" + c.stdin_file + "'";
            cmd += " 2>&1";
            FILE* pipe = ::popen(cmd.c_str(), "r");
            if (!pipe) {
                results[i].code = -1;
                results[i].out = "popen failed";
                continue;
            }
            std::array<char, 4096> buf{};
            size_t got = 0;
            while ((got = std::fread(buf.data(), 1, buf.size(), pipe)) > 0) results[i].out.append(buf.data(), got);
            int status = ::pclose(pipe);
            results[i].code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
        }
    };
    unsigned n = std::max(2u, std::min(6u, std::thread::hardware_concurrency()));
    std::vector<std::thread> threads;
    for (unsigned k = 0; k < n && k < commands.size(); ++k) threads.emplace_back(worker);
    for (std::thread& t : threads) t.join();
    for (const Result& r : results) REQUIRE(r.code != -1);
    return results;
}

// Lines of `text` that are not empty (a trailing '\r' counts as part of the line).
inline std::vector<std::string> nonempty_lines(const std::string& text) {
    std::vector<std::string> lines;
    std::istringstream s(text);
    std::string line;
    while (std::getline(s, line))
        if (!line.empty()) lines.push_back(line);
    return lines;
}

inline bool contains(const std::string& text, const std::string& needle) {
    return text.find(needle) != std::string::npos;
}

// A failed command: exit code != 0, and exactly one non-empty line of output (stdout+stderr)
// that contains every needle (the option or file the problem is about).
inline void check_one_line_failure(const Result& r, std::initializer_list<std::string> needles) {
    INFO("output: <<" << r.out << ">>");
    CHECK(r.code != 0);
    CHECK(r.code < 128);  // an error exit, not a signal
    std::vector<std::string> lines = nonempty_lines(r.out);
    CHECK(lines.size() == 1);
    CHECK(r.out.find('\r') == std::string::npos);
    for (const std::string& needle : needles) {
        INFO("expected the message to name: " << needle);
        CHECK(contains(r.out, needle));
    }
}

// A fresh folder from wc::test::temp_dir, removed when the test program exits (set
// WETCLOTH_KEEP_TEST_FILES=1 to keep them for a look).
inline std::string scratch_dir(const std::string& tag) {
    struct Registry {
        std::vector<std::string> dirs;
        ~Registry() {
            if (std::getenv("WETCLOTH_KEEP_TEST_FILES")) return;
            for (const std::string& d : dirs) {
                std::error_code ec;
                fs::remove_all(d, ec);
            }
        }
    };
    static Registry registry;
    registry.dirs.push_back(wc::test::temp_dir(tag));
    return registry.dirs.back();
}

inline std::string in_dir(const std::string& dir, const std::string& name) { return (fs::path(dir) / name).string(); }

// Names in a folder (hidden ones included), sorted; empty when the folder does not exist.
inline std::vector<std::string> entries(const std::string& dir) {
    std::vector<std::string> names;
    std::error_code ec;
    if (!fs::is_directory(dir, ec)) return names;
    for (const auto& e : fs::directory_iterator(dir)) names.push_back(e.path().filename().string());
    std::sort(names.begin(), names.end());
    return names;
}

inline std::string join(const std::vector<std::string>& names) {
    std::string s;
    for (const std::string& n : names) s += (s.empty() ? "" : " ") + n;
    return s;
}

inline std::string read_bytes(const std::string& path) {
    std::ifstream f(path, std::ios::binary);
    REQUIRE(f.good());
    std::ostringstream s;
    s << f.rdbuf();
    return s.str();
}

inline void write_file(const std::string& path, const std::string& bytes) {
    std::ofstream f(path, std::ios::binary);
    f.write(bytes.data(), std::streamsize(bytes.size()));
    REQUIRE(f.good());
}

// 8-bit codes of a PNG read through read_image_rgb (which gives code / 255).
inline std::vector<int> png_codes(const wc::ImageRGB& image) {
    std::vector<int> codes(image.rgb.size());
    for (size_t i = 0; i < codes.size(); ++i) codes[i] = int(std::lrint(image.rgb[i] * 255.0f));
    return codes;
}

// The "wet X% of cloth px" share of a render summary line; -1 when the line has none.
inline double wet_share(const std::string& summary) {
    static const std::regex re("wet ([0-9.eE+-]+)% of cloth px");
    std::smatch m;
    if (!std::regex_search(summary, m, re)) return -1.0;
    return std::strtod(m[1].str().c_str(), nullptr);
}

// The eval command's CSV output, parsed: the header's column names and the rows as text fields.
struct Csv {
    std::vector<std::string> header;
    std::vector<std::vector<std::string>> rows;
};

inline std::vector<std::string> split_commas(const std::string& line) {
    std::vector<std::string> fields;
    std::string field;
    std::istringstream s(line);
    while (std::getline(s, field, ',')) fields.push_back(field);
    if (!line.empty() && line.back() == ',') fields.push_back("");
    return fields;
}

inline Csv parse_csv(const std::string& text) {
    Csv csv;
    std::istringstream s(text);
    std::string line;
    bool first = true;
    while (std::getline(s, line)) {
        if (line.empty()) continue;
        if (first)
            csv.header = split_commas(line);
        else
            csv.rows.push_back(split_commas(line));
        first = false;
    }
    return csv;
}

inline double num(const std::string& field) {
    char* end = nullptr;
    double v = std::strtod(field.c_str(), &end);
    INFO("field: '" << field << "'");
    REQUIRE(end != field.c_str());
    REQUIRE(*end == '\0');
    return v;
}

}  // namespace wc::test::cli
