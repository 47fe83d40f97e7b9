// load_poses_streamed against load_poses: the same keyframes, value for value, whichever way
// a keyframe is read (a binary PLY's vertex records alone, or read_mesh), and the same
// checks.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cstring>
#include <filesystem>
#include <random>
#include <thread>

#include "core/error.h"
#include "core/thread_pool.h"
#include "io/inputs.h"
#include "samples/figure/blender_ply.h"
#include "samples/figure/figure.h"
#include "tests/support/fixtures.h"

namespace kb::test {
namespace {

namespace fs = std::filesystem;

void expect_same_keyframes(const std::vector<std::string>& paths) {
    ThreadPool pool(2);
    std::vector<std::string> w1, w2;
    PoseSet held = load_poses(paths, pool, w1);
    PoseSet streamed = load_poses_streamed(paths, pool, w2);
    ASSERT_TRUE(streamed.streamed());
    EXPECT_EQ(w1, w2);
    ASSERT_EQ(streamed.keyframe_count(), held.keyframe_count());
    ASSERT_EQ(streamed.vertex_count(), held.vertex_count());
    EXPECT_EQ(streamed.blends_colors(), held.blends_colors());
    EXPECT_EQ(streamed.face_indices, held.face_indices);
    EXPECT_EQ(streamed.uvs, held.uvs);
    EXPECT_EQ(streamed.split_sources, held.split_sources);
    std::vector<float> p(streamed.position_floats()), c(streamed.color_floats());
    for (size_t k = 0; k < held.keyframe_count(); ++k) {
        read_keyframe(streamed, k, p, c);
        ASSERT_EQ(0, std::memcmp(p.data(), held.positions[k].data(), p.size() * 4)) << k;
        if (held.blends_colors()) {
            ASSERT_EQ(0, std::memcmp(c.data(), held.colors[k].data(), c.size() * 4)) << k;
        }
    }
}

// The message of the InputError `load` (load_poses or load_poses_streamed) throws for
// `paths`, or "no error".
template <class Load>
std::string load_error(Load load, const std::vector<std::string>& paths, ThreadPool& pool) {
    try {
        std::vector<std::string> warnings;
        load(paths, pool, warnings);
    } catch (const InputError& e) {
        return e.what();
    }
    return "no error";
}

// The message of the InputError read_keyframe(set, k) throws, or "no error".
std::string keyframe_error(const PoseSet& set, size_t k) {
    std::vector<float> p(set.position_floats()), c(set.color_floats());
    try {
        read_keyframe(set, k, p, c);
    } catch (const InputError& e) {
        return e.what();
    }
    return "no error";
}

// Keyframe k of `held` (positions, colours, faces) with its first face turned around.
Mesh with_first_face_turned(const PoseSet& held, size_t k) {
    Mesh m;
    m.positions.assign(held.positions[k].begin(), held.positions[k].end());
    if (held.blends_colors()) m.colors.assign(held.colors[k].begin(), held.colors[k].end());
    m.face_offsets = held.face_offsets;
    m.face_indices = held.face_indices;
    std::reverse(m.face_indices.begin(), m.face_indices.begin() + 3);
    return m;
}

std::vector<std::string> figure_files(const std::string& dir, int keys, bool colors) {
    FigureOptions o;
    o.keyframes = keys;
    o.target_vertices = 900;
    o.colors = colors;
    std::vector<std::string> paths;
    std::vector<Mesh> poses = make_figure_poses(o);
    for (size_t k = 0; k < poses.size(); ++k) {
        paths.push_back(dir + "/p" + std::to_string(k) + ".ply");
        write_blender_ply(paths.back(), poses[k]);
    }
    return paths;
}

TEST(PoseStream, BlenderPlyKeyframesEqualTheHeldOnes) {
    expect_same_keyframes(figure_files(scratch_dir("stream_blender"), 6, true));
    expect_same_keyframes(figure_files(scratch_dir("stream_blender_nc"), 4, false));
}

// A pose of another layout among Blender's (test_ply: int indices, uchar RGBA) is read by
// read_mesh, the others by their vertex records: the same values either way.
TEST(PoseStream, MixedLayoutsEqualTheHeldOnes) {
    const std::string dir = scratch_dir("stream_mixed");
    std::vector<std::string> paths = figure_files(dir, 5, true);
    ThreadPool pool(1);
    std::vector<std::string> w;
    PoseSet held = load_poses(paths, pool, w);
    Mesh three;
    three.positions.assign(held.positions[3].begin(), held.positions[3].end());
    three.colors.assign(held.colors[3].begin(), held.colors[3].end());
    three.face_offsets = held.face_offsets;
    three.face_indices = held.face_indices;
    write_test_ply(paths[3], three);
    expect_same_keyframes(paths);
}

// MeshLab's per-corner UVs split vertices; the split copies follow each keyframe.
TEST(PoseStream, SplitVerticesFollowEveryKeyframe) {
    const std::string dir = scratch_dir("stream_split");
    std::vector<std::string> paths;
    for (int k = 0; k < 4; ++k) {
        // Two triangles sharing an edge whose corners carry different UVs: vertices 1 and 2
        // split. Binary little-endian, float xyz, a per-corner texcoord list.
        std::string body;
        auto put = [&body](const void* p, size_t n) {
            body.append(static_cast<const char*>(p), n);
        };
        for (int v = 0; v < 4; ++v) {
            float xyz[3] = {float(v & 1), float(v >> 1), 0.1f * float(k * v)};
            put(xyz, sizeof xyz);
        }
        const int tris[2][3] = {{0, 1, 2}, {2, 1, 3}};
        for (int t = 0; t < 2; ++t) {
            unsigned char three = 3, six = 6;
            put(&three, 1);
            put(tris[t], sizeof tris[t]);
            put(&six, 1);
            float uv[6];
            for (int i = 0; i < 6; ++i) uv[i] = 0.5f * float(t) + 0.1f * float(i);
            put(uv, sizeof uv);
        }
        std::string header =
            "ply\nformat binary_little_endian 1.0\nelement vertex 4\nproperty float x\n"
            "property float y\nproperty float z\nelement face 2\n"
            "property list uchar int vertex_indices\nproperty list uchar float texcoord\n"
            "end_header\n";
        paths.push_back(dir + "/s" + std::to_string(k) + ".ply");
        write_file(paths.back(), header + body);
    }
    expect_same_keyframes(paths);
}

// Errors are load_poses' errors, for the first differing pose in order.
TEST(PoseStream, TheFirstDifferingPoseInOrderIsTheError) {
    const std::string dir = scratch_dir("stream_errors");
    std::vector<std::string> paths = figure_files(dir, 6, true);
    ThreadPool pool(2);
    std::vector<std::string> w;
    PoseSet held = load_poses(paths, pool, w);
    Mesh other;
    other.positions.assign(held.positions[0].begin(), held.positions[0].end());
    other.positions.resize(other.positions.size() - 3);  // one vertex fewer
    other.face_offsets = {0, 3};
    other.face_indices = {0, 1, 2};
    write_test_ply(paths[4], other);
    write_test_ply(paths[2], other);
    auto message = [&](auto load) { return load_error(load, paths, pool); };
    const std::string a = message(load_poses), b = message(load_poses_streamed);
    EXPECT_EQ(a, b);
    EXPECT_NE(b.find(paths[2] + ": vertex count"), std::string::npos) << b;
}

// A keyframe file rewritten after the load in another layout is read whole and compared
// with pose 0 again (read again from its file, since binary PLY poses keep no copy of the
// faces): the same topology gives its values, another one is an error naming both files.
TEST(PoseStream, AKeyframeRewrittenAfterTheLoadIsComparedWithPoseZeroAgain) {
    const std::string dir = scratch_dir("stream_rewritten");
    std::vector<std::string> paths = figure_files(dir, 5, true);
    ThreadPool pool(2);
    std::vector<std::string> w;
    PoseSet held = load_poses(paths, pool, w);
    PoseSet streamed = load_poses_streamed(paths, pool, w);
    Mesh same;  // keyframe 3's values in test_ply's layout (int indices, uchar colours)
    same.positions.assign(held.positions[3].begin(), held.positions[3].end());
    same.colors.assign(held.colors[3].begin(), held.colors[3].end());
    same.face_offsets = held.face_offsets;
    same.face_indices = held.face_indices;
    write_test_ply(paths[3], same);
    Mesh other = same;  // and keyframe 2 with its last face turned around
    std::reverse(other.face_indices.end() - 3, other.face_indices.end());
    write_test_ply(paths[2], other);
    std::vector<float> p(streamed.position_floats()), c(streamed.color_floats());
    read_keyframe(streamed, 3, p, c);
    EXPECT_EQ(0, std::memcmp(p.data(), held.positions[3].data(), p.size() * 4));
    const std::string m = keyframe_error(streamed, 2);
    EXPECT_EQ(m.rfind(paths[2] + ": ", 0), 0u) << m;
    EXPECT_NE(m.find("from " + paths[0]), std::string::npos) << m;
    read_keyframe(streamed, 4, p, c);  // untouched: its vertex records, as before
    EXPECT_EQ(0, std::memcmp(p.data(), held.positions[4].data(), p.size() * 4));
    // Keyframe 1 rewritten by the same exporter (header and size as before) with a face
    // turned around: its faces are compared again as it is read, and it is the error.
    write_blender_ply(paths[1], with_first_face_turned(held, 1));
    const std::string turned = keyframe_error(streamed, 1);
    EXPECT_EQ(turned.rfind(paths[1] + ": face 0", 0), 0u) << turned;
}

// Colours read from text keyframes as the reader reads them: each colour's first property
// of either name, integers over their type's maximum, reals clamped to [0, 1], no alpha
// opaque; the others on the line skipped.
TEST(PoseStream, TextColoursAreReadAsTheReaderReadsThem) {
    const std::string dir = scratch_dir("stream_text_colours");
    for (const bool alpha : {false, true}) {
        std::vector<std::string> paths;
        for (int k = 0; k < 4; ++k) {
            std::string text =
                "ply\nformat ascii 1.0\nelement vertex 40\nproperty float x\n"
                "property float y\nproperty float z\nproperty ushort diffuse_red\n"
                "property uchar red\nproperty float green\nproperty char blue\n" +
                std::string(alpha ? "property double alpha\n" : "") +
                "property float nx\nelement face 19\n"
                "property list uchar int vertex_indices\nend_header\n";
            char line[160];
            for (int i = 0; i < 40; ++i) {
                const std::string a = alpha ? std::to_string(0.03 * (i - k)) + " " : "";
                std::snprintf(line, sizeof line, "%d %.4f %g %d %d %.3f %d %s0.5\n", i % 20,
                              0.25 * k + 0.01 * i, i < 20 ? 0.0 : 1.0, (i * 977 + k * 131) % 65536,
                              (i * 7) % 256, -0.5 + 0.05 * (i + k), (i * 13 + k) % 256 - 128,
                              a.c_str());
                text += line;
            }
            for (int i = 0; i < 19; ++i)
                text += "4 " + std::to_string(i) + " " + std::to_string(i + 1) + " " +
                        std::to_string(i + 21) + " " + std::to_string(i + 20) + "\n";
            paths.push_back(dir + "/c" + std::to_string(alpha) + std::to_string(k) + ".ply");
            write_file(paths.back(), text);
        }
        expect_same_keyframes(paths);
        ThreadPool pool(2);
        std::vector<std::string> w;
        PoseSet streamed = load_poses_streamed(paths, pool, w);
        EXPECT_TRUE(streamed.blends_colors());
        EXPECT_EQ(streamed.streamed_checked_whole, 0u);
    }
}

// A text keyframe rewritten after the load (so not as it was checked) has every line
// checked again as it is read: new values are the file's values, as read_mesh reads them,
// and it goes to its reader, whose error names it, when a value is not one the reader
// takes, anywhere on a line, or its lines or tail are not pose 0's any more.
TEST(PoseStream, ATextKeyframeRewrittenAfterTheLoadIsReadAsItsReaderReadsIt) {
    const std::string dir = scratch_dir("stream_text_rewritten");
    const int n = 300;
    auto write = [&](const std::string& path, int k, const std::string& odd = {}, int at = -1,
                     const std::string& faces_end = {}) {
        std::string body;
        char line[160];
        for (int i = 0; i < n; ++i) {
            std::snprintf(line, sizeof line, "%.6f %.6f %.6f %.6f %.6f\n", 0.01 * i + 0.1 * k,
                          0.5 - 0.002 * i * k, 1e-3 * i, (i % 15) / 15.0, (i / 15) / 20.0);
            body += i == at ? odd : line;
        }
        for (int i = 0; i + 16 < n; i += 2) {
            std::snprintf(line, sizeof line, "4 %d %d %d %d\n", i, i + 1, i + 16, i + 15);
            body += line;
        }
        write_file(path, "ply\nformat ascii 1.0\nelement vertex " + std::to_string(n) +
                             "\nproperty float x\nproperty float y\nproperty float z\n"
                             "property float s\nproperty float t\nelement face " +
                             std::to_string((n - 16 + 1) / 2) +
                             "\nproperty list uchar int vertex_indices\nend_header\n" + body +
                             faces_end);
    };
    std::vector<std::string> paths;
    for (int k = 0; k < 4; ++k) {
        paths.push_back(dir + "/t" + std::to_string(k) + ".ply");
        write(paths.back(), k);
    }
    ThreadPool pool(2);
    std::vector<std::string> w;
    PoseSet streamed = load_poses_streamed(paths, pool, w);
    ASSERT_EQ(streamed.streamed_checked_whole, 0u);
    std::vector<float> p(streamed.position_floats()), c(streamed.color_floats());
    auto expect_read_as_loaded = [&](const std::string& what) {
        std::vector<std::string> w2;
        PoseSet held = load_poses({paths[0], paths[2]}, pool, w2);
        read_keyframe(streamed, 2, p, c);
        EXPECT_EQ(0, std::memcmp(p.data(), held.positions[1].data(), p.size() * 4)) << what;
    };
    auto expect_error = [&](const std::string& what, const std::string& error) {
        const std::string m = keyframe_error(streamed, 2);
        EXPECT_EQ(m.rfind(paths[2] + ": ", 0), 0u) << what << ": " << m;
        EXPECT_NE(m.find(error), std::string::npos) << what << ": " << m;
    };
    write(paths[2], 7);  // other positions, every line as long as before or not
    expect_read_as_loaded("new positions");
    write(paths[2], 2, "-0.5 +2 3e-2 0.466667 0.150000\n", 52);  // other spellings
    expect_read_as_loaded("other number text");
    write(paths[2], 2, "0.52 1e39 0.052 0.466667 0.150000\n", 52);
    expect_error("y beyond float", "does not fit float");
    write(paths[2], 2, "0.52 nan 0.052 0.466667 0.150000\n", 52);
    expect_error("y not finite", "finite");
    write(paths[2], 2, "0.52 0.4\n", 52);
    expect_error("z missing", "the line ends");
    // Past x y z too: the file changed since the check, so its lines are checked again.
    write(paths[2], 2, "0.52 0.4 0.052 0.466667\n", 52);
    expect_error("t missing", "the line ends");
    write(paths[2], 2, "0.52 0.4 0.052 nan 0.150000\n", 52);
    expect_error("s not finite", "finite");
    write(paths[2], 2, "0.52 0.4 0.052 0.466667 0.150000 7\n", 52);
    expect_error("a value more", "after the last property");
    write(paths[2], 2);  // a face turned around: the tail as long as before
    {
        std::string text = read_file(paths[2]);
        const size_t face = text.find("\n4 0 1 16 15\n");
        ASSERT_NE(face, std::string::npos);
        text.replace(face, 13, "\n4 15 16 1 0\n");
        write_file(paths[2], text);
    }
    expect_error("a face turned", "face 0");
    write(paths[2], 2, {}, -1, "3 0 1 2\n");  // a longer tail: a face more than declared
    expect_error("a longer tail", "after the last element");
    write(paths[2], 2, "0.52 0.4 0.05 0.466667 0.150000\n0.53 0.4 0.05 0.5 0.25\n", 52);
    expect_error("a line more", "face 0");
    write(paths[2], 2);
    read_keyframe(streamed, 3, p, c);  // untouched
    std::vector<std::string> w3;
    PoseSet held = load_poses(paths, pool, w3);
    EXPECT_EQ(0, std::memcmp(p.data(), held.positions[3].data(), p.size() * 4));
}

// Poses untouched for a while before the load are read later without their faces compared
// again when their file's stamp (inode, size, modification and change times) is as it was
// at the check; a pose rewritten since, even with its modification time put back, has a new
// change time, so its faces are compared and it is the error.
TEST(PoseStream, ASettledPoseRewrittenAfterTheLoadIsStillCaught) {
    const std::string dir = scratch_dir("stream_settled");
    std::vector<std::string> binary = figure_files(dir, 4, false), text;
    for (size_t k = 0; k < binary.size(); ++k) {
        text.push_back(dir + "/t" + std::to_string(k) + ".ply");
        std::string body;
        for (int i = 0; i < 60; ++i)
            body += std::to_string(0.01 * i + 0.1 * double(k)) + " 0.5 " + std::to_string(i / 10) +
                    "\n";
        for (int i = 0; i + 11 < 60; i += 2)
            body += "4 " + std::to_string(i) + " " + std::to_string(i + 1) + " " +
                    std::to_string(i + 11) + " " + std::to_string(i + 10) + "\n";
        write_file(text.back(),
                   "ply\nformat ascii 1.0\nelement vertex 60\nproperty float x\n"
                   "property float y\nproperty float z\nelement face 25\n"
                   "property list uchar int vertex_indices\nend_header\n" +
                       body);
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(2100));  // settled
    ThreadPool pool(2);
    for (const std::vector<std::string>* paths : {&binary, &text}) {
        std::vector<std::string> w;
        PoseSet held = load_poses(*paths, pool, w);
        PoseSet streamed = load_poses_streamed(*paths, pool, w);
        ASSERT_EQ(streamed.streamed_checked_whole, 0u);
        std::vector<float> p(streamed.position_floats()), c(streamed.color_floats());
        for (size_t k = 0; k < paths->size(); ++k) {
            read_keyframe(streamed, k, p, c);
            EXPECT_EQ(0, std::memcmp(p.data(), held.positions[k].data(), p.size() * 4)) << k;
        }
        // Pose 2's first face turned around, same length, its modification time put back.
        const std::string& path = (*paths)[2];
        const auto mtime = fs::last_write_time(path);
        std::string bytes = read_file(path);
        // Binary: the low bytes of its first two uint indices (x y z nx ny nz records before
        // them); text: "4 0 1 11 10" becomes "4 1 0 11 10".
        const bool is_binary = paths == &binary;
        const size_t face = is_binary
                                ? bytes.find("end_header\n") + 11 + 24 * held.vertex_count() + 1
                                : bytes.find("\n4 0 1 11 10\n") + 3;
        std::swap(bytes[face], bytes[face + (is_binary ? 4 : 2)]);
        write_file(path, bytes);
        fs::last_write_time(path, mtime);
        const std::string m = keyframe_error(streamed, 2);
        EXPECT_EQ(m.rfind(path + ": face 0", 0), 0u) << m;
        read_keyframe(streamed, 3, p, c);
        EXPECT_EQ(0, std::memcmp(p.data(), held.positions[3].data(), p.size() * 4));
    }
}

// A whole sequence re-exported with other faces during a bake, pose 0 included: the
// keyframe read next is not pose 0's as loaded, and pose 0's file is not the one loaded
// either, which is the error (it would otherwise compare equal to the new keyframe).
TEST(PoseStream, ASequenceRewrittenDuringABakeIsCaught) {
    const std::string dir = scratch_dir("stream_all_rewritten");
    std::vector<std::string> paths = figure_files(dir, 4, true);
    ThreadPool pool(2);
    std::vector<std::string> w;
    PoseSet held = load_poses(paths, pool, w);
    PoseSet streamed = load_poses_streamed(paths, pool, w);
    for (size_t k = 0; k < paths.size(); ++k)
        write_blender_ply(paths[k], with_first_face_turned(held, k));
    const std::string m = keyframe_error(streamed, 2);
    EXPECT_EQ(m.rfind(paths[0] + ": changed since the bake began", 0), 0u) << m;
}

// Texture coordinates are compared chunk by chunk as the vertex records are read (4 MiB at
// a time): a pose whose UVs differ only past the first chunk is still the error, naming the
// vertex, and equal ones load with pose 0's UVs.
TEST(PoseStream, TextureCoordinatesAreComparedPastTheFirstChunk) {
    const std::string dir = scratch_dir("stream_uv_chunks");
    const int n = 230000;  // x y z s t: 20-byte records, 209 715 to a chunk
    const int late = 220000;
    auto write = [&](const std::string& path, float z, bool shift) {
        std::string body;
        body.reserve(size_t(n) * 20 + size_t(n - 2) * 13);
        auto put = [&](const void* v, size_t bytes) {
            body.append(static_cast<const char*>(v), bytes);
        };
        for (int i = 0; i < n; ++i) {
            float v[5] = {float(i % 480), float(i / 480), z * float(i % 7), float(i % 480) / 480,
                          float(i / 480) / 480 + (shift && i == late ? 0.125f : 0.0f)};
            put(v, sizeof v);
        }
        for (int i = 0; i + 2 < n; i += 3) {
            unsigned char c = 3;
            int f[3] = {i, i + 1, i + 2};
            put(&c, 1);
            put(f, sizeof f);
        }
        write_file(path, "ply\nformat binary_little_endian 1.0\nelement vertex " +
                             std::to_string(n) +
                             "\nproperty float x\nproperty float y\nproperty float z\n"
                             "property float s\nproperty float t\nelement face " +
                             std::to_string(n / 3) +
                             "\nproperty list uchar int vertex_indices\nend_header\n" + body);
    };
    std::vector<std::string> paths;
    for (int k = 0; k < 4; ++k) {
        paths.push_back(dir + "/uv_" + std::to_string(k) + ".ply");
        write(paths.back(), 0.1f * float(k + 1), false);
    }
    ThreadPool pool(2);
    std::vector<std::string> w;
    PoseSet streamed = load_poses_streamed(paths, pool, w);
    ASSERT_EQ(streamed.uvs.size(), size_t(2 * n));
    EXPECT_EQ(streamed.uvs[2 * late + 1], float(late / 480) / 480);
    EXPECT_EQ(streamed.streamed_checked_whole, 0u);  // each checked by its bytes, every chunk
    write(paths[2], 0.3f, true);
    try {
        load_poses_streamed(paths, pool, w);
        ADD_FAILURE() << "no error";
    } catch (const InputError& e) {
        const std::string m = e.what();
        EXPECT_EQ(m.rfind(paths[2] + ": ", 0), 0u) << m;
        EXPECT_NE(m.find("texture coordinates of vertex " + std::to_string(late)),
                  std::string::npos)
            << m;
    }
}

// ASCII PLY poses (x y z s t and uchar colours) are checked line by line against pose 0's
// text: the same keyframes as load_poses, and each difference load_poses' error for it.
TEST(PoseStream, AsciiPlyPosesAreCheckedAsLoadPosesChecksThem) {
    const std::string dir = scratch_dir("stream_ascii");
    const int n = 400;
    auto write = [&](const std::string& path, int k, const std::string& odd = {}, int at = -1) {
        std::string body;
        char line[160];
        for (int i = 0; i < n; ++i) {
            std::snprintf(line, sizeof line, "%g %.7f -%g %.6f %g %d %d %d\r\n", 0.01 * i + 0.1 * k,
                          0.5 + 0.001 * i * k, 1e-5 * i, (i % 20) / 20.0, (i / 20) / 20.0, i % 256,
                          (3 * i) % 256, 255);
            body += i == at ? odd : line;
        }
        for (int i = 0; i + 21 < n; i += 2) {
            std::snprintf(line, sizeof line, "4 %d %d %d %d\r\n", i, i + 1, i + 21, i + 20);
            body += line;
        }
        write_file(path, "ply\r\nformat ascii 1.0\r\nelement vertex " + std::to_string(n) +
                             "\r\nproperty float x\r\nproperty float y\r\nproperty float z\r\n"
                             "property float s\r\nproperty float t\r\nproperty uchar red\r\n"
                             "property uchar green\r\nproperty uchar blue\r\nelement face " +
                             std::to_string((n - 21 + 1) / 2) +
                             "\r\nproperty list uchar int vertex_indices\r\nend_header\r\n" + body);
    };
    std::vector<std::string> paths;
    for (int k = 0; k < 6; ++k) {
        paths.push_back(dir + "/a" + std::to_string(k) + ".ply");
        write(paths.back(), k);
    }
    expect_same_keyframes(paths);

    ThreadPool pool(2);
    auto message = [&](auto load) { return load_error(load, paths, pool); };
    // Each line replaces vertex 77's of pose 4: some load (the same values in other text),
    // the others are errors, load_poses' own.
    const struct {
        const char* line;
        const char* error;  // in the message; null: loads
    } cases[] = {
        {"0.77 0.5 -0.00077 0.850000 0.15 77 231 255\r\n", nullptr},
        {"0.77 0.5 -0.00077 0.85 0.15 77 231 255\r\n", nullptr},  // UV text differs, not value
        {"0.77 0.5 -0.00077 0.850000 0.15 77 231 +255\r\n", nullptr},
        {"0.77 0.5 -0.00077 0.850000 0.25 77 231 255\r\n", "texture coordinates of vertex 77"},
        {"0.77 nan -0.00077 0.850000 0.15 77 231 255\r\n", "finite"},
        {"0.77 1e39 -0.00077 0.850000 0.15 77 231 255\r\n", "does not fit float"},
        {"0.77 0.5 -0.00077 0.850000 0.15 77 231 256\r\n", "does not fit"},
        {"0.77 0.5 -0.00077 0.850000 0.15 77 231\r\n", "the line ends"},
        {"0.77 0.5 -0.00077 0.850000 0.15 77 231 255 9\r\n", "after the last property"},
    };
    for (const auto& c : cases) {
        write(paths[4], 4, c.line, 77);
        const std::string held = message(load_poses), streamed = message(load_poses_streamed);
        EXPECT_EQ(held, streamed) << c.line;
        if (c.error) {
            EXPECT_EQ(streamed.rfind(paths[4] + ": ", 0), 0u) << streamed;
            EXPECT_NE(streamed.find(c.error), std::string::npos) << c.line << streamed;
        } else {
            EXPECT_EQ(streamed, "no error") << c.line;
        }
    }
    // A face turned around in a late pose, and one cut short.
    write(paths[4], 4);
    std::string text = read_file(paths[5]);
    const size_t last = text.rfind("4 ");
    write_file(paths[5], text.substr(0, last) + "4 358 359 379 378\r\n");
    EXPECT_EQ(message(load_poses), message(load_poses_streamed));
    EXPECT_NE(message(load_poses_streamed).find(paths[5] + ": face 189 differs"), std::string::npos)
        << message(load_poses_streamed);
    write_file(paths[5], text.substr(0, last));
    EXPECT_EQ(message(load_poses), message(load_poses_streamed));
    EXPECT_NE(message(load_poses_streamed).find("truncated"), std::string::npos)
        << message(load_poses_streamed);
}

// Random edits of an ASCII pose (bytes changed, inserted, removed): the streamed check and
// load_poses agree on every one, error or not, message for message.
// Three poses as text (`extension` picks the reader), pose 1 edited at random 400 times:
// load_poses_streamed's verdict and message are load_poses' each time. Unedited, the check
// compares the text rather than parsing it (no pose read whole).
void expect_edits_give_load_poses_verdict(const std::string& name, const std::string& text,
                                          const std::string& body_after) {
    const std::string dir = scratch_dir(name);
    const std::string ext = name.substr(name.rfind('_') + 1);
    std::vector<std::string> paths = {dir + "/p0." + ext, dir + "/p1." + ext, dir + "/p2." + ext};
    for (const std::string& path : paths) write_file(path, text);
    ThreadPool pool(2);
    {
        std::vector<std::string> warnings;
        EXPECT_EQ(load_poses_streamed(paths, pool, warnings).streamed_checked_whole, 0u) << name;
        expect_same_keyframes(paths);
    }
    std::mt19937 rng(5);
    const std::string alphabet = " \t\r\n0123456789.-+eE#xn";
    int errors = 0;
    for (int n = 0; n < 400; ++n) {
        std::string edited = text;
        const size_t body = edited.find(body_after) + body_after.size();
        for (int e = 0, edits = 1 + int(rng() % 3); e < edits; ++e) {
            const size_t at = body + rng() % (edited.size() - body);
            const char c = alphabet[rng() % alphabet.size()];
            switch (rng() % 3) {
                case 0:
                    edited[at] = c;
                    break;
                case 1:
                    edited.insert(edited.begin() + long(at), c);
                    break;
                default:
                    edited.erase(at, 1);
                    break;
            }
        }
        // Pose 1 edited, or every fourth time pose 0 (whose lines are taken while it is
        // parsed): the others as they were.
        const size_t which = n % 4 == 3 ? 0 : 1;
        write_file(paths[which], edited);
        write_file(paths[1 - which], text);
        const std::string held = load_error(load_poses, paths, pool);
        EXPECT_EQ(held, load_error(load_poses_streamed, paths, pool)) << name << "\n" << edited;
        errors += held != "no error";
        if (::testing::Test::HasFailure()) return;
    }
    EXPECT_GT(errors, 100) << name;  // the edits reach both verdicts
    EXPECT_LT(errors, 390) << name;
}

// A text pose is read a 256 KiB chunk at a time: edits around the chunk boundaries, late
// texture coordinates and late faces get load_poses' verdict, and the unedited poses are
// compared, not parsed, and decoded to load_poses' keyframes.
TEST(PoseStream, AsciiPosesAreCheckedAcrossChunks) {
    const std::string dir = scratch_dir("stream_ascii_chunks");
    const int n = 60000;  // 3.6 MB in all
    std::string text = "ply\nformat ascii 1.0\nelement vertex " + std::to_string(n) +
                       "\nproperty float x\nproperty float y\nproperty float z\n"
                       "property float s\nproperty float t\nelement face " +
                       std::to_string(n / 2 - 1) +
                       "\nproperty list uchar uint vertex_indices\nend_header\n";
    char line[160];
    for (int i = 0; i < n; ++i) {
        std::snprintf(line, sizeof line, "%.6f %.6f %.6f %.6f %.6f\n", 0.001 * i, -0.5 + 1e-5 * i,
                      (i % 97) * 0.01, (i % 200) / 200.0, (i / 200) / 300.0);
        text += line;
    }
    const size_t faces_at = text.size();
    for (int i = 0; i + 3 < n; i += 2) {
        std::snprintf(line, sizeof line, "4 %d %d %d %d\n", i, i + 1, i + 3, i + 2);
        text += line;
    }
    ASSERT_GT(text.size(), size_t(3) << 20);
    std::vector<std::string> paths = {dir + "/p0.ply", dir + "/p1.ply", dir + "/p2.ply"};
    for (const std::string& path : paths) write_file(path, text);
    ThreadPool pool(2);
    {
        std::vector<std::string> warnings;
        EXPECT_EQ(load_poses_streamed(paths, pool, warnings).streamed_checked_whole, 0u);
        expect_same_keyframes(paths);  // the text decoder's keyframes, chunk after chunk
    }
    auto verdicts = [&](const std::string& edited, const char* what) {
        // Pose 1 edited, or every fourth time pose 0 (whose lines are taken while it is
        // parsed): the others as they were.
        const size_t which = n % 4 == 3 ? 0 : 1;
        write_file(paths[which], edited);
        write_file(paths[1 - which], text);
        const std::string held = load_error(load_poses, paths, pool);
        EXPECT_EQ(held, load_error(load_poses_streamed, paths, pool)) << what;
        return held;
    };
    // A byte changed on each side of the ends of the check's first three reads (each 256 KiB
    // from the start of the line the previous one cut), to another digit, a letter and a blank.
    size_t read_from = 0;
    for (int boundary = 0; boundary < 3; ++boundary) {
        const size_t read_end = read_from + (size_t(1) << 18);
        for (long delta = -3; delta <= 3; ++delta) {
            const size_t at = read_end + size_t(delta);
            for (char c : {'7', 'x', ' '}) {
                std::string edited = text;
                if (edited[at] == '\n') continue;
                edited[at] = edited[at] == c ? '3' : c;
                verdicts(edited, "edit near a chunk boundary");
            }
        }
        read_from = text.rfind('\n', read_end - 1) + 1;
    }
    // A late vertex's t changed, a late face turned, a line removed: each load_poses' error.
    {
        std::string edited = text;
        const size_t last = edited.rfind('\n', faces_at - 2);  // the last vertex line
        edited[faces_at - 3] = edited[faces_at - 3] == '1' ? '2' : '1';
        EXPECT_NE(verdicts(edited, "late UV").find("texture coordinates of vertex"),
                  std::string::npos);
        edited = text;
        edited.erase(last + 1, faces_at - last - 1);  // the last vertex line goes
        EXPECT_NE(verdicts(edited, "a line fewer"), "no error");
        edited = text;
        const size_t face = edited.rfind("4 ");
        edited.replace(face, std::string::npos, "4 1 0 2 3\n");
        EXPECT_NE(verdicts(edited, "late face").find("differs"), std::string::npos);
    }
}

TEST(PoseStream, AsciiEditsGiveLoadPosesVerdict) {
    // Colours (integers, range-checked): token by token.
    std::string text =
        "ply\nformat ascii 1.0\nelement vertex 12\nproperty float x\n"
        "property float y\nproperty float z\nproperty float s\nproperty float t\n"
        "property uchar red\nproperty uchar green\nproperty uchar blue\n"
        "element face 5\nproperty list uchar int vertex_indices\nend_header\n";
    for (int i = 0; i < 12; ++i)
        text += std::to_string(0.25 * i) + " -" + std::to_string(i % 3) + " 1e-3 0." +
                std::to_string(i) + " 0.5 " + std::to_string(20 * i) + " 7 255\n";
    const std::string faces = "3 0 1 2\n4 1 2 3 4\n3 5 6 7\n3 8 9 10\n3 9 10 11\n";
    expect_edits_give_load_poses_verdict("stream_edits_ply", text + faces, "end_header\n");

    // Blender's layout (floats, UVs last): in 64-byte blocks. 40 vertices, so that lines
    // cross blocks.
    std::string blender =
        "ply\nformat ascii 1.0\ncomment Created by Blender\nelement vertex 40\n"
        "property float x\nproperty float y\nproperty float z\nproperty float nx\n"
        "property float ny\nproperty float nz\nproperty float s\nproperty float t\n"
        "element face 5\nproperty list uchar uint vertex_indices\nend_header\n";
    std::string lines;
    char line[200];
    for (int i = 0; i < 40; ++i) {
        std::snprintf(line, sizeof line, "%.6f %.6f %.6f %.6f %.6f %.6f %.6f %.6f\n", 0.1 * i,
                      -0.37 * i, 1.5 - 0.02 * i, 0.6, -0.8, 0.0, (i % 7) / 7.0, (i / 7) / 7.0);
        lines += line;
    }
    expect_edits_give_load_poses_verdict("stream_edits_blender_ply", blender + lines + faces,
                                         "end_header\n");

    // STOFF: x y z s t, the same way.
    std::string off = "STOFF\n40 5 0\n";
    for (int i = 0; i < 40; ++i) {
        std::snprintf(line, sizeof line, "%g %g %.7g %.6f %.6f\n", 0.1 * i, -0.37 * i, 1e-6 * i,
                      (i % 7) / 7.0, (i / 7) / 7.0);
        off += line;
    }
    expect_edits_give_load_poses_verdict("stream_edits_off", off + faces, "40 5 0\n");
}

}  // namespace
}  // namespace kb::test
