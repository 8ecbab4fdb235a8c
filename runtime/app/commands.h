#pragma once
// The commands of `fovea`, one declaration each: every cmd_*.cpp adds its subcommand
// (options, their values and help) to the program's CLI11 App and returns what runs
// once the command line has parsed. cli.cpp puts them together.

#include <functional>
#include <string_view>

namespace CLI {
class App;
}

namespace fovea::runtime::app {

struct Command {
    CLI::App* declaration = nullptr;  // parsed() when the command line names it
    std::function<int()> run;         // returns the exit code
};

// `argv` is the program's: Qt takes its name from argv[0].
Command declare_check(CLI::App& fovea);
Command declare_new(CLI::App& fovea);
Command declare_decode(CLI::App& fovea);
Command declare_convert(CLI::App& fovea);
Command declare_index(CLI::App& fovea);
Command declare_sim(CLI::App& fovea);
Command declare_run(CLI::App& fovea);
Command declare_edge(CLI::App& fovea);
Command declare_replay(CLI::App& fovea, char** argv);
Command declare_volume(CLI::App& fovea);
Command declare_open(CLI::App& fovea, char** argv);
Command declare_render(CLI::App& fovea, char** argv);
Command declare_explore(CLI::App& fovea, char** argv);
// `fovea` without a command: the bundled demo, in the window or, without a display,
// printed on the console until Ctrl-C.
int open_demo(char** argv);

// A usage error found after parsing (values that depend on each other or on a file):
// the message, the command's usage line, and kUsageError to return.
int usage_error(const CLI::App& command, std::string_view message);

// The exit codes, for the footer of each command's help.
extern const std::string_view kExitCodes;

}  // namespace fovea::runtime::app
