#pragma once
// The reading state of one MDF4 data group (adapters/can/mdf4.h), shared by the reader
// (mdf4.cpp) and its resuming (mdf4_resume.cpp): its record stream and how its records are
// told apart, its VLSD sources, and the frames read ahead of the merge (the reorder queue of
// an unsorted group).
// Thread contract: one thread at a time (the reader's).

#include <cstdint>
#include <cstring>
#include <limits>
#include <memory>
#include <optional>
#include <utility>
#include <vector>

#include "adapters/can/detail/le_bytes.h"
#include "adapters/can/detail/mdf4_stream.h"
#include "adapters/can/detail/mdf4_structure.h"
#include "adapters/can/frame.h"
#include "adapters/can/mdf4.h"

namespace fovea::adapters::can {

namespace detail::mdf4 {

// A VLSD entry longer than this is no CAN payload (and would only be skipped).
constexpr std::uint32_t kMaxVlsdEntry = 1u << 24;

// Where a VLSD source reads on from: its stream position and the entry offset there.
struct VlsdState {
    std::uint64_t position = 0;
    std::uint64_t offset = 0;
};

// A frame read from a data group's records and not delivered yet.
struct PendingFrame {
    CanFrame frame;
    std::uint64_t position = 0;   // the record's file offset (read()'s positions)
    std::uint64_t stream_at = 0;  // the record's stream position: file order
    std::uint32_t group = 0;      // its channel group
    VlsdState vlsd;               // its group's VLSD source before its entry was fetched
    // Time order; file order for frames of equal time.
    std::pair<std::int64_t, std::uint64_t> key() const { return {frame.t_ns, stream_at}; }
    bool operator>(const PendingFrame& o) const { return key() > o.key(); }
};

// How a data group's records are told apart: record ID to channel group.
struct RecordLayout {
    std::uint8_t id_size = 0;
    std::vector<int> group_of_id;  // record ID -> index into DataGroup::groups, -1: none

    int group(std::uint64_t id) const {
        if (id_size == 0) return group_of_id.empty() ? -1 : 0;
        return id < group_of_id.size() ? group_of_id[id] : -1;
    }
};

inline std::uint64_t load_id(const std::uint8_t* p, std::uint8_t size) {
    std::uint64_t id = 0;
    std::memcpy(&id, p, size);
    return id;
}

// The data bytes of VLSD channels, found by their offset: in SD blocks (the offset
// points at a 4-byte length and the bytes), or in the records of a VLSD channel group
// of the same data group (the offset counts the 4 + length bytes of each such record,
// ASAM MDF 4.1 section 5.14.3). Offsets normally grow, so each source reads forward
// through its own stream and starts again only when an offset goes back.
class VlsdSource {
  public:
    VlsdSource(DataStream stream, const DataGroup* group, const RecordLayout* layout,
               std::uint64_t record_id)
        : stream_(std::move(stream)), group_(group), layout_(layout), record_id_(record_id) {}

    // The entry at `offset` into `out` (at most 64 bytes kept); the reason when it
    // cannot be found.
    VlsdState state() const { return {stream_.position(), virtual_position_}; }
    void restore(VlsdState state) {
        stream_.seek(state.position);
        virtual_position_ = state.offset;
    }

    const char* fetch(std::uint64_t offset, std::vector<std::uint8_t>& out) {
        if (!group_) return fetch_signal_data(offset, out);
        if (offset < virtual_position_) {
            stream_.seek(0);
            virtual_position_ = 0;
        }
        std::uint8_t buffer[8];
        while (true) {
            if (stream_.read(buffer, layout_->id_size) != layout_->id_size)
                return "its variable-length data is not in the file (cut off?)";
            const std::uint64_t id = load_id(buffer, layout_->id_size);
            const int g = layout_->group(id);
            if (g < 0) return "its variable-length data is behind a record of unknown ID";
            const auto& cg = group_->groups[static_cast<std::size_t>(g)];
            if (cg.kind != GroupKind::VariableLength) {
                if (!stream_.seek(stream_.position() + cg.record_size))
                    return "its variable-length data is not in the file (cut off?)";
                continue;
            }
            if (stream_.read(buffer, 4) != 4) return "its variable-length data is cut off";
            const std::uint32_t length = load_u32(buffer);
            if (id == record_id_ && virtual_position_ == offset) {
                virtual_position_ += 4 + std::uint64_t{length};
                return take(length, out);
            }
            if (id == record_id_) virtual_position_ += 4 + std::uint64_t{length};
            if (id == record_id_ && virtual_position_ > offset)
                return "its variable-length data offset is inside another entry";
            if (!stream_.seek(stream_.position() + length))
                return "its variable-length data is cut off";
        }
    }

  private:
    const char* fetch_signal_data(std::uint64_t offset, std::vector<std::uint8_t>& out) {
        std::uint8_t length_bytes[4];
        if (!stream_.seek(offset) || stream_.read(length_bytes, 4) != 4)
            return "its signal data offset is beyond the signal data";
        return take(load_u32(length_bytes), out);
    }
    const char* take(std::uint32_t length, std::vector<std::uint8_t>& out) {
        if (length > kMaxVlsdEntry) return "its variable-length data entry is too long";
        out.resize(std::min<std::uint32_t>(length, 64));
        if (stream_.read(out.data(), out.size()) != out.size())
            return "its variable-length data is cut off";
        stream_.seek(stream_.position() + (length - out.size()));
        return nullptr;
    }

    DataStream stream_;
    const DataGroup* group_;  // null: signal data blocks
    const RecordLayout* layout_;
    std::uint64_t record_id_;
    std::uint64_t virtual_position_ = 0;
};

}  // namespace detail::mdf4

// The reading state of one data group.
struct Mdf4Reader::Cursor {
    const detail::mdf4::DataGroup* group = nullptr;
    std::optional<detail::mdf4::DataStream> stream;
    detail::mdf4::RecordLayout layout;
    std::vector<std::uint64_t> records_of;  // per channel group: records read so far
    std::vector<std::unique_ptr<detail::mdf4::VlsdSource>> variable;  // per channel group, or null
    std::vector<bool> reported;  // per channel group: its unreadable records reported
    std::vector<std::uint8_t> record;
    std::vector<std::uint8_t> bytes;       // a VLSD entry
    std::uint64_t record_at = 0;           // the stream position of the record being read
    detail::mdf4::VlsdState fetched_from;  // the VLSD source's state before the record's entry
    detail::mdf4::PendingFrame head;       // the merge's read-ahead
    bool has_head = false;
    bool done = false;  // no more records (frames may still be pending)
    // Unsorted groups: frames read ahead, a heap with the earliest in front (kReorderWindowNs).
    std::vector<detail::mdf4::PendingFrame> pending;
    std::int64_t newest_ns = std::numeric_limits<std::int64_t>::min();
    // The latest delivered frame's key (PendingFrame::key()), for resume_point().
    std::pair<std::int64_t, std::uint64_t> delivered{std::numeric_limits<std::int64_t>::min(), 0};
    // While resume_at() reads records again: up to which stream position, and (unsorted
    // groups) the key up to which their frames were delivered before.
    std::optional<std::uint64_t> replay_until;
    std::optional<std::pair<std::int64_t, std::uint64_t>> drop_up_to;
};

}  // namespace fovea::adapters::can
