// keybake: bakes keyframe pose meshes into animations. This file only parses the command
// line and maps errors to exit codes; each command lives in cli/<name>_command.cpp.
#include <CLI/CLI.hpp>
#include <clocale>
#include <cstdio>

#include "cli/command.h"
#include "core/error.h"

namespace {

std::string version_text() {
    std::string s = "keybake " KEYBAKE_VERSION "\nbackends: cpu";
#ifdef KEYBAKE_HAS_CUDA
    s += ", cuda";
#endif
    s += "\noutputs: glb, gltf, ply, off, obj, pc2";
#ifdef KEYBAKE_HAS_RENDER
    s += ", png (OSMesa)";
#endif
    return s;
}

}  // namespace

int main(int argc, char** argv) {
    std::setlocale(LC_ALL, "C");
    CLI::App app{
        "keybake: bakes keyframe pose meshes (PLY/OFF) into animations by per-vertex "
        "Bezier interpolation.",
        "keybake"};
    app.set_version_flag("--version", version_text());
    app.require_subcommand(1);
    app.fallthrough(false);

    std::vector<kb::Command> commands = {kb::add_bake_command(app), kb::add_info_command(app)};
#ifdef KEYBAKE_HAS_RENDER
    commands.push_back(kb::add_render_command(app));
#endif
    commands.push_back(kb::add_bench_command(app));

    if (argc < 2) {  // no arguments: the short overview, as gltfpack does
        std::fputs(app.help().c_str(), stderr);
        return 2;
    }
    std::string first = argv[1], names;
    bool known = first[0] == '-';
    for (const kb::Command& c : commands) {
        known = known || c.app->get_name() == first;
        names += (names.empty() ? "" : ", ") + c.app->get_name();
    }
    if (!known) {
        std::fprintf(stderr, "Error: unknown command \"%s\" (commands: %s)\n", first.c_str(),
                     names.c_str());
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
        for (const kb::Command& c : commands)
            if (c.app->parsed()) return c.run();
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
