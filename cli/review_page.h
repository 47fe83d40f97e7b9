#pragma once
// --html review.html: one self-contained page beside a render's outputs for review: the
// video (or the PNG frames as a flipbook, or the GIF), the contact sheet and the run's
// summary. Everything is inline (styles, the flipbook's and the checks' script): the page
// loads nothing from the network and names the outputs by paths relative to itself.
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace kb {

struct ReviewPage {
    std::string path;    // the .html file
    std::string format;  // the -o row: png, gif, mp4, mov, webm
    // The frame files in order (png), or the one file (gif, video).
    std::vector<std::string> outputs;
    std::string contact_sheet;  // empty: none
    int fps_num = 30, fps_den = 1;
    int width = 0, height = 0;
    int64_t frames = 0;
    std::string title;
    std::vector<std::pair<std::string, std::string>> summary;  // rows: name, value
};

// The page's HTML.
std::string review_page_html(const ReviewPage& page);

// Writes it atomically (io/atomic_file). Throws OutputError.
void write_review_page(const ReviewPage& page);

}  // namespace kb
