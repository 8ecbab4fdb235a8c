#pragma once
// Line-by-line reading of the text header in front of binary voxel data (NRRD,
// MetaImage, legacy VTK): keeps the line number for messages and the byte offset
// where the data begin. Handles "\n" and "\r\n" line ends.

#include <cstdint>
#include <span>
#include <string_view>

namespace fovea::models::volume::detail {

inline std::string_view trim(std::string_view s) {
    while (!s.empty() && (s.front() == ' ' || s.front() == '\t' || s.front() == '\r'))
        s.remove_prefix(1);
    while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r'))
        s.remove_suffix(1);
    return s;
}

class TextHeader {
  public:
    explicit TextHeader(std::span<const std::uint8_t> bytes)
        : text_(reinterpret_cast<const char*>(bytes.data()), bytes.size()) {}

    // The next line without its end (and trimmed); false at the end of the input.
    bool next_line(std::string_view& line) {
        if (offset_ >= text_.size()) return false;
        const auto nl = text_.find('\n', offset_);
        const std::size_t end = nl == std::string_view::npos ? text_.size() : nl;
        line = trim(text_.substr(offset_, end - offset_));
        offset_ = nl == std::string_view::npos ? text_.size() : nl + 1;
        ++line_;
        return true;
    }
    int line_number() const { return line_; }       // of the line last returned (1-based)
    std::size_t offset() const { return offset_; }  // first byte after that line

  private:
    std::string_view text_;
    std::size_t offset_ = 0;
    int line_ = 0;
};

}  // namespace fovea::models::volume::detail
