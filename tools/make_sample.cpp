// keybake-make-sample: writes the shipped sample (samples/wave) from the procedural figure,
// one binary little-endian PLY per keyframe in the layout of Blender 3.x's PLY exporter.
#include <algorithm>
#include <bit>
#include <clocale>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/mesh.h"
#include "samples/figure/blender_ply.h"
#include "samples/figure/figure.h"

namespace {

struct Options {
    std::string out_dir;
    kb::FigureOptions figure;
};

const char* kUsage =
    "Usage: keybake-make-sample OUTDIR [options]\n"
    "Writes OUTDIR/<motion>_01.ply ... one binary PLY per keyframe (Blender 3.x layout).\n"
    "\n"
    "  --vertices N     approximate vertex count (default 1500)\n"
    "  --keyframes K    number of poses (default 11)\n"
    "  --motion M       wave or walk (default wave)\n"
    "  --z-up           Blender axes: Z up, facing -Y (default Y up, facing +Z)\n"
    "  --no-colors      leave out the vertex colours (default with colours)\n";

long parse_number(const std::string& flag, const char* value, long min) {
    char* end = nullptr;
    long n = value ? std::strtol(value, &end, 10) : 0;
    if (!value || *end != '\0' || n < min)
        throw std::invalid_argument(flag + " expects a whole number >= " + std::to_string(min) +
                                    ", got '" + (value ? value : "") + "'");
    return n;
}

Options parse_options(int argc, char** argv) {
    Options o;
    for (int i = 1; i < argc; ++i) {
        std::string a = argv[i];
        const char* next = i + 1 < argc ? argv[i + 1] : nullptr;
        if (a == "--vertices") {
            o.figure.target_vertices = size_t(parse_number(a, next, 1)), ++i;
        } else if (a == "--keyframes") {
            o.figure.keyframes = int(parse_number(a, next, 1)), ++i;
        } else if (a == "--motion") {
            std::string m = next ? next : "";
            if (m != "wave" && m != "walk")
                throw std::invalid_argument("--motion expects wave or walk, got '" + m + "'");
            o.figure.motion =
                m == "wave" ? kb::FigureOptions::Motion::wave : kb::FigureOptions::Motion::walk;
            ++i;
        } else if (a == "--z-up") {
            o.figure.z_up = true;
        } else if (a == "--no-colors") {
            o.figure.colors = false;
        } else if (!a.empty() && a[0] == '-') {
            throw std::invalid_argument("unknown option " + a);
        } else if (o.out_dir.empty()) {
            o.out_dir = a;
        } else {
            throw std::invalid_argument("more than one OUTDIR: " + o.out_dir + ", " + a);
        }
    }
    if (o.out_dir.empty()) throw std::invalid_argument("missing OUTDIR");
    return o;
}

}  // namespace

int main(int argc, char** argv) {
    setlocale(LC_ALL, "C");
    if (argc < 2) {
        std::fputs(kUsage, stderr);
        return 2;
    }
    if (std::string(argv[1]) == "-h" || std::string(argv[1]) == "--help") {
        std::fputs(kUsage, stdout);
        return 0;
    }
    Options o;
    try {
        o = parse_options(argc, argv);
    } catch (const std::exception& e) {
        std::fprintf(stderr, "Error: %s\n%s", e.what(), kUsage);
        return 2;
    }
    try {
        std::filesystem::create_directories(o.out_dir);
        const std::vector<kb::Mesh> poses = kb::make_figure_poses(o.figure);
        const char* motion = o.figure.motion == kb::FigureOptions::Motion::wave ? "wave" : "walk";
        // Zero-padded to at least two digits so that plain and natural sort agree.
        const int digits = std::max(2, int(std::to_string(poses.size()).size()));
        for (size_t k = 0; k < poses.size(); ++k) {
            std::string number = std::to_string(k + 1);
            std::string name = std::string(motion) + "_" +
                               std::string(size_t(digits) - number.size(), '0') + number + ".ply";
            kb::write_blender_ply((std::filesystem::path(o.out_dir) / name).string(), poses[k]);
        }
        std::printf("%zu poses, %zu vertices, %zu faces -> %s\n", poses.size(),
                    poses[0].vertex_count(), poses[0].face_count(), o.out_dir.c_str());
    } catch (const std::exception& e) {
        std::fprintf(stderr, "Error: %s\n", e.what());
        return 1;
    }
    return 0;
}
