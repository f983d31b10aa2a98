// The VideoWriter of a build without FFmpeg's libraries (pkg-config found none): it refuses.
#include "engine/video/video_writer.h"

#include "engine/core/error.h"

namespace wc {

struct VideoWriter::State {
    std::string encoder;
};

bool video_available() { return false; }

VideoWriter::VideoWriter(const std::string& path, const VideoSettings& /*settings*/) {
    fail(path + ": this wetcloth was built without FFmpeg (install libavcodec-dev libavformat-dev libswscale-dev "
                "libavutil-dev and reconfigure), so it cannot write video");
}

VideoWriter::~VideoWriter() = default;

void VideoWriter::add_frame(const uint8_t* /*rgb*/, int /*width*/, int /*height*/) {}
void VideoWriter::finish() {}
const std::string& VideoWriter::encoder_name() const { return state_->encoder; }
int VideoWriter::frames() const { return 0; }

}  // namespace wc
