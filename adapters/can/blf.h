#pragma once
// Vector BLF (Binary Logging Format, CANoe/CANalyzer) logs: reading.
//
// Read: the CAN objects python-can reads - CAN_MESSAGE (1), CAN_MESSAGE2 (86),
// CAN_FD_MESSAGE (100), CAN_FD_MESSAGE_64 (101) and CAN_ERROR_EXT (73) - inside
// LOG_CONTAINER objects, zlib-compressed (through zlib) or stored; every other object
// type is counted as skipped. Frame time = the file header's start time (SYSTEMTIME,
// read as UTC; 0 when the header has none) + the object's timestamp (10 us or 1 ns
// units). Buses are the channel numbers as the file spells them ("1", "2", ...).
// An error frame carries no SocketCAN error class (BLF has none): `id` and `len` are 0.
// A file cut off part way reads up to the cut (a cut compressed container yields the
// objects it holds) and says where it stopped; garbage between objects is reported and
// skipped to the next "LOBJ" signature. Problems are located by byte offset.
//
// Thread contract: a reader is used by one thread at a time.

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "adapters/can/detail/byte_source.h"
#include "adapters/can/log_reader.h"

namespace fovea::adapters::can {

class BlfReader final : public LogReader {
  public:
    BlfReader(std::unique_ptr<detail::ByteSource> bytes, std::string file);
    std::size_t read(std::span<CanFrame> out, std::span<std::uint64_t> positions = {}) override;
    std::error_code io_error() const override { return bytes_->io_error(); }
    // The file header's start of measurement, ns since the epoch (0: none given).
    std::int64_t start_ns() const { return start_ns_; }
    std::optional<std::int64_t> measurement_start_ns() const override { return start_ns_; }
    std::optional<ResumePoint> resume_point() const override;
    models::Expected<void> resume_at(ResumePoint point) override;

  private:
    enum class Next { Object, NeedMore, Garbage };
    void read_file_header();
    bool load_next_container();
    Next find_object(std::size_t& at);
    Parsed parse_object(const std::uint8_t* object, std::uint32_t size, CanFrame& f);
    Parsed parse_classic(const std::uint8_t* body, std::uint32_t size, CanFrame& f);
    Parsed parse_fd(const std::uint8_t* body, std::uint32_t size, CanFrame& f);
    Parsed parse_fd64(const std::uint8_t* body, std::uint32_t size, CanFrame& f);
    bool set_channel(std::uint32_t channel, CanFrame& f);
    Parsed reject(const char* message);
    // A problem that is no object of its own (a cut, garbage), counted as a record.
    void problem(std::uint64_t offset, std::string_view message);
    void drop_container_objects(std::uint64_t at, std::size_t from);
    std::uint64_t object_offset(std::size_t at) const;
    void finish();

    std::unique_ptr<detail::ByteSource> bytes_;
    std::int64_t start_ns_ = 0;
    std::uint64_t next_object_ = 0;  // file offset of the next top-level object
    // The objects of the containers read so far and not yet parsed: the part that began
    // in the previous container (tail_size_ bytes), then the current container's.
    std::vector<std::uint8_t> inner_;
    std::size_t inner_pos_ = 0;
    std::size_t tail_size_ = 0;
    std::uint64_t container_at_ = 0, previous_container_at_ = 0;
    // The current container's data broke off (corrupt or short zlib data): what is left
    // of its objects at its end is cut where the damage began, and no container continues it.
    bool cut_short_ = false;
    std::vector<std::uint8_t> compressed_;
    bool ended_ = false;
    bool warned_short_fd64_ = false;
};

}  // namespace fovea::adapters::can
