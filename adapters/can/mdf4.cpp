#include "adapters/can/mdf4.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <utility>

#include <fmt/format.h>

#include "adapters/can/detail/le_bytes.h"
#include "adapters/can/detail/mdf4_cursor.h"
#include "adapters/can/detail/text.h"

namespace fovea::adapters::can {

namespace mdf4 = detail::mdf4;
using mdf4::GroupKind;
using mdf4::load_id;
using mdf4::PendingFrame;
using mdf4::VlsdSource;
using mdf4::VlsdState;

namespace {

// Record IDs index a table; bus logging writers number their groups below a few hundred.
constexpr std::uint64_t kMaxRecordId = 65535;
// Loggers that write one unsorted data group (CANedge) append each bus's frames in
// blocks, so file order runs up to about a second behind time order; frames are put
// back in time order within this window (later ones come out in file order).
constexpr std::int64_t kReorderWindowNs = 10'000'000'000;

// Integer values of frame fields: a channel may convert to a double; anything that is
// not a whole number in range is no valid field value.
bool whole(double v, double limit, std::uint64_t& out) {
    if (!(v >= 0) || v > limit || v != std::floor(v)) return false;
    out = static_cast<std::uint64_t>(v);
    return true;
}

}  // namespace

Mdf4Reader::Mdf4Reader(std::unique_ptr<detail::ByteSource> bytes, std::string file)
    : LogReader(std::move(file), LogFormat::Mdf4), bytes_(std::move(bytes)) {
    open();
}

Mdf4Reader::~Mdf4Reader() = default;

std::int64_t Mdf4Reader::start_ns() const {
    return structure_ ? structure_->start_ns : 0;
}

void Mdf4Reader::open() {
    auto structure = mdf4::read_structure(*bytes_, file_);
    if (!structure) {
        ++stats_.records;
        malformed_at(
            static_cast<std::uint64_t>(std::max<std::int64_t>(structure.error().offset, 0)),
            structure.error().message);
        return;
    }
    structure_ = std::make_unique<mdf4::File>(std::move(*structure));
    for (const auto& w : structure_->warnings.items())
        warning_at(static_cast<std::uint64_t>(w.offset), w.message);
    const bool grows = structure_->unfinalized_flags & mdf4::kUnfinishedLastDtLength;
    // The block an unfinalized file grows: the data block at the highest offset.
    std::uint64_t growing = 0;
    for (const auto& dg : structure_->data_groups) {
        auto probe = mdf4::DataStream::open(*bytes_, file_, dg.data, "DT");
        if (probe) growing = std::max(growing, probe->last_block());
    }
    for (const auto& dg : structure_->data_groups) {
        auto c = std::make_unique<Cursor>();
        c->group = &dg;
        c->layout.id_size = dg.record_id_size;
        bool usable = true;
        if (dg.record_id_size == 0 && dg.groups.size() > 1) {
            stopped(*c, dg.offset, "a data group of several channel groups without record IDs");
            usable = false;
        }
        for (std::size_t g = 0; g < dg.groups.size() && dg.record_id_size > 0; ++g) {
            const std::uint64_t id = dg.groups[g].record_id;
            if (id > kMaxRecordId) {
                stopped(*c, dg.groups[g].offset,
                        fmt::format("record ID {} (at most {})", id, kMaxRecordId));
                usable = false;
                break;
            }
            if (c->layout.group_of_id.size() <= id) c->layout.group_of_id.resize(id + 1, -1);
            c->layout.group_of_id[id] = static_cast<int>(g);
        }
        if (dg.record_id_size == 0 && dg.groups.size() == 1) c->layout.group_of_id = {0};
        const auto open_data = [&] {
            bool to_end = false;
            if (grows) {
                auto probe = mdf4::DataStream::open(*bytes_, file_, dg.data, "DT");
                to_end = probe && probe->last_block() == growing && growing != 0;
            }
            return mdf4::DataStream::open(*bytes_, file_, dg.data, "DT", to_end);
        };
        auto stream =
            usable ? open_data()
                   : models::Expected<mdf4::DataStream>(models::unexpected(models::Diagnostic{}));
        if (usable && !stream) {
            stopped(*c,
                    static_cast<std::uint64_t>(std::max<std::int64_t>(stream.error().offset, 0)),
                    stream.error().message);
            usable = false;
        }
        c->done = !usable || dg.groups.empty();
        if (usable) c->stream.emplace(std::move(*stream));
        c->records_of.assign(dg.groups.size(), 0);
        c->reported.assign(dg.groups.size(), false);
        c->variable.resize(dg.groups.size());
        for (std::size_t g = 0; usable && g < dg.groups.size(); ++g) {
            const auto& v = dg.groups[g].frame.variable;
            if (v.where == mdf4::VariableData::Where::None) continue;
            auto data = v.where == mdf4::VariableData::Where::SignalData
                            ? mdf4::DataStream::open(*bytes_, file_, v.link, "SD")
                            : open_data();
            if (!data) {
                warning_at(
                    static_cast<std::uint64_t>(std::max<std::int64_t>(data.error().offset, 0)),
                    data.error().message);
                continue;  // its frames are reported as malformed
            }
            c->variable[g] = std::make_unique<VlsdSource>(
                std::move(*data),
                v.where == mdf4::VariableData::Where::ChannelGroup ? &dg : nullptr, &c->layout,
                v.record_id);
        }
        cursors_.push_back(std::move(c));
    }
}

// Reading this data group ends here, for `message`.
void Mdf4Reader::stopped(Cursor& c, std::uint64_t at, std::string message) {
    ++stats_.records;
    malformed_at(at, message);
    c.done = true;
}

// A data block that is there but cannot be trusted (mdf4_stream.h): one malformed record,
// at the block, and reading goes on after it. Sorted records (one channel group, no record
// ID) go on at the first record that starts after the gap, and are counted for the
// record index (virtual channels) as if read; unsorted ones right after it, as writers
// end a block with a whole record.
bool Mdf4Reader::passed_gap(Cursor& c) {
    auto gap = c.stream->pass_gap();
    if (!gap) return false;
    ++stats_.records;
    std::string message = std::move(gap->problem.message);
    const std::uint64_t size = c.group->groups.front().record_size;
    if (c.layout.id_size == 0 && size > 0) {  // a record size of 0: nothing to step over
        const std::uint64_t next = std::min((gap->end + size - 1) / size * size, c.stream->size());
        const std::uint64_t lost = (next - c.record_at + size - 1) / size;
        c.records_of.front() += lost;
        c.stream->seek(next);
        message += fmt::format(" ({} records)", lost);
    }
    malformed_at(static_cast<std::uint64_t>(gap->problem.offset), message);
    return true;
}

void Mdf4Reader::push_pending(Cursor& c, const PendingFrame& p) {
    c.newest_ns = std::max(c.newest_ns, p.frame.t_ns);
    c.pending.push_back(p);
    std::push_heap(c.pending.begin(), c.pending.end(), std::greater<>{});
}

void Mdf4Reader::next_frame(Cursor& c) {
    if (c.layout.id_size == 0) {
        if (!c.done && next_record_frame(c, c.head)) c.has_head = true;
        return;
    }
    while (!c.done &&
           (c.pending.empty() || c.pending.front().frame.t_ns > c.newest_ns - kReorderWindowNs)) {
        PendingFrame p;
        if (!next_record_frame(c, p)) break;
        push_pending(c, p);
    }
    if (c.pending.empty()) return;
    std::pop_heap(c.pending.begin(), c.pending.end(), std::greater<>{});
    c.head = c.pending.back();
    c.pending.pop_back();
    c.has_head = true;
}

bool Mdf4Reader::next_record_frame(Cursor& c, PendingFrame& frame) {
    auto& stream = *c.stream;
    const auto end_of_data = [&](std::uint64_t at, std::size_t got, std::size_t wanted) {
        if (auto problem = stream.take_problem()) {
            ++stats_.records;
            malformed_at(static_cast<std::uint64_t>(problem->offset), problem->message);
        }
        if (got > 0)
            stopped(c, at,
                    fmt::format("the data ends inside a record ({} of its {} bytes are "
                                "there): the file is cut off here",
                                got, wanted));
        c.done = true;
        return false;
    };
    std::uint8_t id_bytes[8];
    while (true) {
        if (c.replay_until && stream.position() >= *c.replay_until) return false;
        const std::uint64_t at = stream.file_offset();
        c.record_at = stream.position();
        c.fetched_from = {};
        const std::uint8_t id_size = c.layout.id_size;
        if (const std::size_t got = stream.read(id_bytes, id_size); got < id_size) {
            if (passed_gap(c)) continue;
            return end_of_data(at, got, id_size);
        }
        const std::uint64_t id = load_id(id_bytes, id_size);
        const int g = c.layout.group(id);
        if (g < 0) {
            stopped(c, at,
                    fmt::format("record ID {} belongs to no channel group of its data "
                                "group: the rest of the group cannot be read",
                                id));
            return false;
        }
        const auto& group = c.group->groups[static_cast<std::size_t>(g)];
        // Records of no bytes without a record ID never move the stream on (found by
        // mdf4_fuzz: a record size of 0 made the reader loop forever).
        if (group.kind != GroupKind::VariableLength && id_size + group.record_size == 0) {
            stopped(c, at,
                    fmt::format("the channel group '{}' has records of 0 bytes and no record "
                                "ID: the rest of its data group cannot be read",
                                group.name));
            return false;
        }
        if (group.kind == GroupKind::VariableLength) {
            std::uint8_t length[4];
            if (const std::size_t got = stream.read(length, 4); got < 4) {
                if (passed_gap(c)) continue;
                return end_of_data(at, id_size + got, id_size + 4);
            }
            const std::uint32_t n = detail::load_u32(length);
            if (!stream.seek(stream.position() + n))
                return end_of_data(at, id_size + 4 + (stream.size() - stream.position()),
                                   id_size + 4 + n);
            continue;
        }
        // A record longer than the data left ends the data here, before its buffer is
        // allocated (found by mdf4_fuzz: a 3 KB file whose record size of 4 GB made the
        // reader allocate 4 GB).
        if (const std::uint64_t left = stream.size() - stream.position(); group.record_size > left)
            return end_of_data(at, id_size + left, id_size + group.record_size);
        c.record.resize(group.record_size);
        if (const std::size_t got = stream.read(c.record.data(), group.record_size);
            got < group.record_size) {
            if (passed_gap(c)) continue;
            if (id_size == 0 && got == 0) return end_of_data(at, 0, group.record_size);
            return end_of_data(at, id_size + got, id_size + group.record_size);
        }
        ++stats_.records;
        const std::uint64_t index = c.records_of[static_cast<std::size_t>(g)]++;
        if (group.kind == GroupKind::Other) {
            ++stats_.skipped;
            continue;
        }
        if (!group.error.empty()) {
            if (!c.reported[static_cast<std::size_t>(g)]) {
                c.reported[static_cast<std::size_t>(g)] = true;
                malformed_at(at, fmt::format("a record of the CAN channel group '{}', which "
                                             "cannot be read (and every other one of it)",
                                             group.name));
            } else {
                ++stats_.malformed;
            }
            continue;
        }
        switch (make_frame(c, group, index, frame.frame)) {
            case Parsed::Frame:
                frame.position = at;
                frame.stream_at = c.record_at;
                frame.group = static_cast<std::uint32_t>(g);
                frame.vlsd = c.fetched_from;
                return true;
            case Parsed::Skip:
                ++stats_.skipped;
                break;
            case Parsed::Malformed:
                malformed_at(at, error_message_);
                break;
        }
    }
}

LogReader::Parsed Mdf4Reader::make_frame(Cursor& c, const mdf4::ChannelGroup& group,
                                         std::uint64_t index, CanFrame& f) {
    const mdf4::FrameLayout& l = group.frame;
    const std::uint8_t* r = c.record.data() + 0;
    const auto reject = [&](const char* message) {
        error_message_ = message;
        return Parsed::Malformed;
    };
    const double seconds = l.time.value(r, index);
    if (!std::isfinite(seconds) || std::fabs(seconds) > 9e9)
        return reject("its time is not a number of seconds");
    // Unsigned arithmetic: a corrupt start time wraps instead of overflowing.
    f.t_ns = static_cast<std::int64_t>(static_cast<std::uint64_t>(structure_->start_ns) +
                                       static_cast<std::uint64_t>(std::llround(seconds * 1e9)));
    // Read again by resume_at() and delivered before: dropped without fetching its VLSD
    // entry (which lies behind the source's restored state).
    if (c.drop_up_to && std::pair(f.t_ns, c.record_at) <= *c.drop_up_to) return Parsed::Skip;
    f.id = 0;
    f.len = 0;
    f.flags = 0;
    std::memset(f.data.data(), 0, f.data.size());
    std::uint64_t bus = 1;
    if (l.bus.present && !whole(l.bus.value(r, index), 65535, bus))
        return reject("its BusChannel is not a channel number");
    const int bus_index = numbered_bus(static_cast<std::uint32_t>(bus));
    if (bus_index < 0) return reject("too many buses (at most 256)");
    f.bus = static_cast<std::uint16_t>(bus_index);
    if (group.kind == GroupKind::CanError) {
        f.flags = CanFrame::kError;
        return Parsed::Frame;
    }
    std::uint64_t id = 0, ide = 0, dlc = 0, length = 0, flag = 0;
    if (!whole(l.id.value(r, index), 4294967295.0, id))
        return reject("its ID is not an identifier");
    if (l.ide.present && !whole(l.ide.value(r, index), 1, ide))
        return reject("its IDE is not 0 or 1");
    // Bus logging puts the IDE flag into bit 31 of the ID as well, in some writers.
    const bool extended = ide != 0 || (id & 0x80000000u);
    f.id = static_cast<std::uint32_t>(id & 0x1FFFFFFFu);
    if (extended)
        f.flags |= CanFrame::kExtended;
    else if (f.id > 0x7FF)
        return reject("a standard (11-bit) identifier is at most 7FF");
    const bool fd = l.edl.present && whole(l.edl.value(r, index), 1, flag) && flag == 1;
    if (l.dlc.present && !whole(l.dlc.value(r, index), 15, dlc))
        return reject("its DLC is not 0..15");
    if (l.data_length.present) {
        if (!whole(l.data_length.value(r, index), 64, length))
            return reject("its DataLength is not 0..64");
    } else {
        length = fd ? detail::kDlcToLength[dlc] : std::min<std::uint64_t>(dlc, 8);
    }
    if (group.kind == GroupKind::CanRemote) {
        f.flags |= CanFrame::kRemote;
        f.len = static_cast<std::uint8_t>(std::min<std::uint64_t>(l.dlc.present ? dlc : length, 8));
        return Parsed::Frame;
    }
    if (fd) {
        f.flags |= CanFrame::kFd;
        if (l.brs.present && whole(l.brs.value(r, index), 1, flag) && flag == 1)
            f.flags |= CanFrame::kBrs;
        if (l.esi.present && whole(l.esi.value(r, index), 1, flag) && flag == 1)
            f.flags |= CanFrame::kEsi;
    }
    const std::uint64_t most = fd ? 64 : 8;
    if (l.variable.where != mdf4::VariableData::Where::None) {
        auto& source = c.variable[static_cast<std::size_t>(&group - c.group->groups.data())];
        if (!source) return reject("its variable-length data cannot be opened");
        c.fetched_from = source->state();
        if (const char* why = source->fetch(l.data_bytes.raw_bits(r), c.bytes)) return reject(why);
        f.len = static_cast<std::uint8_t>(
            std::min<std::uint64_t>({c.bytes.size(), most, l.data_length.present ? length : 64}));
        // An empty entry may have no buffer at all (found by mdf4_fuzz: memcpy from null).
        if (f.len > 0) std::memcpy(f.data.data(), c.bytes.data(), f.len);
        return Parsed::Frame;
    }
    f.len = static_cast<std::uint8_t>(
        std::min<std::uint64_t>({length, l.data_bytes.bit_count / 8, most}));
    std::memcpy(f.data.data(), r + l.data_bytes.byte_offset, f.len);
    return Parsed::Frame;
}

std::size_t Mdf4Reader::read(std::span<CanFrame> out, std::span<std::uint64_t> positions) {
    std::size_t n = 0;
    while (n < out.size()) {
        Cursor* next = nullptr;  // the data group whose next frame is earliest
        for (auto& c : cursors_) {
            if (!c->has_head) next_frame(*c);
            if (c->has_head && (!next || c->head.frame.t_ns < next->head.frame.t_ns))
                next = c.get();
        }
        if (!next) break;
        out[n] = next->head.frame;
        if (!positions.empty()) positions[n] = next->head.position;
        next->delivered = std::max(next->delivered, next->head.key());
        next->has_head = false;
        ++n;
    }
    stats_.frames += n;
    stats_.bytes = bytes_->bytes_read();
    return n;
}

}  // namespace fovea::adapters::can
