#pragma once
// The command line of `fovea`: a small parser and the commands it dispatches to.

#include <map>
#include <optional>
#include <set>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace fovea::runtime::app {

// kCheckFailed: the run itself went well, but its alarms are not the expected ones
// (--expect-alarms), so a regression check can tell that from broken input.
enum Exit : int { kOk = 0, kInputError = 1, kUsageError = 2, kCheckFailed = 3 };

struct CommandLine {
    std::vector<std::string> positional;
    std::map<std::string, std::vector<std::string>, std::less<>>
        options;                               // --key value (repeatable)
    std::set<std::string, std::less<>> flags;  // --flag

    bool has(std::string_view flag) const { return flags.contains(flag); }
    std::optional<std::string> value(std::string_view option) const;
    std::vector<std::string> values(std::string_view option) const;
};

struct CommandSpec {
    std::string_view name;
    std::string_view usage;  // shown by --help and on usage errors
    std::vector<std::string_view> value_options;
    std::vector<std::string_view> flags;
};

// Parses `args` (after the command name). Prints a usage error and returns nullopt on
// unknown options or missing values; --help is reported as the flag "help".
std::optional<CommandLine> parse_command_line(std::span<char* const> args, const CommandSpec& spec);
void print_usage_error(const CommandSpec& spec, std::string_view message);

// Where the bundled demo project is: $FOVEA_DEMO_PROJECT, next to an installed binary
// (../share/fovea/demo), or in the source tree this binary was built from.
std::string demo_project_path(const char* argv0);

int cmd_check(std::span<char* const> args);
int cmd_decode(std::span<char* const> args);  // cmd_decode.cpp
int cmd_sim(std::span<char* const> args);     // cmd_sim.cpp
int cmd_run(std::span<char* const> args);
int cmd_replay(std::span<char* const> args, char** argv);  // cmd_replay.cpp
int cmd_volume(std::span<char* const> args);
int cmd_demo(const char* argv0);
// fovea open PROJECT: the window (needs a display or QT_QPA_PLATFORM).
int cmd_open(std::span<char* const> args, int argc, char** argv);
// fovea render PROJECT --out board.png: the board at a data time, headless.
int cmd_render(std::span<char* const> args, char** argv);

}  // namespace fovea::runtime::app
