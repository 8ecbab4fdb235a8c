// fovea new OUT.toml --dbc A.dbc ...: a complete, commented project for a CAN bus from
// its DBC files (and what logs of it show), ready for `fovea check` and `fovea open`;
// fovea new OUT.toml --from PROJECT.toml: PROJECT with the board it opens on written in
// (new_from.h).

#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <CLI/CLI.hpp>

#include "runtime/app/cli.h"
#include "runtime/app/cli_values.h"
#include "runtime/app/commands.h"
#include "runtime/app/dbc_options.h"
#include "runtime/app/new_from.h"
#include "runtime/project_writer.h"

namespace fovea::runtime::app {

namespace {

struct NewOptions {
    std::string out;
    DbcOptions dbc;
    std::vector<std::string> logs;
    std::string from;  // --from PROJECT: its generated board instead of a DBC's project
    bool force = false;
};

int create(const CLI::App& command, const NewOptions& o) {
    namespace fs = std::filesystem;
    if (o.from.empty() == !o.dbc.given())
        return usage_error(command, o.from.empty()
                                        ? "give --dbc (a project for a CAN bus) or --from PROJECT "
                                          "(a project's generated board)"
                                        : "give --dbc or --from, not both");
    if (!o.from.empty()) {
        if (!o.logs.empty() || !o.dbc.interface.empty() || o.dbc.fd || o.dbc.j1939 ||
            !o.dbc.model.empty())
            return usage_error(command,
                               "--log, --interface, --fd, --j1939 and --model go with --dbc, "
                               "not --from");
        return new_from_project(o.out, o.from, o.force);
    }
    if (fs::exists(o.out) && !o.force) {
        fmt::print(stderr, "fovea new: {} exists; --force overwrites it\n", o.out);
        return kInputError;
    }
    const std::vector<fs::path> logs(o.logs.begin(), o.logs.end());
    auto generated = generate_project(o.dbc, logs, o.out);
    if (!generated) {
        fmt::print(stderr, "{}fovea new: nothing written\n", generated.error().str());
        return kInputError;
    }
    if (const auto& w = generated->warnings; !w.empty())
        fmt::print(stderr,
                   "fovea new: {} warnings about the DBCs and logs (`fovea check` on the DBC "
                   "lists them); the first: {}\n",
                   w.items().size(), w.items().front().str());
    if (auto saved = save_project(generated->project, o.out, &generated->comments); !saved) {
        print_error("fovea new", saved.error());
        return kInputError;
    }
    fmt::print("fovea new: wrote {}: {}\n", o.out, authoring::describe(*generated));
    return kOk;
}

}  // namespace

Command declare_new(CLI::App& fovea) {
    auto* command = fovea.add_subcommand(
        "new",
        "write a complete, commented project for a CAN bus from its DBC files, or a "
        "project's generated board into it");
    auto o = std::make_shared<NewOptions>();
    command->add_option("OUT", o->out, "the project file to write (.toml)")->required();
    declare_dbc_options(*command, o->dbc, true);
    repeatable(command->add_option(
                   "--log", o->logs,
                   "a log of the bus (candump or Vector ASC): only the messages it holds get "
                   "groups, with the ranges and periods it shows where the DBC has none, and a "
                   "stale alarm each; give --log several times for more"))
        ->type_name("LOG");
    command
        ->add_option("--from", o->from,
                     "a project without [[group]]: OUT is its text, comments included, with the "
                     "board it opens on appended as [[anchor]] and [[group]] tables")
        ->type_name("PROJECT");
    command->add_flag("--force", o->force, "overwrite OUT if it exists");
    command->footer(
        "Writes one SocketCAN bus (listen-only) with the DBCs, one instrument group per "
        "message that has a signal worth showing (counters and checksums are left off), levels "
        "of detail chosen from what the signals are, and anchors on a grid by sending node: a "
        "2D board of its own, over the picture of --backdrop, or over the top of --model. "
        "Nothing is written when a DBC does not parse, a log matches none of its messages or "
        "the model or backdrop does not load.\n\n"
        "With --from, a project that has no [[group]] (and so opens on a generated board: "
        "one group per CAN message that carries data, one per Modbus poll group) is written "
        "to OUT with that board appended, the rest of the file byte for byte; write OUT beside "
        "PROJECT when PROJECT names files by relative paths. A project with groups is "
        "refused.\n\n"
        "examples: fovea new car.toml --dbc car.dbc --log drive.log\n"
        "          fovea new rig.toml --dbc rig.dbc --interface can1 --model rig.obj\n"
        "          fovea new plant.toml --dbc plant.dbc --backdrop plant.svg\n"
        "          fovea new plant-board.toml --from plant.toml\n\n" +
        std::string(kExitCodes));
    return {command, [command, o] { return create(*command, *o); }};
}

}  // namespace fovea::runtime::app
