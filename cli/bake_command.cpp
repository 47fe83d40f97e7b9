// keybake bake: inputs -> pose set -> timeline -> backend -> sink.
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <cstdio>
#include <nlohmann/json.hpp>

#include "cli/command.h"
#include "cli/progress.h"
#include "core/bake.h"
#include "core/error.h"
#include "core/thread_pool.h"
#include "io/inputs.h"
#include "io/output_formats.h"

namespace kb {

namespace {

int run_bake(const BakeFlags& s) {
    auto start = std::chrono::steady_clock::now();
    install_stop_handlers();
    ThreadPool pool(s.threads);

    // Everything that can be checked before reading the poses is checked first.
    BakePlan plan = plan_bake(s);
    const Scheme scheme = plan.scheme;
    DeviceChoice device = choose_device(s.device, s.cuda_block);
    device.quiet = s.quiet;
    std::vector<std::string> notes;
    plan.sink.notes = &notes;
    std::unique_ptr<FrameSink> sink = plan.format->make_sink(plan.sink);

    std::vector<std::string> paths = expand_inputs(s.inputs);
    std::vector<std::string> warnings;
    PoseSet poses = load_poses(paths, pool, warnings);
    Timeline timeline = timeline_for(s.timing, poses.keyframe_count());
    FrameRange range = frame_range_for(s.timing, timeline.frame_count());
    double read_seconds = seconds_since(start);

    std::unique_ptr<Backend> backend = make_backend(device, poses, pool);
    Progress progress(!s.quiet && isatty(2), "baking");
    BakeHooks hooks;
    hooks.cancel = &stop_signal();
    hooks.progress = [&](int64_t done, int64_t total) { progress.update(done, total); };

    BakeTimings timings;
    try {
        timings = bake(BakeContext{poses, timeline, scheme, range}, *backend, *sink, hooks);
    } catch (const Cancelled& c) {
        progress.clear();
        return report_interrupted(c.signal, sink->outputs().size());
    }
    progress.clear();
    warnings.insert(warnings.end(), notes.begin(), notes.end());
    for (const auto& w : warnings) print_warning(s.quiet, w);
    double total = seconds_since(start);

    if (!s.quiet)
        std::fprintf(stderr,
                     "Baked frames %lld..%lld (%lld of %lld) of %zu vertices from %zu keyframes "
                     "with %s on %s (%d threads) in %.2f s -> %s\n",
                     (long long)range.first, (long long)range.last - 1, (long long)range.count(),
                     (long long)timeline.frame_count(), poses.vertex_count(),
                     poses.keyframe_count(), scheme_name(scheme), backend->name().c_str(),
                     pool.thread_count(), total, s.output.c_str());
    if (s.json) {
        nlohmann::json j = {{"frames", range.count()},
                            {"first_frame", range.first},
                            {"total_frames", timeline.frame_count()},
                            {"vertices", poses.vertex_count()},
                            {"faces", poses.face_count()},
                            {"keyframes", poses.keyframe_count()},
                            {"inputs", poses.names},
                            {"key_times", timeline.key_times},
                            {"fps", timeline.fps},
                            {"scheme", scheme_name(scheme)},
                            {"device", backend->name()},
                            {"device_note", device.note},
                            {"threads", pool.thread_count()},
                            {"outputs", sink->outputs()},
                            {"warnings", warnings},
                            {"seconds",
                             {{"read", read_seconds},
                              {"blend", timings.blend},
                              {"write", timings.write},
                              {"total", total}}}};
        std::printf("%s\n", j.dump().c_str());
    }
    return 0;
}

}  // namespace

Command add_bake_command(CLI::App& app) {
    auto s = std::make_shared<BakeFlags>();
    CLI::App* cmd = app.add_subcommand("bake", "Interpolate the poses and write the animation");
    cmd->add_option("POSE", s->inputs, "Pose files, directories (natural order) or @list.txt")
        ->required();
    cmd->add_option("-o,--output", s->output, output_examples(OutputCommand::bake, " | ", " | "))
        ->required();
    add_scheme_option(*cmd, s->scheme);
    cmd->add_option("--device", s->device, "auto, cpu or cuda")->capture_default_str();
    cmd->add_option("--threads", s->threads, "CPU threads (default: every core)");
    cmd->add_option("--cuda-block", s->cuda_block,
                    "CUDA threads per block: a multiple of 32, 32 to 1024")
        ->capture_default_str();
    cmd->add_flag("--json", s->json, "Print a one-object JSON summary to stdout");
    cmd->add_flag("-q,--quiet", s->quiet, "No messages except errors");
    add_timing_options(*cmd, s->timing);
    cmd->add_flag("--ascii", s->ascii, "ASCII PLY instead of binary little-endian")
        ->group("Mesh output");
    cmd->add_option("--gltf-curve", s->gltf_curve,
                    "sampled (LINEAR key per frame) or exact (CUBICSPLINE at segment boundaries)")
        ->capture_default_str()
        ->group("glTF output");
    cmd->add_option("--sparse", s->sparse, "Sparse morph targets: auto (when smaller), on, off")
        ->capture_default_str()
        ->group("glTF output");
    cmd->add_flag("--compress", s->compress,
                  "Quantize + meshopt-compress (KHR_mesh_quantization, EXT_meshopt_compression)")
        ->group("glTF output");
    cmd->add_option("--up", s->up, "Up axis of the poses: y, or z (Blender); glTF is written Y-up")
        ->capture_default_str()
        ->group("glTF output");
    return {cmd, [s] { return run_bake(*s); }};
}

}  // namespace kb
