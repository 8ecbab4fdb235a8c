#pragma once
// A progress line for the long commands (`fovea index`, `fovea convert`): percent, MB/s
// and time left, redrawn in place on standard error at most ten times a second, and
// cleared when done. Nothing at all is written when standard error is not a terminal
// (a pipe, a file, a CI log), so scripts see only the commands' own lines.
//
// Usage:
//   TerminalProgress progress("fovea index drive.log", file_size);
//   ... progress.update(bytes_read); ...
//   progress.finish();   // or let it go out of scope
// Thread contract: one thread.

#include <chrono>
#include <cstdint>
#include <string>
#include <string_view>

namespace fovea::runtime::app {

// "LABEL  42%  118.3 MB/s  0:07 left" (without a total: "LABEL  512.0 MB  118.3 MB/s").
std::string progress_line(std::string_view label, std::uint64_t bytes, std::uint64_t total,
                          double elapsed_s);

class TerminalProgress {
  public:
    // `total` 0: unknown (standard input).
    TerminalProgress(std::string label, std::uint64_t total);
    ~TerminalProgress();
    TerminalProgress(const TerminalProgress&) = delete;
    TerminalProgress& operator=(const TerminalProgress&) = delete;

    void update(std::uint64_t bytes);
    void finish();

  private:
    std::string label_;
    std::uint64_t total_;
    bool terminal_;
    bool drawn_ = false;
    std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
    std::chrono::steady_clock::time_point last_draw_{};
};

}  // namespace fovea::runtime::app
