#include "adapters/can/detail/line_reader.h"

#include <unistd.h>
#include <cerrno>
#include <cstring>

namespace fovea::adapters::can::detail {

LineReader::LineReader(std::string_view memory)
    : memory_(memory),
      begin_(memory.data()),
      end_(memory.data() + memory.size()),
      eof_(true),
      bytes_(memory.size()) {}

LineReader::LineReader(int fd) : fd_(fd), buffer_(kBlock + kMaxLine) {
    begin_ = end_ = buffer_.data();
}

LineReader::~LineReader() {
    if (fd_ >= 0) ::close(fd_);
}

bool LineReader::refill() {
    const std::size_t kept = static_cast<std::size_t>(end_ - begin_);
    if (kept > 0 && begin_ != buffer_.data()) std::memmove(buffer_.data(), begin_, kept);
    begin_ = buffer_.data();
    end_ = begin_ + kept;
    for (;;) {
        const ssize_t n = ::read(fd_, buffer_.data() + kept, buffer_.size() - kept);
        if (n > 0) {
            end_ += n;
            bytes_ += static_cast<std::uint64_t>(n);
            return true;
        }
        if (n < 0 && errno == EINTR) continue;
        if (n < 0) io_error_ = std::error_code(errno, std::generic_category());
        eof_ = true;
        return false;
    }
}

std::optional<std::uint64_t> LineReader::consumed() const {
    if (skipping_rest_) return std::nullopt;
    return bytes_ - static_cast<std::uint64_t>(end_ - begin_);
}

bool LineReader::seek(std::uint64_t offset, std::uint64_t lines_before) {
    if (fd_ < 0) {
        if (offset > memory_.size()) return false;
        begin_ = memory_.data() + offset;
    } else {
        if (::lseek(fd_, static_cast<off_t>(offset), SEEK_SET) < 0) return false;
        begin_ = end_ = buffer_.data();
        bytes_ = offset;
        eof_ = false;
    }
    truncated_ = skipping_rest_ = false;
    line_number_ = lines_before;
    return true;
}

std::string_view LineReader::head() {
    if (begin_ == end_ && !eof_) refill();
    return {begin_, static_cast<std::size_t>(end_ - begin_)};
}

static std::string_view without_cr(const char* b, const char* e) {
    if (e > b && e[-1] == '\r') --e;
    return {b, static_cast<std::size_t>(e - b)};
}

bool LineReader::next(std::string_view& line) {
    truncated_ = false;
    for (;;) {
        const auto available = static_cast<std::size_t>(end_ - begin_);
        const char* nl =
            available ? static_cast<const char*>(std::memchr(begin_, '\n', available)) : nullptr;
        if (nl) {
            const char* start = begin_;
            begin_ = nl + 1;
            if (skipping_rest_) {  // the end of an over-long line already returned
                skipping_rest_ = false;
                continue;
            }
            line = without_cr(start, nl);
            ++line_number_;
            return true;
        }
        if (eof_) {
            if (available == 0) return false;
            const char* start = begin_;
            begin_ = end_;
            if (skipping_rest_) {
                skipping_rest_ = false;
                return false;
            }
            line = without_cr(start, end_);  // last line without a terminator
            ++line_number_;
            return true;
        }
        if (skipping_rest_) {
            begin_ = end_;
        } else if (available >= kMaxLine) {
            line = {begin_, kMaxLine};
            truncated_ = true;
            skipping_rest_ = true;
            begin_ = end_;  // the view stays valid: the buffer is reused only on the next call
            ++line_number_;
            return true;
        }
        refill();
    }
}

}  // namespace fovea::adapters::can::detail
