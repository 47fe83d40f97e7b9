#pragma once
// A fixed set of worker threads owned by whoever creates it (no global pool).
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
