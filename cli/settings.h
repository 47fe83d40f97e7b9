#pragma once
// What the command line asked for, filled by cli/main.cpp and run by cli/commands.cpp.
#include <string>
#include <vector>

namespace kb {

struct Settings {
    std::vector<std::string> inputs;  // POSE... as given (files, directories, @lists)
    std::string output;

    // timing (SPEC §3)
    double fps = 30;
    double duration = 0;  // <= 0: 0.2 s per keyframe interval
    std::string times, times_file, frames;

    std::string scheme = "bezier2";
    std::string device = "auto";
    int threads = 0;  // 0: every core
    bool ascii = false;
    bool json = false;
    bool quiet = false;
};

int run_bake(const Settings& settings);
int run_info(const Settings& settings);

}  // namespace kb
