// keybake: bakes keyframe pose meshes into animations. This file only parses the command
// line and maps errors to exit codes; each command lives in cli/<name>_command.cpp.
#include <CLI/CLI.hpp>
#include <clocale>
#include <cstdio>

#include "cli/command.h"
#include "core/error.h"
#include "core/suggest.h"
#include "io/output_formats.h"
#ifdef KEYBAKE_HAS_RENDER
#include "render/video_settings.h"
#endif

namespace {

std::string version_text() {
    std::string s = "keybake " KEYBAKE_VERSION "\nbackends: cpu";
#ifdef KEYBAKE_HAS_CUDA
    s += ", cuda";
#endif
    s += "\noutputs:";
    bool first = true;
    for (const kb::OutputFormat& f : kb::output_formats()) {
#ifndef KEYBAKE_HAS_RENDER
        if (f.command == kb::OutputCommand::render) continue;
#endif
#if defined(KEYBAKE_HAS_RENDER) && !defined(KEYBAKE_HAS_VIDEO)
        if (kb::is_video_format(f.name)) continue;
#endif
        s += std::string(first ? " " : ", ") + f.name;
        first = false;
    }
#ifdef KEYBAKE_HAS_RENDER
    s += " (render: OSMesa)";
#ifdef KEYBAKE_HAS_VIDEO
    s += "\nvideo: yes (FFmpeg's libavcodec: h264, vp9)";
#else
    s += "\nvideo: no (built without FFmpeg's libraries)";
#endif
#else
    s += "\nvideo: no (built without the renderer)";
#endif
    return s;
}

// "--schem" -> " (did you mean \"--scheme\"?)" among the flags of `app`.
std::string flag_hint(const CLI::App& app, const std::string& given) {
    std::string name = given.substr(0, given.find('='));
    std::vector<std::string> flags;
    for (const CLI::Option* o : app.get_options()) {
        for (const std::string& l : o->get_lnames()) flags.push_back("--" + l);
        for (const std::string& s : o->get_snames()) flags.push_back("-" + s);
    }
    return kb::did_you_mean(name, flags);
}

// CLI11's "The following argument was not expected: --schem" plus the closest flag.
std::string parse_error_text(const CLI::App& app, const CLI::ParseError& e) {
    std::string text = e.what();
    const CLI::App* cmd = app.get_subcommands().empty() ? &app : app.get_subcommands()[0];
    if (const auto* extras = dynamic_cast<const CLI::ExtrasError*>(&e); extras && cmd) {
        for (const std::string& arg : cmd->remaining())
            if (arg.size() > 1 && arg[0] == '-') {
                std::string hint = flag_hint(*cmd, arg);
                if (!hint.empty()) return text + hint;
            }
    }
    return text;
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
    std::vector<std::string> command_names;
    bool known = first[0] == '-';
    for (const kb::Command& c : commands) {
        known = known || c.app->get_name() == first;
        names += (names.empty() ? "" : ", ") + c.app->get_name();
        command_names.push_back(c.app->get_name());
    }
    if (!known) {
        std::fprintf(stderr, "Error: unknown command \"%s\"%s (commands: %s)\n", first.c_str(),
                     kb::did_you_mean(first, command_names).c_str(), names.c_str());
        return 2;
    }
    // A flag before the command is one of keybake's own (--help, --version), or misspelt, or
    // the command's, given too early: said so (not CLI11's "A subcommand is required").
    if (first[0] == '-' && !app.get_option_no_throw(first.substr(0, first.find('=')))) {
        std::fprintf(
            stderr,
            "Error: unknown option \"%s\"%s; the command comes first, its options "
            "after it (commands: %s)\nRun 'keybake --help' for usage.\n",
            first.c_str(),
            first.rfind("--", 0) == 0 && first.size() > 3 ? flag_hint(app, first).c_str() : "",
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
        std::fprintf(stderr, "Error: %s\nRun 'keybake %s--help' for usage.\n",
                     parse_error_text(app, e).c_str(),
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
