// The generated malformed-scene corpus (tests/hard/corpus.cpp, issue 7), case by case from its
// table: in process, each file gives one wc::Error line naming the file and its problem within
// 5 seconds and bounded memory (growth of the peak RSS, reset before each case through
// /proc/self/clear_refs); through the wetcloth app (a sample of the table: each run pays the
// app's start-up), a non-zero exit and one error line on stderr, within 5 seconds and bounded
// memory (the child's peak RSS from wait4), never a crash or a hang. The valid seeds and the
// stress cases load and render. tests/engine/test_scene.cpp holds the hand-written hostile
// cases this table adds to.
#include "engine/core/error.h"
#include "engine/gltf/gltf_loader.h"
#include "engine/pipeline/pipeline.h"
#include "engine/scene/scene.h"
#include "tests/hard/corpus.h"
#include "tests/hard/spawn.h"
#include "tests/support.h"

#include <catch2/catch.hpp>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <string>

namespace {

namespace fs = std::filesystem;

#if defined(__SANITIZE_ADDRESS__)
constexpr bool kSanitized = true;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
constexpr bool kSanitized = true;
#else
constexpr bool kSanitized = false;
#endif
#else
constexpr bool kSanitized = false;
#endif

// Issue 7: each bad file is refused within 5 seconds and bounded memory. Under ASan the app
// runs several times slower and its shadow memory counts in the RSS.
constexpr double kSecondsLimit = kSanitized ? 20.0 : 5.0;
constexpr long kMaxRssKb = kSanitized ? 1536L * 1024 : 512L * 1024;     // a whole app process
constexpr long kMaxGrowthKb = kSanitized ? 1024L * 1024 : 256L * 1024;  // one load, in process

// A field of /proc/self/status in KiB ("VmRSS", "VmHWM"), -1 when unknown.
long status_kb(const std::string& key) {
    std::ifstream in("/proc/self/status");
    std::string line;
    while (std::getline(in, line))
        if (line.rfind(key + ":", 0) == 0) return std::stol(line.substr(key.size() + 1));
    return -1;
}

// Resets the peak RSS (VmHWM) to the current RSS; false when the kernel does not allow it.
bool reset_peak_rss() {
    std::ofstream out("/proc/self/clear_refs");
    out << "5";
    out.flush();
    return bool(out);
}

double seconds_since(std::chrono::steady_clock::time_point start) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

// Cases whose files are large to write (a 64 MiB buffer): once in process, not through the app.
bool heavy(const wc::hard::Case& c) {
    size_t bytes = 0;
    for (const wc::hard::File& f : c.files) bytes += f.bytes.size();
    return bytes > (size_t(16) << 20);
}

}  // namespace

TEST_CASE("corpus: the hostile table has unique names and says what each case tests", "[hard][corpus]") {
    std::set<std::string> names;
    const auto cases = wc::hard::hostile_cases();
    for (const wc::hard::Case& c : cases) {
        INFO(c.name);
        REQUIRE(names.insert(c.name).second);
        REQUIRE(!c.what.empty());
        REQUIRE(!c.fragments.empty());
        REQUIRE(!c.valid);
        for (char ch : c.name) REQUIRE(((ch >= 'a' && ch <= 'z') || (ch >= '0' && ch <= '9') || ch == '_'));
    }
    WARN(cases.size() << " hostile cases");
    CHECK(cases.size() >= 150);
}

TEST_CASE("corpus: every hostile scene is one wc::Error line naming the file and the problem", "[hard][corpus]") {
    const fs::path root = wc::test::temp_dir("corpus");
    double slowest = 0.0;
    long largest = 0;
    std::string slowest_name, largest_name;
    for (const wc::hard::Case& c : wc::hard::hostile_cases()) {
        const fs::path scene = wc::hard::write_case(c, root / c.name);
        INFO(c.name << ": " << c.what);
        const bool peak_reset = reset_peak_rss();
        const long rss_before = status_kb("VmRSS");
        const auto start = std::chrono::steady_clock::now();
        std::string message;
        try {
            const wc::Scene s = wc::load_gltf(scene.string());
            FAIL_CHECK("loaded without an error (" << s.meshes.size() << " meshes)");
            continue;
        } catch (const wc::Error& e) {
            message = e.what();
        } catch (const std::exception& e) {
            FAIL_CHECK("threw a non-wc::Error exception: " << e.what());
            continue;
        }
        const double seconds = seconds_since(start);
        const long growth = peak_reset && rss_before > 0 ? status_kb("VmHWM") - rss_before : 0;
        if (seconds > slowest) slowest = seconds, slowest_name = c.name;
        if (growth > largest) largest = growth, largest_name = c.name;
        INFO("message: " << message << " (" << seconds << " s, peak RSS +" << growth << " KiB)");
        CHECK(message.find('\n') == std::string::npos);
        CHECK(message.rfind(scene.string() + ": ", 0) == 0);  // starts with the path it was given
        for (const std::string& f : c.fragments) CHECK(message.find(f) != std::string::npos);
        CHECK(message.size() < 600);
        CHECK(seconds < kSecondsLimit);
        // Bounded: a few times the input (a 64 MiB index buffer is read, kept and widened to
        // 32 bits before the 2^27 limit on the unrolled strip trips), and small for small files.
        size_t bytes = 0;
        for (const wc::hard::File& f : c.files) bytes += f.bytes.size();
        CHECK(growth < kMaxGrowthKb + long(8 * bytes / 1024));
    }
    WARN("in process: slowest refusal " << slowest_name << " " << slowest << " s, largest peak RSS growth "
                                        << largest_name << " " << largest / 1024 << " MiB");
}

TEST_CASE("corpus: through the app hostile scenes exit 1 with one line within 5 s and bounded memory",
          "[hard][corpus][app]") {
    const fs::path root = wc::test::temp_dir("corpus-app");
    double slowest = 0.0;
    long largest = 0;
    std::string slowest_name, largest_name;
    const std::vector<wc::hard::Case> cases = wc::hard::hostile_cases();
    int ran = 0;
    for (size_t k = 0; k < cases.size(); ++k) {
        const wc::hard::Case& c = cases[k];
        // Every 6th case, and every case with a FIFO or a link (the ones that could hang).
        bool special = false;
        for (const wc::hard::File& f : c.files) special |= f.kind != wc::hard::File::Kind::Plain;
        if (heavy(c) || (k % 6 != 0 && !special)) continue;
        ++ran;
        const fs::path dir = root / c.name;
        const fs::path scene = wc::hard::write_case(c, dir);
        const fs::path out = root / (c.name + ".png");
        INFO(c.name << ": " << c.what);
        const wc::hard::RunResult r = wc::hard::run_process(
            {WETCLOTH_APP_PATH, "render", scene.string(), "--size", "16x16", "--threads", "1", "--out", out.string()},
            "", kSecondsLimit + 10.0);
        INFO("exit " << r.exit_code << ", signal " << r.signal << ", " << r.seconds << " s, " << r.max_rss_kb
                     << " KiB; stderr: " << r.err);
        CHECK(!r.timed_out);
        CHECK(r.signal == 0);
        CHECK(r.exit_code == 1);
        CHECK(r.out.empty());
        std::vector<std::string> errors;
        for (const std::string& line : wc::hard::lines_of(r.err))
            if (line.rfind("wetcloth: warning: ", 0) != 0) errors.push_back(line);
        CHECK(errors.size() == 1);
        if (errors.size() != 1) continue;
        CHECK(errors[0].rfind("wetcloth: " + scene.string() + ": ", 0) == 0);
        for (const std::string& f : c.fragments) CHECK(errors[0].find(f) != std::string::npos);
        CHECK(!fs::exists(out));
        CHECK(r.seconds < kSecondsLimit);
        CHECK(r.max_rss_kb < kMaxRssKb);
        if (r.seconds > slowest) slowest = r.seconds, slowest_name = c.name;
        if (r.max_rss_kb > largest) largest = r.max_rss_kb, largest_name = c.name;
    }
    CHECK(ran >= 30);
    WARN("through the app (" << ran << " cases): slowest " << slowest_name << " " << slowest << " s, largest peak RSS "
                             << largest_name << " " << largest / 1024 << " MiB");
}

TEST_CASE("corpus: the valid seeds and the stress cases load and render a finite frame", "[hard][corpus]") {
    const fs::path root = wc::test::temp_dir("corpus-valid");
    std::vector<wc::hard::Case> cases = wc::hard::valid_cases(wc::test::shared_path(""));
    for (wc::hard::Case& c : wc::hard::stress_cases()) cases.push_back(std::move(c));
    REQUIRE(cases.size() >= 8);
    for (const wc::hard::Case& c : cases) {
        INFO(c.name << ": " << c.what);
        REQUIRE(c.valid);
        const fs::path scene = wc::hard::write_case(c, root / c.name);
        const auto start = std::chrono::steady_clock::now();
        wc::Scene s = wc::load_gltf(scene.string());
        REQUIRE(!s.instances.empty());
        wc::Renderer renderer(s);
        wc::RenderSettings settings;
        settings.width = 32, settings.height = 24, settings.threads = 1;
        wc::Frame frame;
        renderer.render(settings, frame);
        // Every animation before its first key, inside and past its last: still finite.
        for (size_t a = 0; a < s.animations.size(); ++a) {
            for (double t : {-1.0, 0.5 * (s.animations[a].start + s.animations[a].end), s.animations[a].end + 1.0}) {
                wc::pose_scene(s, int(a), t);
                wc::Frame posed;
                renderer.render(settings, posed);
                for (float x : posed.rgb) REQUIRE(std::isfinite(x));
            }
        }
        const double seconds = seconds_since(start);
        for (float x : frame.rgb) REQUIRE(std::isfinite(x));
        CHECK(frame.counters.triangles_in > 0);
        // A rain seed's rain is drawn (not refused, not empty): the fuzzer starts from frames
        // that reach the rain stage.
        if (s.rain.enabled) CHECK(renderer.rain_stats().generated > 0);
        CHECK(seconds < kSecondsLimit);
    }
}

TEST_CASE("corpus: every saved fuzz reproducer of the scene target loads or fails with one line",
          "[hard][corpus][fuzz]") {
    // tests/fuzz/regressions/scene: inputs that crashed wetcloth_fuzz_scene once, replayed the way
    // the fuzzer runs them (next to fuzz_folder_files(), rendered at 16x16 on one thread).
    const fs::path saved = fs::path(WETCLOTH_TEST_DATA_DIR) / ".." / "fuzz" / "regressions" / "scene";
    REQUIRE(fs::is_directory(saved));
    const fs::path root = wc::test::temp_dir("fuzz-regressions");
    for (const wc::hard::File& f : wc::hard::fuzz_folder_files()) {
        std::ofstream out(root / f.path, std::ios::binary);
        out.write(reinterpret_cast<const char*>(f.bytes.data()), std::streamsize(f.bytes.size()));
    }
    int replayed = 0;
    for (const fs::directory_entry& e : fs::directory_iterator(saved)) {
        if (!e.is_regular_file() || e.path().filename().string()[0] == '.' || e.path().extension() == ".md") continue;
        std::ifstream in(e.path(), std::ios::binary);
        const std::string bytes((std::istreambuf_iterator<char>(in)), {});
        const fs::path input = root / (bytes.rfind("glTF", 0) == 0 ? "in.glb" : "in.gltf");
        std::ofstream(input, std::ios::binary | std::ios::trunc) << bytes;
        INFO(e.path().filename().string());
        try {
            const wc::Scene s = wc::load_gltf(input.string());
            wc::Renderer renderer(s);
            wc::RenderSettings settings;
            settings.width = 16, settings.height = 16, settings.threads = 1, settings.time = s.time.value_or(0.3);
            wc::Frame frame;
            renderer.render(settings, frame);
            for (float x : frame.rgb) REQUIRE(std::isfinite(x));
        } catch (const wc::Error& e) {
            const std::string message = e.what();
            CHECK(message.find('\n') == std::string::npos);
            CHECK(message.rfind(input.string() + ": ", 0) == 0);
        }
        ++replayed;
    }
    CHECK(replayed >= 1);
}
