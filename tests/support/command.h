#pragma once
// Runs a command line as a user would (through the shell) and collects its exit code
// and everything it printed (stdout, and stderr unless dropped). For tests of the
// `fovea` CLI.

#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <string>

namespace fovea::testing {

struct CommandResult {
    int exit_code = -1;  // -1: killed by a signal
    std::string output;
};

// What becomes of the command's standard error: merged into `output`, or dropped (for
// tests that parse standard output).
enum class Stderr { Merged, Dropped };

inline CommandResult run_command(const std::string& command, Stderr stderr_ = Stderr::Merged) {
    CommandResult r;
    std::FILE* p =
        popen((command + (stderr_ == Stderr::Merged ? " 2>&1" : " 2>/dev/null")).c_str(), "r");
    if (!p) return r;
    std::array<char, 4096> buf;
    while (std::size_t n = std::fread(buf.data(), 1, buf.size(), p)) r.output.append(buf.data(), n);
    const int status = pclose(p);
    r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    return r;
}

}  // namespace fovea::testing
