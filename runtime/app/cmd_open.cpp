// fovea open PROJECT: the project in the control-room window.

#include <fmt/format.h>

#include "runtime/app/cli.h"
#include "runtime/app/gui/window_app.h"

namespace fovea::runtime::app {

namespace {
const CommandSpec kOpen{"open",
                        "fovea open PROJECT\n  Opens the project in the window (needs a display; "
                        "QT_QPA_PLATFORM=offscreen works too).",
                        {},
                        {}};
}

int cmd_open(std::span<char* const> args, int argc, char** argv) {
    const auto cl = parse_command_line(args, kOpen);
    if (!cl) return kUsageError;
    if (cl->has("help")) {
        fmt::print("usage: {}\n", kOpen.usage);
        return kOk;
    }
    if (cl->positional.size() != 1) {
        print_usage_error(kOpen,
                          cl->positional.empty() ? "no project given" : "give exactly one project");
        return kUsageError;
    }
    if (!gui::display_available()) {
        fmt::print(stderr,
                   "fovea open: no display (set DISPLAY, or QT_QPA_PLATFORM=offscreen for a window "
                   "nobody sees; `fovea run --headless` needs none)\n");
        return kUsageError;
    }
    // Qt wants argv; give it only the program name so it does not parse our arguments.
    (void)argc;
    return gui::open_window(cl->positional[0], 1, argv);
}

}  // namespace fovea::runtime::app
