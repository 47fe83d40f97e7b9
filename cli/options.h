#pragma once
// The command line as plain data: what each command's flags hold once parsed (…Flags), and
// plain functions that check them and turn them into validated settings, throwing
// InputError (exit 2) with a message that names the flag, the value and what it takes
// ("did you mean …?" for a near miss). Nothing here parses argv or prints: the CLI11
// registration lives in cli/*_command.cpp, and tests/cli/options_test.cpp calls these
// functions directly.
#include <initializer_list>
#include <string>
#include <vector>

#include "core/schemes.h"
#include "core/timeline.h"
#include "io/output_formats.h"

namespace kb {

// --fps --duration --times --times-file --frames (docs/schemes.md#time)
struct TimingSettings {
    double fps = 30;
    double duration = 0;  // <= 0: 0.2 s per keyframe interval
    std::string times, times_file, frames;
};
// The timeline for `keyframes` poses (reads --times-file). Throws InputError.
Timeline timeline_for(const TimingSettings& s, size_t keyframes);
// --frames over `frame_count` frames. Throws InputError.
FrameRange frame_range_for(const TimingSettings& s, int64_t frame_count);

// --scheme NAME. Throws InputError naming the schemes (and the closest one).
Scheme scheme_for(const std::string& name);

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
    std::string output;
    TimingSettings timing;
    std::string scheme = "bezier2";
    std::string device = "auto";
    std::string gltf_curve = "sampled";
    std::string sparse = "auto";
    std::string up = "y";
    bool compress = false;
    int threads = 0;
    int cuda_block = 256;
    bool ascii = false;
    bool json = false;
    bool quiet = false;
};

// What bake's flags ask for, checked: everything that can be known before a pose is read.
struct BakePlan {
    Scheme scheme = Scheme::bezier2;
    const OutputFormat* format = nullptr;  // the -o type (a bake row of the table)
    SinkOptions sink;                      // for make_output_sink (notes not set)
};
BakePlan plan_bake(const BakeFlags& flags);

}  // namespace kb
