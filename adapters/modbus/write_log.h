#pragma once
// The journal of every write Fovea was asked to make to a Modbus device, carried out or
// refused: when, what value (physical and raw registers), where, who asked, and the
// outcome. One line per record, appended and flushed at once (it survives a kill).
// Thread contract: any thread (a mutex orders the records).

#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "adapters/modbus/config.h"

namespace fovea::adapters::modbus {

struct WriteRecord {
    enum class Result : std::uint8_t { Refused, Written, Failed };
    std::int64_t t_ns = 0;  // wall time, ns since the Unix epoch
    std::string device;
    std::string signal;
    double value = 0.0;
    Table table = Table::Holding;
    std::uint16_t address = 0;
    std::vector<std::uint16_t> raw;  // the registers sent (empty when refused before encoding)
    std::string origin;              // who asked: "cli", "operator:alice", a test name
    Result result = Result::Refused;
    std::string detail;  // why it was refused or failed
};

std::string_view to_string(WriteRecord::Result r);
// "2024-05-01T12:00:00.123Z write device=plc signal=sp value=12.5 holding 10 raw=0x4148,0x0000
//  origin="hmi" result=written"
std::string format_write(const WriteRecord& r);

class WriteLog {
  public:
    // Appends to `path`, or to stderr when it is empty. The file is opened by the first
    // record, so a session that never writes (or is only checked) creates nothing.
    explicit WriteLog(std::filesystem::path path) : path_(std::move(path)) {}
    ~WriteLog();
    WriteLog(const WriteLog&) = delete;
    WriteLog& operator=(const WriteLog&) = delete;

    void append(WriteRecord record);
    std::vector<WriteRecord> records() const;
    // Why the journal's file cannot be written (records then go to stderr); nullopt
    // while it can.
    std::optional<std::string> error() const;

  private:
    const std::filesystem::path path_;
    mutable std::mutex mutex_;
    std::FILE* file_ = nullptr;
    std::optional<std::string> error_;
    std::vector<WriteRecord> records_;
};

}  // namespace fovea::adapters::modbus
