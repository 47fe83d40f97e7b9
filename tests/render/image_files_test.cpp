// PNG and GIF output through OIIO: round trips, channel handling, atomic writes, errors.
#include "render/image_files.h"

#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <numeric>
#include <stdexcept>

#include "core/error.h"
#include "render/frame_encoders.h"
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

// The delay of every frame, from the Graphic Control Extensions, reading the GIF block by
// block (a byte search could match inside the image data).
std::vector<int> gif_delays(const std::string& gif) {
    auto byte = [&](size_t i) {
        if (i >= gif.size()) throw std::runtime_error("truncated GIF");
        return uint8_t(gif[i]);
    };
    auto table = [](uint8_t flags) { return (flags & 0x80) ? size_t(3) << ((flags & 7) + 1) : 0; };
    auto sub_blocks = [&](size_t i) {
        while (byte(i) != 0) i += 1 + byte(i);
        return i + 1;
    };
    if (gif.compare(0, 6, "GIF89a") != 0) throw std::runtime_error("no GIF89a header");
    size_t i = 13 + table(byte(10));
    std::vector<int> delays;
    int controls = 0, images = 0;
    for (;;) {
        uint8_t block = byte(i++);
        if (block == 0x3B) break;
        if (block == 0x21) {
            uint8_t label = byte(i++);
            if (label == 0xF9) {
                if (byte(i) != 4) throw std::runtime_error("graphic control size");
                delays.push_back(byte(i + 2) | byte(i + 3) << 8);
                ++controls;
            }
            i = sub_blocks(i);
        } else if (block == 0x2C) {
            ++images;
            i += 9 + table(byte(i + 8));
            i = sub_blocks(i + 1);  // after the LZW minimum code size
        } else {
            throw std::runtime_error("unknown GIF block " + std::to_string(block));
        }
    }
    if (controls != images) throw std::runtime_error("frames without a graphic control");
    if (i != gif.size()) throw std::runtime_error("bytes after the trailer");
    return delays;
}

// `frames` frames of a moving gradient through the GIF encoder at `fps`; its delays.
std::vector<int> write_gif(const std::string& path, int frames, double fps,
                           std::vector<std::string>* warnings = nullptr) {
    auto writer = make_gif_encoder(path, fps);
    for (int f = 0; f < frames; ++f) {
        Image im = gradient(12, 8);
        im.at(f % 12, 0)[0] = uint8_t(f);
        writer->submit(f, std::move(im));
    }
    writer->finish();
    if (warnings) *warnings = writer->warnings();
    return gif_delays(test::read_file(path));
}

int64_t due_cs(int64_t frame, double fps) {
    return std::llround(double(frame) * 100 / fps);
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
    auto writer = make_png_encoder(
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
    auto writer = make_png_encoder(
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
        auto writer = make_gif_encoder(dir + "/a.gif", 25);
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
        auto writer = make_gif_encoder(dir + "/b.gif", 25);
        writer->submit(0, gradient(20, 10));
    }
    EXPECT_FALSE(fs::exists(dir + "/b.gif"));
    size_t files = 0;
    for (const auto& e : fs::directory_iterator(dir)) files += e.is_regular_file();
    EXPECT_EQ(files, 1u);
}

TEST(FrameWriters, GifDelaysCarryTheRoundingSoTheDurationIsRight) {
    std::string dir = test::scratch_dir("gif_delays");
    for (double fps : {30.0, 24.0, 25.0, 29.97, 10.0, 50.0, 12.5, 1.0 / 3}) {
        for (int frames : {1, 2, 7, 61}) {
            SCOPED_TRACE(testing::Message() << fps << " fps, " << frames << " frames");
            std::vector<std::string> warnings{"not set"};
            std::vector<int> delays = write_gif(dir + "/a.gif", frames, fps, &warnings);
            ASSERT_EQ(delays.size(), size_t(frames));  // every frame, none dropped
            int sum = 0;
            for (int i = 0; i < frames; ++i) {
                EXPECT_EQ(delays[i], due_cs(i + 1, fps) - due_cs(i, fps)) << "frame " << i;
                EXPECT_GE(delays[i], 2) << "frame " << i;
                sum += delays[i];
            }
            EXPECT_EQ(sum, due_cs(frames, fps));
            EXPECT_TRUE(warnings.empty()) << warnings.front();
        }
    }
    // The cases: 30 fps alternates 3, 4, 3 (not 3 throughout: 1.83 s for 2 s).
    EXPECT_EQ(write_gif(dir + "/b.gif", 6, 30), (std::vector<int>{3, 4, 3, 3, 4, 3}));
    std::vector<int> d30 = write_gif(dir + "/c.gif", 61, 30);
    EXPECT_EQ(std::accumulate(d30.begin(), d30.end(), 0), 203);  // 61 frames at 30 fps
    std::vector<int> d24 = write_gif(dir + "/d.gif", 49, 24);
    EXPECT_EQ(std::accumulate(d24.begin(), d24.end(), 0), 204);
    EXPECT_EQ(write_gif(dir + "/e.gif", 4, 25), (std::vector<int>{4, 4, 4, 4}));
    EXPECT_EQ(write_gif(dir + "/f.gif", 3, 10), (std::vector<int>{10, 10, 10}));
    // 29.97 fps: 3.3367 cs a frame, 61 frames 2.035 s.
    std::vector<int> d2997 = write_gif(dir + "/g.gif", 61, 29.97);
    EXPECT_EQ(std::accumulate(d2997.begin(), d2997.end(), 0), 204);
    // Still one looping, readable file.
    std::string bytes = test::read_file(dir + "/a.gif");
    EXPECT_NE(bytes.find("NETSCAPE2.0"), std::string::npos);
    EXPECT_EQ(read_image(dir + "/a.gif").width, 12);
}

TEST(FrameWriters, GifAbove50FpsDropsFramesAndKeepsTheDuration) {
    std::string dir = test::scratch_dir("gif_fast");
    // 2 s at 60 fps: 1 frame in 6 dropped, all delays 2 cs (50 a second), still 2 s.
    std::vector<std::string> warnings;
    std::vector<int> delays = write_gif(dir + "/a.gif", 120, 60, &warnings);
    EXPECT_EQ(delays, std::vector<int>(100, 2));
    ASSERT_EQ(warnings.size(), 1u);
    EXPECT_EQ(warnings[0], dir +
                               "/a.gif: GIF cannot show 60 fps (browsers play delays under "
                               "2/100 s as 1/10 s): wrote 100 of the 120 frames, about 50 a "
                               "second, so that the animation still lasts 2.00 s; render PNG "
                               "frames to keep every frame");
    for (double fps : {60.0, 59.94, 75.0, 100.0, 120.0, 144.0, 240.0, 1000.0}) {
        for (int frames : {2, 3, 7, 121, 500}) {
            SCOPED_TRACE(testing::Message() << fps << " fps, " << frames << " frames");
            delays = write_gif(dir + "/b.gif", frames, fps, &warnings);
            int64_t sum = 0;
            for (int d : delays) {
                EXPECT_GE(d, 2);
                EXPECT_LE(d, 3);  // no frame held on longer than it has to
                sum += d;
            }
            EXPECT_EQ(sum, std::max<int64_t>(due_cs(frames, fps), 2));
            EXPECT_LT(delays.size(), size_t(frames));
            ASSERT_EQ(warnings.size(), 1u);
            EXPECT_NE(warnings[0].find("wrote " + std::to_string(delays.size()) + " of the " +
                                       std::to_string(frames) + " frames"),
                      std::string::npos)
                << warnings[0];
        }
    }
    // One frame: nothing to drop, shown 2 cs, no warning.
    EXPECT_EQ(write_gif(dir + "/c.gif", 1, 60, &warnings), std::vector<int>{2});
    EXPECT_TRUE(warnings.empty());
    // 2 frames at 60 fps last 3 cs: the second is due 1 cs before the end, so the first
    // stays on for all 3.
    EXPECT_EQ(write_gif(dir + "/d.gif", 2, 60, &warnings), std::vector<int>{3});
}

TEST(FrameWriters, GifNeedsAFrameRateAboveZero) {
    std::string dir = test::scratch_dir("gif_bad_fps");
    EXPECT_THROW(make_gif_encoder(dir + "/a.gif", 0), OutputError);
    EXPECT_THROW(make_gif_encoder(dir + "/a.gif", -30), OutputError);
    EXPECT_THROW(make_gif_encoder(dir + "/a.gif", std::nan("")), OutputError);
}

}  // namespace
}  // namespace kb
