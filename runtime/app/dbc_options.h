#pragma once
// The command line's options for a project made from DBC files (`fovea new OUT.toml
// --dbc A.dbc ...`; runtime/authoring/dbc_project.h), and the project they ask for.

#include <filesystem>
#include <string>
#include <vector>

#include "models/diagnostic.h"
#include "models/expected.h"
#include "runtime/authoring/dbc_project.h"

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
};

// Declares --dbc, --interface, --fd, --j1939 and --model on `command`.
void declare_dbc_options(CLI::App& command, DbcOptions& options);

// The project for `options` and `logs`, to live at `file`; errors located.
models::Expected<authoring::GeneratedProject, models::Diagnostics> generate_project(
    const DbcOptions& options, const std::vector<std::filesystem::path>& logs,
    const std::filesystem::path& file);

}  // namespace fovea::runtime::app
