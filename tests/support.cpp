#include "tests/support.h"

#include <catch2/catch.hpp>

#include <array>
#include <atomic>
#include <cstdio>
#include <filesystem>
#include <sys/wait.h>
#include <unistd.h>

namespace wc::test {

wc::Frame render(const wc::Scene& scene, int width, int height, double t, int threads, wc::ShadingMode mode) {
    wc::Renderer renderer(scene);
    wc::RenderSettings settings;
    settings.width = width;
    settings.height = height;
    settings.time = t;
    settings.threads = threads;
    settings.mode = mode;
    wc::Frame frame;
    renderer.render(settings, frame);
    return frame;
}

std::string shared_path(const std::string& relative) {
    std::filesystem::path p = std::filesystem::path(WETCLOTH_SHARED_DIR) / relative;
    if (!std::filesystem::exists(p)) {
        FAIL("shared asset missing: " << p.string()
                                      << " (configure with -DWETCLOTH_SHARED_DIR=<folder with bench/ and assets/>)");
    }
    return p.string();
}

std::string data_path(const std::string& relative) {
    return (std::filesystem::path(WETCLOTH_TEST_DATA_DIR) / relative).string();
}

std::string temp_dir(const std::string& tag) {
    static std::atomic<int> counter{0};
    std::filesystem::path p = std::filesystem::temp_directory_path() / ("wetcloth-test-" + std::to_string(::getpid()) +
                                                                        "-" + tag + "-" + std::to_string(counter++));
    std::filesystem::remove_all(p);
    std::filesystem::create_directories(p);
    return p.string();
}

int run_app(const std::string& args, std::string* output, const std::string& stdin_file) {
    std::string cmd = std::string("'") + WETCLOTH_APP_PATH + "' " + args;
    cmd += stdin_file.empty() ? " < /dev/null" : " < '" + stdin_file + "'";
    cmd += " 2>&1";
    FILE* pipe = ::popen(cmd.c_str(), "r");
    REQUIRE(pipe != nullptr);
    std::string text;
    std::array<char, 4096> buf{};
    size_t got = 0;
    while ((got = std::fread(buf.data(), 1, buf.size(), pipe)) > 0) text.append(buf.data(), got);
    int status = ::pclose(pipe);
    if (output) *output = text;
    return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

}  // namespace wc::test
