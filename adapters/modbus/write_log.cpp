#include "adapters/modbus/write_log.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <ctime>

#include <fmt/format.h>

namespace fovea::adapters::modbus {

namespace {

std::string utc_time(std::int64_t t_ns) {
    const std::time_t seconds = static_cast<std::time_t>(t_ns / 1'000'000'000);
    std::tm tm{};
    gmtime_r(&seconds, &tm);
    return fmt::format("{:04}-{:02}-{:02}T{:02}:{:02}:{:02}.{:03}Z", tm.tm_year + 1900,
                       tm.tm_mon + 1, tm.tm_mday, tm.tm_hour, tm.tm_min, tm.tm_sec,
                       (t_ns / 1'000'000) % 1000);
}

// The journal is opened by its first record, long after the project was loaded and its
// path checked, so a symbolic link put in its place since then must not redirect the
// audit trail (or make Fovea append to a file the link names): O_NOFOLLOW refuses a link
// as the last component (open(2), ELOOP); O_APPEND keeps each record whole at the end.
std::FILE* open_journal(const std::filesystem::path& path, std::optional<std::string>& error) {
    const int fd =
        ::open(path.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_NOFOLLOW | O_CLOEXEC, 0644);
    std::FILE* file = fd < 0 ? nullptr : ::fdopen(fd, "a");
    if (file) return file;
    const int why = errno;
    if (fd >= 0) ::close(fd);
    error = why == ELOOP ? fmt::format(
                               "cannot append to the write log '{}': it is a symbolic "
                               "link, which Fovea does not follow for its journal",
                               path.string())
                         : fmt::format("cannot append to the write log '{}': {}", path.string(),
                                       std::strerror(why));
    return nullptr;
}

}  // namespace

std::string_view to_string(WriteRecord::Result r) {
    switch (r) {
        case WriteRecord::Result::Refused:
            return "refused";
        case WriteRecord::Result::Written:
            return "written";
        case WriteRecord::Result::Failed:
            return "failed";
    }
    return "invalid";
}

std::string format_write(const WriteRecord& r) {
    std::string raw;
    for (std::uint16_t w : r.raw) raw += fmt::format("{}0x{:04x}", raw.empty() ? "" : ",", w);
    std::string out =
        fmt::format("{} write device={} signal={} value={} {} {} raw={} origin=\"{}\" result={}",
                    utc_time(r.t_ns), r.device, r.signal, r.value, to_string(r.table), r.address,
                    raw.empty() ? "-" : raw, r.origin, to_string(r.result));
    if (!r.detail.empty()) out += fmt::format(" ({})", r.detail);
    return out;
}

WriteLog::~WriteLog() {
    if (file_) std::fclose(file_);
}

void WriteLog::append(WriteRecord record) {
    const std::string line = format_write(record) + "\n";
    std::lock_guard lock(mutex_);
    if (!file_ && !path_.empty() && !error_) file_ = open_journal(path_, error_);
    std::FILE* out = file_ ? file_ : stderr;
    std::fputs(line.c_str(), out);
    std::fflush(out);
    records_.push_back(std::move(record));
}

std::optional<std::string> WriteLog::error() const {
    std::lock_guard lock(mutex_);
    return error_;
}

std::vector<WriteRecord> WriteLog::records() const {
    std::lock_guard lock(mutex_);
    return records_;
}

}  // namespace fovea::adapters::modbus
