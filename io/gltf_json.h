#pragma once
// The JSON text of the glTF writer: a compact writer that emits members in the order they are
// given, and the two string conversions glTF needs (UTF-8 names, relative URIs).
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace kb {

// Compact JSON, written in order; commas are tracked per open container.
class Json {
public:
    Json& begin_object() { return open('{'); }
    Json& end_object() { return close('}'); }
    Json& begin_array() { return open('['); }
    Json& end_array() { return close(']'); }
    Json& key(std::string_view k);
    Json& value(std::string_view v);
    Json& value(const char* v) { return value(std::string_view(v)); }
    Json& value(bool v);
    Json& value(uint64_t v);
    Json& value(int v) { return v >= 0 ? value(uint64_t(v)) : number(v); }
    Json& number(double v);  // shortest text that reads back as the same double
    template <typename T>
    Json& field(std::string_view k, T v) {
        key(k);
        return value(v);
    }
    std::string take() { return std::move(s_); }

private:
    Json& open(char c);
    Json& close(char c);
    void separate();
    void string(std::string_view v);

    std::string s_;
    std::vector<bool> first_;
    bool after_key_ = false;
};

// Keeps well-formed UTF-8 sequences, replaces other bytes with '?' (JSON must be UTF-8).
std::string valid_utf8(const std::string& s);

// A relative URI for a file name: unreserved characters as they are, the rest %XX.
std::string uri_escape(const std::string& name);

}  // namespace kb
