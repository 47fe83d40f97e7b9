// keybake's Python module (docs/python.md): the CLI's engine with numpy in and out. Nothing
// here decides anything the CLI decides: arguments become the CLI's settings (BakeFlags,
// TimingSettings), the same functions check them (same messages), and keybake.write runs
// keybake bake's own run_bake. The GIL is released while the engine works; Ctrl-C is polled
// after each frame on the calling thread and raises KeyboardInterrupt, leaving no partial file.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <atomic>
#include <climits>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <type_traits>
#include <vector>

#include "cli/command.h"
#include "core/bake.h"
#include "core/error.h"
#include "core/schemes.h"
#include "core/suggest.h"
#include "core/thread_pool.h"
#include "io/inputs.h"
#ifdef KEYBAKE_HAS_RENDER
#include "cli/render_options.h"
#endif

namespace py = pybind11;
using namespace pybind11::literals;

namespace kb {
namespace {

using Poses = std::shared_ptr<PoseSet>;

// ---- arguments -> the CLI's settings ------------------------------------------------------

// A path argument: a str, bytes (decoded as the file system does: os.fsdecode) or an
// os.PathLike.
std::string path_string(const py::handle& p) {
    return py::str(py::module_::import("os").attr("fsdecode")(p));
}

// One path or a sequence of them (files, directories, @lists, as on the command line); none
// at all is an InputError, as `keybake bake` with no inputs.
std::vector<std::string> path_list(const py::object& paths) {
    std::vector<std::string> out;
    if (py::isinstance<py::str>(paths) || py::isinstance<py::bytes>(paths) ||
        py::hasattr(paths, "__fspath__"))
        out.push_back(path_string(paths));
    else
        for (py::handle p : paths) out.push_back(path_string(p));
    if (out.empty()) throw InputError("no poses: give pose files, folders or @lists");
    return out;
}

// `times` (a sequence of seconds) as --times text, every double exactly (%.17g).
std::string times_text(const std::optional<std::vector<double>>& times) {
    std::string text;
    if (!times) return text;
    for (double t : *times) {
        char buf[40];
        std::snprintf(buf, sizeof buf, "%s%.17g", text.empty() ? "" : ",", t);
        text += buf;
    }
    if (text.empty()) throw InputError("times: empty (one time per keyframe)");
    return text;
}

// A whole number: an int or a numpy integer (anything with __index__), not a bool.
bool is_whole_number(const py::handle& h) {
    return !py::isinstance<py::bool_>(h) &&
           !py::isinstance(h, py::module_::import("numpy").attr("bool_")) && PyIndex_Check(h.ptr());
}

// `frames`: None, "A:B" (as --frames), an int (that frame), (a, b) with either side None, or
// range(a, b) (step 1).
std::string frames_text(const py::object& frames) {
    if (frames.is_none()) return "";
    if (py::isinstance<py::str>(frames)) return frames.cast<std::string>();
    auto side = [](const py::handle& h) -> std::string {
        if (h.is_none()) return "";
        if (!is_whole_number(h))
            throw InputError("frames: expected whole numbers, got " +
                             std::string(py::str(py::repr(h))));
        return std::string(py::str(py::reinterpret_steal<py::object>(PyNumber_Index(h.ptr()))));
    };
    if (is_whole_number(frames)) return side(frames);
    if (py::isinstance(frames, py::module_::import("builtins").attr("range"))) {
        if (frames.attr("step").cast<long long>() != 1)
            throw InputError("frames: a range of step 1, got " +
                             std::string(py::str(py::repr(frames))));
        return side(frames.attr("start")) + ":" + side(frames.attr("stop"));
    }
    if (py::isinstance<py::tuple>(frames) || py::isinstance<py::list>(frames)) {
        py::sequence s = frames;
        if (s.size() == 2) return side(s[0]) + ":" + side(s[1]);
    }
    throw InputError("frames: expected \"A:B\", a frame number, (A, B) or range(A, B), got " +
                     std::string(py::str(py::repr(frames))));
}

TimingSettings timing_settings(double fps, std::optional<double> duration,
                               const std::optional<std::vector<double>>& times,
                               const py::object& frames) {
    TimingSettings t;
    t.fps = fps;
    t.duration_given = duration.has_value();
    t.duration = duration.value_or(0);
    t.times = times_text(times);
    t.frames = frames_text(frames);
    return t;
}

int thread_count(std::optional<int> threads) {
    if (threads) check_range("--threads", *threads, 1, kMaxThreads);
    return threads.value_or(0);
}

// ---- Ctrl-C --------------------------------------------------------------------------------

// Polled by the engine after each frame (GIL released): takes the GIL for a moment and lets
// Python run its signal handlers. When one raises (KeyboardInterrupt), the run is cancelled;
// the exception stays set and is raised once the engine has unwound.
struct Interruption {
    std::atomic<int> cancel{0};
    void poll() {
        py::gil_scoped_acquire gil;
        if (PyErr_CheckSignals() != 0) cancel.store(SIGINT);
    }
    // After the engine stopped for `cancel`: the exception the handler raised.
    [[noreturn]] void raise() {
        if (!PyErr_Occurred()) PyErr_SetNone(PyExc_KeyboardInterrupt);
        throw py::error_already_set();
    }
};

void warn_all(const std::vector<std::string>& warnings) {
    for (const std::string& w : warnings) PyErr_WarnEx(PyExc_UserWarning, w.c_str(), 1);
}

// ---- Poses ---------------------------------------------------------------------------------

// The lock of one Poses: write() and render() on a Poses run one at a time (the run drops
// the texture coordinates or textures for itself, then gives the originals back), and the
// uvs and texture properties wait for the run to end. By address, for the life of the
// module: an address used again later shares its lock.
std::mutex& lock_of(const PoseSet& set) {
    static std::mutex registry;
    static std::map<const PoseSet*, std::mutex> locks;
    std::lock_guard<std::mutex> guard(registry);
    return locks[&set];
}

// lock_of(set) held, taken with the GIL released (a run on another thread may need the GIL
// to poll Ctrl-C before it lets go): for the properties a run changes while it runs.
std::unique_lock<std::mutex> lock_outside_gil(const PoseSet& set) {
    py::gil_scoped_release nogil;
    return std::unique_lock<std::mutex>(lock_of(set));
}

// A read-only numpy view of `data` owned by `owner` (kept alive by the array).
py::array view(const float* data, std::vector<py::ssize_t> shape, const py::object& owner) {
    std::vector<py::ssize_t> strides(shape.size());
    py::ssize_t stride = sizeof(float);
    for (size_t i = shape.size(); i-- > 0;) {
        strides[i] = stride;
        stride *= shape[i];
    }
    py::array a(py::dtype::of<float>(), shape, strides, data, owner);
    py::detail::array_proxy(a.ptr())->flags &= ~py::detail::npy_api::NPY_ARRAY_WRITEABLE_;
    return a;
}

py::array uint_view(const std::vector<uint32_t>& data, const py::object& owner) {
    py::array a(py::dtype::of<uint32_t>(), {py::ssize_t(data.size())}, {}, data.data(), owner);
    py::detail::array_proxy(a.ptr())->flags &= ~py::detail::npy_api::NPY_ARRAY_WRITEABLE_;
    return a;
}

Poses read_poses(const py::object& paths, const std::string& ext, std::optional<int> threads) {
    std::vector<std::string> inputs = path_list(paths);
    std::vector<std::string> warnings;
    auto set = std::make_shared<PoseSet>();
    {
        py::gil_scoped_release nogil;
        ThreadPool pool(thread_count(threads));
        *set = load_poses(input_paths(inputs, ext, {}), pool, warnings);
    }
    warn_all(warnings);
    return set;
}

// `a` as a C-contiguous float32 array of `shape` (-1: any extent >= 1), copied (and converted)
// once into `dst` (sized here); `what` names it in messages.
void copy_floats(const py::object& a, const char* what, std::vector<py::ssize_t> shape,
                 KeyArrays& dst, size_t count, size_t length) {
    dst.assign(count, length);
    // A view of dst (a base object keeps pybind11 from copying), filled by numpy in one pass.
    py::array target(py::dtype::of<float>(), shape, {}, dst.data(),
                     py::capsule(dst.data(), [](void*) {}));
    py::module_::import("numpy").attr("copyto")(target, a, "casting"_a = "same_kind");
    const float* p = dst.data();
    for (size_t i = 0; i < count * length; ++i)
        if (!std::isfinite(p[i]))
            throw InputError(std::string(what) + ": not a finite number (" + std::to_string(p[i]) +
                             ") at flat index " + std::to_string(i));
}

// The shape of an array-like, checked against `ndims` dimensions and a float or integer dtype.
std::vector<py::ssize_t> float_shape(const py::object& a, const char* what,
                                     std::initializer_list<int> ndims) {
    py::array arr = py::module_::import("numpy").attr("asarray")(a);
    const char kind = arr.dtype().kind();
    if (kind != 'f' && kind != 'i' && kind != 'u')
        throw InputError(std::string(what) + ": expected numbers, got an array of dtype " +
                         std::string(py::str(arr.dtype())));
    bool ok = false;
    for (int n : ndims) ok |= arr.ndim() == n;
    if (!ok) {
        std::string shape = "(";
        for (py::ssize_t i = 0; i < arr.ndim(); ++i)
            shape += (i ? ", " : "") + std::to_string(arr.shape(i));
        throw InputError(std::string(what) + ": unexpected shape " + shape +
                         (arr.ndim() == 1 ? ",)" : ")"));
    }
    return {arr.shape(), arr.shape() + arr.ndim()};
}

Poses from_arrays(const py::object& positions, const py::object& faces, const py::object& colors,
                  const py::object& uvs, const py::object& corner_uvs,
                  const std::optional<std::vector<std::string>>& names,
                  const std::string& texture) {
    auto set = std::make_shared<PoseSet>();
    std::vector<py::ssize_t> shape = float_shape(positions, "positions", {3});
    if (shape[2] != 3 || shape[0] < 1 || shape[1] < 1)
        throw InputError("positions: expected shape (poses, vertices, 3), got (" +
                         std::to_string(shape[0]) + ", " + std::to_string(shape[1]) + ", " +
                         std::to_string(shape[2]) + ")");
    const size_t p = size_t(shape[0]), m = size_t(shape[1]);
    if (m >= UINT32_MAX) throw InputError("positions: too many vertices");
    copy_floats(positions, "positions", shape, set->positions, p, 3 * m);

    if (names) {
        if (names->size() != p)
            throw InputError("names: " + std::to_string(names->size()) + " names for " +
                             std::to_string(p) + " poses");
        set->names = *names;
    } else {
        for (size_t k = 0; k < p; ++k) set->names.push_back("pose_" + std::to_string(k));
    }

    // faces: an (f, n) integer array, or a sequence of index sequences (polygons).
    set->face_offsets = {0};
    auto add_index = [&](long long v, size_t face) {
        if (v < 0 || uint64_t(v) >= m)
            throw InputError("faces[" + std::to_string(face) + "]: vertex index " +
                             (v == LLONG_MAX   ? std::string("past 2^63")
                              : v == LLONG_MIN ? std::string("below -2^63")
                                               : std::to_string(v)) +
                             " out of range (" + std::to_string(m) + " vertices)");
        set->face_indices.push_back(uint32_t(v));
    };
    auto end_face = [&](size_t face, size_t n) {
        if (n < 3)
            throw InputError("faces[" + std::to_string(face) + "]: has " + std::to_string(n) +
                             " vertices, a face needs at least 3");
        set->face_offsets.push_back(uint32_t(set->face_indices.size()));
    };
    if (py::isinstance<py::array>(faces)) {
        py::array a = faces;
        if (a.dtype().kind() != 'i' && a.dtype().kind() != 'u')
            throw InputError("faces: expected integer vertex indices, got an array of dtype " +
                             std::string(py::str(a.dtype())));
        if (a.ndim() != 2)
            throw InputError("faces: expected an (faces, n) array or a list of faces, got " +
                             std::to_string(a.ndim()) + " dimensions");
        const size_t f = size_t(a.shape(0)), n = size_t(a.shape(1));
        set->face_indices.reserve(f * n);
        // Unsigned indices as unsigned (a uint64 index past 2^63 is out of range, not negative).
        auto add_all = [&](const auto* d, auto as_index) {
            for (size_t i = 0; i < f; ++i) {
                for (size_t c = 0; c < n; ++c) add_index(as_index(d[i * n + c]), i);
                end_face(i, n);
            }
        };
        constexpr auto flags = py::array::c_style | py::array::forcecast;
        if (a.dtype().kind() == 'u')
            add_all(py::array_t<unsigned long long, flags>::ensure(a).data(),
                    [](unsigned long long v) {
                        return v > uint64_t(LLONG_MAX) ? LLONG_MAX : (long long)v;
                    });
        else
            add_all(py::array_t<long long, flags>::ensure(a).data(), [](long long v) { return v; });
    } else {
        // Each index a whole number (int, a numpy integer, anything with __index__): not a
        // float or a string, which int() would truncate or parse.
        auto list_index = [&](py::handle v, size_t face) {
            PyObject* index = PyNumber_Index(v.ptr());
            if (!index) {
                PyErr_Clear();
                throw InputError("faces[" + std::to_string(face) +
                                 "]: " + std::string(py::repr(v)) +
                                 " is not a vertex index (a whole number)");
            }
            int overflow = 0;
            const long long value = PyLong_AsLongLongAndOverflow(index, &overflow);
            Py_DECREF(index);
            return overflow > 0 ? LLONG_MAX : overflow < 0 ? LLONG_MIN : value;
        };
        size_t i = 0;
        for (py::handle face : faces) {
            size_t n = 0;
            for (py::handle v : face) {
                add_index(list_index(v, i), i);
                ++n;
            }
            end_face(i++, n);
        }
    }

    if (!colors.is_none()) {
        std::vector<py::ssize_t> c = float_shape(colors, "colors", {2, 3});
        const size_t channels = size_t(c.back());
        const bool per_pose = c.size() == 3;
        if ((channels != 3 && channels != 4) || size_t(c[c.size() - 2]) != m ||
            (per_pose && size_t(c[0]) != p))
            throw InputError(
                "colors: expected shape (vertices, 3 or 4) or (poses, vertices, 3 or "
                "4) with " +
                std::to_string(p) + " poses of " + std::to_string(m) + " vertices");
        const size_t count = per_pose ? p : 1;
        KeyArrays rgb;
        copy_floats(colors, "colors", c, rgb, count, channels * m);
        // uint8 and uint16 colours are normalized, 0..255 and 0..65535, as PLY's uchar and
        // ushort colours (and trimesh's vertex_colors) are; any other dtype is 0..1.
        const py::dtype dtype = py::module_::import("numpy").attr("asarray")(colors).attr("dtype");
        const float scale = dtype.kind() != 'u'     ? 1.0f
                            : dtype.itemsize() == 1 ? 1.0f / 255
                            : dtype.itemsize() == 2 ? 1.0f / 65535
                                                    : 1.0f;
        set->colors.assign(count, 4 * m);
        for (size_t k = 0; k < count; ++k)
            for (size_t v = 0; v < m; ++v)
                for (size_t ch = 0; ch < 4; ++ch) {
                    const float value = ch < channels ? rgb[k][channels * v + ch] * scale : 1.0f;
                    if (!(value >= 0 && value <= 1))
                        throw InputError("colors: " + std::to_string(rgb[k][channels * v + ch]) +
                                         " at pose " + std::to_string(k) + ", vertex " +
                                         std::to_string(v) + ", channel " + std::to_string(ch) +
                                         ": expected 0..1 (or a uint8 array, 0..255)");
                    set->colors[k][4 * v + ch] = value;
                }
    }
    if (!uvs.is_none()) {
        std::vector<py::ssize_t> u = float_shape(uvs, "uvs", {2});
        if (size_t(u[0]) != m || u[1] != 2)
            throw InputError("uvs: expected shape (" + std::to_string(m) + ", 2)");
        KeyArrays one;
        copy_floats(uvs, "uvs", u, one, 1, 2 * m);
        set->uvs.assign(one.data(), one.data() + 2 * m);
    }
    if (!corner_uvs.is_none()) {
        if (!uvs.is_none()) throw InputError("uvs and corner_uvs: give one of them");
        std::vector<py::ssize_t> u = float_shape(corner_uvs, "corner_uvs", {2});
        const size_t corners = set->face_indices.size();
        if (size_t(u[0]) != corners || u[1] != 2)
            throw InputError("corner_uvs: expected shape (" + std::to_string(corners) +
                             ", 2), one per face corner in face order");
        KeyArrays one;
        copy_floats(corner_uvs, "corner_uvs", u, one, 1, 2 * corners);
        set->corner_uvs.assign(one.data(), one.data() + 2 * corners);
        split_corner_uvs(*set);  // as the readers do: a vertex per distinct UV at seams
    }
    set->texture = texture;
    return set;
}

// ---- timing and weights --------------------------------------------------------------------

std::vector<double> key_times(const Poses& poses, std::optional<double> duration,
                              const std::optional<std::vector<double>>& times) {
    return timeline_for(timing_settings(30, duration, times, py::none()), poses->keyframe_count())
        .key_times;
}

py::array_t<double> frame_times(const Poses& poses, double fps, std::optional<double> duration,
                                const std::optional<std::vector<double>>& times,
                                const py::object& frames) {
    TimingSettings t = timing_settings(fps, duration, times, frames);
    Timeline timeline = timeline_for(t, poses->keyframe_count());
    FrameRange range = frame_range_for(t, timeline.frame_count());
    py::array_t<double> out(range.count());
    double* d = out.mutable_data();
    for (int64_t f = range.first; f < range.last; ++f) d[f - range.first] = timeline.frame_time(f);
    return out;
}

std::vector<std::pair<uint32_t, double>> weights(const std::string& scheme,
                                                 const std::vector<double>& times, double t) {
    Scheme s = scheme_for(scheme);
    Timeline timeline = make_timeline(times.size(), 0, times, 30);  // checks the times
    if (times.size() < 2) throw InputError("key_times: at least 2 keyframe times are needed");
    check_key_time("t", t, timeline);  // as --time: a finite time within the keyframes'
    std::vector<std::pair<uint32_t, double>> out;
    for (const KeyWeight& kw : scheme_weights(s, timeline.key_times, t))
        out.emplace_back(kw.key, kw.weight);
    return out;
}

std::vector<double> segment_times(const std::string& scheme, const std::vector<double>& times) {
    Scheme s = scheme_for(scheme);
    make_timeline(times.size(), 0, times, 30);  // checks the times
    if (times.size() < 2) throw InputError("key_times: at least 2 keyframe times are needed");
    return scheme_segment_times(s, times);
}

// ---- baking --------------------------------------------------------------------------------

// What bake() and frames() share: the checked timing, scheme and backend for one run.
struct Run {
    Poses poses;
    Timeline timeline;
    Scheme scheme = Scheme::bezier2;
    FrameRange range;
    std::unique_ptr<ThreadPool> pool;
    std::unique_ptr<Backend> backend;
    std::string device_note;

    Run(Poses p, const std::string& scheme_name, double fps, std::optional<double> duration,
        const std::optional<std::vector<double>>& times, const py::object& frames,
        const std::string& device, std::optional<int> threads, int cuda_block)
        : poses(std::move(p)) {
        scheme = scheme_for(scheme_name);
        check_one_of("--device", device, {"auto", "cpu", "cuda"});
        const int thread_setting = thread_count(threads);
        if (poses->keyframe_count() < 2)
            throw InputError("at least 2 keyframes are needed to bake, got " +
                             std::to_string(poses->keyframe_count()));
        TimingSettings t = timing_settings(fps, duration, times, frames);
        timeline = timeline_for(t, poses->keyframe_count());
        range = frame_range_for(t, timeline.frame_count());
        DeviceChoice choice = choose_device(device, cuda_block);
        choice.quiet = true;
        pool = std::make_unique<ThreadPool>(thread_setting);
        backend = make_backend(choice, *poses, *pool, scheme);
        device_note = choice.note;
    }
};

// Copies each frame's positions into one (N, m, 3) array.
class ArraySink final : public FrameSink {
public:
    ArraySink(float* out, size_t m, int64_t first) : out_(out), m_(m), first_(first) {}
    void write_frame(const Frame& frame) override {
        std::memcpy(out_ + size_t(frame.index - first_) * 3 * m_, frame.positions,
                    3 * m_ * sizeof(float));
    }

private:
    float* out_;
    size_t m_;
    int64_t first_;
};

py::array_t<float> bake_array(const Poses& poses, const std::string& scheme, double fps,
                              std::optional<double> duration,
                              const std::optional<std::vector<double>>& times,
                              const py::object& frames, const std::string& device,
                              std::optional<int> threads, int cuda_block) {
    Run run(poses, scheme, fps, duration, times, frames, device, threads, cuda_block);
    const size_t m = poses->vertex_count();
    py::array_t<float> out({py::ssize_t(run.range.count()), py::ssize_t(m), py::ssize_t(3)});
    ArraySink sink(out.mutable_data(), m, run.range.first);
    Interruption stop;
    BakeHooks hooks;
    hooks.cancel = &stop.cancel;
    hooks.progress = [&stop](int64_t, int64_t) { stop.poll(); };
    try {
        py::gil_scoped_release nogil;
        bake(BakeContext{*poses, run.timeline, run.scheme, run.range}, *run.backend, sink, hooks);
    } catch (const Cancelled&) {
        stop.raise();
    }
    return out;
}

// keybake.frames(): one frame per next(), blended into a new (m, 3) array; memory does not
// grow with the frame count (the caller keeps what it keeps).
class FrameIterator {
public:
    explicit FrameIterator(std::unique_ptr<Run> run)
        : run_(std::move(run)), f_(run_->range.first) {}

    // One next() at a time (threads sharing the iterator take turns; its backend and pool
    // blend one frame at a time), waited for with the GIL released.
    py::tuple next() {
        std::unique_lock<std::mutex> turn;
        {
            py::gil_scoped_release nogil;
            turn = std::unique_lock<std::mutex>(*mutex_);
        }
        if (f_ >= run_->range.last) throw py::stop_iteration();
        const int64_t f = f_++;
        BakeContext context{*run_->poses, run_->timeline, run_->scheme, run_->range};
        FrameWeights w = frame_weights(context, f);
        const size_t m = run_->poses->vertex_count();
        py::array_t<float> out({py::ssize_t(m), py::ssize_t(3)});
        float* data = out.mutable_data();
        {
            py::gil_scoped_release nogil;
            run_->backend->blend(w.weights, data, nullptr);
        }
        return py::make_tuple(f, w.time, out);
    }
    int64_t remaining() const { return run_->range.last - f_; }

private:
    std::unique_ptr<Run> run_;
    int64_t f_;
    std::unique_ptr<std::mutex> mutex_ = std::make_unique<std::mutex>();  // movable iterator
};

// ---- writing -------------------------------------------------------------------------------

py::object json_to_python(const nlohmann::json& j) {
    return py::module_::import("json").attr("loads")(j.dump());
}

// Runs a command (run_bake, run_render) on `given` (null: it reads its inputs) with the GIL
// released and Ctrl-C polled, one at a time under `serial` when set; returns its summary as
// a dict, its warnings issued as UserWarning when `quiet` (else it printed them). The run
// may drop the texture (--no-texture, an unreadable one) or the materials' textures: the
// caller's Poses keep theirs.
template <class Command>
py::object run_command(const Poses& given, bool quiet, std::mutex* serial, Command command) {
    Interruption stop;
    RunHooks hooks{&stop.cancel, [&stop] { stop.poll(); }};
    nlohmann::json summary;
    try {
        py::gil_scoped_release nogil;
        std::unique_lock<std::mutex> lock;
        if (serial) lock = std::unique_lock<std::mutex>(*serial);
        if (!given) {
            summary = command(nullptr, hooks);
        } else {
            // The run works on copies of what it may drop; the originals wait here and go
            // back after it, in the same buffers (a numpy view of Poses.uvs points into
            // them), while other runs on this Poses wait.
            std::lock_guard<std::mutex> own(lock_of(*given));
            struct Restore {
                PoseSet& set;
                std::vector<float> uvs;
                std::string texture;
                std::vector<Material> materials;  // and each one's texture
                explicit Restore(PoseSet& s)
                    : set(s), uvs(std::move(s.uvs)), texture(s.texture), materials(s.materials) {
                    set.uvs = uvs;
                }
                ~Restore() {
                    set.uvs = std::move(uvs);
                    set.texture = std::move(texture);
                    set.materials = std::move(materials);
                }
            } restore(*given);
            summary = command(given.get(), hooks);
        }
    } catch (const Interrupted&) {
        stop.raise();
    }
    py::object result = json_to_python(summary);
    if (quiet && result.contains("warnings"))
        warn_all(result["warnings"].cast<std::vector<std::string>>());
    return result;
}

py::object write_outputs(const py::object& poses, const py::object& output,
                         const std::string& scheme, double fps, std::optional<double> duration,
                         const std::optional<std::vector<double>>& times, const py::object& frames,
                         std::optional<double> time, const std::string& device,
                         std::optional<int> threads, int cuda_block, const std::string& gltf_curve,
                         const std::string& sparse, const std::string& up, bool compress,
                         bool ascii, const py::object& texture, bool no_texture, bool overwrite,
                         bool skip_existing, bool clean, bool dry_run, bool quiet,
                         const std::string& ext) {
    BakeFlags s;
    s.ext = ext;
    Poses given;
    if (py::isinstance<PoseSet>(poses))
        given = poses.cast<Poses>();
    else
        s.inputs = path_list(poses);
    s.output = path_string(output);
    s.timing = timing_settings(fps, duration, times, frames);
    if (time) {
        s.time = *time;
        s.given.insert("--time");
    }
    s.scheme = scheme;
    s.device = device;
    if (threads) s.given.insert("--threads");
    s.threads = threads.value_or(0);
    s.cuda_block = cuda_block;
    s.gltf_curve = gltf_curve;
    s.sparse = sparse;
    s.up = up;
    s.compress = compress;
    s.ascii = ascii;
    if (!texture.is_none()) s.texture = path_string(texture);
    s.no_texture = no_texture;
    s.no_overwrite = !overwrite;
    s.skip_existing = skip_existing;
    s.clean = clean;
    s.dry_run = dry_run;
    s.json = true;  // nothing on stdout: the summary is returned
    s.quiet = quiet;

    return run_command(given, quiet, nullptr,
                       [&s](PoseSet* p, const RunHooks& h) { return run_bake(s, p, h); });
}

#ifdef KEYBAKE_HAS_RENDER
// keybake.render(poses, output, **options): each option is the render flag of its name
// (width=640 is --width 640, camera_distance is --camera-distance), given as on the command
// line, so the same checks apply.
struct RenderOption {
    const char* name;
    void (*set)(RenderFlags&, const py::handle&);
};

template <class T>
T option_value(const py::handle& h, const char* name) {
    try {
        if constexpr (std::is_same_v<T, bool>) {
            if (!py::isinstance<py::bool_>(h)) throw py::cast_error();
        } else if constexpr (std::is_integral_v<T>) {
            if (!is_whole_number(h)) throw py::cast_error();
            return py::reinterpret_steal<py::object>(PyNumber_Index(h.ptr())).cast<T>();
        }
        if constexpr (std::is_same_v<T, std::string>)
            if (!py::isinstance<py::str>(h)) return path_string(h);
        return h.cast<T>();
    } catch (const py::cast_error&) {
        throw InputError(std::string(name) + "=" + std::string(py::str(py::repr(h))) +
                         ": expected " +
                         (std::is_same_v<T, bool>       ? "True or False"
                          : std::is_integral_v<T>       ? "a whole number"
                          : std::is_floating_point_v<T> ? "a number"
                                                        : "a string"));
    }
}

#define KB_OPTION(field)                                                                          \
    RenderOption {                                                                                \
#field, [](RenderFlags & f,                                                               \
                   const py::handle& h) { f.field = option_value<decltype(f.field)>(h, #field); } \
    }
const RenderOption kRenderOptions[] = {
    KB_OPTION(contact_sheet),
    KB_OPTION(scheme),
    KB_OPTION(device),
    KB_OPTION(threads),
    KB_OPTION(no_texture),
    KB_OPTION(skip_existing),
    KB_OPTION(dry_run),
    KB_OPTION(quiet),
    KB_OPTION(width),
    KB_OPTION(height),
    KB_OPTION(samples),
    KB_OPTION(background),
    KB_OPTION(shading),
    KB_OPTION(wireframe),
    KB_OPTION(up),
    KB_OPTION(fov),
    KB_OPTION(azimuth),
    KB_OPTION(elevation),
    KB_OPTION(camera_distance),
    KB_OPTION(turntable),
    KB_OPTION(animate),
    KB_OPTION(time),
    KB_OPTION(pose),
    KB_OPTION(png_compression),
    KB_OPTION(png_filter),
    KB_OPTION(encode_threads),
    KB_OPTION(sheet_cell),
    KB_OPTION(sheet_columns),
    KB_OPTION(video_codec),
    KB_OPTION(crf),
    KB_OPTION(label),
    KB_OPTION(label_corner),
    KB_OPTION(html),
    {"fps",
     [](RenderFlags& f, const py::handle& h) { f.timing.fps = option_value<double>(h, "fps"); }},
    {"duration",
     [](RenderFlags& f, const py::handle& h) {
         f.timing.duration = option_value<double>(h, "duration");
         f.timing.duration_given = true;
     }},
    {"times",
     [](RenderFlags& f, const py::handle& h) {
         // A sequence of seconds, as write()'s times (a string would be taken apart).
         if (py::isinstance<py::str>(h) || py::isinstance<py::bytes>(h))
             throw InputError("times=" + std::string(py::repr(h)) +
                              ": expected a sequence of seconds, one per keyframe");
         try {
             f.timing.times = times_text(h.cast<std::vector<double>>());
         } catch (const py::cast_error&) {
             throw InputError("times=" + std::string(py::repr(h)) +
                              ": expected a sequence of seconds, one per keyframe");
         }
     }},
    {"times_file",
     [](RenderFlags& f, const py::handle& h) { f.timing.times_file = path_string(h); }},
    {"ext",
     [](RenderFlags& f, const py::handle& h) { f.ext = option_value<std::string>(h, "ext"); }},
    {"frames",
     [](RenderFlags& f, const py::handle& h) {
         f.timing.frames = frames_text(py::reinterpret_borrow<py::object>(h));
     }},
};
#undef KB_OPTION

py::object render_outputs(const py::object& poses, const py::object& output, py::kwargs options) {
    RenderFlags s;
    Poses given;
    if (py::isinstance<PoseSet>(poses))
        given = poses.cast<Poses>();
    else
        s.inputs = path_list(poses);
    if (!output.is_none()) s.output = path_string(output);
    s.quiet = true;
    std::vector<std::string> names;
    for (const RenderOption& o : kRenderOptions) names.push_back(o.name);
    for (auto [key, value] : options) {
        const std::string name = py::str(key);
        const RenderOption* option = nullptr;
        for (const RenderOption& o : kRenderOptions)
            if (name == o.name) option = &o;
        if (!option)
            throw InputError("render: no option " + name + did_you_mean(name, names) +
                             " (the options are the flags of keybake render, e.g. "
                             "camera_distance for --camera-distance)");
        if (value.is_none()) continue;  // None: not given
        option->set(s, value);
        std::string flag = "--" + name;
        for (char& c : flag)
            if (c == '_') c = '-';
        s.given.insert(flag);
    }
    s.json = true;

    static std::mutex one_render;  // one render at a time per process (one OSMesa thread)
    return run_command(given, s.quiet, &one_render,
                       [&s](PoseSet* p, const RunHooks& h) { return run_render(s, p, h); });
}
#endif

}  // namespace
}  // namespace kb

PYBIND11_MODULE(_keybake, m) {
    using namespace kb;
    m.doc() = "keybake's engine: keyframe poses in, interpolated frames out (docs/python.md)";

    static py::exception<InputError> input_error(m, "InputError", PyExc_ValueError);
    static py::exception<UnavailableError> unavailable_error(m, "UnavailableError",
                                                             PyExc_RuntimeError);
    py::register_exception_translator([](std::exception_ptr p) {
        try {
            if (p) std::rethrow_exception(p);
        } catch (const InputError& e) {
            PyErr_SetString(input_error.ptr(), e.what());
        } catch (const UnavailableError& e) {
            PyErr_SetString(unavailable_error.ptr(), e.what());
        } catch (const OutputError& e) {
            PyErr_SetString(PyExc_OSError, e.what());
        }
    });

    m.attr("__version__") = KEYBAKE_VERSION;
#ifdef KEYBAKE_HAS_CUDA
    m.attr("has_cuda") = true;
#else
    m.attr("has_cuda") = false;
#endif
    m.attr("schemes") = scheme_names();

    py::class_<PoseSet, Poses>(m, "Poses", R"doc(
The keyframes of one bake: every pose's positions, one shared face list, optional colours and
texture coordinates. Make one with keybake.read_poses(paths) or Poses.from_arrays(...).)doc")
        .def_static("from_arrays", &from_arrays, "positions"_a, "faces"_a, "colors"_a = py::none(),
                    "uvs"_a = py::none(), "corner_uvs"_a = py::none(), "names"_a = py::none(),
                    "texture"_a = "",
                    R"doc(
Poses from numpy data. positions: (poses, vertices, 3), any float or integer dtype, any
layout (converted once to float32). faces: an (f, n) integer array (triangles: n = 3) or a
sequence of index sequences (polygons of any size >= 3). colors: (vertices, 3|4) for every
pose, or (poses, vertices, 3|4) to blend them, in 0..1 (uint8: 0..255, uint16: 0..65535).
uvs: (vertices, 2), v up; or corner_uvs: (corners, 2), one per face corner in face order
(Blender's UV layers, MeshLab's texcoord), split into per-vertex UVs at seams as the readers
do (vertex_count grows). names: one per pose (messages and glTF target names; default
pose_0, pose_1, ...). texture: the base colour image (PNG or JPEG) the outputs reference.
Raises keybake.InputError for a wrong shape, a non-finite value or a face index out of
range.)doc")
        .def_property_readonly(
            "positions",
            [](py::object self) {
                const PoseSet& s = self.cast<const PoseSet&>();
                return view(s.positions.data(),
                            {py::ssize_t(s.keyframe_count()), py::ssize_t(s.vertex_count()), 3},
                            self);
            },
            "(poses, vertices, 3) float32, read-only: a view of the keyframes, not a copy")
        .def_property_readonly(
            "colors",
            [](py::object self) -> py::object {
                const PoseSet& s = self.cast<const PoseSet&>();
                if (!s.has_colors()) return py::none();
                return view(s.colors.data(),
                            {py::ssize_t(s.colors.size()), py::ssize_t(s.vertex_count()), 4}, self);
            },
            "(poses, vertices, 4) float32 RGBA view when colours blend, (1, vertices, 4) when "
            "pose 0's are used for every frame, or None")
        .def_property_readonly(
            "uvs",
            [](py::object self) -> py::object {
                const PoseSet& s = self.cast<const PoseSet&>();
                auto lock = lock_outside_gil(s);  // not the copy a run works on
                if (!s.has_uvs()) return py::none();
                return view(s.uvs.data(), {py::ssize_t(s.vertex_count()), 2}, self);
            },
            "(vertices, 2) float32 texture coordinates (v up) view, or None")
        .def_property_readonly(
            "faces",
            [](const PoseSet& s) {
                py::list faces(s.face_count());
                for (size_t f = 0; f < s.face_count(); ++f) {
                    py::tuple face(s.face_offsets[f + 1] - s.face_offsets[f]);
                    for (uint32_t c = s.face_offsets[f]; c < s.face_offsets[f + 1]; ++c)
                        face[c - s.face_offsets[f]] = s.face_indices[c];
                    faces[f] = face;
                }
                return faces;
            },
            "The faces as a list of vertex index tuples (a new list)")
        .def_property_readonly(
            "face_offsets",
            [](py::object self) {
                return uint_view(self.cast<const PoseSet&>().face_offsets, self);
            },
            "uint32 view: face f is face_indices[face_offsets[f]:face_offsets[f + 1]]")
        .def_property_readonly(
            "face_indices",
            [](py::object self) {
                return uint_view(self.cast<const PoseSet&>().face_indices, self);
            },
            "uint32 view of every face's vertex indices, face after face")
        .def_property_readonly("count", &PoseSet::keyframe_count, "Number of poses (keyframes)")
        .def_property_readonly("vertex_count", &PoseSet::vertex_count)
        .def_property_readonly("face_count", &PoseSet::face_count)
        .def_readonly("names", &PoseSet::names, "One name per pose (the input paths)")
        .def_property_readonly(
            "texture",
            [](const PoseSet& s) {
                auto lock = lock_outside_gil(s);
                return s.texture;
            },
            "The base colour texture file, or ''")
        .def("__len__", &PoseSet::keyframe_count)
        .def("__repr__", [](const PoseSet& s) {
            return "<keybake.Poses: " + std::to_string(s.keyframe_count()) + " poses of " +
                   std::to_string(s.vertex_count()) + " vertices, " +
                   std::to_string(s.face_count()) + " faces>";
        });

    m.def("read_poses", &read_poses, "paths"_a, "ext"_a = "", "threads"_a = py::none(),
          R"doc(
Reads pose files as keybake bake does: files, directories (their pose files in natural order)
and @list.txt files; ext picks one pose type from directories. Every pose must share the first
one's vertices and faces. Raises keybake.InputError naming the file and the problem.)doc");

    m.def("key_times", &key_times, "poses"_a, "duration"_a = py::none(), "times"_a = py::none(),
          "The keyframe times in seconds: times as given (checked), else uniform over duration "
          "(default 0.2 s per keyframe interval)");
    m.def("timeline", &frame_times, "poses"_a, "fps"_a = 30.0, "duration"_a = py::none(),
          "times"_a = py::none(), "frames"_a = py::none(),
          "The times of the frames a bake with these settings produces (float64 array): "
          "t_f = t_0 + f / fps for the frames selected (frames: \"A:B\", F, (A, B), range)");
    m.def("weights", &weights, "scheme"_a, "key_times"_a, "t"_a,
          "The scheme's keyframe weights at time t (from the first keyframe time to the last): a "
          "list of (keyframe, weight), summing to 1");

    m.def("segment_times", &segment_times, "scheme"_a, "key_times"_a,
          "The times where the scheme's polynomial pieces meet (first and last keyframe time "
          "included): between two neighbours every weight is one polynomial in t");
    m.def(
        "degree",
        [](const std::string& scheme, long long keyframes) {
            if (keyframes < 2)
                throw InputError("keyframes " + std::to_string(keyframes) +
                                 ": at least 2 keyframes are needed");
            return scheme_degree(scheme_for(scheme), size_t(keyframes));
        },
        "scheme"_a, "keyframes"_a,
        "The highest degree in t of the scheme's weights on one piece (bezier: keyframes - 1)");

    py::class_<FrameIterator>(m, "FrameIterator", "Yields (frame_index, time, positions)")
        .def("__iter__", [](py::object self) { return self; })
        .def("__next__", &FrameIterator::next)
        .def("__len__", &FrameIterator::remaining);

    m.def("bake", &bake_array, "poses"_a, "scheme"_a = "bezier2", "fps"_a = 30.0,
          "duration"_a = py::none(), "times"_a = py::none(), "frames"_a = py::none(),
          "device"_a = "auto", "threads"_a = py::none(), "cuda_block"_a = 256,
          R"doc(
Every frame of the bake as one (frames, vertices, 3) float32 array: the positions
keybake bake writes, from the same engine (device "auto", "cpu" or "cuda").)doc");
    m.def(
        "frames",
        [](const Poses& poses, const std::string& scheme, double fps,
           std::optional<double> duration, const std::optional<std::vector<double>>& times,
           const py::object& frames, const std::string& device, std::optional<int> threads,
           int cuda_block) {
            return FrameIterator(std::make_unique<Run>(poses, scheme, fps, duration, times, frames,
                                                       device, threads, cuda_block));
        },
        "poses"_a, "scheme"_a = "bezier2", "fps"_a = 30.0, "duration"_a = py::none(),
        "times"_a = py::none(), "frames"_a = py::none(), "device"_a = "auto",
        "threads"_a = py::none(), "cuda_block"_a = 256,
        R"doc(
An iterator over the frames of the bake, one at a time: (frame_index, time, positions), each
positions a new (vertices, 3) float32 array. Memory does not grow with the frame count.)doc");

#ifdef KEYBAKE_HAS_RENDER
    m.attr("has_render") = true;
    m.def("render", &render_outputs, "poses"_a, "output"_a = py::none(), R"doc(
Renders what `keybake render POSES -o OUTPUT` renders (PNG frames, a GIF, MP4/WebM video, a
contact sheet, a review page), through the same renderer plugin, and returns the summary
`keybake render --json` prints, as a dict. poses: a keybake.Poses, or paths. Every other
option is the render flag of its name: width=640 is --width 640, camera_distance=3 is
--camera-distance 3, turntable=120, animate=True, label="{frame}", contact_sheet="sheet.png",
fps, duration, times, frames as in bake(), times_file and ext as --times-file and --ext. None
leaves an option out. Raises as write().)doc");
#else
    m.attr("has_render") = false;
#endif
    m.def("write", &write_outputs, "poses"_a, "output"_a, "scheme"_a = "bezier2", "fps"_a = 30.0,
          "duration"_a = py::none(), "times"_a = py::none(), "frames"_a = py::none(),
          "time"_a = py::none(), "device"_a = "auto", "threads"_a = py::none(),
          "cuda_block"_a = 256, "gltf_curve"_a = "sampled", "sparse"_a = "auto", "up"_a = "y",
          "compress"_a = false, "ascii"_a = false, "texture"_a = py::none(), "no_texture"_a = false,
          "overwrite"_a = true, "skip_existing"_a = false, "clean"_a = false, "dry_run"_a = false,
          "quiet"_a = true, "ext"_a = "",
          R"doc(
Writes what `keybake bake POSES -o OUTPUT` writes with the same options (the same bytes), and
returns the summary `keybake bake --json` prints, as a dict. poses: a keybake.Poses, or paths
as for read_poses (ext: the pose type read from folders, as --ext). Warnings are issued as
UserWarning (quiet=False prints the CLI's messages on stderr instead). Raises
keybake.InputError, keybake.UnavailableError, OSError; Ctrl-C raises KeyboardInterrupt and
leaves no partial file.)doc");
}
