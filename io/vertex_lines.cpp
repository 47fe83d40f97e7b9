// The vertex lines of an ASCII PLY or OFF checked without building a mesh: a token at a time,
// or 64 bytes at a time (SSE2, AVX2, AVX-512) with the lines those blocks do not settle taken
// a token at a time.
#include "io/vertex_lines.h"

#include <algorithm>
#include <bit>
#include <charconv>
#include <sstream>

#if defined(__SSE2__)
#include <immintrin.h>
#endif

#include "io/ply_types.h"

namespace kb {

bool is_ply_uv_name(const std::string& n) {
    return n == "s" || n == "u" || n == "texture_u" || n == "texture_s" || n == "t" || n == "v" ||
           n == "texture_v" || n == "texture_t";
}

namespace {

// Marks the properties blockwise when every one is real and the texture coordinates, if
// any, come last.
void set_blockwise(VertexLines& lines) {
    bool uvs = false, trailing = true;
    for (const VertexLines::Prop& prop : lines.props) {
        if (prop.uv)
            uvs = true;
        else if (uvs)
            trailing = false;
        if (!prop.real) trailing = false;
    }
    lines.blockwise = trailing;
}

}  // namespace

std::optional<VertexLines> ascii_ply_layout(std::string_view file) {
    size_t end = file.find("\nend_header");
    if (!file.starts_with("ply") || end == std::string::npos) return std::nullopt;
    end = file.find('\n', end + 1);
    if (end == std::string::npos) return std::nullopt;
    VertexLines ply;
    ply.header.assign(file.substr(0, end + 1));
    std::istringstream lines(ply.header);
    std::string line;
    int element = 0;  // 1: vertex, 2: face, 3: after them
    bool ascii = false;
    while (std::getline(lines, line)) {
        if (!line.empty() && line.back() == '\r') line.pop_back();
        std::istringstream words(line);
        std::string w, a, b;
        words >> w >> a >> b;
        if (w == "format") {
            ascii = a == "ascii" && b == "1.0";
        } else if (w == "element") {
            ++element;
            if ((element == 1 && a != "vertex") || (element == 2 && a != "face"))
                return std::nullopt;
            if (element == 1) {
                auto r = std::from_chars(b.data(), b.data() + b.size(), ply.vertex_count);
                if (r.ec != std::errc() || r.ptr != b.data() + b.size()) return std::nullopt;
            }
        } else if (w == "property" && element == 1) {
            kb::ply::Type type;
            if (!kb::ply::parse_type(a, type)) return std::nullopt;  // a list, or no type
            for (int k = 0; k < 3; ++k)
                if (b == std::string(1, char('x' + k)) && ply.xyz[k] < 0)
                    ply.xyz[k] = int(ply.props.size());
            static const char* const colors[4] = {"red", "green", "blue", "alpha"};
            for (int k = 0; k < 4; ++k)
                if ((b == colors[k] || b == std::string("diffuse_") + colors[k]) &&
                    ply.color[k] < 0)
                    ply.color[k] = int(ply.props.size());
            ply.props.push_back({!kb::ply::is_integer(type), kb::ply::type_min(type),
                                 kb::ply::type_max(type), is_ply_uv_name(b)});
        }
    }
    if (!ascii || element < 2 || ply.props.empty()) return std::nullopt;
    set_blockwise(ply);
    return ply;
}

std::optional<VertexLines> ascii_off_layout(std::string_view file) {
    // The keyword first in the file, as io/off_reader.cpp spells it ([ST][N]OFF: colours,
    // whose scale the reader decides for the whole file, and 4OFF/nOFF are left to it).
    size_t i = 0;
    bool texcoords = false, normals = false;
    for (;;) {
        const std::string_view rest = file.substr(i);
        if (rest.starts_with("OFF")) break;
        if (rest.starts_with("ST") && !texcoords) {
            texcoords = true, i += 2;
        } else if (rest.starts_with("N") && !normals) {
            normals = true, ++i;
        } else {
            return std::nullopt;
        }
    }
    i += 3;
    // Then the counts, on the keyword's line or the next one, alone on their line.
    auto line_end = [&](size_t from) { return file.find('\n', from); };
    size_t end = line_end(i);
    if (end == std::string::npos) return std::nullopt;
    std::string_view counts = file.substr(i, end - i);
    if (counts.find_first_not_of(" \t\r") == std::string_view::npos) {
        const size_t from = end + 1;
        end = line_end(from);
        if (end == std::string::npos) return std::nullopt;
        counts = file.substr(from, end - from);
    }
    std::istringstream words{std::string(counts)};
    std::string v, f, e, more;
    words >> v >> f >> e >> more;
    auto count = [](const std::string& s, uint64_t& n) {
        auto r = std::from_chars(s.data(), s.data() + s.size(), n);
        return r.ec == std::errc() && r.ptr == s.data() + s.size();
    };
    uint64_t vertices = 0, faces = 0, edges = 0;
    if (!count(v, vertices) || !count(f, faces) || (!e.empty() && !count(e, edges)) ||
        !more.empty() || vertices > UINT32_MAX || faces > UINT32_MAX)
        return std::nullopt;
    VertexLines lines;
    lines.header.assign(file.substr(0, end + 1));
    lines.xyz[0] = 0, lines.xyz[1] = 1, lines.xyz[2] = 2;
    lines.vertex_count = vertices;
    const size_t values = 3 + (normals ? 3 : 0) + (texcoords ? 2 : 0);
    for (size_t k = 0; k < values; ++k)
        lines.props.push_back({true, 0, 0, texcoords && k + 2 >= values});
    set_blockwise(lines);
    return lines;
}

namespace {

thread_local uint64_t lines_by_token = 0;

// Takes a plain number token at p for `prop` and advances past it: an integer type's
// decimal digits (at most 9) in its range, or a float's [sign] digits [. digits]
// [e [sign] 1-2 digits] below 1e30 in magnitude. io/ply_reader.cpp reads every such token
// (finite, in range); anything else is left to it (false). The text ends in a '\0'.
[[gnu::always_inline]] inline bool take_plain_number(const char*& p,
                                                     const VertexLines::Prop& prop) {
    auto digit = [](char c) { return unsigned(c - '0') < 10; };
    auto ends = [](char c) { return c == ' ' || c == '\n' || c == '\t' || c == '\r'; };
    const char* q = p;
    const bool negative = *q == '-';
    q += *q == '-' || *q == '+';
    const char* digits = q;
    while (*q == '0') ++q;
    const char* significant = q;
    while (digit(*q)) ++q;
    const int whole = int(q - digits);
    if (!prop.real) {
        if (whole == 0 || whole > 9 || !ends(*q)) return false;
        int64_t value = 0;
        for (const char* d = digits; d != q; ++d) value = value * 10 + (*d - '0');
        if (negative) value = -value;
        if (value < prop.lo || value > prop.hi) return false;
        p = q;
        return true;
    }
    int magnitude = int(q - significant);  // digits before the point, leading zeros aside
    bool any = whole > 0;
    if (*q == '.') {
        const char* f = ++q;
        while (digit(*q)) ++q;
        any = any || q != f;
    }
    if (!any) return false;
    if (*q == 'e' || *q == 'E') {
        ++q;
        const bool negative_exp = *q == '-';
        q += *q == '-' || *q == '+';
        if (!digit(*q)) return false;
        int exponent = *q++ - '0';
        if (digit(*q)) exponent = exponent * 10 + (*q++ - '0');
        if (digit(*q)) return false;
        magnitude += negative_exp ? -exponent : exponent;
    }
    if (!ends(*q) || magnitude > 30) return false;
    p = q;
    return true;
}

// One vertex line from p, a token at a time: where the next line starts, or null. With
// `uv_tokens`, each texture coordinate token goes to `uv`.
template <bool uv_tokens>
[[gnu::always_inline]] inline const char* take_line(const char* p, const VertexLines& ply,
                                                    UvText& uv) {
    for (const VertexLines::Prop& prop : ply.props) {
        while (*p == ' ' || *p == '\t') ++p;
        const char* token = p;
        if (!take_plain_number(p, prop)) return nullptr;
        if (uv_tokens && prop.uv && !uv.take_token(token, size_t(p - token))) return nullptr;
    }
    while (*p == ' ' || *p == '\t' || *p == '\r') ++p;
    if (*p != '\n') return nullptr;
    return p + 1;
}

#if defined(__SSE2__)

// The bytes of one 64-byte block by class, bit i for byte i.
struct Classes {
    uint64_t digit = 0, minus = 0, dot = 0, blank = 0, cr = 0, nl = 0;
    uint64_t odd = 0;  // Check::tokens only: a control byte other than those, or a '#'
};

inline Classes classify_sse2(const char* q) {
    Classes c;
    const __m128i zero = _mm_set1_epi8('0'), nine = _mm_set1_epi8(9);
    for (int i = 0; i < 4; ++i) {
        const __m128i v = _mm_loadu_si128(reinterpret_cast<const __m128i*>(q + 16 * i));
        const __m128i d = _mm_sub_epi8(v, zero);
        auto bits = [i](__m128i m) { return uint64_t(uint16_t(_mm_movemask_epi8(m))) << (16 * i); };
        c.digit |= bits(_mm_cmpeq_epi8(_mm_min_epu8(d, nine), d));
        c.minus |= bits(_mm_cmpeq_epi8(v, _mm_set1_epi8('-')));
        c.dot |= bits(_mm_cmpeq_epi8(v, _mm_set1_epi8('.')));
        c.blank |= bits(_mm_or_si128(_mm_cmpeq_epi8(v, _mm_set1_epi8(' ')),
                                     _mm_cmpeq_epi8(v, _mm_set1_epi8('\t'))));
        c.cr |= bits(_mm_cmpeq_epi8(v, _mm_set1_epi8('\r')));
        c.nl |= bits(_mm_cmpeq_epi8(v, _mm_set1_epi8('\n')));
    }
    return c;
}

[[gnu::target("avx2"), gnu::always_inline]] inline uint64_t mask32(int shift, __m256i m) {
    return uint64_t(uint32_t(_mm256_movemask_epi8(m))) << shift;
}

[[gnu::target("avx2")]] inline Classes classify_avx2(const char* q) {
    Classes c;
    const __m256i zero = _mm256_set1_epi8('0'), nine = _mm256_set1_epi8(9);
    for (int i = 0; i < 2; ++i) {
        const __m256i v = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(q + 32 * i));
        const __m256i d = _mm256_sub_epi8(v, zero);
        const int shift = 32 * i;
        c.digit |= mask32(shift, _mm256_cmpeq_epi8(_mm256_min_epu8(d, nine), d));
        c.minus |= mask32(shift, _mm256_cmpeq_epi8(v, _mm256_set1_epi8('-')));
        c.dot |= mask32(shift, _mm256_cmpeq_epi8(v, _mm256_set1_epi8('.')));
        c.blank |= mask32(shift, _mm256_or_si256(_mm256_cmpeq_epi8(v, _mm256_set1_epi8(' ')),
                                                 _mm256_cmpeq_epi8(v, _mm256_set1_epi8('\t'))));
        c.cr |= mask32(shift, _mm256_cmpeq_epi8(v, _mm256_set1_epi8('\r')));
        c.nl |= mask32(shift, _mm256_cmpeq_epi8(v, _mm256_set1_epi8('\n')));
    }
    return c;
}

[[gnu::target("avx512bw")]] inline Classes classify_avx512(const char* q) {
    const __m512i v = _mm512_loadu_si512(q);
    const __m512i d = _mm512_sub_epi8(v, _mm512_set1_epi8('0'));
    Classes c;
    c.digit = _mm512_cmple_epu8_mask(d, _mm512_set1_epi8(9));
    c.minus = _mm512_cmpeq_epi8_mask(v, _mm512_set1_epi8('-'));
    c.dot = _mm512_cmpeq_epi8_mask(v, _mm512_set1_epi8('.'));
    c.blank = _mm512_cmpeq_epi8_mask(v, _mm512_set1_epi8(' ')) |
              _mm512_cmpeq_epi8_mask(v, _mm512_set1_epi8('\t'));
    c.cr = _mm512_cmpeq_epi8_mask(v, _mm512_set1_epi8('\r'));
    c.nl = _mm512_cmpeq_epi8_mask(v, _mm512_set1_epi8('\n'));
    return c;
}

// The classes Check::tokens needs (blank, cr, nl, odd), with SSE2, AVX2 or AVX-512. A byte
// the reader would take as a blank but these do not ('\v', '\f'), or that starts an OFF
// comment, is odd: its line is taken a token at a time.
inline Classes classify_tokens_sse2(const char* q) {
    Classes c;
    uint64_t low = 0;
    for (int i = 0; i < 4; ++i) {
        const __m128i v = _mm_loadu_si128(reinterpret_cast<const __m128i*>(q + 16 * i));
        auto bits = [i](__m128i m) { return uint64_t(uint16_t(_mm_movemask_epi8(m))) << (16 * i); };
        // Below 0x20: the minimum with 0x1f is the byte itself.
        low |= bits(_mm_cmpeq_epi8(_mm_min_epu8(v, _mm_set1_epi8(0x1f)), v));
        c.blank |= bits(_mm_or_si128(_mm_cmpeq_epi8(v, _mm_set1_epi8(' ')),
                                     _mm_cmpeq_epi8(v, _mm_set1_epi8('\t'))));
        c.cr |= bits(_mm_cmpeq_epi8(v, _mm_set1_epi8('\r')));
        c.nl |= bits(_mm_cmpeq_epi8(v, _mm_set1_epi8('\n')));
        c.odd |= bits(_mm_cmpeq_epi8(v, _mm_set1_epi8('#')));
    }
    c.odd |= low & ~(c.blank | c.cr | c.nl);
    return c;
}

[[gnu::target("avx2")]] inline Classes classify_tokens_avx2(const char* q) {
    Classes c;
    uint64_t low = 0;
    for (int i = 0; i < 2; ++i) {
        const __m256i v = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(q + 32 * i));
        const int shift = 32 * i;
        low |= mask32(shift, _mm256_cmpeq_epi8(_mm256_min_epu8(v, _mm256_set1_epi8(0x1f)), v));
        c.blank |= mask32(shift, _mm256_or_si256(_mm256_cmpeq_epi8(v, _mm256_set1_epi8(' ')),
                                                 _mm256_cmpeq_epi8(v, _mm256_set1_epi8('\t'))));
        c.cr |= mask32(shift, _mm256_cmpeq_epi8(v, _mm256_set1_epi8('\r')));
        c.nl |= mask32(shift, _mm256_cmpeq_epi8(v, _mm256_set1_epi8('\n')));
        c.odd |= mask32(shift, _mm256_cmpeq_epi8(v, _mm256_set1_epi8('#')));
    }
    c.odd |= low & ~(c.blank | c.cr | c.nl);
    return c;
}

[[gnu::target("avx512bw")]] inline Classes classify_tokens_avx512(const char* q) {
    const __m512i v = _mm512_loadu_si512(q);
    Classes c;
    c.blank = _mm512_cmpeq_epi8_mask(v, _mm512_set1_epi8(' ')) |
              _mm512_cmpeq_epi8_mask(v, _mm512_set1_epi8('\t'));
    c.cr = _mm512_cmpeq_epi8_mask(v, _mm512_set1_epi8('\r'));
    c.nl = _mm512_cmpeq_epi8_mask(v, _mm512_set1_epi8('\n'));
    c.odd = (_mm512_cmplt_epu8_mask(v, _mm512_set1_epi8(0x20)) & ~(c.blank | c.cr | c.nl)) |
            _mm512_cmpeq_epi8_mask(v, _mm512_set1_epi8('#'));
    return c;
}

// Bits [from, to] of a 64-bit mask, 0 <= from <= to <= 63.
inline uint64_t bit_range(unsigned from, unsigned to) {
    const uint64_t upto = to == 63 ? ~uint64_t(0) : (uint64_t(2) << to) - 1;
    return upto & ~((uint64_t(1) << from) - 1);
}

// Where a vertex line's texture coordinates start, found backwards from its '\n' at `nl`
// over `uvs` tokens (the line holds at least that many).
inline const char* uv_start_before(const char* nl, size_t uvs) {
    const char* e = nl;
    for (size_t k = 0; k < uvs; ++k) {
        while (e[-1] == ' ' || e[-1] == '\t' || e[-1] == '\r') --e;
        while (e[-1] != ' ' && e[-1] != '\t' && e[-1] != '\n') --e;
    }
    return e;
}

// The bit of the set bit of `mask` with n below it (mask has more than n).
inline unsigned nth_lowest(uint64_t mask, size_t n) {
    for (; n > 0; --n) mask &= mask - 1;
    return unsigned(std::countr_zero(mask));
}

// The most texture coordinates on a line Check::tokens finds by their places (more: the
// layout goes a token at a time).
constexpr size_t kMaxUvPlaces = 8;

// The bit of the n-th highest set bit of `mask` (n >= 1, mask has at least n).
inline unsigned nth_highest(uint64_t mask, size_t n) {
    for (; n > 1; --n) mask &= ~(uint64_t(1) << (63 - std::countl_zero(mask)));
    return unsigned(63 - std::countl_zero(mask));
}

// The blockwise walk. A block's bytes are classified, and a byte is marked bad when it breaks
// the shape of [-]digits[.digits] tokens between blanks (at least one digit; one '.'; a '-'
// only first, followed by a digit or '.'; no run of 16 digits inside one block, so no run of
// more than 30 digits across two and no whole part of 1e30 or more; a '\r' only before the
// '\n'). A line with no bad byte and the declared number of tokens holds
// only numbers the reader takes (a subset of take_plain_number's); any other line is taken a
// token at a time, which decides it. The texture coordinates, the last properties, are the
// line from the first one's token start (the uvs-th last) through the '\n'.
// With Check::tokens (`classify` one of classify_tokens_*), a token is any run of bytes
// between blanks and only an odd byte, or a '\r' not before the '\n', is bad: a line with
// no bad byte and the declared number of tokens is a vertex record to the reader, whatever
// its values read as.
template <Classes (*classify)(const char*), Check check>
inline const char* blockwise(const char* p, const char* end, uint64_t want, const VertexLines& ply,
                             UvText& uv, uint64_t& taken) {
    taken = 0;
    if (want == 0) return p;
    const size_t tokens_per_line = ply.props.size();
    size_t uvs = 0;
    for (const VertexLines::Prop& prop : ply.props) uvs += prop.uv;
    // Check::tokens of a layout whose texture coordinate text is its tokens (not blockwise):
    // each texture coordinate found by its place on the line, as the line's blocks go by
    // (`uv_at`, the current line's found so far), and handed to `uv` with a blank.
    const bool uv_by_place =
        check == Check::tokens && uvs > 0 && uvs <= kMaxUvPlaces && !ply.blockwise;
    size_t uv_place[kMaxUvPlaces], found = 0;
    const char* uv_at[kMaxUvPlaces];
    for (size_t k = 0, n = 0; uv_by_place && k < ply.props.size(); ++k)
        if (ply.props[k].uv) uv_place[n++] = k;
    // Finds the texture coordinates among `mask`'s token starts (block `q`), the line's
    // tokens `first` on.
    auto find_uvs = [&](uint64_t mask, size_t first, const char* q) {
        const size_t last = first + size_t(std::popcount(mask));
        for (; found < uvs && uv_place[found] < last; ++found)
            uv_at[found] = q + nth_lowest(mask, uv_place[found] - first);
    };
    // Each mask's last bit in the previous block (the byte before p ends the header's line).
    uint64_t last_sep = 1, last_sep_minus = 1, last_minus = 0, last_cr = 0, last_lone_dot = 0;
    uint64_t last_dot = 0, last_token = 0;
    bool fraction_carry = false;
    const char* line = p;  // where the current line starts
    bool line_bad = false;
    size_t line_tokens = 0;
    uint64_t before_starts = 0;  // the current line's token starts in the previous block
    uint64_t lines = 0;
    for (const char* q = p; q < end; q += 64) {
        const Classes c = classify(q);
        auto before = [](uint64_t mask, uint64_t last) { return (mask << 1) | last; };
        const uint64_t sep = c.blank | c.nl;
        uint64_t token, bad, lone_dot = 0;
        if constexpr (check == Check::tokens) {
            token = ~(sep | c.cr);
            bad = c.odd | (before(c.cr, last_cr) & ~c.nl);
        } else {
            token = c.digit | c.minus | c.dot;
            // A '.' with no digit before it, which then needs one after it.
            lone_dot = c.dot & before(sep | c.minus, last_sep_minus);
            // The first byte after each '.' and its digits: the digits after a '.' carry an add
            // through to the byte after them.
            const uint64_t after_dot = before(c.dot, last_dot);
            unsigned long long sum;
            const bool carry1 = __builtin_uaddll_overflow(after_dot & c.digit, c.digit, &sum);
            const bool carry2 = __builtin_uaddll_overflow(sum, fraction_carry ? 1 : 0, &sum);
            fraction_carry = carry1 || carry2;
            const uint64_t fraction_end = (sum & ~c.digit) | (after_dot & ~c.digit);
            uint64_t run16 = c.digit;
            run16 &= run16 >> 1, run16 &= run16 >> 2, run16 &= run16 >> 4, run16 &= run16 >> 8;
            bad = ~(token | sep | c.cr) | (c.minus & ~before(sep, last_sep)) |
                  (before(c.minus, last_minus) & ~(c.digit | c.dot)) |
                  (before(c.cr, last_cr) & ~c.nl) | (before(lone_dot, last_lone_dot) & ~c.digit) |
                  (fraction_end & (c.dot | c.minus)) | run16;
        }
        const uint64_t starts = token & ~before(token, last_token);

        unsigned from = 0;  // the current line's first bit in this block
        for (uint64_t nl = c.nl; nl != 0; nl &= nl - 1) {
            const unsigned at = unsigned(std::countr_zero(nl));
            const char* next = q + at + 1;
            if (next > end) return line;  // a line past `end`: left for the next call
            const uint64_t range = bit_range(from, at);
            const uint64_t here = starts & range;
            const size_t here_count = size_t(std::popcount(here));
            if (line_bad || (bad & range) != 0 || line_tokens + here_count != tokens_per_line) {
                ++lines_by_token;
                if (uv_by_place) {
                    if (take_line<true>(line, ply, uv) != next) return nullptr;
                } else {
                    if (take_line<false>(line, ply, uv) != next) return nullptr;
                    if (uvs > 0) {
                        const char* from_uv = uv_start_before(next - 1, uvs);
                        if (!uv.take(from_uv, size_t(next - from_uv))) return nullptr;
                    }
                }
            } else if (uv_by_place) {
                find_uvs(here, line_tokens, q);
                for (size_t k = 0; k < uvs; ++k) {
                    const char* e = uv_at[k];
                    while (*e != ' ' && *e != '\t' && *e != '\r' && *e != '\n') ++e;
                    if (!uv.take_token(uv_at[k], size_t(e - uv_at[k]))) return nullptr;
                }
            } else if (uvs > 0) {
                // The uvs-th last token start: in this block, the previous one, or (a line
                // over more than two blocks) found by walking back.
                const size_t earlier = uvs > here_count ? uvs - here_count : 0;
                const char* from_uv = earlier == 0 ? q + nth_highest(here, uvs)
                                      : size_t(std::popcount(before_starts)) >= earlier
                                          ? q - 64 + nth_highest(before_starts, earlier)
                                          : uv_start_before(next - 1, uvs);
                if (!uv.take(from_uv, size_t(next - from_uv))) return nullptr;
            }
            taken = ++lines;
            if (lines == want) return next;
            line = next, line_bad = false, line_tokens = 0, before_starts = 0, found = 0;
            from = at + 1;
        }
        before_starts = 0;
        if (from < 64) {
            const uint64_t rest = bit_range(from, 63);
            line_bad = line_bad || (bad & rest) != 0;
            before_starts = starts & rest;
            if (uv_by_place) find_uvs(before_starts, line_tokens, q);
            line_tokens += size_t(std::popcount(before_starts));
        }
        last_sep = sep >> 63, last_sep_minus = (sep | c.minus) >> 63, last_minus = c.minus >> 63;
        last_cr = c.cr >> 63, last_lone_dot = lone_dot >> 63, last_dot = c.dot >> 63;
        last_token = token >> 63;
    }
    return line;  // `end` reached
}

// The same walk with AVX-512 (one register a block) or AVX2, and popcnt, on the machines
// that have them.
template <Check check>
[[gnu::target("avx512bw,popcnt"), gnu::flatten]] const char* blockwise_avx512(
    const char* p, const char* end, uint64_t want, const VertexLines& ply, UvText& uv,
    uint64_t& taken) {
    constexpr auto classify = check == Check::tokens ? classify_tokens_avx512 : classify_avx512;
    return blockwise<classify, check>(p, end, want, ply, uv, taken);
}

template <Check check>
[[gnu::target("avx2,popcnt"), gnu::flatten]] const char* blockwise_avx2(
    const char* p, const char* end, uint64_t want, const VertexLines& ply, UvText& uv,
    uint64_t& taken) {
    constexpr auto classify = check == Check::tokens ? classify_tokens_avx2 : classify_avx2;
    return blockwise<classify, check>(p, end, want, ply, uv, taken);
}

template <Check check>
[[gnu::flatten]] const char* blockwise_sse2(const char* p, const char* end, uint64_t want,
                                            const VertexLines& ply, UvText& uv, uint64_t& taken) {
    constexpr auto classify = check == Check::tokens ? classify_tokens_sse2 : classify_sse2;
    return blockwise<classify, check>(p, end, want, ply, uv, taken);
}

#endif

}  // namespace

const char* take_vertex_lines_by_token(const char* p, const VertexLines& ply, UvText& uv) {
    for (uint64_t v = 0; v < ply.vertex_count && p; ++v) p = take_line<true>(p, ply, uv);
    return p;
}

const char* take_vertex_lines(const char* p, const char* end, uint64_t count,
                              const VertexLines& ply, UvText& uv, uint64_t& taken,
                              [[maybe_unused]] Blocks blocks, Check check) {
    lines_by_token = 0;
#if defined(__SSE2__)
    // Check::tokens takes any layout by blocks (but one of more texture coordinates than it
    // finds by their places).
    const size_t uvs = size_t(std::count_if(ply.props.begin(), ply.props.end(),
                                            [](const VertexLines::Prop& prop) { return prop.uv; }));
    if (ply.blockwise || (check == Check::tokens && uvs <= kMaxUvPlaces)) {
        static const int best = __builtin_cpu_supports("popcnt") == 0 ? 0
                                : __builtin_cpu_supports("avx512bw")  ? 2
                                : __builtin_cpu_supports("avx2")      ? 1
                                                                      : 0;
        const int use = blocks == Blocks::fastest ? best
                        : blocks == Blocks::avx2  ? std::min(best, 1)
                                                  : 0;
        if (check == Check::tokens)
            return use == 2   ? blockwise_avx512<Check::tokens>(p, end, count, ply, uv, taken)
                   : use == 1 ? blockwise_avx2<Check::tokens>(p, end, count, ply, uv, taken)
                              : blockwise_sse2<Check::tokens>(p, end, count, ply, uv, taken);
        return use == 2   ? blockwise_avx512<Check::values>(p, end, count, ply, uv, taken)
               : use == 1 ? blockwise_avx2<Check::values>(p, end, count, ply, uv, taken)
                          : blockwise_sse2<Check::values>(p, end, count, ply, uv, taken);
    }
#endif
    for (taken = 0; taken < count && p < end; ++taken) {
        ++lines_by_token;
        if (!(p = take_line<true>(p, ply, uv))) return nullptr;
    }
    return p;
}

const char* take_vertex_lines(const char* p, const char* end, const VertexLines& ply, UvText& uv,
                              Blocks blocks, Check check) {
    uint64_t taken = 0;
    p = take_vertex_lines(p, end, ply.vertex_count, ply, uv, taken, blocks, check);
    return taken == ply.vertex_count ? p : nullptr;
}

uint64_t vertex_lines_by_token() {
    return lines_by_token;
}

}  // namespace kb
