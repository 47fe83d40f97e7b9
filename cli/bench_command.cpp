// keybake bench: measures this machine and prints keybake's figures next to its limits.
#include <unistd.h>
#include <algorithm>

#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "bench/bench.h"
#include "cli/command.h"
#include "core/error.h"
#include "core/thread_pool.h"

namespace kb {

namespace {

struct BenchSettings {
    bool quick = false;
    bool json = false;
    int threads = 0;
    std::string dir;
    std::vector<std::string> only;  // --only: groups of rows
};

// Three significant digits without an exponent: 1190, 36.6, 0.255.
std::string number(double v) {
    char text[32];
    std::snprintf(text, sizeof text, v >= 100 ? "%.0f" : "%.3g", v);
    return text;
}

int run_bench(const BenchSettings& s) {
    // The disk rows measure the disk --dir is on: a misspelt folder is an error, not a new
    // folder on whatever disk its parent is on.
    if (std::error_code ec; !s.dir.empty() && !std::filesystem::is_directory(s.dir, ec))
        throw InputError("--dir " + s.dir +
                         ": no such directory (the disk benchmarks write "
                         "their files in a folder of their own inside it)");
    ThreadPool pool(s.threads);
    BenchOptions o;
    o.quick = s.quick;
    o.dir = s.dir.empty() ? (std::filesystem::temp_directory_path() /
                             ("keybake-bench-" + std::to_string(getpid())))
                                .string()
                          : s.dir + "/keybake-bench-" + std::to_string(getpid());
    std::vector<BenchRow> rows;
    auto wanted = [&s](const char* group) {
        return s.only.empty() || std::find(s.only.begin(), s.only.end(), group) != s.only.end();
    };
    if (wanted("blend")) bench_blend(pool, o, rows);
    if (wanted("cuda")) bench_cuda(o, rows);
    if (wanted("files")) bench_files(pool, o, rows);
    if (wanted("window")) bench_window(o, rows);
    if (wanted("render")) bench_render(pool, o, rows);
    std::filesystem::remove_all(o.dir);

    if (s.json) {
        nlohmann::json j = {{"threads", pool.thread_count()}, {"quick", s.quick}};
        for (const BenchRow& r : rows) {
            nlohmann::json row = {{"name", r.name}};
            if (!r.unit.empty()) row.update({{"value", r.value}, {"unit", r.unit}});
            if (r.limit > 0) {
                row["limit"] = r.limit;
                row["limit_name"] = r.limit_name;
                row["ratio"] = r.ratio();
            }
            if (r.target > 0) row["target"] = r.target;
            if (!r.note.empty()) row["note"] = r.note;
            j["results"].push_back(row);
        }
        std::printf("%s\n", j.dump().c_str());
        return 0;
    }
    std::printf("%-40s %15s   %-30s %6s %7s  %s\n", "what", "keybake", "limit (same run)", "ratio",
                "target", "note");
    for (const BenchRow& r : rows) {
        char value[32], limit[48] = "", ratio[16] = "", target[16] = "";
        if (r.unit.empty())
            std::snprintf(value, sizeof value, "-");
        else
            std::snprintf(value, sizeof value, "%s %s", number(r.value).c_str(), r.unit.c_str());
        if (r.limit > 0) {
            std::snprintf(limit, sizeof limit, "%s %s %s", r.limit_name.c_str(),
                          number(r.limit).c_str(), r.unit.c_str());
            std::snprintf(ratio, sizeof ratio, "%.2f", r.ratio());
        }
        if (r.target > 0) std::snprintf(target, sizeof target, ">= %.1f", r.target);
        std::printf("%-40s %15s   %-30s %6s %7s  %s\n", r.name.c_str(), value, limit, ratio, target,
                    r.note.c_str());
    }
    return 0;
}

}  // namespace

Command add_bench_command(CLI::App& app) {
    auto s = std::make_shared<BenchSettings>();
    CLI::App* cmd = app.add_subcommand(
        "bench",
        "Measure this machine: keybake's speed against its memory, disk and OpenGL limits");
    cmd->add_flag("--quick", s->quick, "A shorter run (under 20 s)");
    cmd->add_flag("--json", s->json, "Print the results as one JSON object");
    cmd->add_option("--threads", s->threads, "CPU threads (default: every core)");
    cmd->add_option("--dir", s->dir, "Directory for the disk benchmarks (default: $TMPDIR)");
    cmd->add_option("--only", s->only, "Only these groups of rows (default: all)")
        ->check(CLI::IsMember({"blend", "cuda", "files", "window", "render"}))
        ->delimiter(',');
    return {cmd, [s, cmd] {
                if (given_flags(*cmd).count("--threads"))
                    check_range("--threads", s->threads, 1, kMaxThreads);
                return run_bench(*s);
            }};
}

}  // namespace kb
