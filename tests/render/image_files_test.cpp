// PNG and GIF output through OIIO: round trips, channel handling, atomic writes, errors.
#include "render/image_files.h"

#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>

#include "core/error.h"
#include "render/frame_writers.h"
#include "tests/support/fixtures.h"

namespace kb {
namespace {

namespace fs = std::filesystem;

Image gradient(int w, int h) {
    Image im(w, h, 4);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            uint8_t* p = im.at(x, y);
            p[0] = uint8_t(x * 255 / (w - 1));
            p[1] = uint8_t(y * 255 / (h - 1));
            p[2] = uint8_t((x + y) & 255);
            p[3] = uint8_t(x % 3 == 0 ? 0 : 200);
        }
    return im;
}

TEST(ImageFiles, PngRoundTripsRgbaAndDropsAlphaForRgb) {
    std::string dir = test::scratch_dir("png_round_trip");
    Image im = gradient(37, 23);
    for (int level : {0, 1, 6, 9}) {
        write_png(dir + "/a.png", im, true, {level, 8});
        EXPECT_EQ(read_image(dir + "/a.png").pixels, im.pixels) << level;
    }
    write_png(dir + "/sub/dir/rgb.png", im, false, {});  // directories are created
    Image rgb = read_image(dir + "/sub/dir/rgb.png");
    ASSERT_EQ(rgb.channels, 3);
    for (int y = 0; y < im.height; ++y)
        for (int x = 0; x < im.width; ++x)
            for (int c = 0; c < 3; ++c) ASSERT_EQ(rgb.at(x, y)[c], im.at(x, y)[c]);
    // No temporary file is left beside the outputs.
    for (const auto& e : fs::recursive_directory_iterator(dir))
        if (e.is_regular_file()) {
            EXPECT_EQ(e.path().extension(), ".png") << e.path();
        }
}

TEST(ImageFiles, EncodingIsDeterministic) {
    Image im = gradient(64, 48);
    EXPECT_EQ(encode_png(im, true, {}, "x"), encode_png(im, true, {}, "x"));
    // Level 1 without filtering is bigger than the default and still exact.
    EXPECT_GT(encode_png(im, true, {1, 8}, "x").size(), encode_png(im, true, {9, 0}, "x").size());
}

TEST(ImageFiles, UnwritableTargetIsAnOutputErrorAndKeepsThePreviousFile) {
    std::string dir = test::scratch_dir("png_errors");
    test::write_file(dir + "/file", "x");
    EXPECT_THROW(write_png(dir + "/file/a.png", gradient(8, 8), true, {}), OutputError);
    write_png(dir + "/keep.png", gradient(8, 8), true, {});
    std::string before = test::read_file(dir + "/keep.png");
    fs::permissions(dir, fs::perms::owner_read | fs::perms::owner_exec);
    bool threw = false;
    try {
        write_png(dir + "/keep.png", gradient(16, 16), true, {});
    } catch (const OutputError&) {
        threw = true;
    }
    fs::permissions(dir, fs::perms::owner_all);
    if (getuid() != 0) {
        EXPECT_TRUE(threw);  // root writes anyway
    }
    if (threw) {
        EXPECT_EQ(test::read_file(dir + "/keep.png"), before);
    }
}

TEST(FrameWriters, PngWorkersWriteEveryFrameInOrderOfNames) {
    std::string dir = test::scratch_dir("png_workers");
    auto writer = make_png_writer(
        [dir](int64_t f) { return dir + "/f" + std::to_string(f) + ".png"; }, true, {}, 3);
    for (int64_t f = 5; f < 25; ++f) {
        Image im = gradient(16, 8);
        im.at(0, 0)[0] = uint8_t(f);
        writer->submit(f, std::move(im));
    }
    writer->finish();
    auto out = writer->outputs();
    ASSERT_EQ(out.size(), 20u);
    for (int64_t f = 5; f < 25; ++f) {
        EXPECT_EQ(out[size_t(f - 5)], dir + "/f" + std::to_string(f) + ".png");
        EXPECT_EQ(read_image(out[size_t(f - 5)]).at(0, 0)[0], f);
    }
    EXPECT_GT(writer->encode_seconds(), 0);
}

TEST(FrameWriters, AWorkerErrorReachesTheProducer) {
    std::string dir = test::scratch_dir("png_worker_error");
    test::write_file(dir + "/blocker", "x");
    auto writer = make_png_writer(
        [dir](int64_t f) { return f == 3 ? dir + "/blocker/x.png" : dir + "/ok.png"; }, true, {},
        2);
    bool threw = false;
    try {
        for (int64_t f = 0; f < 50; ++f) writer->submit(f, gradient(8, 8));
        writer->finish();
    } catch (const OutputError& e) {
        threw = true;
        EXPECT_NE(std::string(e.what()).find("blocker"), std::string::npos) << e.what();
    }
    EXPECT_TRUE(threw);
}

TEST(FrameWriters, GifIsOneLoopingFileWrittenOnlyWhenComplete) {
    std::string dir = test::scratch_dir("gif_writer");
    {
        auto writer = make_gif_writer(dir + "/a.gif", 25);
        for (int f = 0; f < 4; ++f) writer->submit(f, gradient(20, 10));
        EXPECT_FALSE(fs::exists(dir + "/a.gif"));
        writer->finish();
        EXPECT_EQ(writer->outputs(), std::vector<std::string>{dir + "/a.gif"});
    }
    std::string bytes = test::read_file(dir + "/a.gif");
    EXPECT_EQ(bytes.substr(0, 6), "GIF89a");
    EXPECT_NE(bytes.find("NETSCAPE2.0"), std::string::npos);
    Image first = read_image(dir + "/a.gif");
    EXPECT_EQ(first.width, 20);
    EXPECT_EQ(first.height, 10);
    {
        // Abandoned before finish(): nothing appears.
        auto writer = make_gif_writer(dir + "/b.gif", 25);
        writer->submit(0, gradient(20, 10));
    }
    EXPECT_FALSE(fs::exists(dir + "/b.gif"));
    size_t files = 0;
    for (const auto& e : fs::directory_iterator(dir)) files += e.is_regular_file();
    EXPECT_EQ(files, 1u);
}

}  // namespace
}  // namespace kb
