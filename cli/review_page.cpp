#include "cli/review_page.h"

#include <cctype>
#include <cstdio>
#include <filesystem>

#include "io/atomic_file.h"

namespace kb {

namespace {

namespace fs = std::filesystem;

std::string escape_html(const std::string& text) {
    std::string out;
    for (char c : text) switch (c) {
            case '&':
                out += "&amp;";
                break;
            case '<':
                out += "&lt;";
                break;
            case '>':
                out += "&gt;";
                break;
            case '"':
                out += "&quot;";
                break;
            case '\'':
                out += "&#39;";
                break;
            default:
                out += c;
        }
    return out;
}

// `target` relative to the page's folder, as a URL path: every byte but the unreserved ones
// and '/' percent-encoded (names with spaces, '#', '?' or non-ASCII letters load too).
std::string relative_url(const std::string& target, const std::string& page) {
    fs::path base = fs::weakly_canonical(fs::absolute(fs::path(page)).parent_path());
    fs::path rel = fs::weakly_canonical(fs::absolute(fs::path(target))).lexically_relative(base);
    std::string s = rel.generic_string(), out;
    const char* hex = "0123456789ABCDEF";
    for (unsigned char c : s) {
        if (std::isalnum(c) || c == '-' || c == '_' || c == '.' || c == '~' || c == '/') {
            out += char(c);
        } else {
            out += '%';
            out += hex[c >> 4];
            out += hex[c & 15];
        }
    }
    return out;
}

// A JavaScript string literal (inside a <script>: '<' escaped too).
std::string js_string(const std::string& text) {
    std::string out = "\"";
    for (unsigned char c : text) {
        if (c == '"' || c == '\\') {
            out += '\\';
            out += char(c);
        } else if (c < 0x20 || c == '<' || c == '>' || c == '&') {
            char buf[8];
            std::snprintf(buf, sizeof buf, "\\u%04x", c);
            out += buf;
        } else {
            out += char(c);
        }
    }
    return out + "\"";
}

const char* kStyle = R"(
body { background: #1e2024; color: #dde0e4; font: 15px/1.4 sans-serif; margin: 24px; }
h1 { font-size: 20px; font-weight: 600; margin: 0 0 16px; }
h2 { font-size: 16px; font-weight: 600; margin: 24px 0 8px; }
.player video, .player img { max-width: 100%; height: auto; background: #000; display: block; }
.controls { margin: 8px 0; display: flex; gap: 12px; align-items: center; }
.controls input[type=range] { flex: 1; }
table { border-collapse: collapse; }
td { padding: 3px 14px 3px 0; vertical-align: top; }
td:first-child { color: #9aa0a8; white-space: nowrap; }
#sheet { max-width: 100%; height: auto; }
code { font-family: monospace; }
)";

// Fills #media-info with what the browser reports: duration, frame count (duration × fps),
// size, decoded frames once it plays (data-ready then), and the last frame seeked to.
const char* kVideoScript = R"(
(function () {
  var v = document.getElementById('video'), info = document.getElementById('media-info');
  var num = +v.dataset.fpsNum, den = +v.dataset.fpsDen;
  function show() {
    var d = info.dataset, parts = [];
    for (var k in d) parts.push(k + ': ' + d[k]);
    info.textContent = parts.join(', ');
  }
  v.addEventListener('loadedmetadata', function () {
    info.dataset.duration = v.duration.toFixed(6);
    info.dataset.frames = Math.round(v.duration * num / den);
    info.dataset.width = v.videoWidth;
    info.dataset.height = v.videoHeight;
    show();
    var p = v.play();
    if (p && p.catch) p.catch(function (e) { info.dataset.playError = e.name; show(); });
  });
  v.addEventListener('playing', function () {
    info.dataset.playing = 'yes';
    info.dataset.decodedFrames =
        v.getVideoPlaybackQuality ? v.getVideoPlaybackQuality().totalVideoFrames : -1;
    info.dataset.ready = 'yes';
    show();
    // Then the last frame, half a frame before the end (seeked-to once it is shown).
    v.pause();
    v.currentTime = Math.max(0, v.duration - 0.5 * den / num);
  }, { once: true });
  v.addEventListener('seeked', function () {
    info.dataset.seekedTo = v.currentTime.toFixed(6);
    show();
  }, { once: true });
  v.addEventListener('error', function () {
    info.dataset.error = v.error ? v.error.code : 'unknown';
    info.dataset.ready = 'yes';
    show();
  });
})();
)";

const char* kFlipbookScript = R"(
(function () {
  var img = document.getElementById('flipbook'), info = document.getElementById('media-info');
  var slider = document.getElementById('frame'), label = document.getElementById('frame-label');
  var button = document.getElementById('play');
  var i = 0, timer = null, loaded = 0, cache = [];
  function show(n) {
    i = (n + FRAMES.length) % FRAMES.length;
    img.src = FRAMES[i];
    slider.value = i;
    label.textContent = 'frame ' + (i + 1) + ' / ' + FRAMES.length;
  }
  function play() {
    if (timer) { clearInterval(timer); timer = null; button.textContent = 'Play'; return; }
    timer = setInterval(function () { show(i + 1); }, 1000 * FPS_DEN / FPS_NUM);
    button.textContent = 'Pause';
  }
  button.addEventListener('click', play);
  slider.max = FRAMES.length - 1;
  slider.addEventListener('input', function () { if (timer) play(); show(+slider.value); });
  FRAMES.forEach(function (f) {  // preloaded, so playback does not stall
    var im = new Image();
    im.onload = function () {
      if (++loaded === FRAMES.length) {
        info.dataset.frames = FRAMES.length;
        info.dataset.duration = (FRAMES.length * FPS_DEN / FPS_NUM).toFixed(6);
        info.dataset.ready = 'yes';
        info.textContent = FRAMES.length + ' frames loaded';
      }
    };
    im.src = f;
    cache.push(im);
  });
  show(0);
  play();
})();
)";

}  // namespace

std::string review_page_html(const ReviewPage& p) {
    std::string h;
    h += "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n";
    // Nothing from elsewhere: inline styles and scripts, and files beside the page only.
    h += "<meta http-equiv=\"Content-Security-Policy\" content=\"default-src 'none'; "
         "img-src 'self' file: data:; media-src 'self' file:; style-src 'unsafe-inline'; "
         "script-src 'unsafe-inline'\">\n";
    h += "<title>" + escape_html(p.title) + "</title>\n<style>" + kStyle + "</style>\n</head>\n";
    h += "<body>\n<h1>" + escape_html(p.title) + "</h1>\n<div class=\"player\">\n";
    const std::string num = std::to_string(p.fps_num), den = std::to_string(p.fps_den);
    const std::string size =
        " width=\"" + std::to_string(p.width) + "\" height=\"" + std::to_string(p.height) + "\"";
    std::string script;
    if (p.format == "png" && !p.outputs.empty()) {
        h += "<img id=\"flipbook\" alt=\"frames\"" + size + ">\n";
        h += "<div class=\"controls\"><button id=\"play\">Play</button>"
             "<input id=\"frame\" type=\"range\" min=\"0\" value=\"0\">"
             "<span id=\"frame-label\"></span></div>\n";
        script = "var FPS_NUM = " + num + ", FPS_DEN = " + den + ";\nvar FRAMES = [";
        for (size_t i = 0; i < p.outputs.size(); ++i)
            script += (i ? ",\n" : "\n") + js_string(relative_url(p.outputs[i], p.path));
        script += "];\n" + std::string(kFlipbookScript);
    } else if (p.format == "gif" && !p.outputs.empty()) {
        h += "<img id=\"gif\" alt=\"animation\" src=\"" +
             escape_html(relative_url(p.outputs.front(), p.path)) + "\"" + size + ">\n";
    } else if (!p.outputs.empty()) {
        h += "<video id=\"video\" controls loop muted playsinline preload=\"auto\"" + size +
             " data-fps-num=\"" + num + "\" data-fps-den=\"" + den + "\" src=\"" +
             escape_html(relative_url(p.outputs.front(), p.path)) + "\"></video>\n";
        script = kVideoScript;
    }
    h += "<p id=\"media-info\" class=\"info\"></p>\n</div>\n";
    if (!p.contact_sheet.empty())
        h += "<h2>Keyframes</h2>\n<img id=\"sheet\" alt=\"contact sheet\" src=\"" +
             escape_html(relative_url(p.contact_sheet, p.path)) + "\">\n";
    h += "<h2>Run</h2>\n<table id=\"summary\">\n";
    for (const auto& [name, value] : p.summary)
        h += "<tr><td>" + escape_html(name) + "</td><td>" + escape_html(value) + "</td></tr>\n";
    h += "</table>\n";
    if (!script.empty()) h += "<script>\n" + script + "</script>\n";
    h += "</body>\n</html>\n";
    return h;
}

void write_review_page(const ReviewPage& page) {
    AtomicFile file(page.path);
    file.write(review_page_html(page));
    file.commit();
}

}  // namespace kb
