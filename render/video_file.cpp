#include "render/video_file.h"

extern "C" {
#include <libavcodec/avcodec.h>
#include <libavformat/avformat.h>
#include <libavutil/dict.h>
#include <libavutil/error.h>
#include <libavutil/log.h>
#include <libavutil/opt.h>
#include <libswscale/swscale.h>
}

#include <algorithm>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <mutex>
#include <thread>

#include "core/error.h"
#include "io/atomic_file.h"

namespace kb {

namespace {

// FFmpeg's own messages are not printed (x264 reports statistics at the info level): the
// last error it logged is kept and goes into keybake's message instead.
std::mutex log_mutex;
std::string last_log;

void log_callback(void* avcl, int level, const char* format, va_list args) {
    if (level > AV_LOG_ERROR) return;
    char line[512];
    std::vsnprintf(line, sizeof line, format, args);
    std::string text = line;
    while (!text.empty() && (text.back() == '\n' || text.back() == ' ')) text.pop_back();
    if (text.empty()) return;
    std::lock_guard<std::mutex> lock(log_mutex);
    last_log = text;
}

void quiet_ffmpeg() {
    static std::once_flag once;
    std::call_once(once, [] {
        av_log_set_level(AV_LOG_ERROR);
        av_log_set_callback(log_callback);
    });
}

std::string av_error(int code) {
    char text[AV_ERROR_MAX_STRING_SIZE] = {};
    av_strerror(code, text, sizeof text);
    std::string s = text;
    std::lock_guard<std::mutex> lock(log_mutex);
    if (!last_log.empty()) s += " (" + last_log + ")";
    last_log.clear();
    return s;
}

std::string version_of(unsigned v) {
    return std::to_string(AV_VERSION_MAJOR(v)) + "." + std::to_string(AV_VERSION_MINOR(v)) + "." +
           std::to_string(AV_VERSION_MICRO(v));
}

}  // namespace

std::string video_library_versions() {
    return "libavcodec " + version_of(avcodec_version()) + ", libavformat " +
           version_of(avformat_version()) + ", libswscale " + version_of(swscale_version());
}

struct VideoFile::State {
    explicit State(const std::string& path) : file(path) {}
    ~State() {
        sws_freeContext(sws);
        av_frame_free(&frame);
        av_packet_free(&packet);
        avcodec_free_context(&codec);
        if (format) {
            if (format->pb) avio_closep(&format->pb);
            avformat_free_context(format);
        }
        // then `file` removes the temporary unless committed
    }
    AtomicFile file;  // the temporary name, removed unless committed
    AVFormatContext* format = nullptr;
    AVCodecContext* codec = nullptr;
    AVStream* stream = nullptr;
    SwsContext* sws = nullptr;
    int sws_channels = 0;
    AVFrame* frame = nullptr;
    AVPacket* packet = nullptr;
};

VideoFile::VideoFile(std::string path, int width, int height, const VideoSettings& settings)
    : path_(std::move(path)), width_(width), height_(height) {
    quiet_ffmpeg();
    const VideoCodec* info = find_video_codec(settings.codec);
    if (!info) throw OutputError(path_ + ": unknown video codec " + settings.codec);
    if (width % 2 || height % 2)
        throw OutputError(path_ + ": YUV 4:2:0 video needs an even width and height");
    if (settings.rate.num <= 0 || settings.rate.den <= 0)
        throw OutputError(path_ + ": no frame rate for the video");
    const AVCodec* encoder = avcodec_find_encoder_by_name(info->encoder);
    if (!encoder)
        throw UnavailableError(path_ + ": this FFmpeg (" + video_library_versions() + ") has no " +
                               info->encoder + " encoder for " + info->name +
                               " (Debian's libavcodec59 has it)");
    state_ = std::make_unique<State>(path_);
    State& s = *state_;
    auto fail = [&](const char* what, int code) {
        throw OutputError(path_ + ": " + what + ": " + av_error(code));
    };

    const char* muxer = settings.container == "webm"  ? "webm"
                        : settings.container == "mov" ? "mov"
                                                      : "mp4";
    const std::string url = "file:" + s.file.temp_path();
    int rc = avformat_alloc_output_context2(&s.format, nullptr, muxer, url.c_str());
    if (rc < 0 || !s.format) fail("cannot start the video", rc);

    s.codec = avcodec_alloc_context3(encoder);
    if (!s.codec) throw std::bad_alloc();
    AVCodecContext& c = *s.codec;
    c.width = width;
    c.height = height;
    c.time_base = AVRational{settings.rate.den, settings.rate.num};
    c.framerate = AVRational{settings.rate.num, settings.rate.den};
    c.pix_fmt = settings.alpha ? AV_PIX_FMT_YUVA420P : AV_PIX_FMT_YUV420P;
    c.sample_aspect_ratio = AVRational{1, 1};
    // A key frame every 2 s or so: a review player seeks to any frame quickly.
    c.gop_size = std::max(1, int(std::lround(2 * settings.rate.value())));
    // sRGB's primaries are BT.709's; the pixels are converted with BT.709's matrix into
    // limited (TV) range, and tagged so.
    c.color_range = AVCOL_RANGE_MPEG;
    c.colorspace = AVCOL_SPC_BT709;
    c.color_primaries = AVCOL_PRI_BT709;
    c.color_trc = AVCOL_TRC_BT709;
    if (s.format->oformat->flags & AVFMT_GLOBALHEADER) c.flags |= AV_CODEC_FLAG_GLOBAL_HEADER;

    const int crf = settings.crf >= 0 ? settings.crf : info->crf_default;
    AVDictionary* options = nullptr;
    av_dict_set_int(&options, "crf", crf, 0);
    if (settings.codec == "h264") {
        // x264's "faster" preset: about twice "medium"'s speed for a few percent more bytes
        // at the same CRF (docs/render.md#video).
        av_dict_set(&options, "preset", "faster", 0);
        c.thread_count = 0;  // x264's own choice (frame threads over every core)
    } else {
        c.bit_rate = 0;  // constant quality
        av_dict_set(&options, "deadline", "good", 0);
        av_dict_set(&options, "cpu-used", "5", 0);
        av_dict_set(&options, "row-mt", "1", 0);
        c.thread_count = int(std::clamp(std::thread::hardware_concurrency(), 1u, 16u));
    }
    rc = avcodec_open2(s.codec, encoder, &options);
    const AVDictionaryEntry* left = av_dict_get(options, "", nullptr, AV_DICT_IGNORE_SUFFIX);
    std::string unused = left ? left->key : "";
    av_dict_free(&options);
    if (rc < 0) fail("cannot open the encoder", rc);
    if (!unused.empty()) throw OutputError(path_ + ": the encoder does not take " + unused);

    s.stream = avformat_new_stream(s.format, nullptr);
    if (!s.stream) throw std::bad_alloc();
    rc = avcodec_parameters_from_context(s.stream->codecpar, s.codec);
    if (rc < 0) fail("cannot set up the stream", rc);
    s.stream->time_base = c.time_base;
    s.stream->avg_frame_rate = c.framerate;

    rc = avio_open(&s.format->pb, url.c_str(), AVIO_FLAG_WRITE);
    if (rc < 0) fail("cannot create file", rc);
    AVDictionary* header = nullptr;
    // The index (moov) before the data: browsers start playing before the file is loaded.
    if (settings.container != "webm") av_dict_set(&header, "movflags", "+faststart", 0);
    rc = avformat_write_header(s.format, &header);
    av_dict_free(&header);
    if (rc < 0) fail("cannot write the video header", rc);

    s.frame = av_frame_alloc();
    s.packet = av_packet_alloc();
    if (!s.frame || !s.packet) throw std::bad_alloc();
    s.frame->format = c.pix_fmt;
    s.frame->width = width;
    s.frame->height = height;
    s.frame->color_range = c.color_range;
    s.frame->colorspace = c.colorspace;
    s.frame->color_primaries = c.color_primaries;
    s.frame->color_trc = c.color_trc;
    rc = av_frame_get_buffer(s.frame, 0);
    if (rc < 0) fail("cannot allocate a frame", rc);
}

VideoFile::~VideoFile() = default;

void VideoFile::append(const Image& image) {
    State& s = *state_;
    if (image.width != width_ || image.height != height_ ||
        (image.channels != 3 && image.channels != 4))
        throw OutputError(path_ + ": a frame of another size");
    if (!s.sws || s.sws_channels != image.channels) {
        sws_freeContext(s.sws);
        s.sws = sws_getContext(
            width_, height_, image.channels == 4 ? AV_PIX_FMT_RGBA : AV_PIX_FMT_RGB24, width_,
            height_, s.codec->pix_fmt, SWS_BICUBIC | SWS_ACCURATE_RND | SWS_FULL_CHR_H_INT, nullptr,
            nullptr, nullptr);
        if (!s.sws) throw OutputError(path_ + ": libswscale cannot convert the frames");
        s.sws_channels = image.channels;
        // RGB in, BT.709 limited range out.
        const int* bt709 = sws_getCoefficients(SWS_CS_ITU709);
        sws_setColorspaceDetails(s.sws, bt709, 1, bt709, 0, 0, 1 << 16, 1 << 16);
    }
    int rc = av_frame_make_writable(s.frame);
    if (rc < 0) throw OutputError(path_ + ": cannot reuse the frame: " + av_error(rc));
    const uint8_t* src[1] = {image.pixels.data()};
    const int stride[1] = {image.width * image.channels};
    sws_scale(s.sws, src, stride, 0, height_, s.frame->data, s.frame->linesize);
    s.frame->pts = frames_++;
    rc = avcodec_send_frame(s.codec, s.frame);
    if (rc < 0) throw OutputError(path_ + ": cannot encode a frame: " + av_error(rc));
    drain();
}

void VideoFile::drain() {
    State& s = *state_;
    for (;;) {
        int rc = avcodec_receive_packet(s.codec, s.packet);
        if (rc == AVERROR(EAGAIN) || rc == AVERROR_EOF) return;
        if (rc < 0) throw OutputError(path_ + ": cannot encode a frame: " + av_error(rc));
        av_packet_rescale_ts(s.packet, s.codec->time_base, s.stream->time_base);
        s.packet->stream_index = s.stream->index;
        rc = av_interleaved_write_frame(s.format, s.packet);  // takes the packet's data
        if (rc < 0) throw OutputError(path_ + ": cannot write the video: " + av_error(rc));
    }
}

void VideoFile::commit() {
    State& s = *state_;
    int rc = avcodec_send_frame(s.codec, nullptr);  // flush: the frames held back come out
    if (rc < 0) throw OutputError(path_ + ": cannot finish encoding: " + av_error(rc));
    drain();
    rc = av_write_trailer(s.format);
    if (rc < 0) throw OutputError(path_ + ": cannot finish the video: " + av_error(rc));
    if (s.format->pb->error < 0)
        throw OutputError(path_ + ": write failed: " + av_error(s.format->pb->error));
    rc = avio_closep(&s.format->pb);
    if (rc < 0) throw OutputError(path_ + ": write failed: " + av_error(rc));
    s.file.commit();  // fsync (the same file) and rename into place
}

}  // namespace kb
