#pragma once
// How an error message shows a token it found in a file or an argument.
#include <string>
#include <string_view>

namespace kb {

// Quoted, at most 32 characters (then "..."), bytes that are not printable ASCII (and " \)
// as \xNN: a file may hold anything, and a message stays one short line.
inline std::string quoted(std::string_view token) {
    static const char hex[] = "0123456789abcdef";
    std::string s = "\"";
    size_t n = 0;
    for (char ch : token) {
        if (++n > 32) {
            s += "...";
            break;
        }
        auto c = static_cast<unsigned char>(ch);
        if (c >= 0x20 && c < 0x7f && c != '"' && c != '\\') {
            s += ch;
        } else {
            s += "\\x";
            s += hex[c >> 4];
            s += hex[c & 15];
        }
    }
    return s + "\"";
}

}  // namespace kb
