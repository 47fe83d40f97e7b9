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
    std::string_view peek_token() const { return token_at(p); }
    // The token that starts at q, a place this cursor has been: the readers keep where a
    // value started and find its token only for an error message.
    std::string_view token_at(const char* q) const {
        const char* e = q;
        while (e != end && !is_space(*e) && !(hash_comments && *e == '#')) ++e;
        return {q, size_t(e - q)};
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
        // Up to 18 digits cannot overflow: read them here, longer ones by from_chars.
        {
            const char* q = p;
            const bool negative = q != end && *q == '-';
            if (q != end && (*q == '-' || *q == '+')) ++q;
            const char* digits = q;
            uint64_t u = 0;
            while (q != end && unsigned(*q - '0') < 10 && q - digits < 18)
                u = u * 10 + unsigned(*q++ - '0');
            if (q != digits && ends_token(q)) {
                v = negative ? -int64_t(u) : int64_t(u);
                p = q;
                return true;
            }
        }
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
        if (take_short_decimal(v)) return true;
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

    // The common token, "-0.0096398", "0.80012727" or "-8.154553e-06": at most 15
    // significant digits and a small exponent. Its digits u are exact in a double, and so is
    // the power of ten (up to 1e22), so u * 10^e or u / 10^-e rounds once, correctly: the same
    // double as from_chars (Clinger's fast path). Anything else is left to from_chars. On
    // success advances past the token.
    bool take_short_decimal(double& v) {
        static constexpr double kPow10[] = {1e0,  1e1,  1e2,  1e3,  1e4,  1e5,  1e6,  1e7,
                                            1e8,  1e9,  1e10, 1e11, 1e12, 1e13, 1e14, 1e15,
                                            1e16, 1e17, 1e18, 1e19, 1e20, 1e21, 1e22};
        const char* q = p;
        const bool negative = q != end && *q == '-';
        if (q != end && (*q == '-' || *q == '+')) ++q;
        uint64_t u = 0;
        int digits = 0, exponent = 0;
        const char* start = q;
        while (q != end && unsigned(*q - '0') < 10) {
            if (u != 0 || *q != '0') ++digits;  // leading zeros are not significant
            u = u * 10 + unsigned(*q++ - '0');
            if (digits > 15) return false;
        }
        const bool int_digits = q != start;
        bool frac_digits = false;
        if (q != end && *q == '.') {
            const char* f = ++q;
            while (q != end && unsigned(*q - '0') < 10) {
                if (u != 0 || *q != '0') ++digits;
                u = u * 10 + unsigned(*q++ - '0');
                --exponent;
                if (digits > 15) return false;
            }
            frac_digits = q != f;
        }
        if (!int_digits && !frac_digits) return false;
        if (q != end && (*q == 'e' || *q == 'E')) {
            ++q;
            const bool negative_exp = q != end && *q == '-';
            if (q != end && (*q == '-' || *q == '+')) ++q;
            const char* e = q;
            int x = 0;
            while (q != end && unsigned(*q - '0') < 10 && q - e < 4) x = x * 10 + (*q++ - '0');
            if (q == e) return false;
            exponent += negative_exp ? -x : x;
        }
        if (!ends_token(q) || exponent < -22 || exponent > 22) return false;
        double d = double(u);
        d = exponent < 0 ? d / kPow10[-exponent] : d * kPow10[exponent];
        v = negative ? -d : d;
        p = q;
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
