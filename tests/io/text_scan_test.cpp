#include "io/text_scan.h"

#include <gtest/gtest.h>

#include <cstring>
#include <memory>
#include <random>
#include <string>

namespace kb {
namespace {

// What the readers accepted before the short-number paths: a '+' stripped unless another
// sign follows, then std::from_chars, the whole token consumed.
bool reference_double(const std::string& tok, double& v) {
    const char* b = tok.data();
    const char* e = b + tok.size();
    if (b != e && *b == '+' && b + 1 != e && b[1] != '-' && b[1] != '+') ++b;
    auto r = std::from_chars(b, e, v, std::chars_format::general);
    return r.ec == std::errc() && r.ptr == e && std::isfinite(v);
}

bool reference_int(const std::string& tok, int64_t& v) {
    const char* b = tok.data();
    const char* e = b + tok.size();
    if (b != e && *b == '+' && b + 1 != e && b[1] != '-' && b[1] != '+') ++b;
    auto r = std::from_chars(b, e, v);
    return r.ec == std::errc() && r.ptr == e;
}

// The token followed by `after` (a blank, as the readers see it inside a line, by default),
// in a buffer of its own that ends there: the parsers may read eight bytes at a time only
// where eight remain.
struct Parsed {
    bool ok;
    double d;
    int64_t i;
    size_t used;
};
Parsed take(const std::string& tok, bool as_int, const std::string& after = " 7") {
    const std::string text = tok + after;
    std::unique_ptr<char[]> line(new char[text.size()]);
    std::memcpy(line.get(), text.data(), text.size());
    scan::Cursor c{line.get(), line.get() + text.size()};
    Parsed r{false, 0, 0, 0};
    r.ok = as_int ? c.take_int(r.i) : c.take_double(r.d);
    r.used = size_t(c.p - line.get());
    return r;
}

// The token read at the end of its buffer, before a short tail and before a long one (the
// whole token then goes eight bytes at a time).
void expect_same_double(const std::string& tok) {
    double want = 0;
    const bool ok = reference_double(tok, want);
    for (const char* after : {"", " 7", "\t0.25 -1.5 0.75 3\n"}) {
        Parsed got = take(tok, false, after);
        ASSERT_EQ(got.ok, ok) << tok << " before '" << after << "'";
        if (!ok) {
            EXPECT_EQ(got.used, 0u) << tok << ": a failed parse does not move";
            continue;
        }
        EXPECT_EQ(got.used, tok.size()) << tok;
        uint64_t a, b;
        std::memcpy(&a, &got.d, 8);
        std::memcpy(&b, &want, 8);
        EXPECT_EQ(a, b) << tok << ": " << got.d << " against " << want;
    }
}

TEST(TextScan, ShortDecimalsEqualFromCharsBitForBit) {
    for (const char* tok : {"0",
                            "-0",
                            "+0",
                            "0.",
                            ".5",
                            "-.5",
                            "1.",
                            "+5",
                            "+-5",
                            "-+5",
                            "++5",
                            "-",
                            "+",
                            ".",
                            "-.",
                            "1e",
                            "1e+",
                            "1e-",
                            "1e5",
                            "1E5",
                            "1e+05",
                            "-8.154553e-06",
                            "0.80012727",
                            "0.009690833",
                            "-0.0096398",
                            "1e22",
                            "1e23",
                            "1e-22",
                            "1e-23",
                            "123456789012345",
                            "1234567890123456",
                            "9007199254740993",
                            "0.1",
                            "0.30000000000000004",
                            "000000000000000000000001.5",
                            "0.0000000000000000000001",
                            "1.000000000000000000",
                            "1.5x",
                            "1.5e",
                            "1e0005",
                            "1e99999",
                            "nan",
                            "inf",
                            "-inf",
                            "0x10",
                            "1.5.5",
                            "5e-324",
                            "1e400",
                            "3.4028235e38",
                            "1,5",
                            "١"})
        expect_same_double(tok);
    // Runs of thousands of digits: from_chars takes them, as before the short paths.
    expect_same_double("0." + std::string(300, '0') + "1");
    expect_same_double("0." + std::string(5000, '0'));
    expect_same_double(std::string(5000, '0') + "1.5");
    expect_same_double("1." + std::string(5000, '0'));
    expect_same_double("1." + std::string(5000, '0') + "e3");
    Parsed tiny = take("-1e-400", false);  // underflow reads as a (signed) zero
    EXPECT_TRUE(tiny.ok && tiny.d == 0 && std::signbit(tiny.d));

    std::mt19937_64 rng(11);
    for (int n = 0; n < 200000; ++n) {
        std::string tok;
        if (rng() % 3 == 0) tok += '-';
        if (rng() % 4 == 0) tok += std::string(rng() % 12, '0');  // leading zeros
        const int digits = 1 + int(rng() % 27);
        const int point = int(rng() % (digits + 2)) - 1;  // -1: no point
        for (int d = 0; d < digits; ++d) {
            if (d == point) tok += '.';
            tok += char('0' + rng() % 10);
        }
        if (rng() % 3 == 0) tok += "e" + std::to_string(int(rng() % 61) - 30);
        // A byte no number has, after the digits or in place of one.
        if (rng() % 8 == 0) tok[rng() % tok.size()] = "x:/\xb0\x80,"[rng() % 6];
        expect_same_double(tok);
        if (HasFailure()) return;
    }
    // Floats as the exporters print them (shortest round trip, %g, fixed).
    std::uniform_real_distribution<float> coordinate(-3.0f, 3.0f);
    for (int n = 0; n < 100000; ++n) {
        float f = coordinate(rng) * (rng() % 5 == 0 ? 1e-4f : 1.0f);
        char buf[64];
        auto r = std::to_chars(buf, buf + sizeof buf, f);
        expect_same_double(std::string(buf, r.ptr));
        std::snprintf(buf, sizeof buf, n % 2 ? "%g" : "%.6f", double(f));
        expect_same_double(buf);
        if (HasFailure()) return;
    }
}

TEST(TextScan, IntegersEqualFromChars) {
    for (const char* tok :
         {"0", "-0", "+5", "+-5", "-+5", "007", "-007", "-", "+", "12a", "1.0",
          "123456789012345678", "1234567890123456789", "9223372036854775807", "9223372036854775808",
          "-9223372036854775808", "-9223372036854775809", "99999999999999999999"}) {
        int64_t want = 0;
        const bool ok = reference_int(tok, want);
        Parsed got = take(tok, true);
        ASSERT_EQ(got.ok, ok) << tok;
        if (ok) {
            EXPECT_EQ(got.i, want) << tok;
            EXPECT_EQ(got.used, std::strlen(tok)) << tok;
        } else {
            EXPECT_EQ(got.used, 0u) << tok;
        }
    }
}

}  // namespace
}  // namespace kb
