#include "render/gl_thread.h"

namespace kb {

GlThread::GlThread() {
    thread_ = std::thread([this] { loop(); });
    try {
        run([this] { context_ = std::make_unique<GlContext>(); });
    } catch (...) {
        {
            std::lock_guard<std::mutex> lock(mutex_);
            stop_ = true;
        }
        wake_.notify_one();
        thread_.join();
        throw;
    }
}

GlThread::~GlThread() {
    try {
        run([this] { context_.reset(); });
    } catch (...) {
    }
    {
        std::lock_guard<std::mutex> lock(mutex_);
        stop_ = true;
    }
    wake_.notify_one();
    thread_.join();
}

void GlThread::run(const std::function<void()>& fn) {
    std::unique_lock<std::mutex> lock(mutex_);
    job_ = &fn;
    finished_ = false;
    error_ = nullptr;
    wake_.notify_one();
    done_.wait(lock, [&] { return finished_; });
    job_ = nullptr;
    if (error_) std::rethrow_exception(std::exchange(error_, nullptr));
}

void GlThread::loop() {
    std::unique_lock<std::mutex> lock(mutex_);
    for (;;) {
        wake_.wait(lock, [&] { return stop_ || (job_ && !finished_); });
        if (stop_) return;
        const std::function<void()>* job = job_;
        lock.unlock();
        std::exception_ptr error;
        try {
            (*job)();
        } catch (...) {
            error = std::current_exception();
        }
        lock.lock();
        error_ = error;
        finished_ = true;
        done_.notify_one();
    }
}

}  // namespace kb
