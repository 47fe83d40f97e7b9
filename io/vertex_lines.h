#pragma once
// Internal to io/: the vertex lines of an ASCII PLY or OFF checked without building a mesh,
// what the topology check (io/pose_stream.cpp) reads of every pose but pose 0. A line is
// accepted only when the reader (io/ply_reader.cpp, io/off_reader.cpp) reads every value on
// it (finite, in range, the declared count), or, for a pose whose values are never used
// (Check::tokens), when the reader takes it as one vertex record; anything else is left to
// the reader (the pose is then read whole).
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace kb {

// A text pose whose check can go line by line: its header, then the vertex lines, one
// vertex each, then everything from the first face line to the end (the tail). An ASCII PLY
// ("format ascii 1.0", the vertex element first with scalar properties only, then the face
// element) or an ASCII OFF without colours (the keyword, the counts, x y z [nx ny nz] [s t]).
struct VertexLines {
    struct Prop {
        bool real;  // float or double; else an integer type in [lo, hi]
        int64_t lo, hi;
        bool uv;  // a texture coordinate
    };
    std::string header;  // through the newline after end_header, or after the OFF counts
    uint64_t vertex_count = 0;
    std::vector<Prop> props;
    int xyz[3] = {-1, -1, -1};        // the properties the reader takes for x, y and z
    int color[4] = {-1, -1, -1, -1};  // and for red, green, blue and alpha (PLY), or -1
    // Every property a float or double and the texture coordinates, if any, the last ones
    // on the line: its lines are classified 64 bytes at a time (take_vertex_lines).
    bool blockwise = false;
};

// The property names io/ply_reader.cpp takes for texture coordinates.
bool is_ply_uv_name(const std::string& name);

// The layout of the ASCII PLY or OFF `file`, or nothing when it is not such a file.
std::optional<VertexLines> ascii_ply_layout(std::string_view file);
std::optional<VertexLines> ascii_off_layout(std::string_view file);

// The texture coordinate text of the vertex lines, collected (pose 0's), compared with
// pose 0's as it comes, or ignored. Which text depends on the layout: with `blockwise`, each line
// from its first texture coordinate through its '\n'; else each texture coordinate token and a
// blank. The poses compared have pose 0's header, so the same layout.
class UvText {
public:
    static UvText collect(std::string& into) { return UvText(&into, nullptr); }
    static UvText compare(const std::string& with) { return UvText(nullptr, &with); }
    static UvText ignore() { return UvText(nullptr, nullptr); }
    // Takes the bytes [from, from + n); false when they are not the reference's next ones.
    bool take(const char* from, size_t n) {
        if (out_) {
            out_->append(from, n);
            return true;
        }
        if (!ref_) return true;
        if (n > ref_->size() - at_) return false;
        // A line's few bytes, compared 8 at a time inline (a call to memcmp costs more).
        const char* r = ref_->data() + at_;
        auto differ = [](const char* a, const char* b) {
            uint64_t x, y;
            std::memcpy(&x, a, 8);
            std::memcpy(&y, b, 8);
            return x != y;
        };
        if (n >= 8) {
            for (size_t i = 0; i + 8 < n; i += 8)
                if (differ(from + i, r + i)) return false;
            if (differ(from + n - 8, r + n - 8)) return false;  // the last 8, overlapping
        } else {
            for (size_t i = 0; i < n; ++i)
                if (from[i] != r[i]) return false;
        }
        at_ += n;
        return true;
    }
    // Takes a token and the blank after it.
    bool take_token(const char* from, size_t n) {
        if (out_) {
            out_->append(from, n);
            *out_ += ' ';
            return true;
        }
        if (!ref_) return true;
        if (!take(from, n) || at_ == ref_->size() || (*ref_)[at_] != ' ') return false;
        ++at_;
        return true;
    }
    // True when every reference byte was taken (always when collecting).
    bool complete() const { return !ref_ || at_ == ref_->size(); }

private:
    UvText(std::string* out, const std::string* ref) : out_(out), ref_(ref) {}
    std::string* out_;
    const std::string* ref_;
    size_t at_ = 0;
};

// Walks ply.vertex_count vertex lines from p: each exactly the properties' plain numbers
// (blanks between, a '\r' before the '\n' allowed; with Check::tokens, as many tokens),
// the texture coordinates handed to `uv`.
// Returns where the tail starts, or null when a line is not so, `uv` says no or the text
// ends first. The text must be readable for 64 bytes past `end`, and hold a '\0' at `end`.
// `blocks`: the classifier for a blockwise layout (with Check::tokens, any layout), the fastest
// this CPU has (AVX-512, AVX2) unless the tests ask for another one (AVX2 at most, or the
// baseline SSE2).
// `check`: Check::values takes a line only when the reader reads every value on it;
// Check::tokens, for a pose whose values are never used, when the reader takes it as one
// vertex record (the declared number of tokens), whatever its values (what a line must be
// for the reader to reach the faces where pose 0's are): a line with a byte the reader
// splits on that the blocks do not ('\v', '\f'), another control byte, a '#' (an OFF
// comment) or a '\r' before its end goes a token at a time, by values. The texture
// coordinate text is compared either way.
enum class Blocks { fastest, avx2, sse2 };
enum class Check { values, tokens };
const char* take_vertex_lines(const char* p, const char* end, const VertexLines& ply, UvText& uv,
                              Blocks blocks = Blocks::fastest, Check check = Check::values);

// The same walk over part of a file: at most `count` lines, none whose '\n' is past `end`
// (just after a '\n', 64 readable bytes after it; the byte before p a '\n'). Returns where
// it stopped and sets `taken`, or null when a line is not so or `uv` says no. Called again
// from there with the next part, it goes on as if the text were whole.
const char* take_vertex_lines(const char* p, const char* end, uint64_t count,
                              const VertexLines& ply, UvText& uv, uint64_t& taken,
                              Blocks blocks = Blocks::fastest, Check check = Check::values);

// The same walk a token at a time, for any layout: what take_vertex_lines falls back to
// for a line its blocks do not settle, and its reference in the tests.
const char* take_vertex_lines_by_token(const char* p, const VertexLines& ply, UvText& uv);

// How many lines the last take_vertex_lines call on this thread took a token at a time.
uint64_t vertex_lines_by_token();

}  // namespace kb
