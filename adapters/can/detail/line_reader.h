#pragma once
// Splits a log into lines without allocating per line: the file is read in large
// blocks into one buffer, and each line is a string_view into it, valid until the
// next call. Reads from a file descriptor or from memory (tests, fuzzing).
// Thread contract: one thread at a time.

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <system_error>
#include <vector>

namespace fovea::adapters::can::detail {

class LineReader {
  public:
    // Reads an in-memory buffer; it must outlive the reader.
    explicit LineReader(std::string_view memory);
    // Reads an open file descriptor (taking ownership: it is closed on destruction).
    explicit LineReader(int fd);
    ~LineReader();
    LineReader(const LineReader&) = delete;
    LineReader& operator=(const LineReader&) = delete;

    // The next line without its terminator ("\n" or "\r\n"); false at the end.
    // A line longer than kMaxLine is returned cut to kMaxLine with `truncated()` set;
    // the rest of it is skipped.
    bool next(std::string_view& line);
    bool truncated() const { return truncated_; }
    // The bytes read ahead but not yet returned as lines (reading the first block when
    // nothing is buffered yet): how the format of standard input is told.
    std::string_view head();
    std::uint64_t line_number() const { return line_number_; }
    std::uint64_t bytes() const { return bytes_; }
    // The byte offset of the first line next() has not returned yet (where reading can
    // resume); nullopt inside the skipped tail of an over-long line.
    std::optional<std::uint64_t> consumed() const;
    // Continues at byte `offset` (the start of a line, as consumed() gave it) with
    // `lines_before` lines counted before it. False when the descriptor cannot seek (a
    // pipe) or `offset` lies beyond the end of the memory buffer.
    bool seek(std::uint64_t offset, std::uint64_t lines_before);
    // Set when reading the descriptor failed (the lines before the failure were read).
    std::error_code io_error() const { return io_error_; }

    static constexpr std::size_t kBlock = 1 << 20;
    static constexpr std::size_t kMaxLine = 1 << 16;

  private:
    bool refill();

    int fd_ = -1;
    std::string_view memory_;  // the whole buffer when reading memory
    std::vector<char> buffer_;
    const char* begin_ = nullptr;  // unread part of the current block
    const char* end_ = nullptr;
    bool eof_ = false;
    bool truncated_ = false;
    bool skipping_rest_ = false;  // inside the tail of an over-long line
    std::uint64_t line_number_ = 0;
    std::uint64_t bytes_ = 0;
    std::error_code io_error_;
};

}  // namespace fovea::adapters::can::detail
