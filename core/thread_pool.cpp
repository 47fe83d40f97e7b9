#include "core/thread_pool.h"

#include <cstdint>
#include <exception>

namespace kb {

ThreadPool::ThreadPool(int threads) {
    if (threads <= 0) threads = int(std::max(1u, std::thread::hardware_concurrency()));
    for (int i = 1; i < threads; ++i) workers_.emplace_back([this] { work(); });
}

ThreadPool::~ThreadPool() {
    {
        std::lock_guard lock(mutex_);
        stop_ = true;
    }
    wake_.notify_all();
    for (auto& t : workers_) t.join();
}

// Takes tasks from the current job until none are left. Called with mutex_ unlocked.
void ThreadPool::drain() {
    for (;;) {
        size_t task;
        const std::function<void(size_t)>* job;
        {
            std::lock_guard lock(mutex_);
            if (!job_ || next_ >= tasks_) return;
            task = next_++;
            job = job_;
        }
        try {
            (*job)(task);
        } catch (...) {
            std::lock_guard lock(mutex_);
            if (!error_) error_ = std::current_exception();
        }
        std::lock_guard lock(mutex_);
        if (++finished_ == tasks_) done_.notify_all();
    }
}

void ThreadPool::work() {
    unsigned seen = 0;
    for (;;) {
        {
            std::unique_lock lock(mutex_);
            wake_.wait(lock, [&] { return stop_ || generation_ != seen; });
            if (stop_) return;
            seen = generation_;
        }
        drain();
    }
}

void ThreadPool::run(size_t tasks, const std::function<void(size_t)>& fn) {
    if (tasks == 0) return;
    if (workers_.empty() || tasks == 1) {
        for (size_t i = 0; i < tasks; ++i) fn(i);
        return;
    }
    {
        std::lock_guard lock(mutex_);
        job_ = &fn;
        next_ = 0;
        tasks_ = tasks;
        finished_ = 0;
        error_ = nullptr;
        ++generation_;
    }
    wake_.notify_all();
    drain();
    std::exception_ptr error;
    {
        std::unique_lock lock(mutex_);
        done_.wait(lock, [&] { return finished_ == tasks_; });
        job_ = nullptr;
        error = error_;
    }
    if (error) std::rethrow_exception(error);
}

void ThreadPool::run_ordered(size_t items, const std::function<void(size_t, size_t)>& take,
                             const std::function<void(size_t, size_t)>& give,
                             const std::function<void()>& first) {
    const size_t slots = ordered_slots(items);
    // Fewer items than threads: a slot each, and a thread for `first`.
    const size_t threads = std::min(size_t(thread_count()), items + (first ? 1 : 0));
    if (threads < 2) {
        if (first) first();
        for (size_t i = 0; i < items; ++i) {
            take(i, 0);
            give(i, 0);
        }
        return;
    }
    // A thread holds one item from its take to its give; the items between the last given
    // and the one a thread takes are all in hand, one per other thread, so that item i -
    // slots has been given when item i is taken.
    std::mutex mutex;
    std::condition_variable turn;
    size_t next = 0, given = 0;  // items [0, given) have been given
    bool first_done = !first, failed = false;
    size_t failed_at = SIZE_MAX;  // the earliest step that threw: 0 `first`, i + 1 item i
    std::exception_ptr error;
    auto fail = [&](size_t at) {
        std::lock_guard lock(mutex);
        if (at < failed_at) failed_at = at, error = std::current_exception();
        failed = true;
        turn.notify_all();
    };
    run(threads, [&](size_t task) {
        if (task == 0 && first) {
            try {
                first();
            } catch (...) {
                fail(0);
                return;
            }
            std::lock_guard lock(mutex);
            first_done = true;
            turn.notify_all();
        }
        for (;;) {
            size_t i;
            {
                std::lock_guard lock(mutex);
                if (failed || next == items) return;
                i = next++;
            }
            try {
                take(i, i % slots);
                {
                    std::unique_lock lock(mutex);
                    turn.wait(lock, [&] { return failed || (first_done && given == i); });
                    if (failed) return;
                }
                give(i, i % slots);
            } catch (...) {
                fail(i + 1);
                return;
            }
            std::lock_guard lock(mutex);
            given = i + 1;
            turn.notify_all();
        }
    });
    if (error) std::rethrow_exception(error);
}

}  // namespace kb
