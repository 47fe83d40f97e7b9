#include "io/gltf_json.h"

#include <cctype>
#include <charconv>

namespace kb {

Json& Json::key(std::string_view k) {
    separate();
    string(k);
    s_ += ':';
    after_key_ = true;
    return *this;
}

Json& Json::value(std::string_view v) {
    separate();
    string(v);
    return *this;
}

Json& Json::value(bool v) {
    separate();
    s_ += v ? "true" : "false";
    return *this;
}

Json& Json::value(uint64_t v) {
    separate();
    char buf[24];
    s_.append(buf, size_t(std::to_chars(buf, buf + sizeof buf, v).ptr - buf));
    return *this;
}

Json& Json::number(double v) {
    separate();
    char buf[32];
    s_.append(buf, size_t(std::to_chars(buf, buf + sizeof buf, v).ptr - buf));
    return *this;
}

Json& Json::open(char c) {
    separate();
    s_ += c;
    first_.push_back(true);
    return *this;
}

Json& Json::close(char c) {
    s_ += c;
    first_.pop_back();
    return *this;
}

void Json::separate() {
    if (after_key_) {
        after_key_ = false;
        return;
    }
    if (!first_.empty()) {
        if (!first_.back()) s_ += ',';
        first_.back() = false;
    }
}

void Json::string(std::string_view v) {
    s_ += '"';
    for (unsigned char c : v) {
        if (c == '"' || c == '\\') {
            s_ += '\\';
            s_ += char(c);
        } else if (c < 0x20) {
            static const char hex[] = "0123456789abcdef";
            s_ += "\\u00";
            s_ += hex[c >> 4];
            s_ += hex[c & 15];
        } else {
            s_ += char(c);
        }
    }
    s_ += '"';
}

std::string valid_utf8(const std::string& s) {
    std::string out;
    for (size_t i = 0; i < s.size();) {
        unsigned char c = (unsigned char)s[i];
        size_t n = c < 0x80 ? 1 : (c >> 5) == 6 ? 2 : (c >> 4) == 14 ? 3 : (c >> 3) == 30 ? 4 : 0;
        bool ok = n > 0 && i + n <= s.size();
        for (size_t k = 1; ok && k < n; ++k) ok = ((unsigned char)s[i + k] >> 6) == 2;
        if (ok) {
            out.append(s, i, n);
            i += n;
        } else {
            out += '?';
            ++i;
        }
    }
    return out;
}

std::string uri_escape(const std::string& name) {
    static const char hex[] = "0123456789ABCDEF";
    std::string out;
    for (unsigned char c : name) {
        if (std::isalnum(c) || c == '-' || c == '.' || c == '_' || c == '~') {
            out += char(c);
        } else {
            out += '%';
            out += hex[c >> 4];
            out += hex[c & 15];
        }
    }
    return out;
}

}  // namespace kb
