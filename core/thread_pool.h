#pragma once
// A fixed set of worker threads owned by whoever creates it (no global pool).
#include <algorithm>
#include <condition_variable>
#include <cstddef>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace kb {

class ThreadPool {
public:
    // threads <= 0: one per hardware thread. The calling thread works too, so a pool of
    // T threads starts T - 1 workers.
    explicit ThreadPool(int threads = 0);
    ~ThreadPool();
    ThreadPool(const ThreadPool&) = delete;
    ThreadPool& operator=(const ThreadPool&) = delete;

    int thread_count() const { return int(workers_.size()) + 1; }

    // Calls fn(task) for task in [0, tasks) across the threads and waits for all of them.
    // The first exception thrown by a task is rethrown here after all tasks finish.
    void run(size_t tasks, const std::function<void(size_t)>& fn);

    // Items [0, items) through two steps: take(item, slot) on the threads, side by side, each
    // thread taking the next item when its last one is through; then give(item, slot) for
    // each in item order, one at a time (on whichever thread took it), so that one item's
    // give overlaps the next ones' take. At most ordered_slots(items) items are in hand at
    // once, item i in slot i % ordered_slots(items): a thread takes item i only once item
    // i - slots has been given. `first`, when set, runs on one thread before it takes items,
    // and before any give. When a step throws, no later item is taken, and the error of
    // the earliest item that threw (`first`'s before any) is rethrown once every thread has
    // stopped.
    void run_ordered(size_t items, const std::function<void(size_t, size_t)>& take,
                     const std::function<void(size_t, size_t)>& give,
                     const std::function<void()>& first = {});
    size_t ordered_slots(size_t items) const {
        return std::max<size_t>(1, std::min(items, size_t(thread_count())));
    }

private:
    void work();
    void drain();

    std::vector<std::thread> workers_;
    std::mutex mutex_;
    std::condition_variable wake_, done_;
    const std::function<void(size_t)>* job_ = nullptr;
    size_t next_ = 0, tasks_ = 0, finished_ = 0;
    unsigned generation_ = 0;
    bool stop_ = false;
    std::exception_ptr error_;
};

}  // namespace kb
