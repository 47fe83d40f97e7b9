#include "render/frame_encoders.h"

#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <deque>
#include <exception>
#include <map>
#include <mutex>
#include <thread>

#include "core/error.h"
#ifdef KEYBAKE_HAS_VIDEO
#include "render/video_file.h"
#endif

namespace kb {

namespace {

// Worker threads taking (frame, image) jobs from a bounded queue. A job that throws stops
// the queue: later jobs are dropped and the error is rethrown to the producer.
class EncodeQueue {
public:
    using Work = std::function<void(int64_t, Image&)>;

    EncodeQueue(int threads, size_t capacity, Work work)
        : capacity_(capacity), work_(std::move(work)) {
        for (int i = 0; i < threads; ++i) workers_.emplace_back([this] { run(); });
    }

    ~EncodeQueue() { stop(); }

    // Lets the workers finish the job in hand, drops the queue and joins them. Idempotent.
    void stop() {
        {
            std::lock_guard<std::mutex> lock(mutex_);
            stop_ = true;
            jobs_.clear();
        }
        wake_.notify_all();
        for (auto& t : workers_)
            if (t.joinable()) t.join();
    }

    void push(int64_t frame, Image&& image) {
        std::unique_lock<std::mutex> lock(mutex_);
        space_.wait(lock, [&] { return jobs_.size() < capacity_ || error_; });
        if (error_) std::rethrow_exception(error_);
        jobs_.push_back({frame, std::move(image)});
        lock.unlock();
        wake_.notify_one();
    }

    void drain() {
        std::unique_lock<std::mutex> lock(mutex_);
        idle_.wait(lock, [&] { return (jobs_.empty() && busy_ == 0) || error_; });
        if (error_) std::rethrow_exception(error_);
    }

    double seconds() const {
        std::lock_guard<std::mutex> lock(mutex_);
        return seconds_;
    }

    Image spare() {
        std::lock_guard<std::mutex> lock(mutex_);
        if (spares_.empty()) return Image();
        Image image = std::move(spares_.back());
        spares_.pop_back();
        return image;
    }

private:
    struct Job {
        int64_t frame;
        Image image;
    };

    void run() {
        std::unique_lock<std::mutex> lock(mutex_);
        for (;;) {
            wake_.wait(lock, [&] { return stop_ || !jobs_.empty(); });
            if (stop_) return;
            Job job = std::move(jobs_.front());
            jobs_.pop_front();
            ++busy_;
            lock.unlock();
            space_.notify_one();
            auto start = std::chrono::steady_clock::now();
            std::exception_ptr error;
            try {
                work_(job.frame, job.image);
            } catch (...) {
                error = std::current_exception();
            }
            double s =
                std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
            lock.lock();
            seconds_ += s;
            --busy_;
            if (spares_.size() < capacity_) spares_.push_back(std::move(job.image));
            if (error && !error_) {
                error_ = error;
                jobs_.clear();
            }
            if (error_ || (jobs_.empty() && busy_ == 0)) idle_.notify_all();
            if (error_) space_.notify_all();
        }
    }

    const size_t capacity_;
    Work work_;
    mutable std::mutex mutex_;
    std::condition_variable wake_, space_, idle_;
    std::deque<Job> jobs_;
    std::vector<Image> spares_;  // encoded images, their buffers reused for the next frames
    int busy_ = 0;
    bool stop_ = false;
    std::exception_ptr error_;
    double seconds_ = 0;
    std::vector<std::thread> workers_;  // last: started after everything they use exists
};

class PngWriter final : public FrameEncoder {
public:
    PngWriter(std::function<std::string(int64_t)> name_of, bool alpha, const PngSettings& settings,
              int threads)
        : name_of_(std::move(name_of)),
          alpha_(alpha),
          settings_(settings),
          queue_(threads, size_t(threads) + 1,
                 [this](int64_t frame, Image& image) { write(frame, image); }) {}

    void submit(int64_t frame, Image&& image) override { queue_.push(frame, std::move(image)); }
    Image spare_image() override { return queue_.spare(); }
    void finish() override { queue_.drain(); }
    void abandon() override { queue_.stop(); }
    std::vector<std::string> outputs() const override {
        std::lock_guard<std::mutex> lock(mutex_);
        std::vector<std::string> names;
        for (const auto& [frame, name] : written_) names.push_back(name);
        return names;
    }
    double encode_seconds() const override { return queue_.seconds(); }

private:
    void write(int64_t frame, const Image& image) {
        std::string name = name_of_(frame);
        write_png(name, image, alpha_, settings_);
        std::lock_guard<std::mutex> lock(mutex_);
        written_[frame] = name;
    }

    std::function<std::string(int64_t)> name_of_;
    bool alpha_;
    PngSettings settings_;
    mutable std::mutex mutex_;
    std::map<int64_t, std::string> written_;
    EncodeQueue queue_;  // last: its workers use the members above
};

class GifWriter final : public FrameEncoder {
public:
    GifWriter(const std::string& path, double fps)
        : gif_(path, fps), queue_(1, 2, [this](int64_t, Image& image) { gif_.append(image); }) {}

    void submit(int64_t frame, Image&& image) override { queue_.push(frame, std::move(image)); }
    Image spare_image() override { return queue_.spare(); }
    void finish() override {
        queue_.drain();
        gif_.commit();
        done_ = true;
    }
    void abandon() override { queue_.stop(); }
    std::vector<std::string> outputs() const override {
        return done_ ? std::vector<std::string>{gif_.path()} : std::vector<std::string>{};
    }
    double encode_seconds() const override { return queue_.seconds(); }
    std::vector<std::string> warnings() const override {
        return done_ ? gif_.warnings() : std::vector<std::string>{};
    }

private:
    GifFile gif_;
    bool done_ = false;
    EncodeQueue queue_;
};

#ifdef KEYBAKE_HAS_VIDEO
class VideoWriter final : public FrameEncoder {
public:
    VideoWriter(const std::string& path, int width, int height, const VideoSettings& settings)
        : video_(std::make_unique<VideoFile>(path, width, height, settings)),
          path_(path),
          queue_(1, 3, [this](int64_t, Image& image) { video_->append(image); }) {}

    void submit(int64_t frame, Image&& image) override { queue_.push(frame, std::move(image)); }
    Image spare_image() override { return queue_.spare(); }
    void finish() override {
        queue_.drain();
        video_->commit();
        done_ = true;
    }
    void abandon() override {
        queue_.stop();
        video_.reset();  // removes the temporary file: no partial video is left
    }
    std::vector<std::string> outputs() const override {
        return done_ ? std::vector<std::string>{path_} : std::vector<std::string>{};
    }
    double encode_seconds() const override { return queue_.seconds(); }

private:
    std::unique_ptr<VideoFile> video_;
    std::string path_;
    bool done_ = false;
    EncodeQueue queue_;
};
#endif

}  // namespace

std::unique_ptr<FrameEncoder> make_png_encoder(std::function<std::string(int64_t)> name_of,
                                               bool alpha, const PngSettings& settings,
                                               int threads) {
    if (threads <= 0) threads = int(std::max(1u, std::thread::hardware_concurrency()));
    return std::make_unique<PngWriter>(std::move(name_of), alpha, settings, threads);
}

std::unique_ptr<FrameEncoder> make_gif_encoder(const std::string& path, double fps) {
    return std::make_unique<GifWriter>(path, fps);
}

std::unique_ptr<FrameEncoder> make_video_encoder(const std::string& path, int width, int height,
                                                 const VideoSettings& settings) {
#ifdef KEYBAKE_HAS_VIDEO
    return std::make_unique<VideoWriter>(path, width, height, settings);
#else
    (void)width, (void)height, (void)settings;
    throw UnavailableError(path +
                           ": this renderer was built without FFmpeg's libraries (Debian: "
                           "libavcodec-dev libavformat-dev libswscale-dev): no video outputs");
#endif
}

}  // namespace kb
