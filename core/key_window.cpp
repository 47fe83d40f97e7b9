#include "core/key_window.h"

#include <algorithm>
#include <stdexcept>

namespace kb {

KeyWindow::KeyWindow(const PoseSet& poses, Backend& backend, std::vector<KeyUse> uses)
    : poses_(poses), backend_(backend) {
    const size_t p = poses.keyframe_count();
    if (uses.size() != p) throw std::invalid_argument("KeyWindow: one KeyUse per keyframe");
    slots_.resize(p);
    held_.assign(p, false);
    held_for_.assign(p, 0);
    first_span_.resize(p + 1);
    for (size_t k = 0; k < p; ++k) {
        first_span_[k] = spans_.size();
        const KeyUse& u = uses[k];
        if (u.first < 0) continue;
        if (u.spans.empty()) {
            spans_.push_back({k, u.first, u.last});
            continue;
        }
        for (const auto& [first, last] : u.spans) {
            if (first > last || (spans_.size() > first_span_[k] && first <= spans_.back().last))
                throw std::invalid_argument("KeyWindow: spans out of order");
            spans_.push_back({k, first, last});
        }
    }
    first_span_[p] = spans_.size();
    for (size_t s = 0; s < spans_.size(); ++s) by_first_.push_back(s), by_last_.push_back(s);
    std::stable_sort(by_first_.begin(), by_first_.end(),
                     [this](size_t a, size_t b) { return spans_[a].first < spans_[b].first; });
    std::stable_sort(by_last_.begin(), by_last_.end(),
                     [this](size_t a, size_t b) { return spans_[a].last < spans_[b].last; });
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

size_t KeyWindow::span_at(size_t k, int64_t f) const {
    for (size_t s = first_span_[k]; s < first_span_[k + 1]; ++s)
        if (spans_[s].last >= f) return s;
    return first_span_[k + 1] - 1;  // a frame past its uses (the caller's to answer for)
}

void KeyWindow::became_resident(size_t k, size_t span) {
    held_[k] = true;
    held_for_[k] = span;
    peak_ = std::max(peak_, ++resident_);
    backend_.key_entered(k);
}

void KeyWindow::read_now(size_t k, size_t span) {
    if (k != 0) {
        std::unique_ptr<Slot> slot = take_slot();
        poses_.source->read(k, slot->positions, slot->colors);
        slots_[k] = std::move(slot);
        ++reads_;
    }
    became_resident(k, span);
}

void KeyWindow::collect_ahead() {
    worker_.wait();  // rethrows the read's error
    const size_t span = *ahead_;
    const size_t k = spans_[span].key;
    ahead_.reset();
    slots_[k] = std::move(ahead_slot_);
    ++reads_;
    became_resident(k, span);
}

void KeyWindow::start_ahead() {
    if (ahead_) return;
    // The next span in order of first frame whose keyframe is not held for it and that has
    // not passed; none while its keyframe is still held for an earlier span.
    for (; next_first_ < by_first_.size(); ++next_first_) {
        const size_t s = by_first_[next_first_];
        const size_t k = spans_[s].key;
        if (spans_[s].last < frame_ || (held_[k] && held_for_[k] == s)) continue;
        if (held_[k]) return;
        break;
    }
    if (next_first_ == by_first_.size()) return;
    // One keyframe ahead only: not while the last one read ahead is still waiting for its
    // first frame.
    if (next_first_ > 0 && spans_[by_first_[next_first_ - 1]].first > frame_) return;
    const size_t s = by_first_[next_first_];
    const size_t k = spans_[s].key;
    if (k == 0) return read_now(0, s);  // held by the pose set: nothing to read
    ahead_ = s;
    ahead_slot_ = take_slot();
    Slot* slot = ahead_slot_.get();
    const PoseSet* poses = &poses_;
    worker_.start([poses, k, slot] { poses->source->read(k, slot->positions, slot->colors); });
}

void KeyWindow::drop(size_t k) {
    backend_.key_left(k);
    held_[k] = false;
    --resident_;
    if (slots_[k]) spare_.push_back(std::move(slots_[k]));
}

void KeyWindow::enter(int64_t f, const std::vector<KeyWeight>& weights) {
    frame_ = f;
    // The keyframes whose span has passed.
    while (next_last_ < by_last_.size() && spans_[by_last_[next_last_]].last < f) {
        const size_t s = by_last_[next_last_++];
        const size_t k = spans_[s].key;
        if (held_[k] && held_for_[k] == s) drop(k);
    }
    for (const KeyWeight& kw : weights) {
        const size_t k = kw.key;
        if (k >= held_.size()) throw std::out_of_range("KeyWindow: keyframe out of range");
        if (held_[k]) continue;
        if (ahead_ && spans_[*ahead_].key == k)
            collect_ahead();
        else
            read_now(k, span_at(k, f));
    }
    if (ahead_ && !worker_.busy()) collect_ahead();
    start_ahead();
}

}  // namespace kb
