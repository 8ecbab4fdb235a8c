// fovea: one executable, many commands (see `fovea --help` and runtime/app/cli.h).

#include "runtime/app/cli.h"

int main(int argc, char** argv) {
    return fovea::runtime::app::run_command_line(argc, argv);
}
