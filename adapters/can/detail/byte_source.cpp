#include "adapters/can/detail/byte_source.h"

#include <sys/stat.h>
#include <unistd.h>
#include <cerrno>
#include <cstring>

namespace fovea::adapters::can::detail {

ByteSource::ByteSource(std::string_view memory) : memory_(memory), size_(memory.size()) {}

ByteSource::ByteSource(int fd) : fd_(fd) {
    struct stat st {};
    if (::fstat(fd_, &st) == 0)
        size_ = static_cast<std::uint64_t>(st.st_size);
    else
        io_error_ = std::error_code(errno, std::generic_category());
}

ByteSource::~ByteSource() {
    if (fd_ >= 0) ::close(fd_);
}

std::size_t ByteSource::read_at(std::uint64_t offset, std::span<std::uint8_t> out) {
    if (offset >= size_ || out.empty()) return 0;
    const std::size_t wanted =
        static_cast<std::size_t>(std::min<std::uint64_t>(out.size(), size_ - offset));
    if (fd_ < 0) {
        std::memcpy(out.data(), memory_.data() + offset, wanted);
        bytes_read_ += wanted;
        return wanted;
    }
    std::size_t done = 0;
    while (done < wanted) {
        const ssize_t n =
            ::pread(fd_, out.data() + done, wanted - done, static_cast<off_t>(offset + done));
        if (n > 0) {
            done += static_cast<std::size_t>(n);
            continue;
        }
        if (n < 0 && errno == EINTR) continue;
        if (n < 0) io_error_ = std::error_code(errno, std::generic_category());
        break;  // n == 0: the file shrank since it was opened
    }
    bytes_read_ += done;
    return done;
}

}  // namespace fovea::adapters::can::detail
