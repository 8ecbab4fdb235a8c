// fovea check FILE...: validate project files without starting anything.

#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <CLI/CLI.hpp>

#include "adapters/can/dbc.h"
#include "runtime/app/board/backdrop.h"
#include "runtime/app/cli.h"
#include "runtime/app/commands.h"
#include "runtime/session.h"
#include "runtime/view_boards.h"

namespace fovea::runtime::app {

namespace {

// Prints the DBC's located errors and warnings; false when it has errors.
bool check_dbc(const std::string& file) {
    models::Diagnostics diagnostics;
    const auto db = adapters::can::load_dbc(file, diagnostics);
    fmt::print(stderr, "{}", diagnostics.str());
    if (!db || diagnostics.has_errors()) return false;
    std::size_t signals = 0;
    for (const auto& m : db->messages) signals += m.signals.size();
    fmt::print("{}: ok ({} messages, {} signals, {} warnings)\n", file, db->messages.size(),
               signals, diagnostics.items().size());
    return true;
}

// The backdrops are read by Qt, which the session does not use; each that does not load
// is printed.
bool backdrops_load(const runtime::Project& project) {
    bool ok = true;
    for (const auto& view : runtime::view_boards(project)) {
        if (!view.backdrop) continue;
        if (auto backdrop = board::load_backdrop_headless(*view.backdrop, view.backdrop_where);
            !backdrop) {
            fmt::print(stderr, "{}\n", backdrop.error().str());
            ok = false;
        }
    }
    return ok;
}

// "  view 'car': 3D model car.obj, 4 groups", one line per [[view]].
void print_views(const runtime::Project& project) {
    for (const auto& view : runtime::view_boards(project)) {
        if (view.name.empty()) continue;
        const std::string picture = view.model ? "3D model " + view.model->filename().string()
                                    : view.backdrop
                                        ? "backdrop " + view.backdrop->filename().string()
                                    : view.planar ? std::string("2D board")
                                                  : std::string("3D board");
        fmt::print("  view '{}': {}, {} groups\n", view.name, picture, view.groups.size());
    }
}

int check(const std::vector<std::string>& files) {
    int result = kOk;
    for (const auto& file : files) {
        if (file.ends_with(".dbc") || file.ends_with(".DBC")) {  // a CAN database on its own
            if (!check_dbc(file)) result = kInputError;
            continue;
        }
        // Opening a session (not starting it) checks what only the sources know: every
        // signal a rule or group names must exist.
        auto session = runtime::Session::open(file, {});
        if (!session) {
            fmt::print(stderr, "{}", session.error().str());
            result = kInputError;
            continue;
        }
        const auto& project = (*session)->project();
        if (!backdrops_load(project)) {
            result = kInputError;
            continue;
        }
        fmt::print("{}: ok ({} signals, {} alarms, {} groups{})\n", file,
                   (*session)->registry().size(), project.alarms.size(), project.groups.size(),
                   project.board_generated ? ", generated: the file has no [[group]]" : "");
        print_views(project);
    }
    return result;
}

}  // namespace

Command declare_check(CLI::App& fovea) {
    auto* command = fovea.add_subcommand("check", "validate project files and DBC files");
    auto files = std::make_shared<std::vector<std::string>>();
    command->add_option("FILE", *files, "a project (.toml) or a CAN database (.dbc)")->required();
    command->footer(
        "Prints every error as file:line:col. For a project with [[view]] tables, one line per "
        "view follows its summary: its name, its 3D model or backdrop and its number of "
        "groups.\n\n" +
        std::string(kExitCodes));
    return {command, [files] { return check(*files); }};
}

}  // namespace fovea::runtime::app
