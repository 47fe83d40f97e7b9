// Several materials and converted textures through the renderer plugin: a quad pair of two
// materials renders each quad with its own texture; TGA, BMP and EXR textures reach a .glb as
// PNG (decoded back and compared pixel for pixel), their headers checked before decoding.
#include <OpenImageIO/imageio.h>
#include <gtest/gtest.h>
#include <tiny_gltf.h>

#include <cmath>
#include <cstring>
#include <filesystem>

#include "io/texture_file.h"
#include "render/image_files.h"
#include "render/texture_convert.h"
#include "tests/support/fixtures.h"

namespace kb {
namespace {

namespace fs = std::filesystem;
using test::run_keybake;

// Two unit quads facing +z, A at x 0..1 (material Red, red.png) and B at x 2..3 (Blue,
// blue.png), one pose.
std::string write_quad_pair(const std::string& d) {
    fs::create_directories(d);
    test::write_test_png(d + "/red.png", 2, 2, {255, 0, 0, 255, 0, 0, 255, 0, 0, 255, 0, 0});
    test::write_test_png(d + "/blue.png", 2, 2, {0, 0, 255, 0, 0, 255, 0, 0, 255, 0, 0, 255});
    test::write_file(d + "/pair.mtl",
                     "newmtl Red\nKd 1 1 1\nmap_Kd red.png\nnewmtl Blue\nKd 1 1 1\n"
                     "map_Kd blue.png\n");
    test::write_file(d + "/pair.obj",
                     "mtllib pair.mtl\nv 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 2 0 0\nv 3 0 0\n"
                     "v 3 1 0\nv 2 1 0\nvt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\nusemtl Red\n"
                     "f 1/1 2/2 3/3 4/4\nusemtl Blue\nf 5/1 6/2 7/3 8/4\n");
    return d;
}

TEST(MaterialsRender, EachMaterialIsDrawnWithItsOwnTexture) {
    std::string d = write_quad_pair(test::scratch_dir("render_materials"));
    auto r = run_keybake({"render", d + "/pair.obj", "-o", d + "/out/p.png", "--width", "300",
                          "--height", "150", "--elevation", "0", "--samples", "1", "--background",
                          "transparent", "-q"});
    ASSERT_EQ(r.code, 0) << r.err;
    Image im = read_image(d + "/out/p.png");
    int x0 = im.width, x1 = -1, y0 = im.height, y1 = -1;
    for (int y = 0; y < im.height; ++y)
        for (int x = 0; x < im.width; ++x)
            if (im.at(x, y)[3] == 255)
                x0 = std::min(x0, x), x1 = std::max(x1, x), y0 = std::min(y0, y),
                y1 = std::max(y1, y);
    ASSERT_GT(x1 - x0, 100);
    // The pair spans x 0..3: A's centre at 1/6 of the width, B's at 5/6, the gap at 1/2.
    const int ym = (y0 + y1) / 2;
    const uint8_t* a = im.at(x0 + (x1 - x0) / 6, ym);
    const uint8_t* b = im.at(x0 + 5 * (x1 - x0) / 6, ym);
    // Each quad its texture's colour, lit (the specular highlight adds a little white).
    EXPECT_GT(int(a[0]), 3 * int(a[1]) + 40) << int(a[0]) << " " << int(a[1]);
    EXPECT_GT(int(a[0]), 3 * int(a[2]) + 40) << int(a[2]);  // red
    EXPECT_GT(int(b[2]), 3 * int(b[0]) + 40) << int(b[2]) << " " << int(b[0]);
    EXPECT_GT(int(b[2]), 3 * int(b[1]) + 40) << int(b[1]);  // blue
    EXPECT_EQ(im.at((x0 + x1) / 2, ym)[3], 0);              // the gap between them
    // --no-texture: both plain clay (grey).
    r = run_keybake({"render", d + "/pair.obj", "-o", d + "/out/plain.png", "--width", "300",
                     "--height", "150", "--elevation", "0", "--samples", "1", "--background",
                     "transparent", "--no-texture", "-q"});
    ASSERT_EQ(r.code, 0) << r.err;
    Image plain = read_image(d + "/out/plain.png");
    const uint8_t* c = plain.at(x0 + (x1 - x0) / 6, ym);
    EXPECT_LT(std::abs(int(c[0]) - int(c[2])), 40);
}

// 2 x 2 pixels, top row first: red, green / blue, yellow.
const uint8_t kRgb[12] = {255, 0, 0, 0, 255, 0, 0, 0, 255, 255, 255, 0};

// An uncompressed 24-bit TGA, top-left origin; `width` may claim more than the pixels.
void write_tga(const std::string& path, uint16_t width = 2, uint16_t height = 2) {
    std::string b(18, '\0');
    b[2] = 2;  // uncompressed true colour
    std::memcpy(&b[12], &width, 2);
    std::memcpy(&b[14], &height, 2);
    b[16] = 24;
    b[17] = 0x20;  // top-left origin
    for (int i = 0; i < 4; ++i)
        b += {char(kRgb[3 * i + 2]), char(kRgb[3 * i + 1]), char(kRgb[3 * i])};  // BGR
    test::write_file(path, b);
}

// A 24-bit BMP, rows bottom first, padded to 4 bytes.
void write_bmp(const std::string& path) {
    const uint32_t row = 8, pixels = 2 * row, size = 54 + pixels;
    std::string b(54, '\0');
    b[0] = 'B', b[1] = 'M';
    auto put32 = [&](size_t at, uint32_t v) { std::memcpy(&b[at], &v, 4); };
    put32(2, size);
    put32(10, 54);
    put32(14, 40);
    put32(18, 2);
    put32(22, 2);
    b[26] = 1;
    b[28] = 24;
    put32(34, pixels);
    for (int y = 1; y >= 0; --y) {
        for (int x = 0; x < 2; ++x) {
            const uint8_t* p = kRgb + 3 * (2 * y + x);
            b += {char(p[2]), char(p[1]), char(p[0])};
        }
        b += std::string(2, '\0');
    }
    test::write_file(path, b);
}

// The .glb's image 0: its MIME type and its pixels, decoded.
Image glb_image(const std::string& glb, std::string& mime) {
    tinygltf::TinyGLTF loader;
    tinygltf::Model model;
    std::string err, warn;
    loader.SetImageLoader([](tinygltf::Image*, const int, std::string*, std::string*, int, int,
                             const unsigned char*, int, void*) { return true; },
                          nullptr);
    if (!loader.LoadBinaryFromFile(&model, &err, &warn, glb)) throw std::runtime_error(err);
    if (model.images.size() != 1) throw std::runtime_error("not one image");
    mime = model.images[0].mimeType;
    const auto& v = model.bufferViews.at(size_t(model.images[0].bufferView));
    const auto& data = model.buffers.at(0).data;
    const std::string png(data.begin() + long(v.byteOffset),
                          data.begin() + long(v.byteOffset + v.byteLength));
    const std::string file = glb + ".image.png";
    test::write_file(file, png);
    return read_image(file);
}

void expect_pixels(const Image& im, int tolerance = 0) {
    ASSERT_EQ(im.width, 2);
    ASSERT_EQ(im.height, 2);
    ASSERT_GE(im.channels, 3);
    for (int i = 0; i < 4; ++i)
        for (int c = 0; c < 3; ++c)
            EXPECT_NEAR(int(im.pixels[size_t(i * im.channels + c)]), int(kRgb[3 * i + c]),
                        tolerance)
                << "pixel " << i << " channel " << c;
}

TEST(TextureConversion, TgaAndBmpReachTheGlbAsPng) {
    std::string d = test::write_textured_quad_poses(test::scratch_dir("texture_convert"));
    write_tga(d + "/skin.tga");
    write_bmp(d + "/skin.bmp");
    for (const char* name : {"skin.tga", "skin.bmp"}) {
        SCOPED_TRACE(name);
        const std::string out = d + "/out/" + std::string(name) + ".glb";
        auto r = run_keybake({"bake", d, "-o", out, "--texture", d + "/" + name, "-q"});
        ASSERT_EQ(r.code, 0) << r.err;
        std::string mime;
        Image im = glb_image(out, mime);
        EXPECT_EQ(mime, "image/png");
        expect_pixels(im);
        // .gltf: the converted PNG beside it.
        const std::string gltf = d + "/out/" + std::string(name) + ".gltf";
        r = run_keybake({"bake", d, "-o", gltf, "--texture", d + "/" + name, "-q"});
        ASSERT_EQ(r.code, 0) << r.err;
        expect_pixels(read_image(
            (fs::path(gltf).parent_path() / (fs::path(gltf).stem().string() + "_basecolor.png"))
                .string()));
    }
    // A TGA the poses name (a MeshLab TextureFile) is converted too, no warning.
    std::string pose = test::read_file(d + "/quad_0.ply");
    for (int k = 0; k < 3; ++k) {
        const std::string p = d + "/quad_" + std::to_string(k) + ".ply";
        std::string text = test::read_file(p);
        text.replace(text.find("quad.png"), 8, "skin.tga");
        test::write_file(p, text);
    }
    auto r = run_keybake({"bake", d, "-o", d + "/out/named.glb"});
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_EQ(r.err.find("Warning"), std::string::npos) << r.err;
    std::string mime;
    expect_pixels(glb_image(d + "/out/named.glb", mime));
}

// An EXR holds linear light: encoded to sRGB on the way into the PNG.
TEST(TextureConversion, LinearExrIsEncodedToSrgb) {
    std::string d = test::scratch_dir("texture_exr");
    const std::string path = d + "/lin.exr";
    {
        auto out = OIIO::ImageOutput::create(path);
        if (!out) GTEST_SKIP() << "OpenImageIO writes no EXR here";
        OIIO::ImageSpec spec(2, 1, 3, OIIO::TypeDesc::FLOAT);
        ASSERT_TRUE(out->open(path, spec));
        const float px[6] = {0.2f, 0.5f, 1.0f, 0.0f, 0.0031308f, 2.0f};
        ASSERT_TRUE(out->write_image(OIIO::TypeDesc::FLOAT, px));
        ASSERT_TRUE(out->close());
    }
    std::string png, problem;
    ASSERT_TRUE(convert_texture_to_png(path, png, problem)) << problem;
    test::write_file(d + "/lin.png", png);
    Image im = read_image(d + "/lin.png");
    ASSERT_EQ(im.channels, 3);
    const int want[6] = {124, 188, 255, 0, 10, 255};  // sRGB(x) * 255, clamped
    for (int i = 0; i < 6; ++i) EXPECT_NEAR(int(im.pixels[size_t(i)]), want[i], 1) << i;
}

// The header's size is refused before any pixel is decoded, and what cannot be read is one
// line naming the file: exit 2 with --texture, a warning when the poses name it.
TEST(TextureConversion, HostileTexturesAreRefusedBeforeDecoding) {
    std::string d = test::write_textured_quad_poses(test::scratch_dir("texture_hostile"));
    write_tga(d + "/huge.tga", 20000, 1);  // claims 20000 pixels, holds 4
    auto r = run_keybake({"bake", d, "-o", d + "/out/a.glb", "--texture", d + "/huge.tga"});
    EXPECT_EQ(r.code, 2);
    EXPECT_EQ(r.err, "Error: --texture " + d +
                         "/huge.tga: 20000 x 1 pixels, outside the 1 to 16384 x 16384 keybake "
                         "accepts\n");
    EXPECT_FALSE(fs::exists(d + "/out"));
    test::write_file(d + "/junk.tga", "not an image at all");
    r = run_keybake({"bake", d, "-o", d + "/out/a.glb", "--texture", d + "/junk.tga"});
    EXPECT_EQ(r.code, 2);
    EXPECT_EQ(r.err.rfind("Error: --texture " + d +
                              "/junk.tga: not a PNG or JPEG file, and "
                              "OpenImageIO cannot read it",
                          0),
              0u)
        << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1);
    fs::rename(d + "/junk.tga", d + "/quad.png");  // named by the poses: a warning
    r = run_keybake({"bake", d, "-o", d + "/out/a.glb"});
    EXPECT_EQ(r.code, 0) << r.err;
    EXPECT_NE(r.err.find("Warning: " + d + "/quad.png: "), std::string::npos) << r.err;
}

// In a process without the plugin's converter (io/ alone), such a texture is a problem that
// says what converting it needs.
TEST(TextureConversion, WithoutTheConverterTheProblemSaysWhy) {
    std::string d = test::scratch_dir("texture_no_converter");
    write_tga(d + "/skin.tga");
    set_texture_converter(nullptr);
    std::string problem;
    EXPECT_FALSE(read_gltf_texture(d + "/skin.tga", problem));
    EXPECT_EQ(problem, d + "/skin.tga: not a PNG or JPEG file, and converting it to PNG for glTF "
                           "needs the renderer plugin keybake-render.so (OpenImageIO), which this "
                           "keybake does not have");
    // With one, the PNG it returns, its size read from the header.
    set_texture_converter([](const std::string& path, std::string& png, std::string& why) {
        return convert_texture_to_png(path, png, why);
    });
    std::optional<TextureFile> t = read_gltf_texture(d + "/skin.tga", problem);
    ASSERT_TRUE(t) << problem;
    EXPECT_EQ(t->mime, "image/png");
    EXPECT_EQ(t->width, 2u);
    EXPECT_EQ(t->height, 2u);
    set_texture_converter(nullptr);
}

}  // namespace
}  // namespace kb
