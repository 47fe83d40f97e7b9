#pragma once
// The command line as plain data: what each command's flags hold once parsed (…Flags), and
// plain functions that check them and turn them into validated settings, throwing
// InputError (exit 2) with a message that names the flag, the value and what it takes
// ("did you mean …?" for a near miss). Nothing here parses argv or prints: the CLI11
// registration lives in cli/*_command.cpp, and tests/cli/options_test.cpp calls these
// functions directly.
#include <cmath>
#include <initializer_list>
#include <set>
#include <string>
#include <vector>

#include "core/pose_set.h"
#include "core/schemes.h"
#include "core/timeline.h"
#include "io/output_formats.h"

namespace kb {

// --fps --duration --times --times-file --frames (docs/schemes.md#time)
struct TimingSettings {
    double fps = 30;
    double duration = 0;  // not given: 0.2 s per keyframe interval
    bool duration_given = false;
    std::string times, times_file, frames;
};
// The timeline for `keyframes` poses (reads --times-file). Throws InputError for a
// --duration that is not > 0, --duration together with --times or --times-file, and what
// make_timeline refuses.
Timeline timeline_for(const TimingSettings& s, size_t keyframes);
// The inputs of a run (io/inputs.h): files, directories (one pose type, or --ext), @lists,
// never the run's own outputs `outputs`.
std::vector<std::string> input_paths(const std::vector<std::string>& inputs, const std::string& ext,
                                     const std::vector<std::string>& outputs);

// --frames over `frame_count` frames. Throws InputError.
FrameRange frame_range_for(const TimingSettings& s, int64_t frame_count);

// --scheme NAME. Throws InputError naming the schemes (and the closest one).
Scheme scheme_for(const std::string& name);

// The flags given on the command line, by their long name ("--threads"): a flag whose value
// has a meaning only when given (--threads 0 is not "every core") is checked only then.
using GivenFlags = std::set<std::string>;

// A whole-number flag within [lo, hi]: InputError "--threads 0: expected a whole number
// from 1 to 1024".
void check_range(const char* flag, long long value, long long lo, long long hi);
// A number flag that must be finite and within (lo, hi) when `open`, else [lo, hi] (hi may
// be INFINITY: no upper bound):
// InputError "--elevation 95: expected a number above -90 and below 90".
void check_number(const char* flag, double value, double lo, double hi, bool open = false);

// --threads: 1 to kMaxThreads when given (default: every core).
inline constexpr int kMaxThreads = 1024;

// `value` of an enumerated flag, checked against `names`: InputError "--flag value: expected
// a, b or c" plus "did you mean" when one is close.
void check_one_of(const char* flag, const std::string& value,
                  std::initializer_list<const char*> names);

// --device auto|cpu|cuda: the device a command may use and why (for --json).
struct DeviceChoice {
    bool cuda = false;
    std::string note;
    bool required = false;  // --device cuda: never fall back to the CPU
    int cuda_block = 256;   // --cuda-block: threads per block
    bool quiet = false;     // no warning when make_backend falls back to the CPU
};
// auto: CUDA when built in and device 0 answers, else the CPU, with the reason in `note`.
// Throws InputError for a bad device name or cuda_block, UnavailableError (exit 3) for cuda
// when the build has no CUDA or no device is usable, saying what is missing.
DeviceChoice choose_device(const std::string& device, int cuda_block = 256);

// keybake bake's flags as parsed.
struct BakeFlags {
    std::vector<std::string> inputs;
    std::string ext;  // --ext: the pose type read from directories
    std::string output;
    TimingSettings timing;
    double time = NAN;  // --time: one frame at this time, to one mesh file
    std::string scheme = "bezier2";
    std::string device = "auto";
    std::string gltf_curve = "sampled";
    std::string sparse = "auto";
    std::string up = "y";
    bool compress = false;
    std::string texture;      // --texture FILE: the base colour texture (overrides the poses')
    bool no_texture = false;  // --no-texture: neither texture coordinates nor texture
    int threads = 0;
    int cuda_block = 256;
    bool ascii = false;
    bool json = false;
    bool quiet = false;
    bool dry_run = false;
    bool clean = false;          // remove frames of the pattern past the animation's end
    bool skip_existing = false;  // keep frame files already there, write only the others
    bool overwrite = false;      // -y: replace existing outputs (the default, said explicitly)
    bool no_overwrite = false;   // -n: refuse when an output exists
    GivenFlags given;
};

// What bake's flags ask for, checked: everything that can be known before a pose is read.
struct BakePlan {
    Scheme scheme = Scheme::bezier2;
    const OutputFormat* format = nullptr;  // the -o type (a bake row of the table)
    SinkOptions sink;                      // for make_output_sink (notes not set)
};
BakePlan plan_bake(const BakeFlags& flags);

// The appearance a run carries (docs/appearance.md), once the poses are read: --no-texture
// drops the texture coordinates and the texture; --texture FILE (checked by plan_bake)
// replaces the texture the poses name; a texture the poses name that cannot be read, or is
// not a PNG/JPEG within the limits, is a warning (appended) and the run goes on without it.
void choose_texture(PoseSet& poses, const std::string& texture_flag, bool no_texture,
                    std::vector<std::string>& warnings);

// --time `t` (flag names it) within the keyframe times, else InputError (render and bake).
void check_key_time(const char* flag, double t, const Timeline& timeline);

// One file without a frame field (still.ply, still.png) takes one frame: InputError "PATH: N
// frames need a frame number field, e.g. frame_%04d.ply (HINT)" when `frames` is not 1.
void check_one_frame_per_file(const OutputFormat& format, const std::string& path,
                              const std::optional<FramePattern>& pattern, int64_t frames,
                              const std::string& hint);

}  // namespace kb
