// keybake-gpu-check: every GPU claim of docs/cuda.md settled in one run, with its own
// assertions (no GoogleTest, no package beyond CMake, nvcc and a C++20 compiler).
//
//   agreement   GPU vs CPU for every scheme at 3k, 200k and 2M vertices, default and small
//               chunks, staged and straight into pinned frame buffers, positions, colours and
//               normals: the largest difference, and bit-equality (claimed: --fmad=false on
//               the GPU, -ffp-contract=off on the CPU);
//   limits      device-to-device copy and pinned host<->device bandwidth, measured in this run;
//   per frame   at 200k, 2M and 10M vertices on the real chunked path: the kernel (CUDA
//               events), the pinned device-to-host copy of one frame, and a whole blend() into
//               the bake loop's pinned buffers (host clock);
//   end to end  a per-frame bake through core's bake loop (raw frame files) on the GPU and on
//               the CPU backend of the same machine: frames/s, the ratio, the files compared.
//
// Judged against docs/cuda.md#targets: kernel >= 0.8 x device-to-device copy at 10M vertices,
// copy-back >= 0.7 x pinned device-to-host at 10M, GPU frames equal to the CPU's. Without a
// usable GPU it runs the CPU side (the CPU backend against float64, thread counts agreeing)
// and exits 3 saying why. Prints a table, then one JSON object on the last line.
// Exit: 0 every check passed, 1 a check failed, 2 bad usage, 3 no usable GPU.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <memory>
#include <random>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "core/backend.h"
#include "core/bake.h"
#include "core/frame_sink.h"
#include "core/normals.h"
#include "core/stopwatch.h"
#include "core/thread_pool.h"
#include "core/timeline.h"
#include "core/triangulate.h"
#include "samples/figure/figure.h"
#ifdef KEYBAKE_HAS_CUDA
#include "cuda/blend_timing.h"
#include "cuda/cuda_backend.h"
#endif

namespace kb {
namespace {

namespace fs = std::filesystem;

// ---- results: printed as a table, collected as JSON ----

struct Results {
    std::string json = "{";
    int failures = 0;

    void field(const std::string& key, const std::string& raw) {
        if (json.size() > 1) json += ",";
        json += "\"" + key + "\":" + raw;
    }
    void number(const std::string& key, double v) {
        char text[48];
        std::snprintf(text, sizeof text, std::isfinite(v) ? "%.6g" : "null", v);
        field(key, text);
    }
    void text(const std::string& key, const std::string& v) {
        std::string e;
        for (char c : v) e += c == '"' || c == '\\' ? std::string("\\") + c : std::string(1, c);
        field(key, "\"" + e + "\"");
    }
    // Not judged: an INFO line and {"name": {"info": true, ...}} in the JSON.
    void note(const std::string& name, const std::string& detail, const std::string& extra_json) {
        std::printf("  %-4s %-58s %s\n", "INFO", name.c_str(), detail.c_str());
        std::fflush(stdout);
        field(name, "{\"info\":true," + extra_json + "}");
    }
    // One judged check: a PASS/FAIL line and {"name": {"pass": b, ...}} in the JSON.
    void check(const std::string& name, bool pass, const std::string& detail,
               const std::string& extra_json = "") {
        std::printf("  %-4s %-58s %s\n", pass ? "PASS" : "FAIL", name.c_str(), detail.c_str());
        std::fflush(stdout);
        failures += !pass;
        std::string e;
        for (char c : detail)
            e += c == '"' || c == '\\' ? std::string("\\") + c : std::string(1, c);
        field(name, std::string("{\"pass\":") + (pass ? "true" : "false") + ",\"detail\":\"" + e +
                        "\"" + (extra_json.empty() ? "" : "," + extra_json) + "}");
    }
};

std::string fmt(const char* f, double a, double b = 0, double c = 0, double d = 0) {
    char text[256];
    std::snprintf(text, sizeof text, f, a, b, c, d);
    return text;
}

// ---- inputs ----

PoseSet figure_poses(int keyframes, size_t vertices) {
    FigureOptions o;
    o.keyframes = keyframes;
    o.target_vertices = vertices;
    return make_figure_pose_set(o);
}

#ifdef KEYBAKE_HAS_CUDA
// Three poses of m random vertices, no faces to speak of: for timing at 10M, where the figure
// would take longer to build than the measurement.
PoseSet random_poses(size_t m) {
    PoseSet set;
    std::mt19937 rng(7);
    std::uniform_real_distribution<float> d(-1.0f, 1.0f);
    for (int k = 0; k < 3; ++k) {
        Mesh mesh;
        mesh.positions.resize(3 * m);
        for (float& x : mesh.positions) x = d(rng);
        mesh.face_offsets = {0, 3};
        mesh.face_indices = {0, 1, 2};
        add_pose(set, std::move(mesh), "r" + std::to_string(k));
    }
    return set;
}
#endif

// The frames checked: every `step`-th of the 30 fps timeline, the last one included.
std::vector<int64_t> frames_of(const Timeline& timeline, int64_t step) {
    std::vector<int64_t> frames;
    for (int64_t f = 0; f < timeline.frame_count(); f += step) frames.push_back(f);
    if (frames.back() != timeline.frame_count() - 1) frames.push_back(timeline.frame_count() - 1);
    return frames;
}

// How far `got` is from `want`: the largest |difference| and the number of floats that are
// not bit-identical (a NaN sentinel left in `got` counts as infinitely far).
struct Difference {
    double largest = 0;
    size_t differing = 0;
    void add(const std::vector<float>& got, const std::vector<float>& want) {
        for (size_t i = 0; i < want.size(); ++i) {
            if (std::memcmp(&got[i], &want[i], sizeof(float)) == 0) continue;
            differing += 1;
            double d = std::fabs(double(got[i]) - double(want[i]));
            largest = std::max(largest, std::isnan(d) ? INFINITY : d);
        }
    }
};

// ---- CPU side: the CPU backend against float64, and across thread counts ----

void cpu_side(Results& r, int threads) {
    std::printf("\ncpu: the CPU backend against float64, and 1 thread against %d\n", threads);
    for (size_t size : {size_t(3000), size_t(200000)}) {
        PoseSet poses = figure_poses(11, size);
        const size_t m = poses.vertex_count();
        Timeline timeline = make_timeline(poses.keyframe_count(), 0, {}, 30);
        ThreadPool one(1), many(threads);
        auto cpu1 = make_cpu_backend(poses, one), cpun = make_cpu_backend(poses, many);
        double largest = 0, scale = 0;
        for (float x : poses.positions[0]) scale = std::max(scale, double(std::fabs(x)));
        Difference threads_diff;
        std::vector<float> a(3 * m), b(3 * m), ca(4 * m), cb(4 * m);
        for (Scheme scheme : all_schemes())
            for (int64_t f : frames_of(timeline, 5)) {
                auto w = scheme_weights(scheme, timeline.key_times, timeline.frame_time(f));
                cpu1->blend(w, a.data(), ca.data());
                cpun->blend(w, b.data(), cb.data());
                threads_diff.add(b, a);
                threads_diff.add(cb, ca);
                for (size_t i = 0; i < 3 * m; ++i) {
                    double want = 0;
                    for (const KeyWeight& kw : w) want += kw.weight * poses.positions[kw.key][i];
                    largest = std::max(largest, std::fabs(double(a[i]) - want));
                }
            }
        std::string what = "cpu float64 " + std::to_string(m) + " vertices";
        r.check(what, largest <= 1e-5 * scale,
                fmt("largest |error| %.3g (limit 1e-5 x %.3g)", largest, scale),
                "\"largest\":" + fmt("%.6g", largest));
        r.check("cpu threads " + std::to_string(m) + " vertices", threads_diff.differing == 0,
                fmt("%.0f floats differ between 1 and N threads", double(threads_diff.differing)));
    }
}

#ifdef KEYBAKE_HAS_CUDA

// ---- GPU: agreement ----

void agreement(Results& r, int threads) {
    std::printf("\nagreement: GPU vs CPU, every scheme, colours and normals\n");
    ThreadPool pool(threads);
    for (size_t size : {size_t(3000), size_t(200000), size_t(2000000)}) {
        PoseSet poses = figure_poses(size >= 2000000 ? 7 : 11, size);
        const size_t m = poses.vertex_count();
        std::vector<uint32_t> triangles =
            triangulate(poses.positions[0].data(), m, poses.face_offsets, poses.face_indices);
        Timeline timeline = make_timeline(poses.keyframe_count(), 0, {}, 30);
        auto cpu = make_cpu_backend(poses, pool);
        for (size_t chunk : {size_t(1) << 19, size_t(4099)})
            for (bool direct : {false, true}) {
                if (size >= 2000000 && chunk == 4099 && !direct)
                    continue;  // 2 x 488 chunks is enough
                CudaOptions o;
                o.chunk_vertices = chunk;
                // The buffers outlive the backend that pins them (an exception unwinds both).
                std::vector<float> gp(3 * m), gc(4 * m), gn(3 * m), cp(3 * m), cc(4 * m);
                CudaBackend gpu(poses, o);
                gpu.set_triangles(triangles);
                if (direct) gpu.use_frame_buffers({{gp.data(), gp.size()}, {gc.data(), gc.size()}});
                Difference pos, col, nor;
                size_t frames = 0;
                for (Scheme scheme : all_schemes())
                    for (int64_t f : frames_of(timeline, size >= 2000000 ? 15 : 5)) {
                        auto w = scheme_weights(scheme, timeline.key_times, timeline.frame_time(f));
                        for (auto* v : {&gp, &gc, &gn}) std::fill(v->begin(), v->end(), NAN);
                        gpu.blend_with_normals(w, gp.data(), gc.data(), gn.data());
                        cpu->blend(w, cp.data(), cc.data());
                        std::vector<float> cn = vertex_normals(cp.data(), m, triangles);
                        pos.add(gp, cp);
                        col.add(gc, cc);
                        nor.add(gn, cn);
                        frames += 1;
                    }
                CudaTransfers t = gpu.transfers();
                gpu.use_frame_buffers({});
                std::string what = "agree " + std::to_string(m) + " v, chunk " +
                                   std::to_string(chunk) + (direct ? ", direct" : ", staged");
                bool same = pos.differing == 0 && col.differing == 0 && nor.differing == 0;
                bool path = direct ? t.direct_frames == t.frames : t.direct_frames == 0;
                r.check(what, same && path,
                        fmt("%.0f frames; differing floats: positions %.0f, colours %.0f, ",
                            double(frames), double(pos.differing), double(col.differing)) +
                            fmt("normals %.0f; largest %.3g", double(nor.differing),
                                std::max({pos.largest, col.largest, nor.largest})) +
                            (path ? "" : "; copy path not the one asked for"),
                        "\"largest\":" +
                            fmt("%.6g", std::max({pos.largest, col.largest, nor.largest})));
            }
    }
}

// ---- GPU: the keyframe ring (a streamed set through the bake loop) ----

// Compares each frame the bake loop hands it with the CPU's blend of a held set.
class CompareSink final : public FrameSink {
public:
    CompareSink(const PoseSet& held, Backend& cpu) : held_(held), cpu_(cpu) {
        cp_.resize(3 * held.vertex_count());
        cc_.resize(4 * held.vertex_count());
    }
    void write_frame(const Frame& f) override {
        cpu_.blend(f.weights, cp_.data(), cc_.data());
        diff.add(std::vector<float>(f.positions, f.positions + cp_.size()), cp_);
        if (held_.blends_colors())
            diff.add(std::vector<float>(f.colors, f.colors + cc_.size()), cc_);
        frames += 1;
    }
    Difference diff;
    size_t frames = 0;

private:
    const PoseSet& held_;
    Backend& cpu_;
    std::vector<float> cp_, cc_;
};

void ring(Results& r, int threads) {
    std::printf("\nring: a streamed set of 61 keyframes, every scheme, GPU ring vs CPU\n");
    ThreadPool pool(threads);
    PoseSet held = figure_poses(61, 200000);
    PoseSet streamed = stream_from_memory(held);
    const size_t p = held.keyframe_count();
    Timeline timeline = make_timeline(p, 0, {}, 30);
    auto cpu = make_cpu_backend(held, pool);
    // One chunk a frame, and four (on both streams: the second reads the ring's keys too)
    // with every upload held back 2 ms on its stream (a blend that did not wait for it would
    // read a stale buffer).
    for (size_t chunk : {CudaOptions().chunk_vertices, size_t(50000)})
        for (Scheme scheme : all_schemes()) {
            CudaOptions o;
            o.chunk_vertices = chunk;
            o.upload_delay_us = chunk == 50000 ? 2000 : 0;
            CudaBackend gpu(streamed, o);
            CompareSink sink(held, *cpu);
            BakeTimings t = bake(
                BakeContext{streamed, timeline, scheme, {0, timeline.frame_count()}}, gpu, sink);
            CudaTransfers tr = gpu.transfers();
            const size_t support = scheme_support(scheme, p);
            const bool once = tr.keyframe_copies == 2 * p && t.keys_read == p - 1;
            const bool flat = tr.ring_peak <= support + 1;
            r.check(std::string("ring ") + scheme_name(scheme) +
                        (chunk == CudaOptions().chunk_vertices ? "" : ", 4 chunks, late uploads"),
                    sink.diff.differing == 0 && once && flat && sink.frames > 0,
                    fmt("%.0f frames, %.0f floats differ; ring held at most %.0f keyframes ",
                        double(sink.frames), double(sink.diff.differing), double(tr.ring_peak)) +
                        fmt("(support %.0f + 1); %.0f uploads for %.0f keyframes", double(support),
                            double(tr.keyframe_copies), double(p)),
                    "\"ring_peak\":" + fmt("%.0f", double(tr.ring_peak)));
        }
    // The late-upload rows' negative control: the same bake with a blend that does not wait
    // for its keys' uploads. Its frames differ when the uploads really were late (the rows
    // above then show that the blend waits); they do not when the driver made the uploads
    // from pageable memory synchronous, and then those rows cannot tell.
    CudaOptions o;
    o.chunk_vertices = 50000;
    o.upload_delay_us = 2000;
    o.skip_upload_wait = true;
    CudaBackend gpu(streamed, o);
    CompareSink sink(held, *cpu);
    bake(BakeContext{streamed, timeline, Scheme::bezier2, {0, timeline.frame_count()}}, gpu, sink);
    const bool tells = sink.diff.differing > 0;
    r.note("ring bezier2, late uploads, blend not waiting (control)",
           tells ? fmt("%.0f floats differ without the wait: the late-upload rows show it",
                       double(sink.diff.differing))
                 : std::string("no float differs without the wait: the uploads were synchronous, "
                               "so the late-upload rows cannot show that a blend waits"),
           fmt("\"floats_differ\":%.0f,", double(sink.diff.differing)) +
               "\"late_uploads_tell\":" + (tells ? "true" : "false"));
}

// ---- GPU: limits and the per-frame breakdown ----

void per_frame(Results& r, const std::vector<size_t>& sizes, int runs) {
    std::printf("\nper frame (median of %d; GB/s = 1e9 bytes/s):\n", runs);
    // k/d2d: the kernel over the chunks a bake launches; k1/d2d: in one launch over all.
    std::printf("  %10s %9s %9s %8s %8s %9s %9s %9s %9s %8s %8s\n", "vertices", "kernel", "d2d",
                "k/d2d", "k1/d2d", "d2h", "h2d", "blend()", "copyback", "cb/d2h", "host");
    std::printf("  %10s %9s %9s %8s %8s %9s %9s %9s %9s %8s %8s\n", "", "GB/s", "GB/s", "", "",
                "GB/s", "GB/s", "ms", "GB/s", "", "ms");
    std::string rows = "[";
    double kernel_ratio = 0, kernel_one_ratio = 0, copy_ratio = 0;
    for (size_t m : sizes) {
        CudaBlendTiming t = time_cuda_blend(m, runs, 256, size_t(1) << 19);
        // The real path: a CudaBackend blending bezier2 frames into two pinned buffers, as the
        // bake loop does (3 keys, positions only), timed on the host around each blend().
        // (The buffers before the backend: they outlive it, which unpins them.)
        PoseSet poses = random_poses(m);
        std::vector<float> buffers[2] = {std::vector<float>(3 * m), std::vector<float>(3 * m)};
        CudaBackend gpu(poses);
        gpu.use_frame_buffers({{buffers[0].data(), 3 * m}, {buffers[1].data(), 3 * m}});
        std::vector<KeyWeight> w = {{0, 0.25}, {1, 0.5}, {2, 0.25}};
        std::vector<double> ms;
        for (int i = 0; i < std::max(5, runs / 4) + 3; ++i) {
            auto start = std::chrono::steady_clock::now();
            gpu.blend(w, buffers[i & 1].data(), nullptr);
            if (i >= 3) ms.push_back(1e3 * seconds_since(start));  // 3 warm-up frames
        }
        bool direct = gpu.transfers().direct_frames == gpu.transfers().frames;
        gpu.use_frame_buffers({});
        std::nth_element(ms.begin(), ms.begin() + ms.size() / 2, ms.end());
        const double blend_ms = ms[ms.size() / 2];
        const double copyback_gbs = t.frame_bytes / (blend_ms * 1e-3) * 1e-9;
        const double kr = t.kernel_gbs() / t.copy_gbs(), cr = copyback_gbs / t.d2h_gbs();
        const double k1r = t.kernel_one_gbs() / t.copy_gbs();
        // What the host adds: the frame's time beyond its one pinned copy (the kernel of all
        // but the last chunk overlaps the copies).
        const double host_ms = blend_ms - t.d2h_ms;
        std::printf("  %10zu %9.1f %9.1f %8.2f %8.2f %9.1f %9.1f %9.3f %9.1f %8.2f %8.3f%s\n", m,
                    t.kernel_gbs(), t.copy_gbs(), kr, k1r, t.d2h_gbs(), t.h2d_gbs(), blend_ms,
                    copyback_gbs, cr, host_ms, direct ? "" : "  (staged: pinning failed)");
        rows += std::string(rows.size() > 1 ? "," : "") + "{\"vertices\":" + std::to_string(m) +
                fmt(",\"kernel_ms\":%.6g,\"kernel_gbs\":%.6g,\"d2d_gbs\":%.6g", t.kernel_ms,
                    t.kernel_gbs(), t.copy_gbs()) +
                fmt(",\"kernel_one_launch_ms\":%.6g", t.kernel_one_ms) +
                fmt(",\"d2h_ms\":%.6g,\"d2h_gbs\":%.6g,\"h2d_gbs\":%.6g", t.d2h_ms, t.d2h_gbs(),
                    t.h2d_gbs()) +
                fmt(",\"blend_ms\":%.6g,\"copyback_gbs\":%.6g,\"host_ms\":%.6g}", blend_ms,
                    copyback_gbs, host_ms);
        kernel_ratio = kr;
        kernel_one_ratio = k1r;
        copy_ratio = cr;
    }
    r.field("per_frame", rows + "]");
    const std::string at = std::to_string(sizes.back()) + " vertices";
    // Judged over the bake's chunks; the one launch says how much of a miss the chunks are.
    r.check("kernel vs device-to-device copy", kernel_ratio >= 0.8,
            fmt("%.2f x at ", kernel_ratio) + at +
                fmt(" in the bake's chunks (one launch over all: %.2f x; target >= 0.8)",
                    kernel_one_ratio),
            fmt("\"ratio\":%.6g,\"one_launch_ratio\":%.6g,\"target\":0.8", kernel_ratio,
                kernel_one_ratio));
    r.check("copy-back vs pinned device-to-host", copy_ratio >= 0.7,
            fmt("%.2f x at ", copy_ratio) + at + " (target >= 0.7)",
            fmt("\"ratio\":%.6g,\"target\":0.7", copy_ratio));
}

// ---- GPU: end to end ----

// Frame f's positions to dir/f_NNNN.raw, as a per-frame mesh writer writes its vertex block.
class RawFrameFiles final : public FrameSink {
public:
    explicit RawFrameFiles(std::string dir) : dir_(std::move(dir)) { fs::create_directories(dir_); }
    void begin(const BakeContext& context) override { m_ = context.poses.vertex_count(); }
    void write_frame(const Frame& frame) override {
        char name[32];
        std::snprintf(name, sizeof name, "/f_%04lld.raw", (long long)frame.index);
        std::FILE* f = std::fopen((dir_ + name).c_str(), "wb");
        if (!f || std::fwrite(frame.positions, 12, m_, f) != m_ || std::fclose(f) != 0)
            throw std::runtime_error(dir_ + name + ": cannot write");
    }

private:
    std::string dir_;
    size_t m_ = 0;
};

void end_to_end(Results& r, const std::string& out, int threads) {
    std::printf("\nend to end: per-frame bake, 11 poses x 200k vertices, 120 fps\n");
    PoseSet poses = figure_poses(11, 200000);
    Timeline timeline = make_timeline(poses.keyframe_count(), 0, {}, 120);
    FrameRange range{0, timeline.frame_count()};
    ThreadPool pool(threads);
    double fps[2] = {0, 0};
    const char* names[2] = {"gpu", "cpu"};
    for (int d = 0; d < 2; ++d) {
        std::unique_ptr<Backend> backend;
        if (d == 0)
            backend = std::make_unique<CudaBackend>(poses);
        else
            backend = make_cpu_backend(poses, pool);
        RawFrameFiles sink(out + "/" + names[d]);
        auto start = std::chrono::steady_clock::now();
        bake(BakeContext{poses, timeline, Scheme::bezier2, range}, *backend, sink);
        double s = seconds_since(start);
        fps[d] = double(range.count()) / s;
        std::printf("  %s  %lld frames in %.2f s: %.1f frames/s (%s)\n", names[d],
                    (long long)range.count(), s, fps[d], backend->name().c_str());
    }
    size_t differ = 0;
    for (int64_t f = 0; f < range.count(); ++f) {
        char name[32];
        std::snprintf(name, sizeof name, "/f_%04lld.raw", (long long)f);
        auto read = [&](const char* d) {
            std::FILE* file = std::fopen((out + "/" + d + name).c_str(), "rb");
            std::string bytes;
            char buf[1 << 16];
            for (size_t n; file && (n = std::fread(buf, 1, sizeof buf, file)) > 0;)
                bytes.append(buf, n);
            if (file) std::fclose(file);
            return bytes;
        };
        differ += read("gpu") != read("cpu");
    }
    r.number("bake_gpu_fps", fps[0]);
    r.number("bake_cpu_fps", fps[1]);
    r.number("bake_gpu_over_cpu", fps[0] / fps[1]);
    r.check("bake frames gpu == cpu", differ == 0,
            fmt("%.0f of %.0f frame files differ; gpu/cpu %.2f x", double(differ),
                double(range.count()), fps[0] / fps[1]));
    r.text("gltf_bake",
           "the glTF bake blends nothing (morph targets + weights): the same path on every device");
    for (const char* d : names) fs::remove_all(out + "/" + d);
}

#endif  // KEYBAKE_HAS_CUDA

int usage(const char* error) {
    std::fprintf(stderr,
                 "%s%sUsage: keybake-gpu-check [--out DIR] [--runs N] [--sizes M,M,...]\n"
                 "  --out    scratch directory for the end-to-end frames (default "
                 "gpu-check-out)\n"
                 "  --runs   timed runs per measurement (default 100)\n"
                 "  --sizes  vertex counts of the per-frame breakdown, judged at the last "
                 "(default 200000,2000000,10000000)\n",
                 error ? "Error: " : "", error ? error : "");
    return 2;
}

int run(int argc, char** argv) {
    std::string out = "gpu-check-out";
    int runs = 100;
    std::vector<size_t> sizes = {200000, 2000000, 10000000};
    for (int i = 1; i < argc; ++i) {
        std::string a = argv[i];
        if (a == "--help" || a == "-h") {
            usage(nullptr);
            return 0;
        }
        if (i + 1 >= argc) return usage((a + " needs a value\n").c_str());
        std::string v = argv[++i];
        if (a == "--out") {
            out = v;
        } else if (a == "--runs") {
            runs = std::atoi(v.c_str());
            if (runs < 1 || runs > 100000) return usage("--runs: 1 to 100000\n");
        } else if (a == "--sizes") {
            sizes.clear();
            for (size_t p = 0; p <= v.size();) {
                size_t q = v.find(',', p);
                if (q == std::string::npos) q = v.size();
                long long n = std::atoll(v.substr(p, q - p).c_str());
                if (n < 1) return usage("--sizes: vertex counts >= 1, comma separated\n");
                sizes.push_back(size_t(n));
                p = q + 1;
            }
        } else {
            return usage((a + ": unknown option\n").c_str());
        }
    }
    const int threads = int(std::max(1u, std::thread::hardware_concurrency()));
    Results r;
    r.text("keybake", KEYBAKE_VERSION);
    r.number("cpu_threads", threads);
    auto start = std::chrono::steady_clock::now();
    std::printf("keybake-gpu-check %s, %d CPU threads\n", KEYBAKE_VERSION, threads);

    std::string no_gpu;
#ifdef KEYBAKE_HAS_CUDA
    CudaDeviceStatus device = probe_cuda_device();
    if (!device.usable) no_gpu = device.reason;
    r.text("device", device.usable ? device.name : "none");
    std::printf("device: %s\n", device.usable ? device.name.c_str() : no_gpu.c_str());
#else
    no_gpu = "this build has no CUDA backend (nvcc was not found)";
    r.text("device", "none");
#endif
    cpu_side(r, threads);
#ifdef KEYBAKE_HAS_CUDA
    if (no_gpu.empty()) {
        agreement(r, threads);
        ring(r, threads);
        per_frame(r, sizes, runs);
        end_to_end(r, out, threads);
    }
#endif
    const double seconds = seconds_since(start);
    r.number("seconds", seconds);
    r.number("failures", r.failures);
    const int code = r.failures ? 1 : no_gpu.empty() ? 0 : 3;
    if (!no_gpu.empty()) r.text("no_gpu", no_gpu);
    r.number("exit", code);
    const char* verdict = code == 0 ? "PASSED" : code == 3 ? "CPU SIDE PASSED, NO GPU" : "FAILED";
    std::printf("\n%s in %.1f s: %d check(s) failed%s%s\n", verdict, seconds, r.failures,
                no_gpu.empty() ? "" : "; no GPU: ", no_gpu.c_str());
    std::printf("%s}\n", r.json.c_str());
    return code;
}

}  // namespace
}  // namespace kb

int main(int argc, char** argv) {
    try {
        return kb::run(argc, argv);
    } catch (const std::exception& e) {
        std::fprintf(stderr, "Error: %s\n", e.what());
        std::printf("{\"error\":\"check aborted\",\"exit\":1}\n");
        return 1;
    }
}
