#pragma once
// Vector ASC logs (CANoe/CANalyzer "ASCII logging"), read as a stream.
//
// Header lines set the number base ("base hex|dec") and the time form ("timestamps
// absolute|relative": relative times add up). Frame lines:
//   <time> <channel> <id>[x] Rx|Tx d <dlc> <bytes...> [Length = ...]     classic data
//   <time> <channel> <id>[x] Rx|Tx r [<dlc>]                             classic remote
//   <time> <channel> ErrorFrame ...                                       error frame
//   <time> CANFD <channel> Rx|Tx <id>[x] [<name>] <brs> <esi> <dlc> <len> <bytes...>
//          [<duration> <bitcount> <flags> <crc> ...]                      CAN FD (and classic
//          frames on an FD channel: flags without FDF 0x1000 but with RTR 0x10 = remote)
//   <time> CANFD <channel> Rx|Tx ErrorFrame ...
// A classic line whose DLC is 9..15 carries 8 bytes (ISO 11898-1); a DLC above 15 is
// taken as the byte count of a frame that needs FD (as python-can writes 64-byte frames).
// Skipped and counted: "date", "base", "internal events logged", "//" comments,
// "Begin/End Triggerblock", "Start of measurement", status, statistic, J1939TP and
// other non-frame events. Frame time is seconds since the start of measurement.
// Channels become buses named "1", "2", ... Thread contract: one thread at a time.

#include <memory>
#include <string>

#include "adapters/can/detail/line_reader.h"
#include "adapters/can/detail/text.h"
#include "adapters/can/log_reader.h"

namespace fovea::adapters::can {

class AscReader final : public LogReader {
  public:
    AscReader(std::unique_ptr<detail::LineReader> lines, std::string file);
    std::size_t read(std::span<CanFrame> out, std::span<std::uint64_t> lines = {}) override;
    std::error_code io_error() const override { return lines_->io_error(); }
    std::optional<ResumePoint> resume_point() const override;
    models::Expected<void> resume_at(ResumePoint point) override;
    std::optional<std::int64_t> measurement_start_ns() const override { return 0; }

  private:
    Parsed parse_line(std::string_view line, CanFrame& f);
    Parsed parse_header(std::string_view first, detail::Cursor& c);
    Parsed parse_classic(detail::Cursor& c, std::string_view channel, CanFrame& f);
    Parsed parse_fd(detail::Cursor& c, CanFrame& f);
    bool parse_id(std::string_view token, CanFrame& f);
    bool parse_number(std::string_view token, std::uint32_t& out) const;
    bool set_bus(std::string_view channel, CanFrame& f);
    Parsed fail(const char* where, const char* message);

    std::unique_ptr<detail::LineReader> lines_;
    const char* line_begin_ = nullptr;
    bool decimal_ = false;   // "base dec"
    bool relative_ = false;  // "timestamps relative"
    std::int64_t previous_ns_ = 0;
};

}  // namespace fovea::adapters::can
