#pragma once
// Where rendered frames go: PNG files encoded on worker threads while the next frames
// render, or one animated GIF. Both take frames in increasing order from one thread.
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "render/image.h"
#include "render/image_files.h"
#include "render/video_settings.h"

namespace kb {

class FrameEncoder {
public:
    virtual ~FrameEncoder() = default;
    // Queues the frame and returns; waits only while the queue is full. Rethrows the
    // first error a worker hit (the frames written before it stay, complete).
    virtual void submit(int64_t frame, Image&& image) = 0;
    // Waits for every queued frame to be final. Rethrows the first error.
    virtual void finish() = 0;
    // An image buffer to render the next frame into: one the workers are done with when
    // there is one (no allocation, no page faults), else an empty image.
    virtual Image spare_image() = 0;
    // Stops after the frames being encoded now; queued ones are dropped (interrupted runs).
    virtual void abandon() = 0;
    // The files made final so far, in frame order.
    virtual std::vector<std::string> outputs() const = 0;
    // Seconds spent encoding and writing, summed over the workers.
    virtual double encode_seconds() const = 0;
    // After finish(): what the files show differently from the frames submitted, for the
    // user (a GIF above 50 fps drops frames).
    virtual std::vector<std::string> warnings() const { return {}; }
};

// One PNG per frame, named by `name_of(frame)`, encoded by `threads` workers (<= 0: one per
// hardware thread). alpha: write RGBA, else RGB.
std::unique_ptr<FrameEncoder> make_png_encoder(std::function<std::string(int64_t)> name_of,
                                               bool alpha, const PngSettings& settings,
                                               int threads);

// All frames as one looping GIF at `fps`, encoded on one worker thread in frame order.
std::unique_ptr<FrameEncoder> make_gif_encoder(const std::string& path, double fps);

// All frames as one video (render/video_file.h), encoded on one worker thread in frame order
// while the next frames render; the queue holds at most 3 frames, so memory stays flat in
// the frame count. The file appears only at finish(). Throws UnavailableError in a plugin
// built without FFmpeg's libraries, or when libavcodec lacks the codec's encoder.
std::unique_ptr<FrameEncoder> make_video_encoder(const std::string& path, int width, int height,
                                                 const VideoSettings& settings);

}  // namespace kb
