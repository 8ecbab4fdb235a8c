#include "adapters/can/log_reader.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>
#include <cerrno>
#include <cstring>

#include "adapters/can/asc.h"
#include "adapters/can/blf.h"
#include "adapters/can/candump.h"
#include "adapters/can/detail/byte_source.h"
#include "adapters/can/detail/line_reader.h"
#include "adapters/can/mdf4.h"
#include "adapters/can/trc.h"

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

void LogReader::malformed_at(std::uint64_t offset, std::string_view message) {
    ++stats_.malformed;
    if (diagnostics_.items().size() < kMaxDiagnostics)
        diagnostics_.error_at_offset(file_, static_cast<std::int64_t>(offset),
                                     std::string(message));
}

void LogReader::warning_at(std::uint64_t offset, std::string_view message) {
    if (diagnostics_.items().size() < kMaxDiagnostics)
        diagnostics_.warning_at_offset(file_, static_cast<std::int64_t>(offset),
                                       std::string(message));
}

models::Expected<void> LogReader::resume_at(ResumePoint point) {
    if (point == ResumePoint{} && stats_.records == 0) return {};  // the start: every format
    return models::unexpected(cannot_resume("the reader cannot continue at a byte offset"));
}

std::optional<ResumePoint> LogReader::line_resume_point(const detail::LineReader& lines) {
    const auto offset = lines.consumed();
    if (!offset) return std::nullopt;
    return ResumePoint{*offset, lines.line_number()};
}

models::Diagnostic LogReader::cannot_resume(std::string why) const {
    return models::Diagnostic{
        models::Diagnostic::Level::Error, file_, 0, 0,
        "cannot resume this " + std::string(log_format_name(format_)) + " log: " + std::move(why)};
}

int LogReader::bus_index(std::string_view name) {
    if (last_bus_ >= 0 && buses_[static_cast<std::size_t>(last_bus_)] == name) return last_bus_;
    for (std::size_t i = 0; i < buses_.size(); ++i)
        if (buses_[i] == name) return last_bus_ = static_cast<int>(i);
    if (buses_.size() >= kMaxBuses) return -1;
    buses_.emplace_back(name);
    return last_bus_ = static_cast<int>(buses_.size() - 1);
}

int LogReader::numbered_bus(std::uint32_t number) {
    for (const auto& [known, index] : numbered_)
        if (known == number) return index;
    const int index = bus_index(std::to_string(number));
    if (index >= 0) numbered_.emplace_back(number, index);
    return index;
}

namespace {

std::unique_ptr<LogReader> make_text_reader(std::unique_ptr<detail::LineReader> lines,
                                            LogFormat format, std::string name) {
    if (format == LogFormat::Asc)
        return std::make_unique<AscReader>(std::move(lines), std::move(name));
    if (format == LogFormat::Trc)
        return std::make_unique<TrcReader>(std::move(lines), std::move(name));
    return std::make_unique<CandumpReader>(std::move(lines), std::move(name));
}

std::unique_ptr<LogReader> make_binary_reader(std::unique_ptr<detail::ByteSource> bytes,
                                              LogFormat format, std::string name) {
    if (format == LogFormat::Blf)
        return std::make_unique<BlfReader>(std::move(bytes), std::move(name));
    return std::make_unique<Mdf4Reader>(std::move(bytes), std::move(name));
}

models::Diagnostic open_error(const std::string& name, std::string message) {
    return models::Diagnostic{models::Diagnostic::Level::Error, name, 0, 0, std::move(message)};
}

// The first bytes of an open file, for detect_log_format().
std::string_view read_head(int fd, char (&head)[256]) {
    const ssize_t n = ::pread(fd, head, sizeof head, 0);
    return {head, n > 0 ? static_cast<std::size_t>(n) : 0};
}

// The log `name` opened for reading; -1 with `why` set when it cannot be. A folder opens,
// and then reads as an empty log: refused here (pipes and devices are taken).
int open_log_file(const std::string& name, std::string& why) {
    const int fd = ::open(name.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd < 0) {
        why = std::string("cannot open the log: ") + std::strerror(errno);
        return -1;
    }
    struct stat st {};
    if (::fstat(fd, &st) == 0 && S_ISDIR(st.st_mode)) {
        ::close(fd);
        why = "is a folder, not a log";
        return -1;
    }
    return fd;
}

}  // namespace

models::Expected<std::unique_ptr<LogReader>> open_log(const std::filesystem::path& path,
                                                      LogFormat format) {
    const std::string name = path.string();
    const bool standard_input = name == "-";
    if (standard_input && is_binary(format))
        return models::unexpected(
            open_error(name, std::string("a ") + std::string(log_format_name(format)) +
                                 " log cannot be read from standard input: give its file"));
    std::string why = "cannot open standard input";
    const int fd = standard_input ? ::dup(STDIN_FILENO) : open_log_file(name, why);
    if (fd < 0) return models::unexpected(open_error(name, why));
    if (is_binary(format))
        return make_binary_reader(std::make_unique<detail::ByteSource>(fd), format, name);
    return make_text_reader(std::make_unique<detail::LineReader>(fd), format, name);
}

models::Expected<std::unique_ptr<LogReader>> open_log(const std::filesystem::path& path) {
    const std::string name = path.string();
    if (name == "-") {
        // A pipe cannot be read twice: the line reader's first block decides.
        auto lines = std::make_unique<detail::LineReader>(::dup(STDIN_FILENO));
        const LogFormat format = detect_log_format(lines->head());
        if (is_binary(format))
            return models::unexpected(open_error(name, std::string("standard input holds a ") +
                                                           std::string(log_format_name(format)) +
                                                           " log: give its file instead"));
        return make_text_reader(std::move(lines), format, name);
    }
    std::string why;
    const int fd = open_log_file(name, why);
    if (fd < 0) return models::unexpected(open_error(name, why));
    char head[256];
    const LogFormat format = detect_log_format(read_head(fd, head));
    if (is_binary(format))
        return make_binary_reader(std::make_unique<detail::ByteSource>(fd), format, name);
    return make_text_reader(std::make_unique<detail::LineReader>(fd), format, name);
}

std::unique_ptr<LogReader> read_log_memory(std::string_view bytes, LogFormat format,
                                           std::string name) {
    if (is_binary(format))
        return make_binary_reader(std::make_unique<detail::ByteSource>(bytes), format,
                                  std::move(name));
    return make_text_reader(std::make_unique<detail::LineReader>(bytes), format, std::move(name));
}

}  // namespace fovea::adapters::can
