// VideoWriter through FFmpeg's libraries (FFmpeg 5.1's send/receive API: avcodec_send_frame,
// avcodec_receive_packet; https://ffmpeg.org/doxygen/5.1/group__lavc__encdec.html).
#include "engine/video/video_writer.h"

#include "engine/core/error.h"
#include "engine/core/staged_file.h"

extern "C" {
#include <libavcodec/avcodec.h>
#include <libavformat/avformat.h>
#include <libavutil/error.h>
#include <libavutil/log.h>
#include <libavutil/opt.h>
#include <libswscale/swscale.h>
}

#include <filesystem>

namespace wc {

namespace {

std::string av_message(int code) {
    char buf[AV_ERROR_MAX_STRING_SIZE] = {};
    av_strerror(code, buf, sizeof buf);
    return buf;
}

const AVCodec* find_encoder(VideoCodec codec, const std::string& path) {
    const AVCodec* h264 = avcodec_find_encoder_by_name("libx264");
    const AVCodec* mpeg4 = avcodec_find_encoder(AV_CODEC_ID_MPEG4);
    switch (codec) {
        case VideoCodec::H264:
            if (!h264) fail(path + ": this build's libavcodec has no H.264 encoder (libx264)");
            return h264;
        case VideoCodec::Mpeg4:
            if (!mpeg4) fail(path + ": this build's libavcodec has no MPEG-4 encoder");
            return mpeg4;
        case VideoCodec::Auto: break;
    }
    if (h264) return h264;
    if (mpeg4) return mpeg4;
    fail(path + ": this build's libavcodec has neither an H.264 (libx264) nor an MPEG-4 encoder");
}

}  // namespace

struct VideoWriter::State {
    std::string path, staged;
    VideoSettings settings;
    std::string encoder;
    AVFormatContext* format = nullptr;
    AVCodecContext* codec = nullptr;
    AVStream* stream = nullptr;
    SwsContext* sws = nullptr;
    AVFrame* frame = nullptr;
    AVPacket* packet = nullptr;
    int frames = 0;
    bool finished = false;

    ~State() {
        sws_freeContext(sws);
        av_frame_free(&frame);
        av_packet_free(&packet);
        avcodec_free_context(&codec);
        if (format) {
            if (format->pb) avio_closep(&format->pb);
            avformat_free_context(format);
        }
        if (!finished && !staged.empty()) {
            std::error_code ignored;
            std::filesystem::remove(staged, ignored);
        }
    }

    [[noreturn]] void fail_av(const std::string& what, int code) const {
        fail(path + ": " + what + " (" + av_message(code) + ")");
    }

    // Sends `f` (nullptr: flush) and writes every packet the encoder hands back.
    void encode(const AVFrame* f) {
        int rc = avcodec_send_frame(codec, f);
        if (rc < 0) fail_av("the " + encoder + " encoder refused a frame", rc);
        for (;;) {
            rc = avcodec_receive_packet(codec, packet);
            if (rc == AVERROR(EAGAIN) || rc == AVERROR_EOF) return;
            if (rc < 0) fail_av("the " + encoder + " encoder failed", rc);
            av_packet_rescale_ts(packet, codec->time_base, stream->time_base);
            packet->stream_index = stream->index;
            rc = av_interleaved_write_frame(format, packet);  // takes the packet's reference
            if (rc < 0) fail_av("cannot write file", rc);
        }
    }
};

bool video_available() { return true; }

VideoWriter::VideoWriter(const std::string& path, const VideoSettings& settings) : state_(std::make_unique<State>()) {
    // FFmpeg's own log lines would break the one-line messages: its failures come back as
    // return codes, reported below with av_strerror.
    av_log_set_level(AV_LOG_QUIET);
    State& s = *state_;
    s.path = path;
    s.settings = settings;
    if (const std::string problem = check_video_settings(settings); !problem.empty()) fail(path + ": " + problem);
    if (const std::string problem = check_video_path(path); !problem.empty()) fail(path + ": " + problem);
    const char* container = video_container(path);
    const AVCodec* encoder = find_encoder(settings.codec, path);
    s.encoder = encoder->name;

    s.staged = staged_path(path);
    int rc = avformat_alloc_output_context2(&s.format, nullptr, container, s.staged.c_str());
    if (rc < 0 || !s.format) s.fail_av(std::string("cannot set up the ") + container + " container", rc);
    // No library version strings or clock times in the file: the bytes depend on the frames only.
    s.format->flags |= AVFMT_FLAG_BITEXACT;
    s.stream = avformat_new_stream(s.format, nullptr);
    s.codec = avcodec_alloc_context3(encoder);
    s.packet = av_packet_alloc();
    s.frame = av_frame_alloc();
    if (!s.stream || !s.codec || !s.packet || !s.frame) fail(path + ": out of memory setting up the encoder");

    AVCodecContext& c = *s.codec;
    c.width = settings.width;
    c.height = settings.height;
    c.pix_fmt = AV_PIX_FMT_YUV420P;
    c.time_base = AVRational{1, settings.fps};
    c.framerate = AVRational{settings.fps, 1};
    c.gop_size = 2 * settings.fps;  // a key frame every 2 s, for seeking
    c.max_b_frames = 0;
    // One encoder thread: x264's frame threads and lookahead split work by timing, so only one
    // thread gives the same bytes on every run (x264 docs, --non-deterministic).
    c.thread_count = 1;
    c.flags |= AV_CODEC_FLAG_BITEXACT;
    if (s.format->oformat->flags & AVFMT_GLOBALHEADER) c.flags |= AV_CODEC_FLAG_GLOBAL_HEADER;
    // The frames are sRGB (Rec. 709 primaries and white point, sRGB transfer); the YUV is
    // Rec. 709's matrix at limited range, as swscale below writes it.
    c.color_primaries = AVCOL_PRI_BT709;
    c.color_trc = AVCOL_TRC_IEC61966_2_1;
    c.colorspace = AVCOL_SPC_BT709;
    c.color_range = AVCOL_RANGE_MPEG;
    AVDictionary* options = nullptr;
    if (s.encoder == "libx264") {
        // Constant quality, visually lossless for rendered frames (x264 CRF 18).
        av_dict_set(&options, "preset", "medium", 0);
        av_dict_set(&options, "crf", "18", 0);
    } else {
        // MPEG-4 part 2 at a fixed quantiser (qscale 3 of 1..31).
        c.flags |= AV_CODEC_FLAG_QSCALE;
        c.global_quality = FF_QP2LAMBDA * 3;
    }
    rc = avcodec_open2(s.codec, encoder, &options);
    av_dict_free(&options);
    if (rc < 0) s.fail_av("cannot open the " + s.encoder + " encoder", rc);
    rc = avcodec_parameters_from_context(s.stream->codecpar, s.codec);
    if (rc < 0) s.fail_av("cannot set up the video stream", rc);
    s.stream->time_base = c.time_base;
    s.stream->avg_frame_rate = c.framerate;

    s.frame->format = c.pix_fmt;
    s.frame->width = c.width;
    s.frame->height = c.height;
    rc = av_frame_get_buffer(s.frame, 0);
    if (rc < 0) s.fail_av("cannot allocate a frame", rc);
    // No scaling, only RGB -> YUV and the 2x2 chroma subsampling; bit-exact C code, so every
    // CPU converts alike.
    s.sws = sws_getContext(c.width, c.height, AV_PIX_FMT_RGB24, c.width, c.height, AV_PIX_FMT_YUV420P,
                           SWS_BILINEAR | SWS_ACCURATE_RND | SWS_BITEXACT, nullptr, nullptr, nullptr);
    if (!s.sws) fail(path + ": swscale cannot convert RGB24 to yuv420p");
    const int* bt709 = sws_getCoefficients(SWS_CS_ITU709);
    sws_setColorspaceDetails(s.sws, bt709, 1, bt709, 0, 0, 1 << 16, 1 << 16);

    rc = avio_open(&s.format->pb, s.staged.c_str(), AVIO_FLAG_WRITE);
    if (rc < 0) s.fail_av("cannot write file", rc);
    AVDictionary* muxer = nullptr;
    // The index (moov) at the front, so players and browsers start before the whole file loads.
    if (std::string(container) != "matroska") av_dict_set(&muxer, "movflags", "+faststart", 0);
    rc = avformat_write_header(s.format, &muxer);
    av_dict_free(&muxer);
    if (rc < 0) s.fail_av("cannot write the " + std::string(container) + " header", rc);
}

VideoWriter::~VideoWriter() = default;

void VideoWriter::add_frame(const uint8_t* rgb, int width, int height) {
    State& s = *state_;
    if (s.finished) fail(s.path + ": a frame after the video was finished");
    if (width != s.settings.width || height != s.settings.height)
        fail(s.path + ": a " + std::to_string(width) + "x" + std::to_string(height) + " frame in a " +
             std::to_string(s.settings.width) + "x" + std::to_string(s.settings.height) + " video");
    int rc = av_frame_make_writable(s.frame);
    if (rc < 0) s.fail_av("cannot allocate a frame", rc);
    const uint8_t* const planes[1] = {rgb};
    const int strides[1] = {3 * width};
    sws_scale(s.sws, planes, strides, 0, height, s.frame->data, s.frame->linesize);
    s.frame->pts = s.frames;
    s.encode(s.frame);
    ++s.frames;
}

void VideoWriter::finish() {
    State& s = *state_;
    if (s.finished) return;
    if (s.frames == 0) fail(s.path + ": no frames to write");
    s.encode(nullptr);
    int rc = av_write_trailer(s.format);
    if (rc < 0) s.fail_av("cannot write the file's index", rc);
    rc = avio_closep(&s.format->pb);
    if (rc < 0) s.fail_av("cannot write file", rc);
    rename_into_place(s.staged, s.path);
    s.finished = true;
}

const std::string& VideoWriter::encoder_name() const { return state_->encoder; }
int VideoWriter::frames() const { return state_->frames; }

}  // namespace wc
