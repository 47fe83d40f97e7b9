// The blockwise walk over an ASCII PLY's or OFF's vertex lines against the walk a token at a time
// (which the pose-stream tests hold to load_poses' verdicts): the same verdict and tail on
// exporter-style lines and on random edits of them, with the blocks doing the work.
#include "io/vertex_lines.h"

#include <gtest/gtest.h>

#include "core/quote.h"
#include "io/mesh_reader.h"
#include "tests/fuzz/fuzz_checks.h"

#include <cstdio>
#include <cstring>
#include <random>
#include <string>

namespace kb {
namespace {

// An ASCII PLY header: `props` float properties named so (x y z first), its vertex count.
std::string header(const std::vector<std::string>& props, size_t vertices,
                   const char* type = "float") {
    std::string h = "ply\nformat ascii 1.0\nelement vertex " + std::to_string(vertices) + "\n";
    for (const std::string& p : props) h += std::string("property ") + type + " " + p + "\n";
    return h + "element face 1\nproperty list uchar int vertex_indices\nend_header\n";
}

// A pose's text in a buffer as the check holds it: kPadding zero bytes after it.
struct Text {
    std::string bytes;
    size_t size;
    explicit Text(std::string s) : bytes(std::move(s)), size(bytes.size()) {
        bytes.append(64, '\0');
    }
    const char* begin() const { return bytes.data(); }
    const char* end() const { return bytes.data() + size; }
};

enum class Style { blender, shortest, messy };

// m vertex lines of `cols` values: Blender's "%.6f", keybake's shortest "%.9g" (exponents
// for small values), or a mix of blanks, tabs, "\r\n", "-0", ".5", "5." and long digits.
std::string vertex_lines(size_t m, size_t cols, Style style, std::mt19937& rng) {
    std::uniform_real_distribution<double> value(-2.0, 2.0);
    std::string s;
    char buf[64];
    for (size_t v = 0; v < m; ++v) {
        for (size_t c = 0; c < cols; ++c) {
            double x = value(rng);
            if (style == Style::shortest && rng() % 7 == 0) x *= 1e-6;
            const char* sep = c == 0 ? "" : " ";
            if (style == Style::messy) {
                const char* seps[] = {" ", "  ", "\t", " \t "};
                sep = c == 0 ? (rng() % 5 == 0 ? " " : "") : seps[rng() % 4];
                switch (rng() % 8) {
                    case 0:
                        std::snprintf(buf, sizeof buf, "-0");
                        break;
                    case 1:
                        std::snprintf(buf, sizeof buf, ".%u", unsigned(rng() % 1000));
                        break;
                    case 2:
                        std::snprintf(buf, sizeof buf, "%u.", unsigned(rng() % 1000));
                        break;
                    case 3:
                        std::snprintf(buf, sizeof buf, "%.20f", x);  // a 20-digit fraction
                        break;
                    case 4:
                        std::snprintf(buf, sizeof buf, "%.3e", x);
                        break;
                    default:
                        std::snprintf(buf, sizeof buf, "%.7g", x);
                }
            } else {
                std::snprintf(buf, sizeof buf, style == Style::blender ? "%.6f" : "%.9g", x);
            }
            s += sep;
            s += buf;
        }
        if (style == Style::messy && rng() % 4 == 0) s += rng() % 2 ? " " : "\r";
        s += '\n';
    }
    return s;
}

struct Walks {
    const char* blocks;  // take_vertex_lines with the fastest classifier (AVX-512 here)
    const char* avx2;    // with AVX2 at most
    const char* sse2;    // with the SSE2 one
    const char* by_token;
    uint64_t lines_by_token;  // of the fastest walk
};

// The three walks over `text` (header included); texture coordinates compared with `uvs`
// when given, else collected.
Walks walk(const Text& text, const VertexLines& ply, const std::string* uvs_blocks = nullptr,
           const std::string* uvs_tokens = nullptr) {
    const char* body = text.begin() + ply.header.size();
    std::string sink1, sink2, sink3, sink4;
    UvText a = uvs_blocks ? UvText::compare(*uvs_blocks) : UvText::collect(sink1);
    UvText d = uvs_blocks ? UvText::compare(*uvs_blocks) : UvText::collect(sink4);
    UvText b = uvs_blocks ? UvText::compare(*uvs_blocks) : UvText::collect(sink2);
    UvText c = uvs_tokens ? UvText::compare(*uvs_tokens) : UvText::collect(sink3);
    Walks w;
    w.blocks = take_vertex_lines(body, text.end(), ply, a);
    w.lines_by_token = vertex_lines_by_token();
    w.avx2 = take_vertex_lines(body, text.end(), ply, d, Blocks::avx2);
    w.sse2 = take_vertex_lines(body, text.end(), ply, b, Blocks::sse2);
    w.by_token = take_vertex_lines_by_token(body, ply, c);
    if (w.blocks && !a.complete()) w.blocks = nullptr;
    if (w.sse2 && !b.complete()) w.sse2 = nullptr;
    if (w.avx2 && !d.complete()) w.avx2 = nullptr;
    if (w.by_token && !c.complete()) w.by_token = nullptr;
    return w;
}

TEST(VertexLines, ExporterLinesAreTakenByTheBlocks) {
    std::mt19937 rng(7);
    const std::vector<std::string> props = {"x", "y", "z", "nx", "ny", "nz"};
    for (Style style : {Style::blender, Style::shortest, Style::messy}) {
        const size_t m = 3000;
        const std::string lines = vertex_lines(m, props.size(), style, rng);
        const Text text(header(props, m) + lines + "3 0 1 2\n");
        std::optional<VertexLines> ply = ascii_ply_layout(text.bytes);
        ASSERT_TRUE(ply);
        ASSERT_TRUE(ply->blockwise);
        const Walks w = walk(text, *ply);
        const char* tail = text.begin() + ply->header.size() + lines.size();
        EXPECT_EQ(w.by_token, tail) << int(style);
        EXPECT_EQ(w.blocks, tail) << int(style);
        EXPECT_EQ(w.sse2, tail) << int(style);
        EXPECT_EQ(w.avx2, tail) << int(style);
        // Blender's lines never need a token at a time; shortest ones only with exponents.
        if (style == Style::blender) {
            EXPECT_EQ(w.lines_by_token, 0u);
        } else if (style == Style::shortest) {
            EXPECT_LT(w.lines_by_token, m * 3 / 4);
        }
    }
}

// A line of three values and the verdict a walk must give it.
struct LineCase {
    std::string line;
    bool ok;
};

// Each case's line between good ones, after 0 to 69 blanks so that it sits across block
// boundaries: `check(text, ply, want, what)` with the tail the walk must give (null when the
// line is refused).
template <class Check>
void each_line_shifted(const std::vector<LineCase>& cases, Check&& check) {
    const std::vector<std::string> props = {"x", "y", "z"};
    for (size_t shift = 0; shift < 70; ++shift) {
        for (const LineCase& c : cases) {
            const std::string pad = std::string(shift, ' ') + "0 0 0\n";
            const std::string lines = pad + c.line + "\n" + pad;
            const Text text(header(props, 3) + lines + "3 0 1 2\n");
            std::optional<VertexLines> ply = ascii_ply_layout(text.bytes);
            ASSERT_TRUE(ply);
            const char* want = c.ok ? text.begin() + ply->header.size() + lines.size() : nullptr;
            check(text, *ply, want, kb::quoted(c.line) + " shifted " + std::to_string(shift));
        }
    }
}

// Lines of three values, each with the verdict io/ply_reader.cpp gives it (the accepted
// ones parse), one after a
// block boundary's worth of good lines so that it sits across block boundaries too.
TEST(VertexLines, EachRuleOfTheBlocksGivesTheReadersVerdict) {
    const std::string digits30(30, '7');
    const std::vector<LineCase> cases = {
        {"1 2 3", true},
        {"-1 -2. -.5", true},
        {"1\t2\t3 \r", true},
        {"  0.25 -0 000.5", true},
        {digits30 + ".5 0 0", true},
        {"0." + digits30 + digits30 + " 1 1", true},
        {"1" + digits30 + ".5 0 0", false},  // 31 digits: 1e30 or more
        {"1e5 2E-3 +3", true},
        {"1 2", false},
        {"1 2 3 4", false},
        {"1..2 0 0", false},
        {"1.2.3 0 0", false},
        {". 0 0", false},
        {"- 0 0", false},
        {"-. 0 0", false},
        {"1- 0 0", false},
        {"1-2 0 0", false},
        {"--1 0 0", false},
        {"1e 0 0", false},
        {"1 2\r3", false},
        {"1 2 \r 3", false},
        {"nan 0 0", false},
        {"inf 0 0", false},
        {"1 2 3x", false},
        {"", false}};
    each_line_shifted(cases, [](const Text& text, const VertexLines& ply, const char* want,
                                const std::string& what) {
        const Walks w = walk(text, ply);
        EXPECT_EQ(w.by_token, want) << what;
        EXPECT_EQ(w.blocks, want) << what;
        EXPECT_EQ(w.sse2, want) << what;
        EXPECT_EQ(w.avx2, want) << what;
        if (want) {
            EXPECT_NO_THROW(parse_ply(text.begin(), text.size, "t.ply")) << what;
        }
    });
}

// An edit at a random place: a byte replaced by, or inserted as, one that matters to the
// number grammar or the line structure, or a byte removed.
std::string edited(std::string s, size_t from, std::mt19937& rng) {
    static const char kinds[] = "0123456789-+.eE \t\r\n\v#x";
    const size_t at = from + rng() % (s.size() - from);
    const char c = kinds[rng() % (sizeof kinds - 1)];
    switch (rng() % 3) {
        case 0:
            s[at] = c;
            break;
        case 1:
            s.insert(s.begin() + long(at), c);
            break;
        default:
            s.erase(s.begin() + long(at));
    }
    return s;
}

// Without texture coordinates the blocks only decide which lines go a token at a time: the
// verdict and the tail are the token walk's, edit for edit.
TEST(VertexLines, EditsGetTheTokenWalksVerdict) {
    std::mt19937 rng(11);
    const std::vector<std::string> props = {"x", "y", "z"};
    const size_t m = 200;
    int accepted = 0;
    for (int i = 0; i < 3000; ++i) {
        const Style style = Style(i % 3);
        std::string base = header(props, m) + vertex_lines(m, props.size(), style, rng);
        const size_t body = base.size();
        base += "3 0 1 2\n";
        std::optional<VertexLines> ply = ascii_ply_layout(base);
        ASSERT_TRUE(ply);
        std::string s = base;
        for (int e = 0, n = 1 + int(rng() % 3); e < n; ++e) s = edited(s, ply->header.size(), rng);
        const Text text(s);
        const Walks w = walk(text, *ply);
        ASSERT_EQ(w.blocks, w.by_token) << "edit " << i << ":\n" << s.substr(0, body + 40);
        ASSERT_EQ(w.sse2, w.by_token) << "edit " << i;
        ASSERT_EQ(w.avx2, w.by_token) << "edit " << i;
        accepted += w.by_token != nullptr;
    }
    // Both kinds of verdict were seen.
    EXPECT_GT(accepted, 100);
    EXPECT_LT(accepted, 2900);
}

// With texture coordinates (the last properties) the blocks compare each line's text from
// the first one on, a stricter test than token by token: whatever they accept, the token walk
// accepts too, and a pose whose coordinates are pose 0's text is accepted by both.
TEST(VertexLines, TextureCoordinatesAcceptedByTheBlocksAreAcceptedByTokens) {
    std::mt19937 rng(13);
    const std::vector<std::string> props = {"x", "y", "z", "s", "t"};
    const size_t m = 150;
    int same = 0;
    for (int i = 0; i < 2000; ++i) {
        const Style style = Style(i % 3);
        const std::string base =
            header(props, m) + vertex_lines(m, props.size(), style, rng) + "3 0 1 2\n";
        std::optional<VertexLines> ply = ascii_ply_layout(base);
        ASSERT_TRUE(ply);
        ASSERT_TRUE(ply->blockwise);
        const Text first(base);
        std::string uv_blocks, uv_tokens;
        UvText a = UvText::collect(uv_blocks), b = UvText::collect(uv_tokens);
        const char* body = first.begin() + ply->header.size();
        ASSERT_TRUE(take_vertex_lines(body, first.end(), *ply, a));
        ASSERT_TRUE(take_vertex_lines_by_token(body, *ply, b));

        std::string s = base;
        if (i % 4 != 0) s = edited(s, ply->header.size(), rng);
        const Text text(s);
        const Walks w = walk(text, *ply, &uv_blocks, &uv_tokens);
        if (w.blocks) {
            ASSERT_EQ(w.blocks, w.by_token) << "edit " << i;
        }
        ASSERT_EQ(w.blocks, w.sse2) << "edit " << i;
        ASSERT_EQ(w.blocks, w.avx2) << "edit " << i;
        if (i % 4 == 0) {  // unedited
            EXPECT_NE(w.blocks, nullptr);
            EXPECT_NE(w.by_token, nullptr);
        }
        same += w.blocks == w.by_token;
    }
    EXPECT_GT(same, 1800);
}

// The walk in pieces (cut after random newlines, each piece copied to the front of a buffer
// as the check reads a file) takes the lines the whole walk takes, with the same verdict,
// checking values or tokens.
TEST(VertexLines, PiecewiseWalksEqualTheWholeOne) {
    std::mt19937 rng(17);
    const std::vector<std::string> props = {"x", "y", "z", "s", "t"};
    const size_t m = 400;
    for (int i = 0; i < 600; ++i) {
        const Check check = i < 300 ? Check::values : Check::tokens;
        const Style style = Style(i % 3);
        const std::string lines = vertex_lines(m, props.size(), style, rng);
        const std::string base = header(props, m) + lines + "3 0 1 2\n";
        std::optional<VertexLines> ply = ascii_ply_layout(base);
        ASSERT_TRUE(ply);
        const Text first(base);
        std::string uvs;
        UvText collect = UvText::collect(uvs);
        ASSERT_TRUE(
            take_vertex_lines(first.begin() + ply->header.size(), first.end(), *ply, collect));
        const std::string s = i % 2 ? edited(base, ply->header.size(), rng) : base;
        const Text text(s);
        UvText whole_uv = UvText::compare(uvs);
        const char* whole = take_vertex_lines(text.begin() + ply->header.size(), text.end(), *ply,
                                              whole_uv, Blocks::fastest, check);
        if (whole && !whole_uv.complete()) whole = nullptr;

        UvText uv = UvText::compare(uvs);
        std::string buffer(1 + 64 + s.size() + 64, '\0');
        buffer[0] = '\n';
        size_t pos = ply->header.size();  // in s
        uint64_t taken = 0;
        bool failed = false;
        while (taken < m && !failed) {
            // The next piece: through a random newline ahead (or the end of s).
            size_t cut = pos + 1 + rng() % 300;
            cut = cut >= s.size() ? s.size() : s.find('\n', cut);
            cut = cut == std::string::npos ? s.size() : cut + 1;
            std::memcpy(&buffer[1], s.data() + pos, cut - pos);
            std::memset(&buffer[1 + cut - pos], 0, 64);
            uint64_t n = 0;
            const char* stop = take_vertex_lines(&buffer[1], &buffer[1] + (cut - pos), m - taken,
                                                 *ply, uv, n, Blocks::fastest, check);
            if (!stop) {
                failed = true;
                break;
            }
            taken += n;
            pos += size_t(stop - &buffer[1]);
            if (cut == s.size() && taken < m) failed = true;  // the text ended first
        }
        const bool ok = !failed && taken == m && uv.complete();
        ASSERT_EQ(ok, whole != nullptr) << "text " << i;
        if (ok) {
            EXPECT_EQ(pos, size_t(whole - text.begin())) << "text " << i;
        }
    }
}

// Integer properties (colours) are range-checked token by token: no blocks.
TEST(VertexLines, IntegerPropertiesGoTokenByToken) {
    std::optional<VertexLines> ply = ascii_ply_layout(header({"x", "y", "z", "red"}, 1, "uchar"));
    ASSERT_TRUE(ply);
    EXPECT_FALSE(ply->blockwise);
    std::optional<VertexLines> mid = ascii_ply_layout(header({"x", "s", "t", "z"}, 1));
    ASSERT_TRUE(mid);
    EXPECT_FALSE(mid->blockwise) << "texture coordinates before the last property";
    const Text text(header({"x", "y", "z", "red"}, 2, "uchar") + "1 2 3 255\n4 5 6 256\n3 0 1 2\n");
    std::optional<VertexLines> two = ascii_ply_layout(text.bytes);
    ASSERT_TRUE(two);
    std::string sink;
    UvText uv = UvText::collect(sink);
    EXPECT_EQ(take_vertex_lines(text.begin() + two->header.size(), text.end(), *two, uv), nullptr)
        << "256 does not fit uchar";
    EXPECT_EQ(vertex_lines_by_token(), 2u);
}

// Check::tokens over `text` (header included) with each classifier, texture coordinates
// compared with `uvs` when given: the tails, or null, fastest, AVX2 and SSE2.
struct TokenWalks {
    const char* fastest;
    const char* avx2;
    const char* sse2;
};
TokenWalks token_walks(const Text& text, const VertexLines& ply, const std::string* uvs = nullptr) {
    const char* body = text.begin() + ply.header.size();
    TokenWalks w;
    const char** to[3] = {&w.fastest, &w.avx2, &w.sse2};
    const Blocks blocks[3] = {Blocks::fastest, Blocks::avx2, Blocks::sse2};
    for (int i = 0; i < 3; ++i) {
        UvText uv = uvs ? UvText::compare(*uvs) : UvText::ignore();
        const char* tail = take_vertex_lines(body, text.end(), ply, uv, blocks[i], Check::tokens);
        *to[i] = tail && uv.complete() ? tail : nullptr;
    }
    return w;
}

// Check::tokens, for a pose whose values are never used, takes a line when the reader takes
// it as one vertex record: its values may be anything but blanks, not its count; a byte the
// reader splits on that the blocks do not ('\v'), an OFF comment's '#' or a '\r' inside a line
// send it a token at a time, which decides by values.
TEST(VertexLines, TokensTakeLinesOfTheirCountWhateverTheirValues) {
    const std::vector<LineCase> cases = {{"1 2 3", true},
                                         {"nan 0 0", true},
                                         {"inf -inf 1e999", true},
                                         {"abc x 1.2.3", true},
                                         {"--1 0 0\r", true},
                                         {"\xff\xfe 0 0", true},
                                         {"  1\t2 \t3 \t ", true},
                                         {"1 2", false},
                                         {"1 2 3 4", false},
                                         {"1 2 3 #", false},
                                         {"# 1 2 3", false},
                                         {"1 2\r3", false},
                                         {"1\v2 3", false},
                                         {"1\f2 3", false},
                                         {"", false},
                                         // Three tokens to the blocks, four to the reader.
                                         {"1\v2 3 4", false},
                                         {"1 2 3\f4", false},
                                         {"1 2\r3 4", false}};
    each_line_shifted(cases, [](const Text& text, const VertexLines& ply, const char* want,
                                const std::string& what) {
        const TokenWalks w = token_walks(text, ply);
        EXPECT_EQ(w.fastest, want) << what;
        EXPECT_EQ(w.avx2, want) << what;
        EXPECT_EQ(w.sse2, want) << what;
        if (want) {  // by the blocks (the count is the last walk's, SSE2)
            EXPECT_EQ(vertex_lines_by_token(), 0u) << what;
        }
    });
    // In an OFF a '#' starts a comment: one value to the reader, three tokens to the blocks.
    for (const char* line : {"1 #2 3", "1 2 3 # 4"}) {
        const std::string lines = std::string("0 0 0\n") + line + "\n0 0 0\n";
        const Text text("OFF\n3 1 0\n" + lines + "3 0 1 2\n");
        std::optional<VertexLines> off = ascii_off_layout(text.bytes);
        ASSERT_TRUE(off);
        const TokenWalks w = token_walks(text, *off);
        EXPECT_EQ(w.fastest, nullptr) << line;
        EXPECT_EQ(w.avx2, nullptr) << line;
        EXPECT_EQ(w.sse2, nullptr) << line;
    }
}

// The vertex lines of `vertex_lines`, each with uchar colours after its values (before any
// blanks or '\r' that end it), as Blender writes a mesh with a colour layer.
std::string with_colours(const std::string& lines, std::mt19937& rng) {
    std::string out;
    size_t from = 0;
    for (size_t nl = lines.find('\n'); nl != std::string::npos; nl = lines.find('\n', from)) {
        size_t end = nl;
        while (end > from && (lines[end - 1] == ' ' || lines[end - 1] == '\r')) --end;
        out.append(lines, from, end - from);
        out += " " + std::to_string(rng() % 256) + " " + std::to_string(rng() % 256) + " " +
               std::to_string(rng() % 256) + " 255";
        out.append(lines, end, nl + 1 - end);
        from = nl + 1;
    }
    return out;
}

// Edited poses with texture coordinates, last on the line (blockwise: the text from the first
// one through the '\n') or before uchar colours (their tokens): whatever Check::values takes,
// Check::tokens takes with the same tail, and whatever Check::tokens takes is the reader's
// records, with pose 0's texture coordinate text; the three classifiers agree.
TEST(VertexLines, TokensTakeTheReadersRecordsWithPoseZerosTextureCoordinates) {
    std::mt19937 rng(19);
    const size_t m = 150;
    for (bool colours : {false, true}) {
        const std::vector<std::string> props =
            colours ? std::vector<std::string>{"x", "y", "z", "s", "t"}
                    : std::vector<std::string>{"x", "y", "z", "nx", "ny", "nz", "s", "t"};
        std::string head = header(props, m);
        if (colours)
            head.insert(head.find("element face"),
                        "property uchar red\nproperty uchar green\n"
                        "property uchar blue\nproperty uchar alpha\n");
        int values_took = 0, tokens_took = 0;
        for (int i = 0; i < 3000; ++i) {
            const Style style = Style(i % 3);
            std::string lines = vertex_lines(m, props.size(), style, rng);
            if (colours) lines = with_colours(lines, rng);
            const std::string base = head + lines + "3 0 1 2\n";
            std::optional<VertexLines> ply = ascii_ply_layout(base);
            ASSERT_TRUE(ply);
            ASSERT_EQ(ply->blockwise, !colours);
            const Text first(base);
            std::string uvs;
            UvText collect = UvText::collect(uvs);
            ASSERT_TRUE(
                take_vertex_lines(first.begin() + ply->header.size(), first.end(), *ply, collect));
            std::string s = base;
            for (int e = 0, n = i % 5 == 0 ? 0 : 1 + int(rng() % 3); e < n; ++e)
                s = edited(s, ply->header.size(), rng);
            const Text text(s);
            const char* body = text.begin() + ply->header.size();
            UvText values_uv = UvText::compare(uvs);
            const char* values = take_vertex_lines(body, text.end(), *ply, values_uv);
            if (values && !values_uv.complete()) values = nullptr;
            const TokenWalks w = token_walks(text, *ply, &uvs);
            ASSERT_EQ(w.avx2, w.fastest) << colours << " edit " << i;
            ASSERT_EQ(w.sse2, w.fastest) << colours << " edit " << i;
            if (values) {
                ASSERT_EQ(w.fastest, values) << colours << " edit " << i;
            }
            if (w.fastest) {
                std::string uv_text;
                EXPECT_EQ(fuzz::reader_records(body, text.end(), *ply, false, &uv_text), w.fastest)
                    << colours << " edit " << i;
                EXPECT_TRUE(uv_text == uvs) << colours << " edit " << i;
            }
            if (i % 5 == 0) {
                EXPECT_NE(w.fastest, nullptr) << colours << " unedited " << i;
                EXPECT_EQ(vertex_lines_by_token(), 0u) << colours << " unedited " << i;
            }
            values_took += values != nullptr;
            tokens_took += w.fastest != nullptr;
        }
        // Edits that leave the records but not their values: taken by tokens only.
        EXPECT_GT(tokens_took, values_took + 100) << colours;
        EXPECT_LT(tokens_took, 2900) << colours;
    }
}

// Check::tokens goes by blocks for a layout the values go token by token (integer colours): a
// colour out of its type's range is still a record.
TEST(VertexLines, TokensGoByBlocksForIntegerProperties) {
    const Text text(header({"x", "y", "z", "red"}, 2, "uchar") + "1 2 3 255\n4 5 6 256\n3 0 1 2\n");
    std::optional<VertexLines> ply = ascii_ply_layout(text.bytes);
    ASSERT_TRUE(ply);
    ASSERT_FALSE(ply->blockwise);
    UvText uv = UvText::ignore();
    const char* tail = take_vertex_lines(text.begin() + ply->header.size(), text.end(), *ply, uv,
                                         Blocks::fastest, Check::tokens);
    EXPECT_EQ(tail, text.end() - std::string("3 0 1 2\n").size());
    EXPECT_EQ(vertex_lines_by_token(), 0u);
}

// The OFF keywords and count lines io/off_reader.cpp reads, and the ones left to it.
TEST(VertexLines, OffLayoutFollowsTheKeyword) {
    const struct {
        const char* text;
        bool taken;
        size_t values;  // per vertex line
    } cases[] = {{"OFF\n8 6 12\n", true, 3},
                 {"OFF 8 6 12\n", true, 3},
                 {"OFF8 6\n", true, 3},
                 {"OFF\r\n8 6 0\r\n", true, 3},
                 {"NOFF\n8 6 0\n", true, 6},
                 {"STOFF\n8 6 0\n", true, 5},
                 {"STNOFF\n8 6 0\n", true, 8},
                 {"NSTOFF\n8 6 0\n", true, 8},
                 {"COFF\n8 6 0\n", false, 0},  // colours: scaled for the whole file
                 {"OFF BINARY\n", false, 0},
                 {"# a comment\nOFF\n8 6 0\n", false, 0},
                 {"OFF\n8 6 0 # counts\n", false, 0},
                 {"OFF\n\n8 6 0\n", false, 0},
                 {"4OFF\n8 6 0\n", false, 0},
                 {"OFF\n8\n", false, 0},
                 {"OFF\n-8 6 0\n", false, 0}};
    for (const auto& c : cases) {
        std::optional<VertexLines> lines = ascii_off_layout(c.text);
        ASSERT_EQ(lines.has_value(), c.taken) << quoted(c.text);
        if (!lines) continue;
        EXPECT_EQ(lines->vertex_count, 8u) << c.text;
        EXPECT_EQ(lines->header, c.text) << "the header runs through the counts' line";
        ASSERT_EQ(lines->props.size(), c.values) << c.text;
        EXPECT_TRUE(lines->blockwise) << c.text;
        const bool st = std::string_view(c.text).find("ST") != std::string_view::npos;
        for (size_t k = 0; k < c.values; ++k)
            EXPECT_EQ(lines->props[k].uv, st && k + 2 >= c.values) << c.text << " value " << k;
    }
}

}  // namespace
}  // namespace kb
