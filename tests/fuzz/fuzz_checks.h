#pragma once
// What each fuzz target does with one input, shared by the libFuzzer targets in tests/fuzz
// and by tests/io/fuzz_regressions_test.cpp, which replays the saved findings and the seeds.
// Each function returns "" when the input was handled correctly: parsed into a result that
// passes the checks below, or refused with kb::InputError whose message starts where it
// should. Otherwise it returns what is wrong. Any other exception escapes: also a finding.
#include <charconv>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <optional>
#include <string>
#include <string_view>
#include <tuple>
#include <vector>

#include "core/error.h"
#include "core/mesh.h"
#include "core/timeline.h"
#include "io/frame_pattern.h"
#include "io/inputs.h"
#include "io/mesh_reader.h"
#include "io/vertex_lines.h"

namespace kb::fuzz {

// The invariants every loaded pose must keep (docs/input.md#loaded-poses, core/mesh.h).
inline std::string check_mesh(const Mesh& m) {
    const size_t v = m.vertex_count();
    if (m.positions.size() != 3 * v) return "positions are not #V by 3";
    for (float p : m.positions)
        if (!std::isfinite(p)) return "a position is not finite";
    if (!m.colors.empty()) {
        if (m.colors.size() != 4 * v) return "colours are not #V by 4";
        for (float c : m.colors)
            if (!(c >= 0.0f && c <= 1.0f)) return "a colour is outside [0,1]";
    }
    if (!m.uvs.empty()) {
        if (m.uvs.size() != 2 * v) return "texture coordinates are not #V by 2";
        for (float t : m.uvs)
            if (!std::isfinite(t)) return "a texture coordinate is not finite";
    }
    if (m.face_offsets.empty()) {
        if (!m.face_indices.empty()) return "face indices without face offsets";
        return {};
    }
    if (m.face_offsets.front() != 0) return "face_offsets does not start at 0";
    if (m.face_offsets.back() != m.face_indices.size()) return "face_offsets does not end at #I";
    for (size_t f = 0; f + 1 < m.face_offsets.size(); ++f)
        if (m.face_offsets[f + 1] < m.face_offsets[f] + 3) return "a face of fewer than 3 vertices";
    for (uint32_t i : m.face_indices)
        if (i >= v) return "a face index out of range";
    // Several materials: two or more, one index per face, each one used (core/mesh.h).
    if (m.materials.empty() != m.face_materials.empty()) return "materials without face materials";
    if (!m.materials.empty()) {
        if (m.materials.size() < 2) return "a material list of one";
        if (m.face_materials.size() != m.face_count()) return "face materials are not #F";
        std::vector<bool> used(m.materials.size(), false);
        for (uint32_t i : m.face_materials) {
            if (i >= m.materials.size()) return "a face material out of range";
            used[i] = true;
        }
        for (bool u : used)
            if (!u) return "a material no face uses";
    }
    return {};
}

// A message names the file first, and quotes what it found in a few characters: a
// 10 MB garbage token must not become a 10 MB message.
constexpr size_t kMaxMessage = 1024;

inline std::string check_error(const InputError& e, const std::string& name) {
    std::string_view what = e.what();
    if (what.substr(0, name.size() + 2) != name + ": ")
        return "the message does not start with the file name: " + std::string(what);
    if (what.size() > kMaxMessage)
        return "a message of " + std::to_string(what.size()) +
               " bytes: " + std::string(what.substr(0, 200));
    return {};
}

inline std::string check_ply(const char* data, size_t size) {
    const std::string name = "fuzz.ply";
    try {
        return check_mesh(parse_ply(data, size, name));
    } catch (const InputError& e) {
        return check_error(e, name);
    }
}

inline std::string check_off(const char* data, size_t size) {
    const std::string name = "fuzz.off";
    try {
        return check_mesh(parse_off(data, size, name));
    } catch (const InputError& e) {
        return check_error(e, name);
    }
}

// What io/ply_reader.cpp and io/off_reader.cpp take as the vertex records of `lines`' layout
// from `body`: a line each, its tokens split by the readers' blanks (with `off`, up to a
// '#', which starts a comment). The tail, or null; with `uv_text`, the texture coordinate
// text appended to it as the layout's walks take it (UvText): for a blockwise layout each
// line's text from its first texture coordinate through its '\n', else each texture
// coordinate token and a blank.
inline const char* reader_records(const char* body, const char* end, const VertexLines& lines,
                                  bool off, std::string* uv_text = nullptr) {
    auto blank = [](char c) {
        return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f';
    };
    const size_t n = lines.props.size();
    const char* p = body;
    for (uint64_t v = 0; v < lines.vertex_count; ++v) {
        const char* nl = static_cast<const char*>(std::memchr(p, '\n', size_t(end - p)));
        if (!nl) return nullptr;
        std::vector<const char*> starts;
        for (const char* q = p; q != nl && !(off && *q == '#'); ++q)
            if (!blank(*q) && (q == p || blank(q[-1]))) starts.push_back(q);
        if (starts.size() != n) return nullptr;
        for (size_t k = 0; uv_text && k < n; ++k) {
            if (!lines.props[k].uv) continue;
            if (lines.blockwise) {
                uv_text->append(starts[k], nl + 1);
                break;
            }
            const char* e = starts[k];
            while (e != nl && !blank(*e)) ++e;
            uv_text->append(starts[k], e);
            *uv_text += ' ';
        }
        p = nl + 1;
    }
    return p;
}

// The vertex-line walks of the topology check (io/vertex_lines.h), on hostile text. Byte 0
// picks one of five headers (ASCII PLY of floats, with normals and texture coordinates, with
// texture coordinates then uchar colours; STOFF; NOFF), byte 1 the vertex count (1 to 16), the rest
// is the body. Every blockwise walk (AVX-512, AVX2, SSE2 as the CPU has them) must give the token
// walk's verdict and tail, texture coordinates collected; compared with what it collected, a walk
// must accept its own text again. Check::tokens: the classifiers agree, what the values
// take it takes with the same tail (and their texture coordinate text), and what it takes
// is the readers' records. The layouts of the raw input, as a whole file, are taken the
// same way when it has one.
inline std::string check_walks(const std::string& text, size_t size, bool off) {
    std::optional<VertexLines> lines = off ? ascii_off_layout(std::string_view(text.data(), size))
                                           : ascii_ply_layout(std::string_view(text.data(), size));
    if (!lines) return "";
    if (lines->header.size() > size || text.compare(0, lines->header.size(), lines->header) != 0)
        return "the layout's header is not the text's start";
    const char* body = text.data() + lines->header.size();
    const char* end = text.data() + size;
    std::string uv_tokens, uv_blocks, uv_avx2, uv_sse2;
    UvText t = UvText::collect(uv_tokens), b = UvText::collect(uv_blocks),
           a = UvText::collect(uv_avx2), s = UvText::collect(uv_sse2);
    const char* by_token = take_vertex_lines_by_token(body, *lines, t);
    if (by_token && by_token > end) return "the token walk went past the text";
    for (auto [blocks, uv, what] :
         {std::tuple{Blocks::fastest, &b, "fastest"}, std::tuple{Blocks::avx2, &a, "avx2"},
          std::tuple{Blocks::sse2, &s, "sse2"}}) {
        const char* got = take_vertex_lines(body, end, *lines, *uv, blocks);
        if (got != by_token)
            return std::string("the ") + what + " walk's verdict differs from the token walk's";
    }
    const char* tokens = nullptr;
    for (Blocks blocks : {Blocks::fastest, Blocks::avx2, Blocks::sse2}) {
        UvText ignore = UvText::ignore();
        const char* got = take_vertex_lines(body, end, *lines, ignore, blocks, Check::tokens);
        if (blocks != Blocks::fastest && got != tokens)
            return "the classifiers' Check::tokens verdicts differ";
        tokens = got;
    }
    std::string reader_uvs;
    if (tokens && reader_records(body, end, *lines, off, &reader_uvs) != tokens)
        return "Check::tokens took lines that are not the readers' records";
    if (tokens) {  // their texture coordinate text is the readers'
        UvText compare = UvText::compare(reader_uvs);
        if (take_vertex_lines(body, end, *lines, compare, Blocks::fastest, Check::tokens) !=
                tokens ||
            !compare.complete())
            return "Check::tokens does not take the readers' texture coordinate text";
    }
    if (!by_token) return "";
    if (tokens != by_token) return "Check::tokens does not take what the values take";
    if (uv_blocks != uv_avx2 || uv_blocks != uv_sse2) return "the classifiers collect other text";
    {
        UvText compare = UvText::compare(uv_blocks);
        if (take_vertex_lines(body, end, *lines, compare, Blocks::fastest, Check::tokens) !=
                by_token ||
            !compare.complete())
            return "Check::tokens does not take the values' texture coordinate text";
    }
    UvText again = UvText::compare(uv_blocks);
    if (take_vertex_lines(body, end, *lines, again) != by_token || !again.complete())
        return "the blocks do not accept their own text again";
    UvText again_tokens = UvText::compare(uv_tokens);
    if (take_vertex_lines_by_token(body, *lines, again_tokens) != by_token ||
        !again_tokens.complete())
        return "the token walk does not accept its own text again";
    return "";
}

// check_lines' text for an input of 2 bytes or more: the header its byte 0 picks (`off`:
// an OFF one), then its body; 64 zero bytes follow the returned size.
inline std::string lines_text(const char* data, size_t size, bool& off, size_t& n) {
    static const char* const kProps[] = {
        "property float x\nproperty float y\nproperty float z\n",
        "property float x\nproperty float y\nproperty float z\nproperty float nx\n"
        "property float ny\nproperty float nz\nproperty float s\nproperty float t\n",
        "property float x\nproperty float y\nproperty float z\nproperty float s\n"
        "property float t\nproperty uchar red\nproperty uchar green\nproperty uchar blue\n"};
    const unsigned layout = uint8_t(data[0]) % 5, count = 1 + uint8_t(data[1]) % 16;
    std::string text;
    if (layout < 3)
        text = "ply\nformat ascii 1.0\nelement vertex " + std::to_string(count) + "\n" +
               kProps[layout] +
               "element face 1\nproperty list uchar int vertex_indices\nend_header\n";
    else
        text =
            std::string(layout == 3 ? "STOFF" : "NOFF") + "\n" + std::to_string(count) + " 1 0\n";
    text.append(data + 2, size - 2);
    n = text.size();
    text.append(64, '\0');
    off = layout >= 3;
    return text;
}

inline std::string check_lines(const char* data, size_t size) {
    // The raw input as a whole file (a '\0' and 64 bytes of padding after it).
    std::string raw(data, size);
    raw.append(64, '\0');
    for (bool off : {false, true}) {
        std::string problem = check_walks(raw, size, off);
        if (!problem.empty()) return "raw input: " + problem;
    }
    if (size < 2) return "";
    bool off = false;
    size_t n = 0;
    const std::string text = lines_text(data, size, off, n);
    if (!(off ? ascii_off_layout(std::string_view(text.data(), n))
              : ascii_ply_layout(std::string_view(text.data(), n))))
        return "its header is not taken";
    return check_walks(text, n, off);
}

// --times-file contents: parse_times, then a timeline from them (2 or more values).
inline std::string check_times(const char* data, size_t size) {
    const std::string name = "times.txt";
    std::vector<double> times;
    try {
        times = parse_times(std::string(data, size), name);
    } catch (const InputError& e) {
        return check_error(e, name);
    }
    if (times.empty()) return "parse_times returned no times";
    for (double t : times)
        if (!std::isfinite(t)) return "parse_times returned a time that is not finite";
    try {
        Timeline tl = make_timeline(times.size(), 0, times, 30);
        for (size_t k = 1; k < tl.key_times.size(); ++k)
            if (!(tl.key_times[k] > tl.key_times[k - 1])) return "key times are not increasing";
        int64_t n = tl.frame_count();
        if (n < 1 || n > 100000001) return "frame count " + std::to_string(n) + " out of bounds";
        const double slack =
            1e-6 * (1 + std::fabs(tl.key_times.front()) + std::fabs(tl.key_times.back()));
        if (!(tl.frame_time(n - 1) <= tl.key_times.back() + slack))
            return "the last frame is after the last keyframe";
    } catch (const InputError&) {
    }
    return {};
}

// The first line is a frame count (1 to 10^8, anything else reads as 61); the rest is
// given to parse_frame_range as --frames, and to parse_frame_pattern as -o.
inline std::string check_frames(const char* data, size_t size) {
    std::string_view all(data, size);
    size_t nl = all.find('\n');
    std::string_view count_text = all.substr(0, nl);
    std::string spec(nl == std::string_view::npos ? std::string_view() : all.substr(nl + 1));
    spec = spec.substr(0, spec.find('\0'));  // a command-line argument ends at a NUL
    int64_t count = 61;
    auto r = std::from_chars(count_text.data(), count_text.data() + count_text.size(), count);
    if (r.ec != std::errc() || count < 1 || count > 100000000) count = 61;

    try {
        FrameRange range = parse_frame_range(spec, count, "--frames");
        if (!(range.first >= 0 && range.first < range.last && range.last <= count))
            return "range [" + std::to_string(range.first) + ", " + std::to_string(range.last) +
                   ") outside [0, " + std::to_string(count) + ")";
    } catch (const InputError& e) {
        if (std::string_view(e.what()).substr(0, 9) != "--frames ")
            return std::string("the message does not name --frames: ") + e.what();
    }
    try {
        if (auto pattern = parse_frame_pattern(spec)) {
            if (pattern->width > 18) return "frame field width over 18";
            for (int64_t f : {int64_t(0), count - 1, int64_t(99999999)}) {
                std::string name = pattern->format(f);
                std::string digits = std::to_string(f);
                if (name.size() < pattern->prefix.size() + digits.size() + pattern->suffix.size())
                    return "a formatted name lost characters";
                if (name.compare(0, pattern->prefix.size(), pattern->prefix) != 0)
                    return "a formatted name does not start with the prefix";
            }
        }
    } catch (const InputError& e) {
        if (std::string_view(e.what()).substr(0, spec.size()) != spec)
            return std::string("the message does not start with the pattern: ") + e.what();
    }
    return {};
}

// File names as a directory gives them: natural_less must be a strict weak order, or
// std::sort on a directory listing is undefined behaviour. The input is up to three names
// separated by '\n'.
inline std::string check_names(const char* data, size_t size) {
    std::vector<std::string> names;
    std::string_view all(data, size);
    while (names.size() < 3) {
        size_t nl = all.find('\n');
        names.emplace_back(all.substr(0, nl));
        if (nl == std::string_view::npos) break;
        all.remove_prefix(nl + 1);
    }
    while (names.size() < 3) names.push_back(names.back() + "0");
    auto less = [](const std::string& a, const std::string& b) { return natural_less(a, b); };
    for (const std::string& a : names)
        if (less(a, a)) return "natural_less(a, a) is true for \"" + a + "\"";
    for (const std::string& a : names)
        for (const std::string& b : names) {
            if (less(a, b) && less(b, a)) return "natural_less is not asymmetric";
            for (const std::string& c : names) {
                if (less(a, b) && less(b, c) && !less(a, c))
                    return "natural_less is not transitive";
                // incomparability (neither is less) must be transitive too
                bool ab = !less(a, b) && !less(b, a), bc = !less(b, c) && !less(c, b);
                if (ab && bc && (less(a, c) || less(c, a)))
                    return "natural_less: equivalence is not transitive";
            }
        }
    return {};
}

}  // namespace kb::fuzz
