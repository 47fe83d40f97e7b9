#pragma once
// Internal to io/: PLY's scalar types, one table for the reader (io/ply_reader.cpp) and the
// checks that lay a header out without it (io/pose_stream.cpp, io/vertex_lines.cpp).
#include <cstddef>
#include <cstdint>
#include <string_view>

namespace kb::ply {

enum class Type : uint8_t { i8, u8, i16, u16, i32, u32, f32, f64 };

inline size_t type_size(Type t) {
    static const size_t sizes[] = {1, 1, 2, 2, 4, 4, 4, 8};
    return sizes[size_t(t)];
}
inline bool is_integer(Type t) {
    return t != Type::f32 && t != Type::f64;
}
inline const char* type_name(Type t) {
    static const char* names[] = {"char", "uchar", "short", "ushort",
                                  "int",  "uint",  "float", "double"};
    return names[size_t(t)];
}
// An integer type's range (0 for the real types).
inline int64_t type_min(Type t) {
    static const int64_t mins[] = {INT8_MIN, 0, INT16_MIN, 0, INT32_MIN, 0, 0, 0};
    return mins[size_t(t)];
}
inline int64_t type_max(Type t) {
    static const int64_t maxs[] = {INT8_MAX,  UINT8_MAX,  INT16_MAX, UINT16_MAX,
                                   INT32_MAX, UINT32_MAX, 0,         0};
    return maxs[size_t(t)];
}
// The type a header names, in either spelling ("uchar" or "uint8"); false for another word.
inline bool parse_type(std::string_view s, Type& t) {
    static const struct {
        const char* name;
        Type type;
    } table[] = {{"char", Type::i8},    {"int8", Type::i8},     {"uchar", Type::u8},
                 {"uint8", Type::u8},   {"short", Type::i16},   {"int16", Type::i16},
                 {"ushort", Type::u16}, {"uint16", Type::u16},  {"int", Type::i32},
                 {"int32", Type::i32},  {"uint", Type::u32},    {"uint32", Type::u32},
                 {"float", Type::f32},  {"float32", Type::f32}, {"double", Type::f64},
                 {"float64", Type::f64}};
    for (const auto& e : table)
        if (s == e.name) {
            t = e.type;
            return true;
        }
    return false;
}

}  // namespace kb::ply
