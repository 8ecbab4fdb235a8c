#pragma once
// The command line's options for a project made from DBC files (runtime/authoring/
// dbc_project.h): `fovea new OUT.toml --dbc A.dbc ...` writes it; `fovea open --dbc
// A.dbc`, `fovea replay --dbc A.dbc --log LOG` and `fovea render --dbc ... --log ...`
// build the same project in memory and start at once.

#include <filesystem>
#include <string>
#include <vector>

#include "models/diagnostic.h"
#include "models/expected.h"
#include "runtime/authoring/dbc_project.h"
#include "runtime/session.h"

namespace CLI {
class App;
}

namespace fovea::runtime::app {

struct DbcOptions {
    std::vector<std::string> dbc;  // --dbc, one per occurrence
    std::string interface;         // --interface
    bool fd = false;               // --fd
    bool j1939 = false;            // --j1939
    std::string model;             // --model
    std::string backdrop;          // --backdrop

    bool given() const { return !dbc.empty(); }
};

// Declares --dbc, --interface, --fd and --j1939 on `command`, and --model and
// --backdrop (exclusive) when `model_option` (fovea new).
void declare_dbc_options(CLI::App& command, DbcOptions& options, bool model_option);

// The project for `options` and `logs`, to live at `file`; errors located.
models::Expected<authoring::GeneratedProject, models::Diagnostics> generate_project(
    const DbcOptions& options, const std::vector<std::filesystem::path>& logs,
    const std::filesystem::path& file);

// Logs that are all sample logs (.csv, as replay_setup.h sorts them): they need no
// project, since they name their signals (runtime/authoring/sample_log_project.h).
bool sample_logs_only(const std::vector<std::filesystem::path>& logs);

// The usage error of a command given both a PROJECT and --dbc, or neither (unless its
// `logs` are sample logs only); empty when it was given what it needs.
std::string project_or_dbc(const std::string& project, const DbcOptions& dbc,
                           const std::vector<std::filesystem::path>& logs = {});

// The session a command runs: of the project file `project` (on its generated board
// when it has no [[group]], Session::open()), or, with --dbc (then `project` is empty),
// of the project generated for the DBCs and `logs`, kept in memory as <first DBC's
// stem>.toml in the current folder (what Save project as... suggests), or, with
// neither, of the project of the sample logs `logs` (<first log's stem>.toml); the
// comments of a project made from DBCs go to `comments` when given.
models::Expected<std::unique_ptr<runtime::Session>, models::Diagnostics> open_session(
    const std::string& project, const DbcOptions& dbc,
    const std::vector<std::filesystem::path>& logs, const runtime::SessionOptions& options,
    runtime::ProjectComments* comments = nullptr);

}  // namespace fovea::runtime::app
