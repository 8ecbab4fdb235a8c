#pragma once
// PEAK TRC logs (PCAN-View, PCAN-Explorer, PEAK-Converter), versions 1.0 to 2.1, read as
// a stream. Reference: PEAK-System's "PEAK CAN TRC File Format" (version 1.x sections:
// fixed columns; 2.x: the order given by ";$COLUMNS=").
//
//   1.0   "     1)      1841  0001    8  00 11 22 33 44 55 66 77"     N) O I L D
//   1.1   "     1)      1059.9  Rx         0300  8  00 ..."            N) O T I L D
//   1.2   "     1)      1059.900 1  Rx        0300  8  00 ..."         N) O B T I L D
//   1.3   "     1)      1059.900 1  Rx        0300 -  8    00 ..."     N) O B T I R L D
//   2.0   "      1      1059.900 DT     0300 Rx 8  00 ..."             ;$COLUMNS=N,O,T,I,d,l,D
//   2.1   "      1      1059.900 DT 1      0300 Rx -  8    00 ..."     ;$COLUMNS=N,O,T,B,I,d,R,L,D
//
// Columns: N number, O time offset in ms, T type, B bus, I ID in hex (more than 4 digits:
// extended), d direction, R reserved, L DLC (2.x: 0..15, an FD frame's length by ISO
// 11898-1 table), l data length in bytes, D data bytes in hex. In 1.x a remote frame
// has "RTR" instead of data; its type is Rx, Tx, Warng (status, skipped) or Error. In
// 2.x types are DT (data), FD, FB (FD + BRS), FE (FD + ESI), BI (FD + BRS + ESI), RR
// (remote), ER (error frame); ST, EC and EV (status, error counters, events) are
// skipped, as are 1.0's status lines with ID FFFFFFFF. Comment lines start with ';'.
// Frame time is the offset since the start of the trace (like ASC); buses are "1",
// "2", ... (versions without a bus column: "1"). Thread contract: one thread at a time.

#include <array>
#include <memory>
#include <string>

#include "adapters/can/detail/line_reader.h"
#include "adapters/can/detail/text.h"
#include "adapters/can/log_reader.h"

namespace fovea::adapters::can {

class TrcReader final : public LogReader {
  public:
    TrcReader(std::unique_ptr<detail::LineReader> lines, std::string file);
    std::size_t read(std::span<CanFrame> out, std::span<std::uint64_t> lines = {}) override;
    std::error_code io_error() const override { return lines_->io_error(); }
    std::optional<ResumePoint> resume_point() const override;
    models::Expected<void> resume_at(ResumePoint point) override;
    std::optional<std::int64_t> measurement_start_ns() const override { return 0; }

  private:
    Parsed parse_line(std::string_view line, CanFrame& f);
    Parsed parse_header(std::string_view line);
    Parsed parse_v1(detail::Cursor& c, CanFrame& f);
    Parsed parse_v2(detail::Cursor& c, std::string_view first, CanFrame& f);
    Parsed parse_data(detail::Cursor& c, std::uint32_t length, CanFrame& f);
    bool parse_id(std::string_view token, CanFrame& f);
    bool parse_time(std::string_view token, CanFrame& f);
    bool set_bus(std::string_view token, CanFrame& f);
    Parsed fail(const char* where, const char* message);

    std::unique_ptr<detail::LineReader> lines_;
    const char* line_begin_ = nullptr;
    int version_ = 10;  // 10 * the file version: 10 (1.0, no $FILEVERSION) .. 21
    // 2.x: the column letters in order (";$COLUMNS=N,O,T,B,I,d,R,L,D").
    std::array<char, 16> columns_{};
    std::size_t column_count_ = 0;
    bool saw_frame_ = false;
};

}  // namespace fovea::adapters::can
