#pragma once
// Random access to the bytes of a binary log (BLF, MDF4): a file read with pread(2), or
// a buffer in memory (tests, fuzzing). Short reads at the end of the input are normal;
// a failing read is kept as io_error() and reads as the end.
// Thread contract: one thread at a time.

#include <cstdint>
#include <span>
#include <string_view>
#include <system_error>

namespace fovea::adapters::can::detail {

class ByteSource {
  public:
    // Reads an in-memory buffer; it must outlive the source.
    explicit ByteSource(std::string_view memory);
    // Reads an open file descriptor of a regular file (taking ownership: it is closed on
    // destruction); its size is taken once, here.
    explicit ByteSource(int fd);
    ~ByteSource();
    ByteSource(const ByteSource&) = delete;
    ByteSource& operator=(const ByteSource&) = delete;

    std::uint64_t size() const { return size_; }
    // Copies up to out.size() bytes from `offset` into `out`; returns how many (fewer at
    // the end of the input or after a read error).
    std::size_t read_at(std::uint64_t offset, std::span<std::uint8_t> out);
    // Bytes handed out so far.
    std::uint64_t bytes_read() const { return bytes_read_; }
    std::error_code io_error() const { return io_error_; }

  private:
    int fd_ = -1;
    std::string_view memory_;
    std::uint64_t size_ = 0;
    std::uint64_t bytes_read_ = 0;
    std::error_code io_error_;
};

}  // namespace fovea::adapters::can::detail
