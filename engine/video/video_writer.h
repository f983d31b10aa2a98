// A sequence of 8-bit sRGB frames encoded into a video file through FFmpeg's libraries
// (libavformat, libavcodec, libswscale). H.264 (libx264) when the build's libavcodec has it,
// else MPEG-4 part 2. Frames are converted from RGB24 to yuv420p (BT.709, limited range, as the
// stream is tagged) by swscale; the encoder runs on one thread with fixed parameters and
// FFmpeg's bit-exact flags, so the same frames give the same file bytes.
//
// The file is written under a staged name beside the target and renamed into place by finish():
// a failure (or a writer destroyed before finish) leaves no file at the target path.
//
// Built without FFmpeg (pkg-config found none), video_available() is false and constructing a
// VideoWriter throws wc::Error saying so.
#pragma once

#include <cstdint>
#include <memory>
#include <string>

namespace wc {

enum class VideoCodec { Auto, H264, Mpeg4 };

// Parses "auto", "h264" or "mpeg4"; false for anything else.
bool parse_video_codec(const std::string& text, VideoCodec& out);

struct VideoSettings {
    int width = 0, height = 0;  // each even (yuv420p halves both for chroma), 2..8192
    int fps = 24;               // frames per second, 1..240
    VideoCodec codec = VideoCodec::Auto;
};

// True when the build links FFmpeg's libraries.
bool video_available();
// The ranges VideoSettings takes, checked by the writer: "" when valid, else the problem.
std::string check_video_settings(const VideoSettings& settings);
// The container (libavformat muxer name) the file's extension names: "mp4" (.mp4), "mov"
// (.mov), "matroska" (.mkv), case-insensitive; nullptr for any other.
const char* video_container(const std::string& path);
// What the writer would refuse in the path before opening it: "" when its extension names a
// container and it is not a folder, else the problem.
std::string check_video_path(const std::string& path);

class VideoWriter {
public:
    // Opens the staged file and the encoder. Throws wc::Error("<path>: <problem>") for a bad
    // size or frame rate, an unknown container (.mp4, .mov or .mkv), no encoder for the codec,
    // or an unwritable path.
    VideoWriter(const std::string& path, const VideoSettings& settings);
    ~VideoWriter();
    VideoWriter(const VideoWriter&) = delete;
    VideoWriter& operator=(const VideoWriter&) = delete;

    // One frame: width x height RGB bytes, rows top to bottom (Frame::srgb8).
    void add_frame(const uint8_t* rgb, int width, int height);
    // Flushes the encoder, writes the trailer and renames the file into place.
    void finish();

    // The encoder's name ("libx264", "mpeg4") and frames written so far.
    const std::string& encoder_name() const;
    int frames() const;

private:
    struct State;
    std::unique_ptr<State> state_;
};

}  // namespace wc
