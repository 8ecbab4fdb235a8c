// fovea: one executable, many commands (see `fovea --help`).

#include <cstdio>
#include <string_view>

#include <fmt/format.h>

#include "runtime/app/cli.h"
#include "runtime/app/gui/window_app.h"

namespace {

constexpr std::string_view kHelp =
    "fovea " FOVEA_VERSION
    " - focus+context process monitor\n"
    "\n"
    "usage: fovea [COMMAND] [ARGS...]\n"
    "\n"
    "  (no command)            open the bundled demo project (in the console without a display)\n"
    "  open PROJECT            open a project in the window\n"
    "  check FILE...           validate project files\n"
    "  run --headless PROJECT  run the pipeline without a window\n"
    "  decode --dbc DBC LOG... decode CAN logs (candump, ASC) to CSV\n"
    "  sim --out demo.log      write the demo scenario as a candump log\n"
    "  volume VOLUME --out PNG render a volume headless (two-level volume rendering)\n"
    "\n"
    "  render PROJECT --out PNG render the board at a data time, headless\n"
    "  replay PROJECT --log LOG replay a recorded session (alarms journal with --alarms)\n"
    "\n"
    "`fovea COMMAND --help` describes a command. Exit codes: 0 success, 1 input errors, 2 usage "
    "errors,\n"
    "3 a run or replay whose alarms differ from --expect-alarms.\n";

}  // namespace

int main(int argc, char** argv) {
    using namespace fovea::runtime::app;
    if (argc < 2) {
        if (gui::display_available())
            return gui::open_window(demo_project_path(argv[0]), argc, argv);
        return cmd_demo(argv[0]);
    }
    const std::string_view command = argv[1];
    const std::span<char* const> rest(argv + 2, static_cast<std::size_t>(argc - 2));
    if (command == "--help" || command == "-h" || command == "help") {
        fmt::print("{}", kHelp);
        return kOk;
    }
    if (command == "--version") {
        fmt::print("fovea {}\n", FOVEA_VERSION);
        return kOk;
    }
    if (command == "check") return cmd_check(rest);
    if (command == "decode") return cmd_decode(rest);
    if (command == "sim") return cmd_sim(rest);
    if (command == "run") return cmd_run(rest);
    if (command == "volume") return cmd_volume(rest);
    if (command == "open") return cmd_open(rest, argc, argv);
    if (command == "render") return cmd_render(rest, argv);
    if (command == "replay") return cmd_replay(rest, argv);
    fmt::print(stderr, "fovea: unknown command '{}'\n\n{}", command, kHelp);
    return kUsageError;
}
