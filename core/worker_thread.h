#pragma once
#include <chrono>
#include <condition_variable>
#include <exception>
#include <functional>
#include <mutex>
#include <thread>
#include <utility>

#include "core/stopwatch.h"

namespace kb {

// One thread that runs jobs one at a time while its owner goes on: the bake loop's writer
// (the sink writes frame f while f + 1 is blended) and the keyframe window's reader (the next
// keyframe is read while the current ones are blended). Destroying it waits for the job in
// flight.
class WorkerThread {
public:
    WorkerThread() : thread_([this] { run(); }) {}
    ~WorkerThread() {
        {
            std::lock_guard<std::mutex> lock(mutex_);
            stop_ = true;
        }
        changed_.notify_all();
        thread_.join();
    }

    // Waits for the previous job (rethrowing its error), then starts `job`.
    void start(std::function<void()> job) {
        wait();
        std::lock_guard<std::mutex> lock(mutex_);
        job_ = std::move(job);
        busy_ = true;
        changed_.notify_all();
    }

    // Waits for the job in flight; rethrows its error.
    void wait() {
        std::unique_lock<std::mutex> lock(mutex_);
        changed_.wait(lock, [this] { return !busy_; });
        if (error_) std::rethrow_exception(std::exchange(error_, nullptr));
    }

    bool busy() {
        std::lock_guard<std::mutex> lock(mutex_);
        return busy_;
    }
    double seconds() const { return seconds_; }  // in the jobs so far (after wait())

private:
    void run() {
        std::unique_lock<std::mutex> lock(mutex_);
        for (;;) {
            changed_.wait(lock, [this] { return job_ || stop_; });
            if (!job_) return;
            std::function<void()> job = std::move(job_);
            job_ = nullptr;
            lock.unlock();
            auto start = std::chrono::steady_clock::now();
            std::exception_ptr error;
            try {
                job();
            } catch (...) {
                error = std::current_exception();
            }
            lock.lock();
            seconds_ += seconds_since(start);
            error_ = error;
            busy_ = false;
            changed_.notify_all();
        }
    }

    std::mutex mutex_;
    std::condition_variable changed_;
    std::function<void()> job_;
    bool busy_ = false, stop_ = false;
    std::exception_ptr error_;
    double seconds_ = 0;
    std::thread thread_;  // last: starts once the state above exists
};

}  // namespace kb
