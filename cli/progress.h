#pragma once
// A one-line progress bar on stderr, drawn only when stderr is a terminal.
#include <chrono>
#include <cstdint>
#include <cstdio>

namespace kb {

class Progress {
public:
    Progress(bool enabled, const char* label) : enabled_(enabled), label_(label) {}

    void update(int64_t done, int64_t total) {
        if (!enabled_ || total <= 0) return;
        auto now = std::chrono::steady_clock::now();
        if (done < total && now - last_ < std::chrono::milliseconds(100)) return;
        last_ = now;
        int filled = int(30 * done / total);
        std::fprintf(stderr, "\r%s [%.*s%*s] %lld/%lld", label_, filled,
                     "==============================", 30 - filled, "", (long long)done,
                     (long long)total);
        drawn_ = true;
    }

    void clear() {
        if (drawn_) std::fprintf(stderr, "\r\033[K");
        drawn_ = false;
    }

private:
    bool enabled_;
    const char* label_;
    bool drawn_ = false;
    std::chrono::steady_clock::time_point last_{};
};

}  // namespace kb
