#pragma once
// Helpers shared by the tests: scratch directories, files, running the keybake binary.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "core/mesh.h"
#include "core/pose_set.h"
#include "io/output_formats.h"

namespace kb::test {

// A fresh, empty directory for one test (under $TMPDIR or /tmp), removed first if it exists.
// All of them go when the test program ends, unless a test failed or KEYBAKE_KEEP_SCRATCH is
// set.
std::string scratch_dir(const std::string& name);

void write_file(const std::string& path, const std::string& bytes);
std::string read_file(const std::string& path);

struct RunResult {
    int code = -1;  // exit status; 128+signal when killed
    std::string out;
    std::string err;
    long max_rss_kib = 0;  // peak resident memory of the run
};
// Limits applied to the child before it runs keybake.
struct RunOptions {
    // RLIMIT_AS (bytes, 0: none): a reader that allocates what a file claims instead of what
    // it holds fails with bad_alloc under it. Not applied in AddressSanitizer builds, whose
    // shadow memory needs terabytes of address space (max_rss_kib still tells).
    size_t address_space_bytes = 0;
    // RLIMIT_FSIZE (bytes, 0: none), with SIGXFSZ ignored: a write that would grow a file
    // past it fails with EFBIG, as a write to a full disk fails with ENOSPC.
    size_t file_size_bytes = 0;
};

// True when this binary (and so keybake, built with the same flags) runs under ASan.
bool address_sanitizer_build();

// Runs the built keybake binary with `args` (no shell involved).
RunResult run_keybake(const std::vector<std::string>& args, const RunOptions& options = {});

// `keys` poses of `vertices` random positions in [-1, 1) (and colours in [0, 1) when asked)
// sharing one triangle (0, 1, 2), named "pose0", "pose1", ...: for blends and bake loops.
PoseSet random_pose_set(size_t keys, size_t vertices, bool colors, unsigned seed = 7);

// Writes a mesh as a binary little-endian PLY with float xyz, uchar RGBA colours when
// present and `list uchar int vertex_indices` faces. Independent of io/'s writers.
void write_test_ply(const std::string& path, const Mesh& mesh);

// A w x h RGB8 PNG of `rgb` (w * h * 3 bytes, rows top first), written without zlib (stored
// deflate blocks): a texture fixture whose every pixel the tests know. Returns its bytes.
std::string write_test_png(const std::string& path, uint32_t w, uint32_t h,
                           const std::vector<uint8_t>& rgb);

// Three poses of a textured unit quad (4 vertices, 2 triangles) moving along z, written as
// ASCII PLY with "s t" UVs (u = x, v = y) and "comment TextureFile quad.png", plus
// quad.png: 2 x 2 pixels, red top left, green top right, blue bottom left, yellow bottom
// right (as the image is stored, top row first). `spelling`: the UV property names.
std::string write_textured_quad_poses(const std::string& dir, const std::string& spelling = "s t");

// `poses` small poses of a tetrahedron (t0.ply, t1.ply, ..., growing by 10 % each) written
// into `dir`, which is created. Returns `dir`.
std::string write_tetra_poses(const std::string& dir, size_t poses = 3);
// The same in a fresh scratch_dir(name).
inline std::string tetra_dir(const std::string& name, size_t poses = 3) {
    return write_tetra_poses(scratch_dir(name), poses);
}

// One -o name under `dir` for every bake output type in io/output_formats.cpp, from the
// row's example ("frames/frame_%04d.ply" -> dir/frames/frame_%04d.ply); only the rows that
// write `files` when given. A new output type is then covered by every test that uses it.
std::vector<std::string> every_bake_output(const std::string& dir,
                                           std::optional<OutputFiles> files = std::nullopt);

}  // namespace kb::test
