// ThreadPool::run_ordered: items taken side by side, given in order one at a time, a slot
// never held by two items, and the earliest item's error whichever thread throws first.
#include "core/thread_pool.h"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

namespace kb {
namespace {

struct Trace {
    std::vector<size_t> given;  // in the order give ran
    std::vector<std::atomic<int>> holders;
    std::atomic<int> giving{0}, overlaps{0}, slot_clashes{0}, before_first{0};
    std::atomic<bool> first_done{false};
    explicit Trace(size_t slots) : holders(slots) {}
};

// Runs `items` through the pool; item i's take sleeps (i % 3) ms so that the threads finish
// out of order.
void run_traced(ThreadPool& pool, size_t items, Trace& t, bool with_first) {
    auto take = [&](size_t i, size_t slot) {
        if (t.holders[slot]++ != 0) ++t.slot_clashes;
        std::this_thread::sleep_for(std::chrono::milliseconds(i % 3));
    };
    auto give = [&](size_t i, size_t slot) {
        if (t.giving++ != 0) ++t.overlaps;
        if (with_first && !t.first_done) ++t.before_first;
        t.given.push_back(i);
        --t.giving;
        --t.holders[slot];
    };
    auto first = [&] {
        std::this_thread::sleep_for(std::chrono::milliseconds(5));
        t.first_done = true;
    };
    pool.run_ordered(items, take, give, with_first ? std::function<void()>(first) : nullptr);
}

TEST(ThreadPool, OrderedItemsAreGivenInOrderOneAtATime) {
    for (int threads : {1, 2, 3, 8})
        for (size_t items : {0, 1, 2, 5, 40})
            for (bool with_first : {false, true}) {
                ThreadPool pool(threads);
                Trace t(pool.ordered_slots(items));
                run_traced(pool, items, t, with_first);
                std::vector<size_t> want(items);
                for (size_t i = 0; i < items; ++i) want[i] = i;
                const std::string what = std::to_string(threads) + " threads, " +
                                         std::to_string(items) + " items" +
                                         (with_first ? ", first" : "");
                EXPECT_EQ(t.given, want) << what;
                EXPECT_EQ(t.overlaps, 0) << what;
                EXPECT_EQ(t.slot_clashes, 0) << what;
                EXPECT_EQ(t.before_first, 0) << what;
                EXPECT_EQ(t.first_done.load(), with_first) << what;
            }
}

TEST(ThreadPool, OrderedRunsGiveWhileTheNextAreTaken) {
    // Item 0's take ends once item 1's has begun, which takes 50 ms: item 0 is given while
    // item 1 is still being taken (not once every thread's item is in).
    ThreadPool pool(2);
    std::atomic<bool> taking_1{false}, given_during{false};
    pool.run_ordered(
        2,
        [&](size_t i, size_t) {
            if (i == 0) {
                for (int ms = 0; ms < 2000 && !taking_1; ++ms)
                    std::this_thread::sleep_for(std::chrono::milliseconds(1));
                return;
            }
            taking_1 = true;
            std::this_thread::sleep_for(std::chrono::milliseconds(50));
            taking_1 = false;
        },
        [&](size_t i, size_t) {
            if (i == 0) given_during = taking_1.load();
        });
    EXPECT_TRUE(given_during) << "item 0 was given after item 1 was taken";
}

TEST(ThreadPool, OrderedRunsRethrowTheEarliestItemsError) {
    for (int threads : {2, 3, 8}) {
        ThreadPool pool(threads);
        try {
            pool.run_ordered(
                20,
                [&](size_t i, size_t) {
                    // Item 2 fails late, item 3 at once: 3's error is thrown first.
                    if (i == 2) {
                        std::this_thread::sleep_for(std::chrono::milliseconds(30));
                        throw std::runtime_error("item 2");
                    }
                    if (i == 3) throw std::runtime_error("item 3");
                },
                [](size_t, size_t) {});
            FAIL() << "no error";
        } catch (const std::runtime_error& e) {
            EXPECT_STREQ(e.what(), "item 2") << threads << " threads";
        }
    }
    // `first` counts as before every item.
    ThreadPool pool(3);
    try {
        pool.run_ordered(
            6,
            [](size_t i, size_t) {
                if (i == 0) throw std::runtime_error("item 0");
            },
            [](size_t, size_t) {},
            [] {
                std::this_thread::sleep_for(std::chrono::milliseconds(20));
                throw std::runtime_error("first");
            });
        FAIL() << "no error";
    } catch (const std::runtime_error& e) {
        EXPECT_STREQ(e.what(), "first");
    }
    // A give that throws stops the run too.
    try {
        pool.run_ordered(
            10, [](size_t, size_t) {},
            [](size_t i, size_t) {
                if (i == 4) throw std::runtime_error("give 4");
            });
        FAIL() << "no error";
    } catch (const std::runtime_error& e) {
        EXPECT_STREQ(e.what(), "give 4");
    }
}

}  // namespace
}  // namespace kb
