// keybake info: counts, bounds, colours and the topology check, for people and scripts.
// Exit 2 (after the report) when the poses do not share vertices and faces.
#include <cstdio>
#include <nlohmann/json.hpp>

#include "cli/command.h"
#include "io/inputs.h"
#include "io/mesh_reader.h"

namespace kb {

namespace {

struct InfoSettings {
    std::vector<std::string> inputs;
    std::string ext;
    bool json = false;
};

int run_info(const InfoSettings& s) {
    std::vector<std::string> paths = input_paths(s.inputs, s.ext, {});
    nlohmann::json poses = nlohmann::json::array();
    Mesh first;
    std::string mismatch;
    for (size_t i = 0; i < paths.size(); ++i) {
        Mesh mesh = read_mesh(paths[i]);
        for (const std::string& w : mesh.warnings) print_warning(false, w);
        Bounds b = mesh_bounds(mesh.positions.data(), mesh.vertex_count());
        poses.push_back(
            {{"path", paths[i]},
             {"vertices", mesh.vertex_count()},
             {"faces", mesh.face_count()},
             {"colors", mesh.has_colors()},
             {"bounds", {{b.min[0], b.min[1], b.min[2]}, {b.max[0], b.max[1], b.max[2]}}},
             {"warnings", mesh.warnings}});
        if (!s.json)
            std::printf("%s: %zu vertices, %zu faces, %s, bounds [%g %g %g] .. [%g %g %g]\n",
                        paths[i].c_str(), mesh.vertex_count(), mesh.face_count(),
                        mesh.has_colors() ? "vertex colours" : "no colours", b.min[0], b.min[1],
                        b.min[2], b.max[0], b.max[1], b.max[2]);
        if (i == 0) {
            first = std::move(mesh);
            first.positions = {};
        } else if (mismatch.empty()) {
            size_t m0 = poses[0]["vertices"].get<size_t>();
            if (mesh.vertex_count() != m0)
                mismatch = paths[i] + ": vertex count " + std::to_string(mesh.vertex_count()) +
                           " vs " + std::to_string(m0) + " in " + paths[0];
            else if (std::string d = face_difference(first, mesh); !d.empty())
                mismatch = paths[i] + ": " + d + " from " + paths[0];
        }
    }
    if (s.json) {
        nlohmann::json j = {{"poses", poses}, {"topology_match", mismatch.empty()}};
        if (!mismatch.empty()) j["topology_note"] = mismatch;
        std::printf("%s\n", j.dump().c_str());
    } else if (paths.size() > 1) {
        std::printf("topology: %s\n", mismatch.empty() ? "all poses share vertices and faces"
                                                       : ("differs: " + mismatch).c_str());
    }
    if (!mismatch.empty()) {  // the report is out; the poses cannot be baked together
        std::fflush(stdout);
        std::fprintf(stderr, "Error: the poses do not share topology: %s\n", mismatch.c_str());
        return 2;
    }
    return 0;
}

}  // namespace

Command add_info_command(CLI::App& app) {
    auto s = std::make_shared<InfoSettings>();
    CLI::App* cmd = app.add_subcommand("info", "Print counts, bounds and colours of the poses");
    cmd->add_option("POSE", s->inputs, "Pose files, directories or @list.txt")->required();
    cmd->add_flag("--json", s->json, "Print JSON to stdout");
    cmd->add_option("--ext", s->ext, "The pose type read from directories when one holds several");
    return {cmd, [s] { return run_info(*s); }};
}

}  // namespace kb
