// fovea check FILE...: validate project files without starting anything.

#include <cstdio>

#include <fmt/format.h>

#include "adapters/can/dbc.h"
#include "runtime/app/cli.h"
#include "runtime/project.h"
#include "runtime/session.h"

namespace fovea::runtime::app {

namespace {
const CommandSpec kCheck{"check",
                         "fovea check FILE...\n  Validates project files and DBC files (.dbc); "
                         "prints every error as file:line:col.",
                         {},
                         {}};
}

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
}  // namespace

int cmd_check(std::span<char* const> args) {
    const auto cl = parse_command_line(args, kCheck);
    if (!cl) return kUsageError;
    if (cl->has("help")) {
        fmt::print("usage: {}\n", kCheck.usage);
        return kOk;
    }
    if (cl->positional.empty()) {
        print_usage_error(kCheck, "no file given");
        return kUsageError;
    }
    int result = kOk;
    for (const auto& file : cl->positional) {
        if (file.ends_with(".dbc") || file.ends_with(".DBC")) {  // a CAN database on its own
            if (!check_dbc(file)) result = kInputError;
            continue;
        }
        auto project = runtime::load_project(file);
        if (!project) {
            fmt::print(stderr, "{}", project.error().str());
            result = kInputError;
            continue;
        }
        // Building (not starting) a session checks what only the sources know: every
        // signal a rule or group names must exist.
        auto session = runtime::Session::create(*project, {});
        if (!session) {
            fmt::print(stderr, "{}", session.error().str());
            result = kInputError;
            continue;
        }
        fmt::print("{}: ok ({} signals, {} alarms, {} groups)\n", file,
                   (*session)->registry().size(), project->alarms.size(), project->groups.size());
    }
    return result;
}

}  // namespace fovea::runtime::app
