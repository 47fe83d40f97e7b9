// io/gltf_glb.cpp and AtomicFile::insert_front: a large binary chunk stays where it was
// streamed and the header goes in front of it, giving the bytes the copying path gives.
#include <gtest/gtest.h>
#include <tiny_gltf.h>

#include <cstdint>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include "core/bake.h"
#include "core/thread_pool.h"
#include "core/timeline.h"
#include "io/atomic_file.h"
#include "io/gltf_buffer.h"
#include "io/gltf_glb.h"
#include "io/gltf_writer.h"
#include "tests/support/fixtures.h"

namespace kb {
namespace {

namespace fs = std::filesystem;

uint32_t u32_at(const std::string& bytes, size_t at) {
    uint32_t v;
    std::memcpy(&v, bytes.data() + at, 4);
    return v;
}

bool temporaries_left(const std::string& dir) {
    for (const auto& e : fs::directory_iterator(dir))
        if (e.path().filename().string().find(".kbtmp-") != std::string::npos) return true;
    return false;
}

TEST(AtomicFile, InsertFrontPutsWholeBlocksBeforeWhatWasWritten) {
    const std::string dir = test::scratch_dir("insert_front");
    std::string body(3 << 20, '\0');
    for (size_t i = 0; i < body.size(); ++i) body[i] = char(i * 7 + i / 4096);
    const std::string head(8192, 'h');
    AtomicFile f(dir + "/a.bin");
    f.write(body);
    if (!f.insert_front(head)) GTEST_SKIP() << "this filesystem cannot insert blocks";
    f.commit();
    EXPECT_EQ(test::read_file(dir + "/a.bin"), head + body);
    EXPECT_FALSE(temporaries_left(dir));
}

// Buffer 0 of `size` bytes streamed to `bin`, then the .glb at `path`.
void glb_of(const std::string& path, AtomicFile& bin, size_t size, const std::string& json) {
    gltf::Buffers buffers;
    buffers.stream_to(bin);
    buffers.add_view(size, 0, 0, [size](gltf::ViewOut& out) {
        std::string block(1 << 16, '\0');
        for (size_t at = 0; at < size; at += block.size()) {
            for (size_t i = 0; i < block.size(); ++i) block[i] = char((at + i) * 31 >> 5);
            out.write(block.data(), std::min(block.size(), size - at));
        }
    });
    buffers.finish();
    gltf::write_glb(path, json, buffers, bin);
}

TEST(Glb, ALargeChunkInPlaceIsByteForByteTheCopiedOne) {
    const std::string dir = test::scratch_dir("glb_in_place");
    const std::string json = R"({"asset":{"version":"2.0"}})";
    const size_t size = (size_t(9) << 20) + 12;
    {
        AtomicFile bin(dir + "/in_place.glb");  // the .glb's own temporary
        glb_of(dir + "/in_place.glb", bin, size, json);
    }
    {
        AtomicFile bin(dir + "/scratch.bin");  // another file: copied behind the JSON
        glb_of(dir + "/copied.glb", bin, size, json);
    }
    EXPECT_FALSE(fs::exists(dir + "/scratch.bin"));
    EXPECT_FALSE(temporaries_left(dir));
    const std::string a = test::read_file(dir + "/in_place.glb");
    const std::string b = test::read_file(dir + "/copied.glb");
    ASSERT_EQ(a.size(), b.size());
    EXPECT_TRUE(a == b);
    // Header, then the JSON padded with spaces so that the chunk starts on a 4096-byte block.
    const uint32_t json_length = u32_at(a, 12);
    EXPECT_EQ(u32_at(a, 0), 0x46546C67u);
    EXPECT_EQ(u32_at(a, 8), a.size());
    EXPECT_EQ((20 + json_length + 8) % 4096, 0u);
    EXPECT_EQ(a.substr(20, json.size()), json);
    EXPECT_EQ(a.find_first_not_of(' ', 20 + json.size()), 20 + json_length);
    EXPECT_EQ(u32_at(a, 20 + json_length), size);
    EXPECT_EQ(a.size(), 20 + json_length + 8 + size);
}

TEST(Glb, ASmallChunkIsPaddedToFourBytesOnly) {
    const std::string dir = test::scratch_dir("glb_small");
    const std::string json = R"({"asset":{"version":"2.0"}})";  // 27 bytes: one space
    AtomicFile bin(dir + "/small.glb");
    glb_of(dir + "/small.glb", bin, 1000, json);
    const std::string a = test::read_file(dir + "/small.glb");
    EXPECT_EQ(u32_at(a, 12), 28u);
    EXPECT_EQ(a.size(), 20 + 28 + 8 + 1000);
}

// A real bake whose chunk is over 8 MiB: the file written in place loads, with its targets.
TEST(Glb, ABakeWrittenInPlaceLoads) {
    const size_t m = 400000;  // positions and normals alone: 9.6 MB
    PoseSet poses = test::random_pose_set(3, m, false);
    const std::string path = test::scratch_dir("glb_bake") + "/anim.glb";
    Timeline tl = make_timeline(3, 0, {}, 10);
    ThreadPool pool(2);
    auto backend = make_cpu_backend(poses, pool);
    auto sink = make_gltf_writer(path, GltfOptions{}, nullptr, &pool);
    bake(BakeContext{poses, tl, Scheme::bezier2, {0, tl.frame_count()}}, *backend, *sink);
    const std::string bytes = test::read_file(path);
    EXPECT_EQ((20 + u32_at(bytes, 12) + 8) % 4096, 0u) << "the large-chunk layout";
    tinygltf::TinyGLTF loader;
    tinygltf::Model model;
    std::string err, warn;
    ASSERT_TRUE(loader.LoadBinaryFromFile(&model, &err, &warn, path)) << err;
    ASSERT_EQ(model.meshes.size(), 1u);
    EXPECT_EQ(model.meshes[0].primitives[0].targets.size(), 2u);
    EXPECT_EQ(model.accessors[size_t(model.meshes[0].primitives[0].attributes["POSITION"])].count,
              m);
}

}  // namespace
}  // namespace kb
