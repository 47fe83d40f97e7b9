#include "render/image_files.h"

#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/imageio.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <deque>
#include <stdexcept>

#include "core/error.h"
#include "io/atomic_file.h"

namespace kb {

namespace {

namespace fs = OIIO::Filesystem;

// Raises the error an OIIO object holds, if any: the only reliable signal (see the header).
template <class T>
void check(T& out, const std::string& name, const char* what) {
    if (out.has_error()) throw OutputError(name + ": " + what + ": " + out.geterror());
}

std::unique_ptr<OIIO::ImageOutput> create_output(const char* format, const std::string& name) {
    auto out = OIIO::ImageOutput::create(format);
    if (!out)
        throw OutputError(name + ": OpenImageIO cannot write " + format + ": " + OIIO::geterror());
    return out;
}

void write_pixels(OIIO::ImageOutput& out, const Image& image, const std::string& name) {
    const OIIO::stride_t x = image.channels, y = OIIO::stride_t(image.width) * image.channels;
    bool ok = out.write_image(OIIO::TypeDesc::UINT8, image.pixels.data(), x, y);
    check(out, name, "cannot encode the image");
    if (!ok) throw OutputError(name + ": cannot encode the image");
}

// Follows a GIF byte stream block by block and sets the delay of each Graphic Control
// Extension to the next one queued: OIIO 2.4's GIF writer gives every frame the same delay,
// (int)(100 / FramesPerSecond) truncated. Structural bytes are held until their block is
// whole, everything else (colour tables, image data) passes straight through.
class GifDelayRewriter {
public:
    void queue(int delay) { delays_.push_back(delay); }
    // Adds `cs` to the delay queued last (the frame written last stays on longer).
    void extend_last(int cs) {
        if (delays_.empty()) throw std::logic_error("GIF: no delay to extend");
        delays_.back() = std::min(delays_.back() + cs, 65535);
    }
    // The trailer was seen and every queued delay used.
    bool complete() const { return state_ == State::done && delays_.empty(); }

    // Appends `data` to `out`, rewritten. Throws std::runtime_error on a stream it cannot
    // follow, or a frame without a delay queued.
    void feed(const unsigned char* data, size_t size, std::vector<unsigned char>& out) {
        while (size > 0) {
            if (pass_ > 0) {
                size_t n = std::min(pass_, size);
                out.insert(out.end(), data, data + n);
                data += n, size -= n, pass_ -= n;
                continue;
            }
            if (state_ == State::done) throw std::runtime_error("GIF: bytes after the trailer");
            unit_.push_back(*data++);
            --size;
            if (unit_.size() == need()) take_unit(out);
        }
    }

private:
    // header: signature and logical screen descriptor; block: an introducer; label: an
    // extension's; control: a Graphic Control Extension's size, flags, delay and colour;
    // image: an image descriptor; code_size: LZW minimum code size; sub_block: a data
    // sub-block's size (0 ends the block).
    enum class State { header, block, label, control, image, code_size, sub_block, done };

    size_t need() const {
        switch (state_) {
            case State::header:
                return 13;
            case State::control:
                return 5;
            case State::image:
                return 9;
            default:
                return 1;
        }
    }

    static size_t colour_table(unsigned char flags) {
        return (flags & 0x80) ? size_t(3) << ((flags & 7) + 1) : 0;
    }

    void take_unit(std::vector<unsigned char>& out) {
        std::vector<unsigned char>& u = unit_;
        switch (state_) {
            case State::header:
                if (u[0] != 'G' || u[1] != 'I' || u[2] != 'F')
                    throw std::runtime_error("GIF: the encoder wrote no GIF header");
                pass_ = colour_table(u[10]);
                state_ = State::block;
                break;
            case State::block:
                if (u[0] == 0x21)
                    state_ = State::label;
                else if (u[0] == 0x2C)
                    state_ = State::image;
                else if (u[0] == 0x3B)
                    state_ = State::done;
                else
                    throw std::runtime_error("GIF: unknown block in the encoder's output");
                break;
            case State::label:
                state_ = u[0] == 0xF9 ? State::control : State::sub_block;
                break;
            case State::control: {
                if (u[0] != 4) throw std::runtime_error("GIF: unexpected graphic control size");
                if (delays_.empty()) throw std::runtime_error("GIF: a frame without a delay");
                int delay = delays_.front();
                delays_.pop_front();
                u[2] = uint8_t(delay & 0xFF);
                u[3] = uint8_t(delay >> 8);
                state_ = State::sub_block;  // the block's terminator follows
                break;
            }
            case State::image:
                pass_ = colour_table(u[8]);
                state_ = State::code_size;
                break;
            case State::code_size:
                state_ = State::sub_block;
                break;
            case State::sub_block:
                if (u[0] == 0)
                    state_ = State::block;
                else
                    pass_ = u[0];
                break;
            case State::done:
                break;
        }
        out.insert(out.end(), u.begin(), u.end());
        u.clear();
    }

    State state_ = State::header;
    std::vector<unsigned char> unit_;  // the structural bytes of the block being read
    size_t pass_ = 0;                  // bytes to copy before the next structural one
    std::deque<int> delays_;
};

// An IOProxy that streams into an AtomicFile, for encoders that write as they go, through
// an optional GifDelayRewriter. It may only append; errors are kept and surface through the
// ImageOutput's has_error().
class AtomicFileProxy final : public fs::IOProxy {
public:
    explicit AtomicFileProxy(std::string path, GifDelayRewriter* rewriter = nullptr)
        : IOProxy(path, Write), file_(std::move(path)), rewriter_(rewriter) {}
    const char* proxytype() const override { return "keybake-atomic"; }
    size_t write(const void* buf, size_t size) override { return pwrite(buf, size, m_pos); }
    size_t pwrite(const void* buf, size_t size, int64_t offset) override {
        if (offset != m_pos || !failure_.empty()) {
            if (failure_.empty()) failure_ = "the encoder tried to seek in a streamed file";
            error(failure_);
            return 0;
        }
        try {
            if (rewriter_) {
                bytes_.clear();
                rewriter_->feed(static_cast<const unsigned char*>(buf), size, bytes_);
                if (!bytes_.empty()) file_.write(bytes_.data(), bytes_.size());
            } else {
                file_.write(buf, size);
            }
        } catch (const std::exception& e) {
            failure_ = e.what();
            error(failure_);
            return 0;
        }
        m_pos += int64_t(size);
        return size;
    }
    size_t size() const override { return size_t(m_pos); }
    void commit() {
        if (!failure_.empty()) throw OutputError(failure_);
        file_.commit();
    }

private:
    AtomicFile file_;
    GifDelayRewriter* rewriter_;
    std::vector<unsigned char> bytes_;
    std::string failure_;
};

}  // namespace

std::vector<unsigned char> encode_png(const Image& image, bool alpha, const PngSettings& settings,
                                      const std::string& name) {
    int channels = alpha ? std::min(image.channels, 4) : std::min(image.channels, 3);
    OIIO::ImageSpec spec(image.width, image.height, channels, OIIO::TypeDesc::UINT8);
    spec.attribute("png:compressionLevel", settings.compression);
    spec.attribute("png:filter", settings.filter);
    spec.attribute("oiio:ColorSpace", "sRGB");
    // Our pixels hold straight alpha, as PNG does: OIIO would otherwise un-premultiply them.
    spec.attribute("oiio:UnassociatedAlpha", 1);
    std::vector<unsigned char> bytes;
    fs::IOVecOutput proxy(bytes);
    auto out = create_output("png", name);
    if (!out->set_ioproxy(&proxy)) throw OutputError(name + ": PNG writer takes no I/O proxy");
    bool ok = out->open(name, spec);
    check(*out, name, "cannot start the PNG");
    if (!ok) throw OutputError(name + ": cannot start the PNG");
    write_pixels(*out, image, name);
    ok = out->close();
    check(*out, name, "cannot finish the PNG");
    if (!ok) throw OutputError(name + ": cannot finish the PNG");
    return bytes;
}

void write_png(const std::string& path, const Image& image, bool alpha,
               const PngSettings& settings) {
    std::vector<unsigned char> bytes = encode_png(image, alpha, settings, path);
    AtomicFile file(path);
    file.write(bytes.data(), bytes.size());
    file.commit();
}

struct GifFile::State {
    GifDelayRewriter rewriter;
    std::unique_ptr<AtomicFileProxy> proxy;
    std::unique_ptr<OIIO::ImageOutput> out;
    Image held;
};

GifFile::GifFile(std::string path, double fps)
    : state_(std::make_unique<State>()), path_(std::move(path)), fps_(fps) {
    if (!std::isfinite(fps_) || fps_ <= 0)
        throw OutputError(path_ + ": a GIF needs a frame rate above 0");
    state_->proxy = std::make_unique<AtomicFileProxy>(path_, &state_->rewriter);
    state_->out = create_output("gif", path_);
    if (!state_->out->set_ioproxy(state_->proxy.get()))
        throw OutputError(path_ + ": GIF writer takes no I/O proxy");
}

GifFile::~GifFile() = default;

int64_t GifFile::due(int64_t frame) const {
    return std::llround(double(frame) * 100 / fps_);
}

void GifFile::append(const Image& image) {
    const int64_t frame = frames_++;
    int64_t start = due(frame);
    if (held_) {
        // No delay under 2 cs: shown late, at most until the next frame is due, or dropped.
        start = std::max(start, held_start_ + 2);
        if (start >= due(frame + 1)) {
            ++dropped_;
            return;
        }
        send(state_->held, start - held_start_);
    }
    state_->held = image;  // reuses the buffer: no allocation after the first frame
    held_ = true;
    held_start_ = start;
}

// Encodes a frame that stays on `delay` cs. OIIO writes each frame's delay (rewritten from
// the queue) once it has the next frame or closes.
void GifFile::send(const Image& image, int64_t delay) {
    OIIO::ImageSpec spec(image.width, image.height, 3, OIIO::TypeDesc::UINT8);
    // Any rate: the delays are rewritten. 50 makes OIIO's delay 2, not 0 (a 0 would drop
    // the NETSCAPE extension, and the loop with it).
    int rational[2] = {50, 1};
    spec.attribute("FramesPerSecond", OIIO::TypeRational, rational);
    spec.attribute("oiio:Movie", 1);
    spec.attribute("oiio:LoopCount", 0);  // forever
    state_->rewriter.queue(int(std::min<int64_t>(delay, 65535)));
    OIIO::ImageOutput& out = *state_->out;
    bool ok = out.open(path_, spec,
                       sent_ == 0 ? OIIO::ImageOutput::Create : OIIO::ImageOutput::AppendSubimage);
    check(out, path_, "cannot add a GIF frame");
    if (!ok) throw OutputError(path_ + ": cannot add a GIF frame");
    write_pixels(out, image, path_);
    ++sent_;
}

void GifFile::commit() {
    const int64_t end = due(frames_);
    if (held_) {
        held_ = false;
        int64_t delay = end - held_start_;
        if (delay < 2 && sent_ > 0) {
            // Due too close to the end: the frame before stays on until then instead.
            state_->rewriter.extend_last(int(delay));
            ++dropped_;
        } else {
            send(state_->held, std::max<int64_t>(delay, 2));
        }
        state_->held = Image();
    }
    OIIO::ImageOutput& out = *state_->out;
    bool ok = out.close();
    check(out, path_, "cannot finish the GIF");
    if (!ok) throw OutputError(path_ + ": cannot finish the GIF");
    if (sent_ > 0 && !state_->rewriter.complete())
        throw OutputError(path_ + ": the GIF encoder wrote frames keybake did not time");
    state_->proxy->commit();
    if (dropped_ > 0) {
        const double shown = double(std::max<int64_t>(end, 2)) / 100;  // seconds
        char text[300];
        std::snprintf(text, sizeof text,
                      "GIF cannot show %.6g fps (browsers play delays under 2/100 s as 1/10 s): "
                      "wrote %lld of the %lld frames, about %.0f a second, so that the animation "
                      "still lasts %.2f s; render PNG frames to keep every frame",
                      fps_, static_cast<long long>(sent_), static_cast<long long>(frames_),
                      double(sent_) / shown, shown);
        warnings_.push_back(path_ + ": " + text);
    }
}

Image read_image(const std::string& path) {
    OIIO::ImageSpec config;
    config.attribute("oiio:UnassociatedAlpha", 1);  // straight alpha, as stored
    auto in = OIIO::ImageInput::open(path, &config);
    if (!in) throw std::runtime_error(path + ": " + OIIO::geterror());
    const OIIO::ImageSpec& spec = in->spec();
    Image image(spec.width, spec.height, spec.nchannels);
    if (!in->read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::UINT8, image.pixels.data()) ||
        in->has_error())
        throw std::runtime_error(path + ": " + in->geterror());
    return image;
}

}  // namespace kb
