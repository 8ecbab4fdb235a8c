#include "runtime/app/dbc_options.h"

#include <algorithm>

#include <CLI/CLI.hpp>

#include "runtime/app/board/backdrop.h"
#include "runtime/app/cli_values.h"
#include "runtime/authoring/sample_log_project.h"

namespace fovea::runtime::app {

void declare_dbc_options(CLI::App& command, DbcOptions& o, bool model_option) {
    repeatable(command.add_option("--dbc", o.dbc,
                                  "a CAN database (Vector DBC) of the bus; give --dbc several "
                                  "times for more"))
        ->type_name("DBC");
    command
        .add_option("--interface", o.interface,
                    "the bus's SocketCAN interface, also its name (default: the one the logs "
                    "name, else can0)")
        ->type_name("NAME");
    command.add_flag("--fd", o.fd, "receive CAN FD frames (on anyway when a DBC has FD messages)");
    command.add_flag("--j1939", o.j1939, "match extended frames by J1939 PGN");
    if (!model_option) return;
    auto* model =
        command.add_option("--model", o.model, "a 3D model (Wavefront OBJ): anchors over its top")
            ->type_name("M.obj");
    command
        .add_option("--backdrop", o.backdrop,
                    "a 2D backdrop (SVG, PNG or JPEG): anchors on a grid over the picture")
        ->type_name("B.svg")
        ->excludes(model);
}

models::Expected<authoring::GeneratedProject, models::Diagnostics> generate_project(
    const DbcOptions& o, const std::vector<std::filesystem::path>& logs,
    const std::filesystem::path& file) {
    authoring::DbcProjectRequest request;
    request.file = file;
    request.dbc.assign(o.dbc.begin(), o.dbc.end());
    request.interface = o.interface;
    request.fd = o.fd;
    request.j1939 = o.j1939;
    request.logs = logs;
    if (!o.model.empty()) request.model = o.model;
    if (!o.backdrop.empty()) {
        // Measured here, where Qt reads it; a file given on the command line has no
        // location of its own.
        auto backdrop = board::load_backdrop_headless(o.backdrop, {});
        if (!backdrop) {
            models::Diagnostics errors;
            errors.add(backdrop.error());
            return models::unexpected(std::move(errors));
        }
        request.backdrop = o.backdrop;
        request.backdrop_size = {static_cast<float>(backdrop->size.width()),
                                 static_cast<float>(backdrop->size.height())};
    }
    return authoring::project_from_dbc(request);
}

bool sample_logs_only(const std::vector<std::filesystem::path>& logs) {
    return !logs.empty() && std::all_of(logs.begin(), logs.end(),
                                        [](const auto& log) { return log.extension() == ".csv"; });
}

std::string project_or_dbc(const std::string& project, const DbcOptions& dbc,
                           const std::vector<std::filesystem::path>& logs) {
    if (project.empty() && !dbc.given() && !sample_logs_only(logs))
        return "PROJECT is required (or --dbc, for a project made in memory; sample logs "
               "(.csv) need neither)";
    if (!project.empty() && dbc.given())
        return "give a PROJECT or --dbc (a project made in memory), not both";
    return {};
}

models::Expected<std::unique_ptr<runtime::Session>, models::Diagnostics> open_session(
    const std::string& project, const DbcOptions& dbc,
    const std::vector<std::filesystem::path>& logs, const runtime::SessionOptions& options,
    runtime::ProjectComments* comments) {
    if (!dbc.given() && project.empty() && sample_logs_only(logs)) {
        auto made = authoring::project_from_sample_logs(
            logs, std::filesystem::current_path() / (logs.front().stem().string() + ".toml"));
        if (!made) return models::unexpected(std::move(made).error());
        return runtime::Session::create(std::move(*made), options);
    }
    if (!dbc.given()) return runtime::Session::open(project, options);
    const std::filesystem::path file =
        std::filesystem::current_path() /
        (std::filesystem::path(dbc.dbc.front()).stem().string() + ".toml");
    auto generated = generate_project(dbc, logs, file);
    if (!generated) return models::unexpected(std::move(generated).error());
    if (comments) *comments = std::move(generated->comments);
    return runtime::Session::create(std::move(generated->project), options);
}

}  // namespace fovea::runtime::app
