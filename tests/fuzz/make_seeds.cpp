// Writes the fuzzers' seed corpus (tests/fuzz/seed_corpus.h) under OUTDIR:
// OUTDIR/ply, OUTDIR/off, OUTDIR/times, OUTDIR/frames, OUTDIR/names, OUTDIR/lines.
//   keybake-make-seeds OUTDIR
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "tests/fuzz/seed_corpus.h"

namespace {

bool write_all(const std::filesystem::path& dir, const std::vector<kb::fuzz::Seed>& seeds) {
    std::error_code ec;
    std::filesystem::create_directories(dir, ec);
    if (ec) {
        std::fprintf(stderr, "Error: %s: %s\n", dir.c_str(), ec.message().c_str());
        return false;
    }
    for (const kb::fuzz::Seed& s : seeds) {
        std::ofstream f(dir / s.name, std::ios::binary);
        f.write(s.bytes.data(), std::streamsize(s.bytes.size()));
        if (!f) {
            std::fprintf(stderr, "Error: %s: cannot write\n", (dir / s.name).c_str());
            return false;
        }
    }
    return true;
}

}  // namespace

int main(int argc, char** argv) {
    if (argc != 2) {
        std::fprintf(stderr, "usage: keybake-make-seeds OUTDIR\n");
        return 2;
    }
    const std::filesystem::path out = argv[1];
    std::vector<kb::fuzz::Seed> names = {
        {"poses", "pose_2.ply\npose_10.ply\npose_02.ply", true},
        {"digits", "a9\na10\na010", true},
        {"zeros", "x00\nx0\nx000y", true},
    };
    bool ok = write_all(out / "ply", kb::fuzz::ply_seeds()) &&
              write_all(out / "off", kb::fuzz::off_seeds()) &&
              write_all(out / "times", kb::fuzz::times_seeds()) &&
              write_all(out / "frames", kb::fuzz::frames_seeds()) &&
              write_all(out / "names", names) && write_all(out / "lines", kb::fuzz::lines_seeds());
    return ok ? 0 : 1;
}
