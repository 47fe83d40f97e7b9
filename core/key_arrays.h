#pragma once
// Arrays of one length in one block of memory: array k is floats [k * length, (k + 1) *
// length). A pose set keeps its keyframes' positions (and colours) this way, so all of them
// are one (p, m, 3) array that Python's keybake.Poses.positions shows without a copy.
#include <cstddef>
#include <initializer_list>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

namespace kb {

class KeyArrays {
public:
    KeyArrays() = default;
    // Tests: {{...}, {...}}, arrays of one length.
    KeyArrays(std::initializer_list<std::vector<float>> arrays) {
        for (const std::vector<float>& a : arrays) push_back(a);
    }

    size_t size() const { return count_; }
    bool empty() const { return count_ == 0; }
    size_t length() const { return length_; }  // floats per array

    std::span<float> operator[](size_t k) { return {data_.data() + k * length_, length_}; }
    std::span<const float> operator[](size_t k) const {
        return {data_.data() + k * length_, length_};
    }
    std::span<const float> back() const { return (*this)[count_ - 1]; }
    float* data() { return data_.data(); }
    const float* data() const { return data_.data(); }

    // Appends a copy of `array`. The first array sets the length; a later one of another
    // length is a logic error (std::invalid_argument).
    void push_back(std::span<const float> array) {
        if (count_ == 0 && data_.empty()) length_ = array.size();
        if (array.size() != length_)
            throw std::invalid_argument("KeyArrays: an array of " + std::to_string(array.size()) +
                                        " floats among arrays of " + std::to_string(length_));
        data_.insert(data_.end(), array.begin(), array.end());
        ++count_;
    }
    void push_back(std::initializer_list<float> array) {
        push_back(std::span<const float>(array.begin(), array.size()));
    }
    void push_back(const std::vector<float>& array) { push_back(std::span<const float>(array)); }
    // The first array of an empty set with no room reserved is taken, not copied.
    void push_back(std::vector<float>&& array) {
        if (count_ != 0 || !data_.empty() || data_.capacity() > array.size())
            return push_back(std::span<const float>(array));
        length_ = array.size();
        data_ = std::move(array);
        count_ = 1;
    }
    // Room for `count` arrays of `length` floats (the length the next push_back must have).
    void reserve(size_t count, size_t length) {
        if (count_ == 0) length_ = length;
        data_.reserve(count * length_);
    }
    // Keeps the first `count` arrays (count <= size()).
    void truncate(size_t count) {
        count_ = count < count_ ? count : count_;
        data_.resize(count_ * length_);
        if (count_ == 0) length_ = 0;
    }
    // `count` arrays of `length` zeros.
    void assign(size_t count, size_t length) {
        count_ = count;
        length_ = length;
        data_.assign(count * length, 0.0f);
    }
    void clear() { assign(0, 0); }

    // Iterates the arrays as spans (range-for over the keyframes).
    template <class Span, class Owner>
    struct Iterator {
        Owner* owner;
        size_t k;
        Span operator*() const { return (*owner)[k]; }
        Iterator& operator++() {
            ++k;
            return *this;
        }
        bool operator!=(const Iterator& o) const { return k != o.k; }
    };
    Iterator<std::span<float>, KeyArrays> begin() { return {this, 0}; }
    Iterator<std::span<float>, KeyArrays> end() { return {this, count_}; }
    Iterator<std::span<const float>, const KeyArrays> begin() const { return {this, 0}; }
    Iterator<std::span<const float>, const KeyArrays> end() const { return {this, count_}; }

private:
    std::vector<float> data_;
    size_t count_ = 0, length_ = 0;
};

}  // namespace kb
