#pragma once
// The command line of `fovea`: every command is declared once through CLI11
// (runtime/app/commands.h), and its help is generated from that declaration.
// This header is the part the rest of the application needs: exit codes and messages.

#include <string>
#include <string_view>

#include "models/diagnostic.h"

namespace fovea::runtime::app {

// kCheckFailed: the run itself went well, but its alarms are not the expected ones
// (--expect-alarms), so a regression check can tell that from broken input.
enum Exit : int { kOk = 0, kInputError = 1, kUsageError = 2, kCheckFailed = 3 };

// Parses the command line, runs the command it names (the demo without one) and
// returns the exit code. Usage errors (unknown option, missing or bad value) print a
// message naming the option and give kUsageError.
int run_command_line(int argc, char** argv);

// Where the bundled demo project is: $FOVEA_DEMO_PROJECT, next to an installed binary
// (../share/fovea/demo), or in the source tree this binary was built from.
std::string demo_project_path();

// An error about a command's own input or output (a file it was told to read or write,
// not a project file, whose diagnostics print as they are): "fovea run: file:line: message".
void print_error(std::string_view command, const models::Diagnostic& error);

}  // namespace fovea::runtime::app
