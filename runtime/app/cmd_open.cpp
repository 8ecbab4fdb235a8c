// fovea open PROJECT: the project in the control-room window.

#include <cstdio>
#include <memory>
#include <string>

#include <fmt/format.h>
#include <CLI/CLI.hpp>

#include "runtime/app/cli.h"
#include "runtime/app/commands.h"
#include "runtime/app/gui/window_app.h"

namespace fovea::runtime::app {

Command declare_open(CLI::App& fovea, char** argv) {
    auto* command = fovea.add_subcommand("open", "open a project in the window");
    auto project = std::make_shared<std::string>();
    command->add_option("PROJECT", *project, "the project file (.toml)")->required();
    command->footer("Needs a display; QT_QPA_PLATFORM=offscreen works too.\n\n" +
                    std::string(kExitCodes));
    return {command, [project, argv] {
                if (!gui::display_available()) {
                    fmt::print(stderr,
                               "fovea open: no display (set DISPLAY, or QT_QPA_PLATFORM=offscreen "
                               "for a window nobody sees; `fovea run --headless` needs none)\n");
                    return static_cast<int>(kUsageError);
                }
                // Qt wants argv; give it only the program name so it does not parse ours.
                return gui::open_window(*project, 1, argv);
            }};
}

}  // namespace fovea::runtime::app
