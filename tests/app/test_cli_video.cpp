// animate --video: the sequence encoded into one file (read back through libavformat and
// libavcodec), the PNG frames beside it on request, the same bytes for any thread count, and
// the refusals (one line, no partial file).
#include "cli_helpers.h"

#include "engine/image/image_io.h"
#include "tests/support.h"

#include <catch2/catch.hpp>

#include <string>
#include <vector>

#if WETCLOTH_HAVE_FFMPEG
#include "tests/video_readback.h"
#endif

using namespace wc::test::cli;

namespace {

const std::string kSequence = "animate --size 64x36 --from 0 --to 1 --frames 4 --grid 24";

}  // namespace

#if WETCLOTH_HAVE_FFMPEG

TEST_CASE("animate --video encodes the sequence; with --out-dir the PNG frames too; same bytes for any threads") {
    const std::string dir = scratch_dir("cli-video");
    const std::vector<Result> r = app_batch({
        {kSequence + " --threads 1 --fps 12 --video " + q(in_dir(dir, "one.mp4")), ""},
        {kSequence + " --threads 2 --fps 12 --video " + q(in_dir(dir, "two.mp4")) + " --out-dir " +
             q(in_dir(dir, "frames")),
         ""},
        {kSequence + " --threads 2 --video-codec mpeg4 --video " + q(in_dir(dir, "sub/m.mkv")), ""},
    });
    for (const Result& x : r) {
        INFO(x.out);
        REQUIRE(x.code == 0);
    }
    CHECK(contains(r[0].out, "wrote " + in_dir(dir, "one.mp4") + ": 4 frames 64x36 at 12 fps, H.264 (libx264)"));
    CHECK_FALSE(contains(r[0].out, "wrote 4 frames"));  // --video alone: no PNG frames
    CHECK(contains(r[1].out, "wrote 4 frames (0..3 of 4) to " + in_dir(dir, "frames")));
    CHECK(contains(r[2].out, "at 24 fps, MPEG-4 part 2 (mpeg4)"));
    CHECK(entries(dir) == std::vector<std::string>{"frames", "one.mp4", "sub", "two.mp4"});
    CHECK(entries(in_dir(dir, "frames")).size() == 4);

    // The encoder runs on one thread with fixed parameters and the frames are the same for any
    // thread count: the files are equal byte for byte.
    CHECK(read_bytes(in_dir(dir, "one.mp4")) == read_bytes(in_dir(dir, "two.mp4")));

    const wc::test::DecodedVideo v = wc::test::decode_video(in_dir(dir, "two.mp4"));
    CHECK(v.codec == "h264");
    CHECK(v.width == 64);
    CHECK(v.height == 36);
    CHECK(v.frames == 4);
    CHECK(v.fps == Approx(12.0));
    // The decoded first frame is the rendered one, up to 4:2:0 chroma and the encoder's loss.
    const wc::ImageRGB png = wc::read_image_rgb(in_dir(dir, "frames/frame_0000.png"));
    std::vector<uint8_t> rendered;
    for (int code : png_codes(png)) rendered.push_back(uint8_t(code));
    const wc::test::ByteDifference d = wc::test::byte_difference(v.first_rgb, rendered);
    INFO("mean " << d.mean << " max " << d.max);
    // 3.0 measured at this size: sharp edges lose most to the 2x2 chroma.
    CHECK(d.mean < 4.0);
    const wc::test::DecodedVideo m = wc::test::decode_video(in_dir(dir, "sub/m.mkv"));
    CHECK(m.codec == "mpeg4");
    CHECK(m.frames == 4);
}

TEST_CASE("animate --video refuses odd sizes, bad rates, bad paths and codecs in one line, leaving no file") {
    const std::string dir = scratch_dir("cli-video-bad");
    write_file(in_dir(dir, "plain"), "not a folder");
    const std::string video = q(in_dir(dir, "v.mp4"));
    const std::vector<Result> r = app_batch({
        {"animate --size 65x36 --from 0 --to 1 --frames 2 --grid 8 --video " + video, ""},
        {kSequence + " --fps 0 --video " + video, ""},
        {kSequence + " --fps 12 --out-dir " + q(in_dir(dir, "frames")), ""},
        {kSequence + " --video " + q(in_dir(dir, "plain/v.mp4")), ""},
        {kSequence + " --video " + q(in_dir(dir, "new/v.avi")), ""},  // refused before "new" is made
        {kSequence + " --video-codec vp9 --video " + video, ""},
        {kSequence, ""},
        {kSequence + " --video " + q(dir), ""},
    });
    check_one_line_failure(r[0], {"v.mp4", "65x36", "even"});
    check_one_line_failure(r[1], {"--fps 0", "1..240"});
    check_one_line_failure(r[2], {"--fps", "--video"});
    check_one_line_failure(r[3], {"plain"});
    check_one_line_failure(r[4], {"v.avi", "container"});
    check_one_line_failure(r[5], {"--video-codec vp9"});
    check_one_line_failure(r[6], {"--out-dir", "--video"});
    check_one_line_failure(r[7], {"is a folder"});
    CHECK(entries(dir) == std::vector<std::string>{"plain"});
}

#else

TEST_CASE("animate --video in a build without FFmpeg says so in one line") {
    const std::string dir = scratch_dir("cli-video-none");
    const Result r = app(kSequence + " --video " + q(in_dir(dir, "v.mp4")));
    check_one_line_failure(r, {"v.mp4", "built without FFmpeg"});
    CHECK(entries(dir).empty());
}

#endif
