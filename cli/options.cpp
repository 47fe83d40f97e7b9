#include "cli/options.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string_view>

#include "core/error.h"
#include "core/suggest.h"
#include "io/inputs.h"
#include "io/texture_file.h"
#ifdef KEYBAKE_HAS_CUDA
#include "cuda/cuda_backend.h"
#endif
#ifdef KEYBAKE_HAS_RENDER
#include "render/plugin_loader.h"
#include "render/texture_convert.h"
#endif

namespace kb {

namespace {

#ifdef KEYBAKE_HAS_RENDER
// io's TextureConverter: the renderer plugin's keybake_texture_to_png, loaded only when a
// texture is neither PNG nor JPEG.
bool plugin_texture_converter(const std::string& path, std::string& png, std::string& problem) {
    try {
        auto convert =
            reinterpret_cast<TextureConvertEntry>(render_plugin_symbol(kTextureConvertEntryName));
        return convert(texture_convert_abi(), path, png, problem);
    } catch (const std::exception& e) {
        problem = path +
                  ": not a PNG or JPEG file, and converting it to PNG needs the renderer "
                  "plugin: " +
                  e.what();
        return false;
    }
}
#endif

// Textures that are not PNG or JPEG are converted to PNG by the renderer plugin, when this
// keybake has one (io/texture_file.h).
void install_texture_converter() {
#ifdef KEYBAKE_HAS_RENDER
    set_texture_converter(plugin_texture_converter);
#endif
}

}  // namespace

Timeline timeline_for(const TimingSettings& s, size_t keyframes) {
    if (!s.times.empty() && !s.times_file.empty())
        throw InputError("--times and --times-file: give one of them, not both");
    if (s.duration_given) {
        check_number("--duration", s.duration, 0, INFINITY, true);
        if (!s.times.empty() || !s.times_file.empty())
            throw InputError(std::string("--duration and ") +
                             (s.times.empty() ? "--times-file" : "--times") +
                             ": give one of them (the keyframe times fix the duration)");
    }
    std::vector<double> times;
    if (!s.times.empty()) times = parse_times(s.times, "--times");
    if (!s.times_file.empty()) {
        std::FILE* f = std::fopen(s.times_file.c_str(), "rb");
        if (!f) throw InputError(s.times_file + ": cannot open times file");
        std::string text;
        char buf[4096];
        size_t n;
        while ((n = std::fread(buf, 1, sizeof buf, f)) > 0) {
            text.append(buf, n);
            if (text.size() > (size_t(1) << 24)) {
                std::fclose(f);
                throw InputError(s.times_file + ": times file is over 16 MiB");
            }
        }
        std::fclose(f);
        times = parse_times(text, s.times_file);
    }
    return make_timeline(keyframes, s.duration, times, s.fps, {"--fps", "--duration", "--times"});
}

std::vector<std::string> input_paths(const std::vector<std::string>& inputs, const std::string& ext,
                                     const std::vector<std::string>& outputs) {
    InputOptions options;
    options.ext = ext;
    for (const std::string& o : outputs)
        if (!o.empty()) options.exclude.push_back(o);
    return expand_inputs(inputs, options);
}

FrameRange frame_range_for(const TimingSettings& s, int64_t frame_count) {
    return parse_frame_range(s.frames, frame_count, "--frames");
}

Scheme scheme_for(const std::string& name) {
    if (auto scheme = parse_scheme(name)) return *scheme;
    std::string names;
    for (const auto& n : scheme_names()) names += " " + n;
    throw InputError("--scheme " + name + ": unknown scheme" + did_you_mean(name, scheme_names()) +
                     " (one of:" + names + ")");
}

namespace {
std::string number_text(double v) {
    char text[32];
    std::snprintf(text, sizeof text, "%.9g", v);
    return text;
}
}  // namespace

void check_range(const char* flag, long long value, long long lo, long long hi) {
    if (value < lo || value > hi)
        throw InputError(std::string(flag) + " " + std::to_string(value) +
                         ": expected a whole number from " + std::to_string(lo) + " to " +
                         std::to_string(hi));
}

void check_number(const char* flag, double value, double lo, double hi, bool open) {
    bool inside =
        std::isfinite(value) && (open ? value > lo && value < hi : value >= lo && value <= hi);
    if (inside) return;
    if (std::isinf(lo) && std::isinf(hi))
        throw InputError(std::string(flag) + " " + number_text(value) +
                         ": expected a finite number");
    std::string range = std::isinf(hi) ? (open ? "above " : "from ") + number_text(lo)
                        : open ? "above " + number_text(lo) + " and below " + number_text(hi)
                               : "from " + number_text(lo) + " to " + number_text(hi);
    throw InputError(std::string(flag) + " " + number_text(value) + ": expected a number " + range);
}

void check_one_of(const char* flag, const std::string& value,
                  std::initializer_list<const char*> names) {
    std::vector<std::string> candidates(names.begin(), names.end());
    for (const std::string& n : candidates)
        if (value == n) return;
    std::string list;
    for (size_t i = 0; i < candidates.size(); ++i)
        list += (i == 0 ? "" : i + 1 == candidates.size() ? " or " : ", ") + candidates[i];
    throw InputError(std::string(flag) + " " + value + ": expected " + list +
                     did_you_mean(value, candidates));
}

DeviceChoice choose_device(const std::string& device, int cuda_block) {
    check_one_of("--device", device, {"auto", "cpu", "cuda"});
    DeviceChoice choice;
    choice.cuda_block = cuda_block;
    if (cuda_block < 32 || cuda_block > 1024 || cuda_block % 32 != 0)
        throw InputError("--cuda-block " + std::to_string(cuda_block) +
                         ": threads per block must be a multiple of 32 from 32 to 1024");
    if (device == "cpu") {
        choice.note = "--device cpu";
        return choice;
    }
#ifdef KEYBAKE_HAS_CUDA
    // cuda: the whole check (a context, the kernel image) before any input is read. auto:
    // only the count here, which needs no context; make_backend falls back if the rest fails.
    choice.required = device == "cuda";
    CudaDeviceStatus status;
    if (choice.required)
        status = probe_cuda_device();
    else
        status.usable = cuda_device_count(&status.reason) > 0;
    if (status.usable) {
        choice.cuda = true;
        choice.note = choice.required ? "--device cuda" : "a CUDA device answered";
        return choice;
    }
    if (choice.required)
        throw UnavailableError("--device cuda: no usable CUDA device: " + status.reason);
    choice.note = "no usable CUDA device, using the CPU: " + status.reason;
    return choice;
#else
    if (device == "cuda")
        throw UnavailableError(
            "--device cuda: this keybake was built without the CUDA backend (nvcc was not found "
            "at build time)");
    choice.note = "built without CUDA: using the CPU";
    return choice;
#endif
}

BakePlan plan_bake(const BakeFlags& f) {
    BakePlan plan;
    plan.scheme = scheme_for(f.scheme);
    check_one_of("--device", f.device, {"auto", "cpu", "cuda"});
    check_one_of("--gltf-curve", f.gltf_curve, {"sampled", "exact"});
    check_one_of("--sparse", f.sparse, {"auto", "on", "off"});
    check_one_of("--up", f.up, {"y", "z"});
    if (f.given.count("--threads")) check_range("--threads", f.threads, 1, kMaxThreads);
    plan.format = find_output_format(f.output, OutputCommand::bake);
    if (!plan.format) throw InputError(unknown_output_message(f.output, OutputCommand::bake));
    plan.sink.path = f.output;
    plan.sink.pattern = output_pattern(*plan.format, f.output);
    // A flag of one output type given for another would do nothing: refused, as a flag that
    // does nothing lies (given on the command line, or set off its default from Python).
    const std::string_view type = plan.format->name;
    const bool gltf = type == "glb" || type == "gltf";
    const std::pair<const char*, bool> gltf_flags[] = {{"--gltf-curve", f.gltf_curve != "sampled"},
                                                       {"--sparse", f.sparse != "auto"},
                                                       {"--compress", f.compress},
                                                       {"--up", f.up != "y"}};
    for (auto [flag, set] : gltf_flags)
        if (!gltf && (set || f.given.count(flag)))
            throw InputError(std::string(flag) +
                             " is for glTF output (-o anim.glb or anim.gltf), not " + f.output);
    if (type != "ply" && (f.ascii || f.given.count("--ascii")))
        throw InputError("--ascii is for PLY output (-o frames/frame_%04d.ply), not " + f.output);
    if (f.overwrite && f.no_overwrite)
        throw InputError("-y/--overwrite and -n/--no-overwrite: give one of them");
    if (f.skip_existing && f.overwrite)
        throw InputError(
            "--skip-existing keeps the frames already there, -y/--overwrite replaces "
            "them: give one of them");
    if (f.given.count("--time")) {
        check_number("--time", f.time, -INFINITY, INFINITY);
        if (!f.timing.frames.empty())
            throw InputError(
                "--time and --frames: give one of them (--time bakes one pose, "
                "--frames a part of the sequence)");
        if (plan.format->files != OutputFiles::either || plan.sink.pattern)
            throw InputError("--time bakes the pose at one time to one mesh file (-o still" +
                             std::string(plan.format->files == OutputFiles::either
                                             ? plan.format->extension
                                             : ".ply") +
                             "), not to " + f.output);
    }
    if (!f.texture.empty() && f.no_texture)
        throw InputError("--texture and --no-texture: give one of them");
    if (!f.texture.empty()) {  // given by the user: a problem is an input error (exit 2)
        install_texture_converter();
        std::string problem;
        if (!read_gltf_texture(f.texture, problem)) throw InputError("--texture " + problem);
    }
    for (auto [given, flag] : {std::pair{f.skip_existing, "--skip-existing"}, {f.clean, "--clean"}})
        if (given && !plan.sink.pattern)
            throw InputError(std::string(flag) +
                             " is for one file per frame (-o frames/frame_%04d.ply " +
                             "and the like), not " + f.output);
    plan.sink.ascii = f.ascii;
    GltfOptions& g = plan.sink.gltf;
    g.curve = f.gltf_curve == "exact" ? GltfOptions::Curve::exact : GltfOptions::Curve::sampled;
    g.sparse = f.sparse == "on"    ? GltfOptions::Sparse::on
               : f.sparse == "off" ? GltfOptions::Sparse::off
                                   : GltfOptions::Sparse::auto_;
    g.compress = f.compress;
    g.z_up = f.up == "z";
    return plan;
}

void choose_texture(PoseSet& poses, const std::string& texture_flag, bool no_texture,
                    std::vector<std::string>& warnings) {
    install_texture_converter();
    // The texture and, with several materials, each one's: every place a texture is named.
    std::vector<std::string*> named_at{&poses.texture};
    for (Material& m : poses.materials) named_at.push_back(&m.texture);
    if (no_texture) {
        poses.uvs.clear();
        for (std::string* t : named_at) t->clear();
        return;
    }
    const std::string named = poses.names.empty() ? "the poses" : poses.names[0];
    if (!texture_flag.empty()) {  // replaces every material's texture
        for (std::string* t : named_at) *t = texture_flag;
        if (!poses.has_uvs())
            warnings.push_back("--texture " + texture_flag + ": " + named +
                               " has no texture coordinates; the texture is not used");
        return;
    }
    auto first = std::find_if(named_at.begin(), named_at.end(),
                              [](const std::string* t) { return !t->empty(); });
    if (first == named_at.end()) return;
    if (!poses.has_uvs()) {
        warnings.push_back(named + " names the texture " + **first +
                           " but has no texture coordinates; the texture is not used");
        for (std::string* t : named_at) t->clear();
        return;
    }
    // Each distinct file checked once; one that cannot be used is dropped wherever named.
    std::vector<std::string> checked;
    for (std::string* t : named_at) {
        if (t->empty() || std::find(checked.begin(), checked.end(), *t) != checked.end()) continue;
        const std::string path = *t;
        checked.push_back(path);
        std::string problem;
        if (read_gltf_texture(path, problem)) continue;
        warnings.push_back(problem + " (named by " + named +
                           "): baked without it; --texture FILE gives one");
        for (std::string* u : named_at)
            if (*u == path) u->clear();
    }
}

void check_key_time(const char* flag, double t, const Timeline& timeline) {
    if (t >= timeline.key_times.front() - 1e-9 && t <= timeline.key_times.back() + 1e-9) return;
    char text[160];
    std::snprintf(text, sizeof text, "%s %.9g: outside the keyframe times %.9g to %.9g s", flag, t,
                  timeline.key_times.front(), timeline.key_times.back());
    throw InputError(text);
}

void check_one_frame_per_file(const OutputFormat& format, const std::string& path,
                              const std::optional<FramePattern>& pattern, int64_t frames,
                              const std::string& hint) {
    if (format.files != OutputFiles::either || pattern || frames == 1) return;
    throw InputError(path + ": " + std::to_string(frames) +
                     " frames need a frame number field, e.g. frame_%04d" + format.extension +
                     " (" + hint + ")");
}

}  // namespace kb
