#include "adapters/can/log_index.h"

#include <sys/stat.h>
#include <algorithm>
#include <cerrno>
#include <cstring>
#include <limits>
#include <optional>
#include <string>

namespace fovea::adapters::can {

namespace {

models::Diagnostic log_error(const std::filesystem::path& log, std::string message) {
    return models::Diagnostic{models::Diagnostic::Level::Error, log.string(), 0, 0,
                              std::move(message)};
}

}  // namespace

LogIndexEntry LogIndex::entry_before(std::int64_t t_ns) const {
    const auto after =
        std::lower_bound(entries.begin(), entries.end(), t_ns,
                         [](const LogIndexEntry& e, std::int64_t t) { return e.t_ns < t; });
    if (after == entries.begin()) return {};
    return *std::prev(after);
}

models::Expected<LogIdentity> identify_log(const std::filesystem::path& log) {
    struct stat st {};
    if (::stat(log.c_str(), &st) != 0)
        return models::unexpected(
            log_error(log, std::string("cannot read the log: ") + std::strerror(errno)));
    return LogIdentity{
        static_cast<std::uint64_t>(st.st_size),
        static_cast<std::int64_t>(st.st_mtim.tv_sec) * 1'000'000'000 + st.st_mtim.tv_nsec};
}

models::Expected<LogIndex> build_log_index(
    const std::filesystem::path& log, const std::function<void(std::uint64_t bytes)>& progress) {
    auto identity = identify_log(log);
    if (!identity) return models::unexpected(std::move(identity.error()));
    auto opened = open_log(log);
    if (!opened) return models::unexpected(std::move(opened.error()));
    LogReader& reader = **opened;
    LogIndex index;
    index.format = reader.format();
    index.log = *identity;
    // Batches of kFramesPerEntry frames: between two batches the reader stands where an
    // entry can point, and the next batch's first frame gives the entry its time.
    std::vector<CanFrame> batch(kFramesPerEntry);
    std::optional<ResumePoint> pending = ResumePoint{};  // the start
    std::int64_t newest = std::numeric_limits<std::int64_t>::min();
    std::uint64_t reported = 0;
    while (const std::size_t n = reader.read(batch)) {
        // An entry only where no earlier frame is later than its first (see the header).
        if (pending && batch[0].t_ns >= newest) index.entries.push_back({batch[0].t_ns, *pending});
        for (std::size_t i = 0; i < n; ++i) {
            newest = std::max(newest, batch[i].t_ns);
            if (index.frames == 0 && i == 0) index.first_t_ns = batch[i].t_ns;
            index.first_t_ns = std::min(index.first_t_ns, batch[i].t_ns);
        }
        index.frames += n;
        index.last_t_ns = newest;
        pending = reader.resume_point();
        if (progress && reader.stats().bytes - reported >= (std::uint64_t{8} << 20)) {
            reported = reader.stats().bytes;
            progress(reported);
        }
    }
    if (const std::error_code ec = reader.io_error())
        return models::unexpected(log_error(log, "reading the log failed: " + ec.message()));
    if (progress) progress(reader.stats().bytes);
    return index;
}

models::Expected<std::unique_ptr<LogReader>> open_log_at(const std::filesystem::path& log,
                                                         const LogIndex& index, std::int64_t t_ns) {
    auto opened = open_log(log, index.format);
    if (!opened) return opened;
    if (auto resumed = (*opened)->resume_at(index.entry_before(t_ns).at); !resumed)
        return models::unexpected(std::move(resumed.error()));
    return opened;
}

}  // namespace fovea::adapters::can
