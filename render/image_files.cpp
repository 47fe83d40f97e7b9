#include "render/image_files.h"

#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/imageio.h>

#include <cmath>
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

// An IOProxy that streams into an AtomicFile, for encoders that write as they go. It may
// only append; errors are kept and surface through the ImageOutput's has_error().
class AtomicFileProxy final : public fs::IOProxy {
public:
    explicit AtomicFileProxy(std::string path) : IOProxy(path, Write), file_(std::move(path)) {}
    const char* proxytype() const override { return "keybake-atomic"; }
    size_t write(const void* buf, size_t size) override { return pwrite(buf, size, m_pos); }
    size_t pwrite(const void* buf, size_t size, int64_t offset) override {
        if (offset != m_pos || !failure_.empty()) {
            if (failure_.empty()) failure_ = "the encoder tried to seek in a streamed file";
            error(failure_);
            return 0;
        }
        try {
            file_.write(buf, size);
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
    std::unique_ptr<AtomicFileProxy> proxy;
    std::unique_ptr<OIIO::ImageOutput> out;
};

GifFile::GifFile(std::string path, double fps)
    : state_(std::make_unique<State>()), path_(std::move(path)), fps_(fps) {
    state_->proxy = std::make_unique<AtomicFileProxy>(path_);
    state_->out = create_output("gif", path_);
    if (!state_->out->set_ioproxy(state_->proxy.get()))
        throw OutputError(path_ + ": GIF writer takes no I/O proxy");
}

GifFile::~GifFile() = default;

void GifFile::append(const Image& image) {
    OIIO::ImageSpec spec(image.width, image.height, 3, OIIO::TypeDesc::UINT8);
    // GIF delays are whole hundredths of a second.
    int rational[2] = {int(std::lround(fps_ * 100)), 100};
    spec.attribute("FramesPerSecond", OIIO::TypeRational, rational);
    spec.attribute("oiio:Movie", 1);
    spec.attribute("oiio:LoopCount", 0);  // forever
    OIIO::ImageOutput& out = *state_->out;
    bool ok = out.open(
        path_, spec, frames_ == 0 ? OIIO::ImageOutput::Create : OIIO::ImageOutput::AppendSubimage);
    check(out, path_, "cannot add a GIF frame");
    if (!ok) throw OutputError(path_ + ": cannot add a GIF frame");
    write_pixels(out, image, path_);
    ++frames_;
}

void GifFile::commit() {
    OIIO::ImageOutput& out = *state_->out;
    bool ok = out.close();
    check(out, path_, "cannot finish the GIF");
    if (!ok) throw OutputError(path_ + ": cannot finish the GIF");
    state_->proxy->commit();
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
