#pragma once
// ASAM MDF 4.1 bus logging files (CANedge and other loggers, Vector, ...): the CAN
// frames of their CAN_DataFrame, CAN_RemoteFrame and CAN_ErrorFrame channel groups
// (ASAM MDF Bus Logging), classic and FD, read as a stream.
//
// Both sorted data groups (one channel group each; several are merged in time order)
// and unsorted ones (record IDs, as CANedge writes them: their frames are put in time
// order within a 10 s window, as such a logger appends each bus in blocks) are read; DataBytes
// either fixed in the record or variable length (VLSD) in signal data blocks or in a VLSD channel
// group; channels real or virtual (cn_type 6, the value implied by the group); data in DT blocks,
// DL lists, HL headers and DZ blocks (zlib deflate, also with transposition). Unfinalized files
// ("UnFinMF ") as loggers leave them are read too: the last DT block runs to the end of the file
// when its length was never updated (id_unfin_flags bit 2), and a record cut off by the end of the
// file ends the reading with the place it stopped. A data block that is there but cannot be
// trusted (a DL member whose block id is damaged, a DZ block failing its Adler-32 check)
// costs its own records only: one malformed record at the block, and the next block is read.
// Records of other groups (LIN, signals) are skipped. Frame time = hd_start_time_ns + the time
// master channel in seconds; buses are the BusChannel values ("1", "2", ...); an error frame has
// id 0 and no data.
// Problems are located by byte offset.
//
// Resuming (LogReader::resume_point(), resume_at()): a point holds, per data group, the
// record stream position of the earliest record read but not delivered yet (the reorder
// queue's frames and the merge's read-ahead), where reading had got to, and the small state
// that reading needs there (record counts per channel group for virtual channels, where the
// VLSD source continues, the reorder window's latest time and the latest delivered frame).
// resume_at() reads the records between the two positions again without counting them, and
// drops their frames delivered before; so a resume reads at most one reorder window again
// (a seek into a DZ block inflates that block). Frames read again are told from delivered
// ones by (time, record position): every frame still queued comes after every delivered one
// (the queue hands a frame more than the window late on at once). The one exception is such
// a late frame taken from the queue and held by the merge behind another data group's
// earlier frame: resume_point() gives nullopt there (the index leaves that point out).
// Thread contract: one thread at a time.

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "adapters/can/detail/byte_source.h"
#include "adapters/can/log_reader.h"

namespace fovea::adapters::can {

namespace detail::mdf4 {
struct File;
struct ChannelGroup;
struct PendingFrame;
}  // namespace detail::mdf4

class Mdf4Reader final : public LogReader {
  public:
    Mdf4Reader(std::unique_ptr<detail::ByteSource> bytes, std::string file);
    ~Mdf4Reader() override;
    std::size_t read(std::span<CanFrame> out, std::span<std::uint64_t> positions = {}) override;
    std::error_code io_error() const override { return bytes_->io_error(); }
    // hd_start_time_ns: the start of measurement, ns since the epoch.
    std::int64_t start_ns() const;
    std::optional<std::int64_t> measurement_start_ns() const override { return start_ns(); }
    std::optional<ResumePoint> resume_point() const override;
    models::Expected<void> resume_at(ResumePoint point) override;

  private:
    struct Cursor;
    void open();
    void next_frame(Cursor& c);
    void push_pending(Cursor& c, const detail::mdf4::PendingFrame& p);
    bool next_record_frame(Cursor& c, detail::mdf4::PendingFrame& frame);
    Parsed make_frame(Cursor& c, const detail::mdf4::ChannelGroup& group, std::uint64_t index,
                      CanFrame& f);
    void stopped(Cursor& c, std::uint64_t at, std::string message);
    bool passed_gap(Cursor& c);
    std::optional<ResumeCursor> cursor_point(const Cursor& c) const;
    // Records per channel group between two stream positions (their IDs and sizes only).
    std::vector<std::uint64_t> count_records(Cursor& c, std::uint64_t from, std::uint64_t until);
    void replay(Cursor& c, const ResumeCursor& part);

    std::unique_ptr<detail::ByteSource> bytes_;
    std::unique_ptr<detail::mdf4::File> structure_;
    std::vector<std::unique_ptr<Cursor>> cursors_;
    std::uint64_t frames_before_ = 0;  // delivered before the point resumed at
};

}  // namespace fovea::adapters::can
