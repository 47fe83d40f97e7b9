// Replays what the fuzzers found (tests/fuzz/regressions/<target>/*) and the generated seed
// corpus (tests/fuzz/seed_corpus.h) through the fuzz targets' own checks, in the normal
// test build: a finding that comes back fails here without clang or libFuzzer. Seeds meant
// to be valid must load, and the others must be refused with an InputError.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <vector>

#include "core/error.h"
#include "io/mesh_reader.h"
#include "tests/fuzz/fuzz_checks.h"
#include "tests/fuzz/seed_corpus.h"
#include "tests/support/fixtures.h"

namespace kb {
namespace {

namespace fs = std::filesystem;

using Check = std::string (*)(const char*, size_t);

struct Target {
    const char* name;
    Check check;
};
const Target kTargets[] = {{"ply", fuzz::check_ply},     {"off", fuzz::check_off},
                           {"times", fuzz::check_times}, {"frames", fuzz::check_frames},
                           {"names", fuzz::check_names}, {"lines", fuzz::check_lines}};

TEST(FuzzRegressions, EverySavedFindingIsHandled) {
    size_t replayed = 0;
    for (const Target& t : kTargets) {
        fs::path dir = fs::path(KEYBAKE_SOURCE_DIR) / "tests/fuzz/regressions" / t.name;
        if (!fs::is_directory(dir)) continue;
        for (const auto& e : fs::directory_iterator(dir)) {
            if (!e.is_regular_file() || e.path().filename() == "README.md") continue;
            std::string bytes = test::read_file(e.path().string());
            std::string problem;
            try {
                problem = t.check(bytes.data(), bytes.size());
            } catch (const std::exception& ex) {
                problem = std::string("exception escaped: ") + ex.what();
            }
            EXPECT_EQ(problem, "") << e.path();
            ++replayed;
        }
    }
    EXPECT_GT(replayed, 0u) << "no regression inputs found under " KEYBAKE_SOURCE_DIR
                               "/tests/fuzz/regressions";
}

void expect_seeds(const std::vector<fuzz::Seed>& seeds, Check check,
                  Mesh (*parse)(const char*, size_t, const std::string&)) {
    ASSERT_FALSE(seeds.empty());
    for (const fuzz::Seed& s : seeds) {
        EXPECT_EQ(check(s.bytes.data(), s.bytes.size()), "") << s.name;
        if (!parse) continue;
        std::string error;
        try {
            Mesh m = parse(s.bytes.data(), s.bytes.size(), s.name);
            if (s.valid) {
                EXPECT_EQ(m.vertex_count(), 5u) << s.name;
                bool faces = s.name.find("point_cloud") == std::string::npos &&
                             s.name.find("zero_faces") == std::string::npos;
                EXPECT_EQ(m.face_count(), faces ? 5u : 0u) << s.name;
                if (m.vertex_count() == 5) {
                    EXPECT_EQ(m.positions[12], 0.0f) << s.name;
                    EXPECT_EQ(m.positions[13], 1.5f) << s.name;
                }
                if (faces && m.face_count() == 5) {
                    EXPECT_EQ(m.face_offsets, (std::vector<uint32_t>{0, 4, 7, 10, 13, 16}))
                        << s.name;
                }
            }
        } catch (const InputError& e) {
            error = e.what();
        }
        if (s.valid)
            EXPECT_EQ(error, "") << s.name << " is meant to be valid";
        else
            EXPECT_NE(error, "") << s.name << " is meant to be refused";
    }
}

TEST(FuzzSeeds, EveryPlyHeaderFormLoadsAndEveryBadOneIsRefused) {
    auto seeds = fuzz::ply_seeds();
    EXPECT_GT(seeds.size(), 100u);
    expect_seeds(seeds, fuzz::check_ply, parse_ply);
    // Texture coordinates, where declared, are read (docs/appearance.md).
    size_t textured = 0;
    for (const fuzz::Seed& s : seeds) {
        if (s.name.find("_tex_") == std::string::npos) continue;
        Mesh m = parse_ply(s.bytes.data(), s.bytes.size(), s.name);
        ASSERT_EQ(m.uvs.size(), 2 * m.vertex_count()) << s.name;
        EXPECT_EQ(m.uvs[2 * 3], 0.75f) << s.name;
        textured += 1;
    }
    EXPECT_EQ(textured, 12u);
    // Colours, where declared, are read.
    for (const fuzz::Seed& s : seeds) {
        if (s.name.find("_color_") == std::string::npos) continue;
        Mesh m = parse_ply(s.bytes.data(), s.bytes.size(), s.name);
        ASSERT_TRUE(m.has_colors()) << s.name;
        EXPECT_NEAR(m.colors[4 * 4 + 1], (30 * 4 + 50) / 255.0f, 1e-3f) << s.name;
    }
}

TEST(FuzzSeeds, EveryOffFormLoadsAndEveryBadOneIsRefused) {
    expect_seeds(fuzz::off_seeds(), fuzz::check_off, parse_off);
}

// The vertex-line seeds pass check_lines and are vertex lines the token walk takes.
TEST(FuzzSeeds, LinesSeedsAreTakenLines) {
    expect_seeds(fuzz::lines_seeds(), fuzz::check_lines, nullptr);
    for (const fuzz::Seed& s : fuzz::lines_seeds()) {
        bool off = false;
        size_t n = 0;
        const std::string text = fuzz::lines_text(s.bytes.data(), s.bytes.size(), off, n);
        std::optional<VertexLines> lines = off ? ascii_off_layout(std::string_view(text.data(), n))
                                               : ascii_ply_layout(std::string_view(text.data(), n));
        ASSERT_TRUE(lines) << s.name;
        std::string uvs;
        UvText uv = UvText::collect(uvs);
        EXPECT_NE(take_vertex_lines_by_token(text.data() + lines->header.size(), *lines, uv),
                  nullptr)
            << s.name;
    }
}

TEST(FuzzSeeds, TimesAndFramesSeedsAreHandled) {
    expect_seeds(fuzz::times_seeds(), fuzz::check_times, nullptr);
    expect_seeds(fuzz::frames_seeds(), fuzz::check_frames, nullptr);
    for (const fuzz::Seed& s : fuzz::times_seeds()) {
        bool parsed = true;
        try {
            auto t = parse_times(s.bytes, "t.txt");
            make_timeline(t.size(), 0, t, 30);
        } catch (const InputError&) {
            parsed = false;
        }
        EXPECT_EQ(parsed, s.valid) << s.name;
    }
    for (const fuzz::Seed& s : fuzz::frames_seeds()) {
        std::string spec = s.bytes.substr(s.bytes.find('\n') + 1);
        bool parsed = true;
        try {
            if (spec.find('%') != std::string::npos)
                parse_frame_pattern(spec);
            else
                parse_frame_range(spec, 61);
        } catch (const InputError&) {
            parsed = false;
        }
        EXPECT_EQ(parsed, s.valid) << s.name;
    }
}

}  // namespace
}  // namespace kb
