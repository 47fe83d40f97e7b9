#pragma once
// One thread that owns the OSMesa context and runs every GL call. The bake loop hands
// frames to a sink from changing threads, while a GL context is current on one thread
// only: work is posted here and waited for.
#include <condition_variable>
#include <exception>
#include <functional>
#include <memory>
#include <mutex>
#include <thread>
#include <utility>

#include "render/gl_context.h"

namespace kb {

class GlThread {
public:
    // Starts the thread and creates the context on it; rethrows its UnavailableError.
    GlThread();
    ~GlThread();
    GlThread(const GlThread&) = delete;
    GlThread& operator=(const GlThread&) = delete;

    // Runs fn on the GL thread and waits; rethrows what it threw. One caller at a time.
    void run(const std::function<void()>& fn);
    const GlContext& context() const { return *context_; }

private:
    void loop();

    std::mutex mutex_;
    std::condition_variable wake_, done_;
    const std::function<void()>* job_ = nullptr;
    bool finished_ = false, stop_ = false;
    std::exception_ptr error_;
    std::unique_ptr<GlContext> context_;
    std::thread thread_;
};

}  // namespace kb
