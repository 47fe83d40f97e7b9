#pragma once
// Internal to io/: the pieces the PLY and OFF readers share. A cursor over an in-memory
// text buffer that counts lines, number parsing with std::from_chars (no locale, no
// allocation), and byte-order helpers for binary payloads.
#include <bit>
#include <charconv>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string>
#include <string_view>
#include <utility>

#include "core/quote.h"

namespace kb::scan {

inline bool is_blank(char c) {
    return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f';
}
inline bool is_space(char c) {
    return is_blank(c) || c == '\n';
}

// Walks a text buffer token by token. `hash_comments`: '#' starts a comment that runs to
// the end of the line (OFF); PLY has no comments in its body.
struct Cursor {
    const char* p;
    const char* end;
    size_t line = 1;
    bool hash_comments = false;

    bool at_end() const { return p == end; }
    // True at the end of the line: a '\n', the end of the buffer, or (with hash_comments)
    // the start of a comment.
    bool at_line_end() const { return p == end || *p == '\n' || (hash_comments && *p == '#'); }

    // Skips blanks on the current line; stops at a '\n', a comment or a token.
    void skip_blanks() {
        while (p != end && is_blank(*p)) ++p;
    }
    // Skips the rest of the current line, comment included, and its '\n'.
    void skip_line() {
        const void* nl = p == end ? nullptr : std::memchr(p, '\n', size_t(end - p));
        if (!nl) {
            p = end;
            return;
        }
        p = static_cast<const char*>(nl) + 1;
        ++line;
    }
    // Skips blanks, line ends and comments up to the next token or the end.
    void skip_space() {
        while (p != end) {
            if (is_blank(*p)) {
                ++p;
            } else if (*p == '\n') {
                ++p;
                ++line;
            } else if (hash_comments && *p == '#') {
                skip_line();
            } else {
                break;
            }
        }
    }
    // The token that starts at p (up to a blank, a line end or a comment). Does not advance.
    std::string_view peek_token() const {
        const char* q = p;
        while (q != end && !is_space(*q) && !(hash_comments && *q == '#')) ++q;
        return {p, size_t(q - p)};
    }
    std::string_view take_token() {
        std::string_view t = peek_token();
        p += t.size();
        return t;
    }
    // True when q ends a token: end, blank, line end or comment.
    bool ends_token(const char* q) const {
        return q == end || is_space(*q) || (hash_comments && *q == '#');
    }

    // Parses a decimal integer token at p (optional sign). On success advances past it.
    bool take_int(int64_t& v) {
        const char* q = p;
        if (q != end && *q == '+' && q + 1 != end && *(q + 1) != '-' && *(q + 1) != '+') ++q;
        auto r = std::from_chars(q, end, v);
        if (r.ec != std::errc() || !ends_token(r.ptr)) return false;
        p = r.ptr;
        return true;
    }
    // Parses a real number token at p. Fails on garbage and numbers too large for a double,
    // and (unless `finite_only` is false) on nan and inf; a number too small for a double
    // reads as 0. On success advances past it.
    bool take_double(double& v, bool finite_only = true) {
        const char* q = p;
        if (q != end && *q == '+' && q + 1 != end && *(q + 1) != '-' && *(q + 1) != '+') ++q;
        auto r = std::from_chars(q, end, v, std::chars_format::general);
        if (r.ec == std::errc::result_out_of_range && ends_token(r.ptr) && is_underflow(q, r.ptr)) {
            v = (*q == '-') ? -0.0 : 0.0;
        } else if (r.ec != std::errc() || !ends_token(r.ptr) ||
                   (finite_only && !std::isfinite(v))) {
            return false;
        }
        p = r.ptr;
        return true;
    }

private:
    // An out-of-range token is an underflow when its exponent is negative or it has no
    // non-zero digit before the decimal point.
    static bool is_underflow(const char* b, const char* e) {
        bool nonzero_int = false;
        for (const char* q = b; q != e; ++q) {
            if (*q == 'e' || *q == 'E') return q + 1 != e && *(q + 1) == '-';
            if (*q == '.') break;
            if (*q >= '1' && *q <= '9') nonzero_int = true;
        }
        return !nonzero_int;
    }
};

// Loads a T stored in the given byte order at p (which may be unaligned).
template <typename T>
T load(const char* p, bool big_endian) {
    static_assert(std::endian::native == std::endian::little ||
                  std::endian::native == std::endian::big);
    unsigned char b[sizeof(T)];
    std::memcpy(b, p, sizeof(T));
    if (big_endian != (std::endian::native == std::endian::big)) {
        for (size_t i = 0; i < sizeof(T) / 2; ++i) std::swap(b[i], b[sizeof(T) - 1 - i]);
    }
    T v;
    std::memcpy(&v, b, sizeof(T));
    return v;
}

}  // namespace kb::scan
