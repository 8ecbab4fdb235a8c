#pragma once
// Writing CAN logs in the formats other tools read: candump -l (canplayer, can-utils),
// Vector ASC and Vector BLF (CANoe/CANalyzer, python-can). `fovea convert` writes any
// readable log through these.
//
// Usage:
//   auto writer = create_log_writer("out.blf", LogFormat::Blf, start_ns);
//   (*writer)->write(frame, "can0");  ...  (*writer)->finish();
//
// Times: candump lines carry the frame time as it is; ASC lines the time since `start_ns`
// (the "date" header says when that was); BLF objects the time since the file header's
// start time (`start_ns`, whole milliseconds), in ns. A frame before the start cannot be
// written to ASC or BLF: it is counted as failed. Without a start (nullopt), the first
// frame's time, cut to whole seconds, is the start.
// Buses: candump keeps the bus names; ASC and BLF number channels: a bus named by a
// number ("1", "2", as the ASC, TRC, BLF and MDF4 readers name them) keeps it, others
// get the lowest free number in order of first appearance (channels()).
// Thread contract: a writer is used by one thread at a time.

#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "adapters/can/frame.h"
#include "adapters/can/log_format.h"
#include "models/diagnostic.h"
#include "models/expected.h"

namespace fovea::adapters::can {

class LogWriter {
  public:
    virtual ~LogWriter() = default;
    // False when the frame could not be written (counted in frames_failed()).
    virtual bool write(const CanFrame& f, std::string_view bus) = 0;
    // Writes out what is buffered and the format's trailer (BLF: its last container and
    // the file header's sizes, count and stop time) and closes the file. False on failure.
    virtual bool finish() = 0;

    std::uint64_t frames_written() const { return written_; }
    std::uint64_t frames_failed() const { return failed_; }
    // The bus name -> channel number of ASC and BLF output, in order of first appearance.
    const std::vector<std::pair<std::string, std::uint32_t>>& channels() const { return channels_; }

  protected:
    std::uint32_t channel(std::string_view bus);

    std::uint64_t written_ = 0;
    std::uint64_t failed_ = 0;

  private:
    std::vector<std::pair<std::string, std::uint32_t>> channels_;
};

// True for the formats create_log_writer() writes: candump, ASC, BLF.
bool is_writable(LogFormat format);
// The format an output file name asks for: .blf, .asc, otherwise candump (.log, .txt, ...).
LogFormat format_for_output(const std::filesystem::path& path);
// Opens `path` ("-" = standard output, candump and ASC only) for writing.
models::Expected<std::unique_ptr<LogWriter>> create_log_writer(
    const std::filesystem::path& path, LogFormat format, std::optional<std::int64_t> start_ns);

}  // namespace fovea::adapters::can
