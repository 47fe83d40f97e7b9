// keybake: bakes keyframe pose meshes into animations. This file only parses the command
// line into Settings and maps errors to exit codes; the work is in cli/commands.cpp.
#include <CLI/CLI.hpp>
#include <clocale>
#include <cstdio>

#include "cli/settings.h"
#include "core/error.h"
#include "core/schemes.h"

namespace {

std::string version_text() {
    std::string s = "keybake " KEYBAKE_VERSION "\nbackends: cpu";
#ifdef KEYBAKE_HAS_CUDA
    s += ", cuda";
#endif
    s += "\noutputs: ply, off, obj, pc2";
    return s;
}

void add_timing(CLI::App& cmd, kb::Settings& s) {
    cmd.add_option("--fps", s.fps, "Frames per second")->capture_default_str()->group("Timing");
    cmd.add_option("--duration", s.duration,
                   "Seconds from first to last keyframe (default: 0.2 per keyframe interval)")
        ->group("Timing");
    cmd.add_option("--times", s.times, "Keyframe times in seconds, e.g. 0,0.25,0.4 (one per pose)")
        ->group("Timing");
    cmd.add_option("--times-file", s.times_file, "File with one keyframe time per line")
        ->group("Timing");
    cmd.add_option("--frames", s.frames,
                   "Global frame range A:B (A <= f < B; either side may be empty)")
        ->group("Timing");
}

void add_common(CLI::App& cmd, kb::Settings& s) {
    cmd.add_option("--threads", s.threads, "CPU threads (default: every core)");
    cmd.add_flag("--json", s.json, "Print a one-object JSON summary to stdout");
    cmd.add_flag("-q,--quiet", s.quiet, "No messages except errors");
}

}  // namespace

int main(int argc, char** argv) {
    std::setlocale(LC_ALL, "C");
    kb::Settings s;
    CLI::App app{"keybake: bakes keyframe pose meshes (PLY/OFF) into animations by per-vertex "
                 "Bezier interpolation.",
                 "keybake"};
    app.set_version_flag("--version", version_text());
    app.require_subcommand(1);
    app.fallthrough(false);

    std::string schemes;
    for (const auto& n : kb::scheme_names()) schemes += (schemes.empty() ? "" : ", ") + n;

    CLI::App* bake = app.add_subcommand("bake", "Interpolate the poses and write the frames");
    bake->add_option("POSE", s.inputs, "Pose files, directories (natural order) or @list.txt")
        ->required();
    bake->add_option("-o,--output", s.output,
                     "frames/frame_%04d.ply|.off|.obj (one mesh per frame) or anim.pc2")
        ->required();
    bake->add_option("--scheme", s.scheme, "Interpolation: " + schemes)->capture_default_str();
    bake->add_option("--device", s.device, "auto, cpu or cuda")
        ->capture_default_str()
        ->check(CLI::IsMember({"auto", "cpu", "cuda"}));
    bake->add_flag("--ascii", s.ascii, "Write ASCII PLY instead of binary little-endian");
    add_timing(*bake, s);
    add_common(*bake, s);

    CLI::App* info = app.add_subcommand("info", "Print counts, bounds and colours of the poses");
    info->add_option("POSE", s.inputs, "Pose files, directories or @list.txt")->required();
    info->add_flag("--json", s.json, "Print JSON to stdout");
    info->add_option("--threads", s.threads, "CPU threads (default: every core)");

    if (argc < 2) {  // no arguments: the short overview, as gltfpack does
        std::fputs(app.help().c_str(), stderr);
        return 2;
    }
    std::string first = argv[1], commands;
    bool known = first[0] == '-';
    for (CLI::App* sub : app.get_subcommands([](CLI::App*) { return true; })) {
        known = known || sub->get_name() == first;
        commands += (commands.empty() ? "" : ", ") + sub->get_name();
    }
    if (!known) {
        std::fprintf(stderr, "Error: unknown command \"%s\" (commands: %s)\n", first.c_str(),
                     commands.c_str());
        return 2;
    }
    try {
        app.parse(argc, argv);
    } catch (const CLI::CallForHelp& e) {
        return app.exit(e);
    } catch (const CLI::CallForAllHelp& e) {
        return app.exit(e);
    } catch (const CLI::CallForVersion& e) {
        return app.exit(e);
    } catch (const CLI::ParseError& e) {
        std::fprintf(stderr, "Error: %s\nRun 'keybake %s--help' for usage.\n", e.what(),
                     app.get_subcommands().empty()
                         ? ""
                         : (app.get_subcommands()[0]->get_name() + " ").c_str());
        return 2;
    }

    try {
        if (bake->parsed()) return kb::run_bake(s);
        if (info->parsed()) return kb::run_info(s);
    } catch (const kb::InputError& e) {
        std::fprintf(stderr, "Error: %s\n", e.what());
        return 2;
    } catch (const kb::UnavailableError& e) {
        std::fprintf(stderr, "Error: %s\n", e.what());
        return 3;
    } catch (const std::bad_alloc&) {
        std::fprintf(stderr, "Error: out of memory\n");
        return 1;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "Error: %s\n", e.what());
        return 1;
    }
    return 1;
}
