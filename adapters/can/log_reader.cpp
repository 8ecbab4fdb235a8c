#include "adapters/can/log_reader.h"

#include <fcntl.h>
#include <unistd.h>
#include <cerrno>
#include <cstring>

#include "adapters/can/asc.h"
#include "adapters/can/candump.h"

namespace fovea::adapters::can {

void LogReader::malformed(std::uint64_t line, int column, std::string_view message) {
    ++stats_.malformed;
    if (diagnostics_.items().size() < kMaxDiagnostics)
        diagnostics_.error(file_, static_cast<int>(line), column, std::string(message));
}

void LogReader::warning(std::uint64_t line, int column, std::string_view message) {
    if (diagnostics_.items().size() < kMaxDiagnostics)
        diagnostics_.warning(file_, static_cast<int>(line), column, std::string(message));
}

int LogReader::bus_index(std::string_view name) {
    if (last_bus_ >= 0 && buses_[static_cast<std::size_t>(last_bus_)] == name) return last_bus_;
    for (std::size_t i = 0; i < buses_.size(); ++i)
        if (buses_[i] == name) return last_bus_ = static_cast<int>(i);
    if (buses_.size() >= kMaxBuses) return -1;
    buses_.emplace_back(name);
    return last_bus_ = static_cast<int>(buses_.size() - 1);
}

namespace {

std::unique_ptr<LogReader> make_reader(std::unique_ptr<detail::LineReader> lines, LogFormat format,
                                       std::string name) {
    if (format == LogFormat::Asc)
        return std::make_unique<AscReader>(std::move(lines), std::move(name));
    return std::make_unique<CandumpReader>(std::move(lines), std::move(name));
}

// ASC files start with "date ..." or "base ..." (after optional blank lines).
bool looks_like_asc(int fd) {
    char head[256];
    const ssize_t n = ::pread(fd, head, sizeof head, 0);
    if (n <= 0) return false;
    std::string_view s(head, static_cast<std::size_t>(n));
    while (!s.empty() && (s[0] == ' ' || s[0] == '\t' || s[0] == '\r' || s[0] == '\n'))
        s.remove_prefix(1);
    return s.starts_with("date ") || s.starts_with("base ");
}

}  // namespace

models::Expected<std::unique_ptr<LogReader>> open_log(const std::filesystem::path& path,
                                                      LogFormat format) {
    const std::string name = path.string();
    int fd = name == "-" ? ::dup(STDIN_FILENO) : ::open(name.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd < 0)
        return models::unexpected(
            models::Diagnostic{models::Diagnostic::Level::Error, name, 0, 0,
                               std::string("cannot open the log: ") + std::strerror(errno)});
    return make_reader(std::make_unique<detail::LineReader>(fd), format, name);
}

models::Expected<std::unique_ptr<LogReader>> open_log(const std::filesystem::path& path) {
    std::string ext = path.extension().string();
    for (char& ch : ext) ch = static_cast<char>(ch >= 'A' && ch <= 'Z' ? ch - 'A' + 'a' : ch);
    if (ext == ".asc") return open_log(path, LogFormat::Asc);
    if (path != "-") {
        const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
        if (fd >= 0) {
            const bool asc = looks_like_asc(fd);
            ::close(fd);
            if (asc) return open_log(path, LogFormat::Asc);
        }
    }
    return open_log(path, LogFormat::Candump);
}

std::unique_ptr<LogReader> read_log_memory(std::string_view text, LogFormat format,
                                           std::string name) {
    return make_reader(std::make_unique<detail::LineReader>(text), format, std::move(name));
}

}  // namespace fovea::adapters::can
