#include "core/key_window.h"

#include <algorithm>
#include <stdexcept>

namespace kb {

KeyWindow::KeyWindow(const PoseSet& poses, Backend& backend, std::vector<KeyUse> uses)
    : poses_(poses), backend_(backend), uses_(std::move(uses)) {
    const size_t p = poses.keyframe_count();
    if (uses_.size() != p) throw std::invalid_argument("KeyWindow: one KeyUse per keyframe");
    slots_.resize(p);
    held_.assign(p, false);
    done_.assign(p, false);
    for (size_t k = 0; k < p; ++k) {
        if (uses_[k].first < 0) {
            done_[k] = true;
            continue;
        }
        by_first_.push_back(k);
        by_last_.push_back(k);
    }
    std::stable_sort(by_first_.begin(), by_first_.end(),
                     [this](size_t a, size_t b) { return uses_[a].first < uses_[b].first; });
    std::stable_sort(by_last_.begin(), by_last_.end(),
                     [this](size_t a, size_t b) { return uses_[a].last < uses_[b].last; });
    backend_.use_keys(this);
}

KeyWindow::~KeyWindow() {
    try {
        if (ahead_) worker_.wait();
    } catch (...) {  // the read's error was not asked for: the bake already failed
    }
    for (size_t k = 0; k < held_.size(); ++k)
        if (held_[k]) {
            try {
                backend_.key_left(k);
            } catch (...) {
            }
        }
    backend_.use_keys(nullptr);
}

const float* KeyWindow::positions(size_t k) const {
    if (k >= held_.size() || !held_[k])
        throw std::logic_error("KeyWindow: keyframe " + std::to_string(k) + " is not held");
    return k == 0 ? poses_.positions[0].data() : slots_[k]->positions.data();
}

const float* KeyWindow::colors(size_t k) const {
    if (!poses_.blends_colors()) return nullptr;
    if (k >= held_.size() || !held_[k])
        throw std::logic_error("KeyWindow: keyframe " + std::to_string(k) + " is not held");
    return k == 0 ? poses_.colors[0].data() : slots_[k]->colors.data();
}

std::unique_ptr<KeyWindow::Slot> KeyWindow::take_slot() {
    if (!spare_.empty()) {
        std::unique_ptr<Slot> s = std::move(spare_.back());
        spare_.pop_back();
        return s;
    }
    ++slots_made_;
    auto s = std::make_unique<Slot>();
    s->positions.resize(poses_.position_floats());
    s->colors.resize(poses_.color_floats());
    return s;
}

void KeyWindow::became_resident(size_t k) {
    held_[k] = true;
    peak_ = std::max(peak_, ++resident_);
    backend_.key_entered(k);
}

void KeyWindow::read_now(size_t k) {
    if (k != 0) {
        std::unique_ptr<Slot> slot = take_slot();
        poses_.source->read(k, slot->positions, slot->colors);
        slots_[k] = std::move(slot);
        ++reads_;
    }
    became_resident(k);
}

void KeyWindow::collect_ahead() {
    worker_.wait();  // rethrows the read's error
    const size_t k = *ahead_;
    ahead_.reset();
    slots_[k] = std::move(ahead_slot_);
    ++reads_;
    became_resident(k);
}

void KeyWindow::start_ahead() {
    if (ahead_) return;
    // The next keyframe in order of first use that is neither held nor done.
    while (next_first_ < by_first_.size() &&
           (held_[by_first_[next_first_]] || done_[by_first_[next_first_]]))
        ++next_first_;
    if (next_first_ == by_first_.size()) return;
    // One keyframe ahead only: not while the last one read ahead is still waiting for its
    // first frame.
    if (next_first_ > 0 && uses_[by_first_[next_first_ - 1]].first > frame_) return;
    const size_t k = by_first_[next_first_];
    if (k == 0) return read_now(0);  // held by the pose set: nothing to read
    ahead_ = k;
    ahead_slot_ = take_slot();
    Slot* slot = ahead_slot_.get();
    const PoseSet* poses = &poses_;
    worker_.start([poses, k, slot] { poses->source->read(k, slot->positions, slot->colors); });
}

void KeyWindow::drop(size_t k) {
    backend_.key_left(k);
    held_[k] = false;
    done_[k] = true;
    --resident_;
    if (slots_[k]) spare_.push_back(std::move(slots_[k]));
}

void KeyWindow::enter(int64_t f, const std::vector<KeyWeight>& weights) {
    frame_ = f;
    // The keyframes whose last frame has passed.
    while (next_last_ < by_last_.size() && uses_[by_last_[next_last_]].last < f) {
        const size_t k = by_last_[next_last_++];
        if (held_[k]) drop(k);
        done_[k] = true;
    }
    for (const KeyWeight& kw : weights) {
        const size_t k = kw.key;
        if (k >= held_.size()) throw std::out_of_range("KeyWindow: keyframe out of range");
        if (held_[k]) continue;
        if (ahead_ && *ahead_ == k)
            collect_ahead();
        else
            read_now(k);
    }
    if (ahead_ && !worker_.busy()) collect_ahead();
    start_ahead();
}

}  // namespace kb
