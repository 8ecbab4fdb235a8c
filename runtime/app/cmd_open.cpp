// fovea open PROJECT: the project in the control-room window.

#include <cstdio>
#include <memory>
#include <string>

#include <fmt/format.h>
#include <CLI/CLI.hpp>

#include "runtime/app/cli.h"
#include "runtime/app/commands.h"
#include "runtime/app/dbc_options.h"
#include "runtime/app/gui/window_app.h"

namespace fovea::runtime::app {

Command declare_open(CLI::App& fovea, char** argv) {
    auto* command = fovea.add_subcommand("open", "open a project in the window");
    auto project = std::make_shared<std::string>();
    auto dbc = std::make_shared<DbcOptions>();
    command->add_option("PROJECT", *project, "the project file (.toml), unless --dbc");
    declare_dbc_options(*command, *dbc, false);
    command->footer(
        "Needs a display; QT_QPA_PLATFORM=offscreen works too. With --dbc instead of a PROJECT "
        "the window shows the project `fovea new` would write for the DBCs, made in memory; "
        "File > Save project as... keeps it. In the window Ctrl+E is edit mode (drag an anchor's "
        "ring to move it, drag signals from the signal browser onto the board to make a group "
        "there, drag an instrument onto another to merge their groups, Delete deletes "
        "the selected group; Ctrl+Z, Ctrl+Shift+Z undo and redo) and Ctrl+S saves the edits into "
        "the project file, its comments kept and the previous version left as FILE.bak; "
        "[project] editable = false locks edit mode. View > Explore opens the explore panel on the "
        "history the window keeps (Refresh takes it as it is then).\n\n"
        "examples: fovea open car.toml\n"
        "          fovea open --dbc car.dbc --interface can0\n\n" +
        std::string(kExitCodes));
    return {command, [command, project, dbc, argv] {
                if (const std::string wrong = project_or_dbc(*project, *dbc); !wrong.empty())
                    return usage_error(*command, wrong);
                if (!gui::display_available()) {
                    fmt::print(stderr,
                               "fovea open: no display (set DISPLAY, or QT_QPA_PLATFORM=offscreen "
                               "for a window nobody sees; `fovea run --headless` needs none)\n");
                    return static_cast<int>(kUsageError);
                }
                runtime::ProjectComments comments;
                auto opened = open_session(*project, *dbc, {}, {}, &comments);
                if (!opened) {
                    fmt::print(stderr, "{}", opened.error().str());
                    return static_cast<int>(kInputError);
                }
                // Qt wants argv; give it only the program name so it does not parse ours.
                return gui::open_window(std::move(*opened), std::move(comments), 1, argv);
            }};
}

}  // namespace fovea::runtime::app
