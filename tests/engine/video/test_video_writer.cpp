// engine/video/: sequences encoded through FFmpeg, read back through libavformat/libavcodec
// (tests/video_readback.cpp); the refusals and the no-partial-file rule.
#include "engine/core/error.h"
#include "engine/video/video_writer.h"
#include "tests/support.h"

#include <catch2/catch.hpp>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#if WETCLOTH_HAVE_FFMPEG
#include "tests/video_readback.h"

extern "C" {
#include <libavcodec/avcodec.h>
}
#endif

namespace fs = std::filesystem;

TEST_CASE("video settings: sizes must be even, the frame rate 1..240") {
    wc::VideoSettings s;
    s.width = 64, s.height = 48, s.fps = 24;
    CHECK(wc::check_video_settings(s).empty());
    s.width = 65;
    CHECK_THAT(wc::check_video_settings(s), Catch::Contains("must be even (yuv420p)"));
    s.width = 64, s.height = 1;
    CHECK_THAT(wc::check_video_settings(s), Catch::Contains("2..8192"));
    s.height = 48, s.fps = 0;
    CHECK_THAT(wc::check_video_settings(s), Catch::Contains("frame rate 0: must be 1..240"));
    s.fps = 241;
    CHECK_FALSE(wc::check_video_settings(s).empty());
    wc::VideoCodec codec = wc::VideoCodec::Auto;
    CHECK(wc::parse_video_codec("mpeg4", codec));
    CHECK(codec == wc::VideoCodec::Mpeg4);
    CHECK_FALSE(wc::parse_video_codec("vp9", codec));
    CHECK(std::string(wc::video_container("a/b.MP4")) == "mp4");
    CHECK(std::string(wc::video_container("b.mkv")) == "matroska");
    CHECK(wc::video_container("b.avi") == nullptr);
    CHECK(wc::video_container("mp4") == nullptr);
    CHECK_THAT(wc::check_video_path("b.webm"), Catch::Contains("unknown video container"));
    CHECK_THAT(wc::check_video_path(fs::temp_directory_path().string()), Catch::Contains("is a folder"));
}

#if WETCLOTH_HAVE_FFMPEG

namespace {

// A smooth frame that changes with i: gradients, so 4:2:0 chroma and the encoder's quantiser
// lose little, and a moving bright square, so the frames differ.
std::vector<uint8_t> test_frame(int width, int height, int i) {
    std::vector<uint8_t> rgb(size_t(width) * size_t(height) * 3);
    for (int y = 0; y < height; ++y)
        for (int x = 0; x < width; ++x) {
            uint8_t* p = &rgb[(size_t(y) * size_t(width) + size_t(x)) * 3];
            p[0] = uint8_t(40 + 160 * x / width);
            p[1] = uint8_t(60 + 120 * y / height);
            p[2] = uint8_t(90 + 4 * i);
            const int sx = 4 + 2 * i;
            if (x >= sx && x < sx + 12 && y >= 8 && y < 20) p[0] = p[1] = p[2] = 230;
        }
    return rgb;
}

std::vector<std::string> entries(const std::string& dir) {
    std::vector<std::string> names;
    for (const auto& e : fs::directory_iterator(dir)) names.push_back(e.path().filename().string());
    return names;
}

std::string read_bytes(const std::string& path) {
    std::ifstream f(path, std::ios::binary);
    std::ostringstream s;
    s << f.rdbuf();
    return s.str();
}

std::string refusal(const std::string& path, const wc::VideoSettings& settings) {
    try {
        wc::VideoWriter writer(path, settings);
    } catch (const wc::Error& e) {
        return e.what();
    }
    return "";
}

}  // namespace

TEST_CASE("video: a short sequence reads back with its codec, frame count, size and first frame") {
    const std::string dir = wc::test::temp_dir("video-readback");
    const bool has_x264 = avcodec_find_encoder_by_name("libx264") != nullptr;
    struct Case {
        wc::VideoCodec codec;
        const char* encoder;
        const char* decoder;
        const char* file;
    };
    std::vector<Case> cases = {{wc::VideoCodec::Mpeg4, "mpeg4", "mpeg4", "m.mp4"}};
    // Debian's libavcodec links libx264: auto must then pick H.264, and h264 must work.
    if (has_x264) {
        cases.push_back({wc::VideoCodec::H264, "libx264", "h264", "h.mkv"});
        cases.push_back({wc::VideoCodec::Auto, "libx264", "h264", "a.mp4"});
    } else {
        cases.push_back({wc::VideoCodec::Auto, "mpeg4", "mpeg4", "a.mp4"});
    }
    for (const Case& c : cases) {
        INFO(c.file);
        const std::string path = (fs::path(dir) / c.file).string();
        wc::VideoSettings settings;
        settings.width = 64, settings.height = 48, settings.fps = 12, settings.codec = c.codec;
        wc::VideoWriter writer(path, settings);
        CHECK(writer.encoder_name() == c.encoder);
        for (int i = 0; i < 5; ++i) writer.add_frame(test_frame(64, 48, i).data(), 64, 48);
        CHECK_FALSE(fs::exists(path));  // staged until finished
        writer.finish();
        REQUIRE(fs::exists(path));
        const wc::test::DecodedVideo v = wc::test::decode_video(path);
        CHECK(v.codec == c.decoder);
        CHECK(v.width == 64);
        CHECK(v.height == 48);
        CHECK(v.frames == 5);
        CHECK(v.fps == Approx(12.0));
        CHECK(v.bt709);
        const wc::test::ByteDifference d = wc::test::byte_difference(v.first_rgb, test_frame(64, 48, 0));
        INFO("mean " << d.mean << " max " << d.max);
        CHECK(d.mean < 2.0);  // 1.2 (x264), 1.3 (mpeg4) measured
        CHECK(d.max < 32);
    }
    // The folder holds the videos and no staged leftovers.
    CHECK(entries(dir).size() == cases.size());
}

TEST_CASE("video: the same frames give the same bytes") {
    const std::string dir = wc::test::temp_dir("video-determinism");
    for (const wc::VideoCodec codec : {wc::VideoCodec::Auto, wc::VideoCodec::Mpeg4}) {
        std::string bytes[2];
        for (int run = 0; run < 2; ++run) {
            const std::string path = (fs::path(dir) / (run == 0 ? "v0.mp4" : "v1.mp4")).string();
            wc::VideoSettings settings;
            settings.width = 48, settings.height = 32, settings.codec = codec;
            wc::VideoWriter writer(path, settings);
            for (int i = 0; i < 6; ++i) writer.add_frame(test_frame(48, 32, i).data(), 48, 32);
            writer.finish();
            bytes[run] = read_bytes(path);
        }
        CHECK(bytes[0].size() > 100);
        CHECK(bytes[0] == bytes[1]);
    }
}

TEST_CASE("video: bad settings, containers and paths are refused with one line and leave no file") {
    const std::string dir = wc::test::temp_dir("video-refusals");
    const std::string path = (fs::path(dir) / "v.mp4").string();
    wc::VideoSettings ok;
    ok.width = 32, ok.height = 32;
    wc::VideoSettings odd = ok;
    odd.width = 33;
    CHECK_THAT(refusal(path, odd), Catch::StartsWith(path + ": video size 33x32: width and height must be even"));
    wc::VideoSettings slow = ok;
    slow.fps = 0;
    CHECK_THAT(refusal(path, slow), Catch::Contains("frame rate 0"));
    CHECK_THAT(refusal((fs::path(dir) / "v.avi").string(), ok), Catch::Contains("unknown video container"));
    CHECK_THAT(refusal(dir, ok), Catch::Contains("is a folder"));
    // A folder that does not exist, and a "folder" that is a file.
    CHECK_THAT(refusal((fs::path(dir) / "none" / "v.mp4").string(), ok), Catch::Contains("cannot write file"));
    { std::ofstream(fs::path(dir) / "file") << "x"; }
    CHECK_THAT(refusal((fs::path(dir) / "file" / "v.mp4").string(), ok), Catch::Contains("cannot write file"));
    for (const std::string& message : {refusal(path, odd), refusal(dir + "/file/v.mp4", ok)})
        CHECK(message.find('\n') == std::string::npos);
    CHECK(entries(dir) == std::vector<std::string>{"file"});
}

TEST_CASE("video: a writer given up before finish, or fed a wrong frame, leaves no file") {
    const std::string dir = wc::test::temp_dir("video-abandoned");
    const std::string path = (fs::path(dir) / "v.mp4").string();
    wc::VideoSettings settings;
    settings.width = 32, settings.height = 32;
    {
        wc::VideoWriter writer(path, settings);
        writer.add_frame(test_frame(32, 32, 0).data(), 32, 32);
        CHECK(entries(dir).size() == 1);  // the staged file
        CHECK_THROWS_WITH(writer.add_frame(test_frame(32, 16, 0).data(), 32, 16),
                          path + ": a 32x16 frame in a 32x32 video");
    }
    CHECK(entries(dir).empty());
    {
        wc::VideoWriter writer(path, settings);
        CHECK_THROWS_WITH(writer.finish(), path + ": no frames to write");
    }
    CHECK(entries(dir).empty());
}

#else

TEST_CASE("video: a build without FFmpeg refuses, saying so") {
    CHECK_FALSE(wc::video_available());
    wc::VideoSettings settings;
    settings.width = 32, settings.height = 32;
    CHECK_THROWS_WITH(wc::VideoWriter("v.mp4", settings), Catch::Contains("built without FFmpeg"));
    CHECK_FALSE(fs::exists("v.mp4"));
}

#endif
