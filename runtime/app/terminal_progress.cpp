#include "runtime/app/terminal_progress.h"

#include <unistd.h>
#include <algorithm>
#include <cmath>
#include <cstdio>

#include <fmt/format.h>

namespace fovea::runtime::app {

std::string progress_line(std::string_view label, std::uint64_t bytes, std::uint64_t total,
                          double elapsed_s) {
    const double mb = static_cast<double>(bytes) / 1e6;
    const double rate = elapsed_s > 0 ? mb / elapsed_s : 0.0;
    if (total == 0) return fmt::format("{}  {:.1f} MB  {:.1f} MB/s", label, mb, rate);
    const double fraction = std::min(1.0, static_cast<double>(bytes) / static_cast<double>(total));
    std::string line =
        fmt::format("{}  {:3.0f}%  {:.1f} MB/s", label, std::floor(fraction * 100), rate);
    if (rate > 0 && fraction < 1) {
        const auto left = static_cast<long>((static_cast<double>(total) / 1e6 - mb) / rate + 0.5);
        line += fmt::format("  {}:{:02} left", left / 60, left % 60);
    }
    return line;
}

TerminalProgress::TerminalProgress(std::string label, std::uint64_t total)
    : label_(std::move(label)), total_(total), terminal_(::isatty(STDERR_FILENO) == 1) {}

TerminalProgress::~TerminalProgress() {
    finish();
}

void TerminalProgress::update(std::uint64_t bytes) {
    if (!terminal_) return;
    const auto now = std::chrono::steady_clock::now();
    if (drawn_ && now - last_draw_ < std::chrono::milliseconds(100)) return;
    last_draw_ = now;
    drawn_ = true;
    const double elapsed = std::chrono::duration<double>(now - start_).count();
    // "\r" back to the start of the line, ESC [ K (ECMA-48 EL) erases what a longer line
    // before left behind.
    fmt::print(stderr, "\r{}\x1b[K", progress_line(label_, bytes, total_, elapsed));
    std::fflush(stderr);
}

void TerminalProgress::finish() {
    if (!drawn_) return;
    fmt::print(stderr, "\r\x1b[K");
    std::fflush(stderr);
    drawn_ = false;
}

}  // namespace fovea::runtime::app
