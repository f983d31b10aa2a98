#include "engine/video/video_writer.h"

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <string>

namespace wc {

bool parse_video_codec(const std::string& text, VideoCodec& out) {
    if (text == "auto")
        out = VideoCodec::Auto;
    else if (text == "h264")
        out = VideoCodec::H264;
    else if (text == "mpeg4")
        out = VideoCodec::Mpeg4;
    else
        return false;
    return true;
}

std::string check_video_settings(const VideoSettings& s) {
    constexpr int kMaxSide = 8192;
    if (s.width < 2 || s.height < 2 || s.width > kMaxSide || s.height > kMaxSide)
        return "video size " + std::to_string(s.width) + "x" + std::to_string(s.height) + ": each side must be 2.." +
               std::to_string(kMaxSide);
    // yuv420p stores chroma at half the width and height: an odd side has no whole chroma
    // sample for its last column or row, and libx264 refuses it. Refused, not padded, so the
    // video shows exactly the frames' pixels.
    if (s.width % 2 != 0 || s.height % 2 != 0)
        return "video size " + std::to_string(s.width) + "x" + std::to_string(s.height) +
               ": width and height must be even (yuv420p)";
    if (s.fps < 1 || s.fps > 240) return "frame rate " + std::to_string(s.fps) + ": must be 1..240 frames per second";
    return "";
}

// The formats whose muxers take H.264 and MPEG-4 part 2 and write to a seekable file.
const char* video_container(const std::string& path) {
    std::string ext = std::filesystem::path(path).extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return char(std::tolower(c)); });
    if (ext == ".mp4") return "mp4";
    if (ext == ".mov") return "mov";
    if (ext == ".mkv") return "matroska";
    return nullptr;
}

std::string check_video_path(const std::string& path) {
    std::error_code ec;
    if (std::filesystem::is_directory(path, ec)) return "is a folder, not a video file";
    if (!video_container(path)) return "unknown video container (expected .mp4, .mov or .mkv)";
    return "";
}

}  // namespace wc
