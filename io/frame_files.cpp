#include "io/frame_files.h"

#include <charconv>
#include <filesystem>

namespace kb {

namespace fs = std::filesystem;

std::map<int64_t, std::string> existing_frame_files(const FramePattern& pattern) {
    std::map<int64_t, std::string> frames;
    const fs::path first(pattern.format(0));
    const fs::path dir = first.parent_path();
    const std::string name_prefix = fs::path(pattern.prefix + "x").filename().string();
    const std::string head = name_prefix.substr(0, name_prefix.size() - 1);  // prefix's name part
    std::error_code ec;
    for (const fs::directory_entry& e : fs::directory_iterator(dir.empty() ? "." : dir, ec)) {
        std::string name = e.path().filename().string();
        if (name.size() <= head.size() + pattern.suffix.size() ||
            name.compare(0, head.size(), head))
            continue;
        if (name.compare(name.size() - pattern.suffix.size(), pattern.suffix.size(),
                         pattern.suffix))
            continue;
        std::string digits =
            name.substr(head.size(), name.size() - head.size() - pattern.suffix.size());
        size_t lead = digits.find_first_not_of(' ');  // %4d pads with spaces
        if (lead == std::string::npos) continue;
        int64_t n = -1;
        auto r = std::from_chars(digits.data() + lead, digits.data() + digits.size(), n);
        if (r.ec != std::errc() || r.ptr != digits.data() + digits.size() || n < 0) continue;
        std::string path = pattern.format(n);
        if (fs::path(path).filename() != name || !e.is_regular_file(ec)) continue;
        frames[n] = path;
    }
    return frames;
}

}  // namespace kb
