#pragma once
// Writes Vector BLF logs (see detail/blf_format.h for the layout) as python-can's
// BLFWriter does: objects collected into LOG_CONTAINER objects of up to 128 KiB,
// zlib-compressed (through zlib); CAN_MESSAGE for classic frames, CAN_FD_MESSAGE for FD
// frames, CAN_ERROR_EXT for error frames (which has no FD mark: an error frame of an FD
// channel reads back as a classic one), with 1 ns timestamps since the file header's
// start time; the file header (file and uncompressed sizes, object count, start and stop
// time as UTC SYSTEMTIMEs) is rewritten by finish(). Created by create_log_writer().
// Thread contract: one thread at a time.

#include <cstdio>
#include <optional>
#include <vector>

#include "adapters/can/log_writer.h"

namespace fovea::adapters::can {

class BlfWriter final : public LogWriter {
  public:
    // Takes ownership of `file` (opened for writing, seekable).
    BlfWriter(std::FILE* file, std::optional<std::int64_t> start_ns);
    ~BlfWriter() override;
    bool write(const CanFrame& f, std::string_view bus) override;
    bool finish() override;

  private:
    void object(std::uint32_t type, std::uint64_t offset_ns, const std::uint8_t* body,
                std::uint32_t size);
    bool write_container();
    bool write_header();

    std::FILE* file_;
    std::optional<std::int64_t> start_ns_;
    std::int64_t last_ns_ = 0;
    std::vector<std::uint8_t> objects_;  // the container being filled, uncompressed
    std::vector<std::uint8_t> compressed_;
    std::uint64_t file_size_ = 0;
    std::uint64_t uncompressed_size_ = 0;
    std::uint32_t object_count_ = 0;
    bool ok_ = true;
};

}  // namespace fovea::adapters::can
