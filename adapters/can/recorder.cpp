#include "adapters/can/recorder.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cinttypes>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <system_error>

#include "adapters/can/candump.h"

namespace fovea::adapters::can {

namespace {

// "(1714557600.000125)" as candump writes times: microseconds, truncated.
std::string candump_time(std::int64_t t_ns) {
    std::int64_t sec = t_ns / 1'000'000'000, rem = t_ns % 1'000'000'000;
    if (rem < 0) rem += 1'000'000'000, --sec;
    char text[48];
    std::snprintf(text, sizeof text, "(%" PRId64 ".%06" PRId64 ")", sec, rem / 1000);
    return text;
}

// "2024-05-01T10:00:00.000000Z", or the compact "20240501T100000Z" for file names.
std::string utc_time(std::int64_t t_ns, bool compact) {
    std::int64_t sec = t_ns / 1'000'000'000, rem = t_ns % 1'000'000'000;
    if (rem < 0) rem += 1'000'000'000, --sec;
    const std::time_t tt = static_cast<std::time_t>(sec);
    std::tm tm{};
    gmtime_r(&tt, &tm);
    char text[64];
    std::strftime(text, sizeof text, compact ? "%Y%m%dT%H%M%SZ" : "%Y-%m-%dT%H:%M:%S", &tm);
    std::string out = text;
    if (!compact) {
        std::snprintf(text, sizeof text, ".%06" PRId64 "Z", rem / 1000);
        out += text;
    }
    return out;
}

}  // namespace

Recorder::Recorder(RecorderConfig config) : config_(std::move(config)) {
    buffer_.reserve(config_.flush_bytes + kMaxCandumpLine);
}

Recorder::~Recorder() {
    close(last_t_ns_);
}

void Recorder::frame(const CanFrame& f) {
    char line[kMaxCandumpLine];
    const std::size_t n = format_candump_line(f, config_.interface, line);
    before_line(f.t_ns, n);
    if (fd_ < 0) {
        ++stats_.lost_lines;
        return;
    }
    buffer_.append(line, n);
    ++buffered_lines_;
    ++buffered_frames_;
    ++file_frames_;
    if (buffer_.size() >= config_.flush_bytes) flush();
}

void Recorder::note(std::int64_t t_ns, std::string_view text) {
    std::string line = "# " + candump_time(t_ns) + " " + config_.interface + " ";
    for (char ch : text) line += ch == '\n' || ch == '\r' ? ' ' : ch;
    line += '\n';
    before_line(t_ns, line.size());
    if (fd_ < 0) {
        ++stats_.lost_lines;
        return;
    }
    buffer_ += line;
    ++buffered_lines_;
    ++buffered_notes_;
    if (buffer_.size() >= config_.flush_bytes) flush();
}

// Rotates when the next line would pass a limit, and opens a file when none is open.
void Recorder::before_line(std::int64_t t_ns, std::size_t line_bytes) {
    last_t_ns_ = t_ns;
    if (fd_ >= 0) {
        const std::uint64_t size = file_bytes_ + buffer_.size();
        const bool too_big =
            config_.rotate_bytes > 0 && size > 0 && size + line_bytes > config_.rotate_bytes;
        const bool too_old = config_.rotate_ns > 0 && t_ns - file_start_ns_ >= config_.rotate_ns;
        if (too_big || too_old) close_file(t_ns, true);
    }
    if (fd_ < 0) open_file(t_ns);
    if (buffer_.empty()) oldest_buffered_ns_ = t_ns;
}

void Recorder::poll(std::int64_t now_ns) {
    if (!buffer_.empty() && now_ns - oldest_buffered_ns_ >= config_.flush_ns / 2) flush();
}

bool Recorder::flush() {
    if (buffer_.empty()) return true;  // lines are only ever buffered for an open file
    std::size_t done = 0;
    while (done < buffer_.size()) {
        const ssize_t n = ::write(fd_, buffer_.data() + done, buffer_.size() - done);
        if (n < 0 && errno == EINTR) continue;
        if (n <= 0) {
            const int err = n < 0 ? errno : EIO;
            // What this flush wrote is cut off again (shrinking needs no space), so the
            // file ends with its last whole line and every line of the buffer counts as
            // lost; if that fails too, only the last line is cut (later lines go to a new
            // file, or nowhere).
            const bool cut = done > 0 && ::ftruncate(fd_, static_cast<off_t>(file_bytes_)) != 0;
            fail("writing", files_.back(), err);
            if (cut) stats_.last_error += " (its last line stays cut)";
            stats_.lost_lines += buffered_lines_;
            buffer_.clear();
            buffered_lines_ = buffered_frames_ = buffered_notes_ = 0;
            close_file(0, false);
            open_failed_ = true;  // and wait before the next file, as after a failed open
            open_failed_at_ns_ = last_t_ns_;
            return false;
        }
        done += static_cast<std::size_t>(n);
    }
    if (config_.sync && ::fdatasync(fd_) != 0) fail("syncing", files_.back(), errno);
    file_bytes_ += buffer_.size();
    stats_.bytes += buffer_.size();
    stats_.frames += buffered_frames_;
    stats_.notes += buffered_notes_;
    ++stats_.flushes;
    buffer_.clear();
    buffered_lines_ = buffered_frames_ = buffered_notes_ = 0;
    return true;
}

void Recorder::close(std::int64_t now_ns) {
    if (fd_ >= 0) close_file(now_ns, true);
}

bool Recorder::open_file(std::int64_t t_ns) {
    if (stats_.stopped) return false;
    // After a failed open, wait a flush period of data time before trying again, so
    // that a full disk costs one system call per second rather than one per frame.
    if (open_failed_ && t_ns - open_failed_at_ns_ < config_.flush_ns) return false;
    std::error_code ec;
    std::filesystem::create_directories(config_.dir, ec);
    const std::string stem = config_.bus + "-" + utc_time(t_ns, true);
    std::filesystem::path path;
    int fd = -1;
    for (int n = 1; n <= 1000 && fd < 0; ++n) {
        path = config_.dir / (n == 1 ? stem + ".log" : stem + "-" + std::to_string(n) + ".log");
        fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_APPEND | O_CLOEXEC, 0644);
        if (fd < 0 && errno != EEXIST) break;
    }
    if (fd < 0) {
        fail("creating", path, errno);
        open_failed_ = true;
        open_failed_at_ns_ = t_ns;
        return false;
    }
    open_failed_ = false;
    fd_ = fd;
    file_bytes_ = 0;
    file_frames_ = 0;
    file_start_ns_ = t_ns;
    ++stats_.files;
    files_.push_back(path);
    // The header is a comment too, so the file is a candump log from its first byte.
    if (buffer_.empty()) oldest_buffered_ns_ = t_ns;
    buffer_ += "# fovea recording of bus '" + config_.bus + "' on " + config_.interface +
               ", file " + std::to_string(stats_.files) + ", started " + utc_time(t_ns, false) +
               "\n";
    ++buffered_lines_;
    ++buffered_notes_;
    return true;
}

void Recorder::close_file(std::int64_t t_ns, bool write_trailer) {
    if (fd_ < 0) return;
    if (write_trailer) {
        buffer_ += "# " + candump_time(t_ns) + " " + config_.interface + " end of file, " +
                   std::to_string(file_frames_) + " frames\n";
        ++buffered_lines_;
        ++buffered_notes_;
        flush();
        if (fd_ < 0) return;  // flush failed and closed it
        if (::fdatasync(fd_) != 0) fail("syncing", files_.back(), errno);
    }
    ::close(fd_);
    fd_ = -1;
}

void Recorder::fail(const std::string& what, const std::filesystem::path& path, int err) {
    ++stats_.write_errors;
    stats_.last_error = "recorder: " + what + " '" + path.string() + "': " + std::strerror(err);
    if (err == ENOSPC || err == EDQUOT || err == EFBIG) {
        // Retrying would leave a torn file per attempt on a full disk.
        stats_.stopped = true;
        stats_.last_error += "; recording stopped";
    }
}

}  // namespace fovea::adapters::can
