// Reads a video file back through libavformat and libavcodec, independently of the writer in
// engine/video/: the tests check what a player would see (codec, size, frame count, pixels).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace wc::test {

struct DecodedVideo {
    std::string codec;               // the decoder's name: "h264", "mpeg4"
    int width = 0, height = 0;       // of the stream
    int frames = 0;                  // frames decoded
    double fps = 0.0;                // the stream's average frame rate
    bool bt709 = false;              // tagged Rec. 709 matrix at limited range
    std::vector<uint8_t> first_rgb;  // the first frame as RGB24 (read as Rec. 709, limited range)
};

// Throws std::runtime_error (with FFmpeg's message) when the file cannot be read.
DecodedVideo decode_video(const std::string& path);

// Mean and largest absolute difference of two same-sized 8-bit buffers.
struct ByteDifference {
    double mean = 0.0;
    int max = 0;
};
ByteDifference byte_difference(const std::vector<uint8_t>& a, const std::vector<uint8_t>& b);

}  // namespace wc::test
