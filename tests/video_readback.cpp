#include "tests/video_readback.h"

extern "C" {
#include <libavcodec/avcodec.h>
#include <libavformat/avformat.h>
}

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <memory>
#include <stdexcept>

namespace wc::test {

namespace {

void check(int rc, const std::string& what) {
    if (rc >= 0) return;
    char buf[AV_ERROR_MAX_STRING_SIZE] = {};
    av_strerror(rc, buf, sizeof buf);
    throw std::runtime_error(what + ": " + buf);
}

// yuv420p at Rec. 709's matrix and limited range (what the writer tags) back to RGB24, written
// out here rather than through swscale so the check does not share the writer's converter:
// E'R = Y' + 1.5748 Pr, E'G = Y' - 0.1873 Pb - 0.4681 Pr, E'B = Y' + 1.8556 Pb, with
// Y' = (Y - 16) / 219 and Pb, Pr = (C - 128) / 224 (ITU-R BT.709-6, items 3.2 to 3.5). Each
// chroma sample covers its 2x2 pixels.
std::vector<uint8_t> to_rgb(const AVFrame& f) {
    if (f.format != AV_PIX_FMT_YUV420P) throw std::runtime_error("decoded frames are not yuv420p");
    std::vector<uint8_t> rgb(size_t(f.width) * size_t(f.height) * 3);
    auto clamp8 = [](double v) { return uint8_t(std::lround(std::min(255.0, std::max(0.0, v * 255.0)))); };
    for (int y = 0; y < f.height; ++y)
        for (int x = 0; x < f.width; ++x) {
            const double Y = (f.data[0][y * f.linesize[0] + x] - 16.0) / 219.0;
            const double pb = (f.data[1][(y / 2) * f.linesize[1] + x / 2] - 128.0) / 224.0;
            const double pr = (f.data[2][(y / 2) * f.linesize[2] + x / 2] - 128.0) / 224.0;
            uint8_t* p = &rgb[(size_t(y) * size_t(f.width) + size_t(x)) * 3];
            p[0] = clamp8(Y + 1.5748 * pr);
            p[1] = clamp8(Y - 0.1873 * pb - 0.4681 * pr);
            p[2] = clamp8(Y + 1.8556 * pb);
        }
    return rgb;
}

}  // namespace

DecodedVideo decode_video(const std::string& path) {
    AVFormatContext* format = nullptr;
    check(avformat_open_input(&format, path.c_str(), nullptr, nullptr), path);
    std::unique_ptr<AVFormatContext*, void (*)(AVFormatContext**)> close_format(&format, avformat_close_input);
    check(avformat_find_stream_info(format, nullptr), path + ": stream info");
    const AVCodec* decoder = nullptr;
    const int index = av_find_best_stream(format, AVMEDIA_TYPE_VIDEO, -1, -1, &decoder, 0);
    check(index, path + ": no video stream");
    const AVStream* stream = format->streams[index];
    AVCodecContext* codec = avcodec_alloc_context3(decoder);
    std::unique_ptr<AVCodecContext*, void (*)(AVCodecContext**)> free_codec(&codec, avcodec_free_context);
    check(avcodec_parameters_to_context(codec, stream->codecpar), path + ": codec parameters");
    check(avcodec_open2(codec, decoder, nullptr), path + ": open decoder");

    DecodedVideo out;
    out.codec = decoder->name;
    out.width = stream->codecpar->width;
    out.height = stream->codecpar->height;
    out.fps = av_q2d(stream->avg_frame_rate);
    out.bt709 = stream->codecpar->color_space == AVCOL_SPC_BT709 && stream->codecpar->color_range == AVCOL_RANGE_MPEG;
    AVPacket* packet = av_packet_alloc();
    AVFrame* frame = av_frame_alloc();
    auto receive = [&] {
        for (;;) {
            const int rc = avcodec_receive_frame(codec, frame);
            if (rc == AVERROR(EAGAIN) || rc == AVERROR_EOF) return;
            check(rc, path + ": decode");
            if (out.frames == 0) out.first_rgb = to_rgb(*frame);
            ++out.frames;
            av_frame_unref(frame);
        }
    };
    int rc = 0;
    while ((rc = av_read_frame(format, packet)) >= 0) {
        if (packet->stream_index == index) {
            check(avcodec_send_packet(codec, packet), path + ": send packet");
            receive();
        }
        av_packet_unref(packet);
    }
    if (rc != AVERROR_EOF) check(rc, path + ": read");
    check(avcodec_send_packet(codec, nullptr), path + ": flush");
    receive();
    av_frame_free(&frame);
    av_packet_free(&packet);
    return out;
}

ByteDifference byte_difference(const std::vector<uint8_t>& a, const std::vector<uint8_t>& b) {
    if (a.size() != b.size() || a.empty()) throw std::runtime_error("byte_difference: sizes differ or are empty");
    ByteDifference d;
    double sum = 0.0;
    for (size_t i = 0; i < a.size(); ++i) {
        const int e = std::abs(int(a[i]) - int(b[i]));
        sum += e;
        d.max = std::max(d.max, e);
    }
    d.mean = sum / double(a.size());
    return d;
}

}  // namespace wc::test
