#pragma once
// LogReader::read_lines(): the read loop of the line-based log formats (candump, ASC, TRC),
// a template so that each format's line parser is inlined into it. Included by the
// readers' sources only.

#include <span>
#include <string>
#include <string_view>

#include "adapters/can/detail/line_reader.h"
#include "adapters/can/log_reader.h"

namespace fovea::adapters::can {

template <class ParseLine>
std::size_t LogReader::read_lines(detail::LineReader& lines, std::span<CanFrame> out,
                                  std::span<std::uint64_t> numbers, ParseLine parse_line) {
    static_assert(detail::LineReader::kMaxLine == 65536, "the message below names the limit");
    std::size_t n = 0;
    std::string_view line;
    while (n < out.size() && lines.next(line)) {
        ++stats_.records;
        const std::uint64_t number = lines.line_number();
        if (lines.truncated()) {
            malformed(number, 1, "line longer than 65536 characters");
            continue;
        }
        switch (parse_line(line, out[n])) {
            case Parsed::Frame:
                if (!numbers.empty()) numbers[n] = number;
                ++n;
                break;
            case Parsed::Skip:
                ++stats_.skipped;
                break;
            case Parsed::Malformed:
                malformed(number, error_column_, error_message_);
                break;
        }
    }
    stats_.frames += n;
    stats_.bytes = lines.bytes();
    return n;
}

template <class ParseLine>
models::Expected<void> LogReader::resume_lines(detail::LineReader& lines, ResumePoint point,
                                               ParseLine parse_line) {
    if (stats_.records != 0) return models::unexpected(cannot_resume("the reader has read lines"));
    if (point.offset == 0) return {};  // the start: nothing to skip
    // The header's settings, from the lines up to (and with) the first frame; that frame,
    // the counts and the messages about those lines are dropped: a resumed reader
    // reports what it reads from `point` on.
    CanFrame first;
    (void)read_lines(lines, std::span(&first, 1), {}, parse_line);
    if (stats_.frames != 0 && !resume_point())
        return models::unexpected(cannot_resume("its frames' times depend on the lines before"));
    stats_ = {};
    diagnostics_ = {};
    if (!lines.seek(point.offset, point.line))
        return models::unexpected(
            cannot_resume("cannot move to byte " + std::to_string(point.offset)));
    return {};
}

}  // namespace fovea::adapters::can
