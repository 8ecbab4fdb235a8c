#include "adapters/modbus/write_log.h"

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
    if (!file_ && !path_.empty() && !error_) {
        file_ = std::fopen(path_.c_str(), "a");
        if (!file_)
            error_ = fmt::format("cannot append to the write log '{}': {}", path_.string(),
                                 std::strerror(errno));
    }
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
