// Resuming an MDF4 reader (mdf4.h, "Resuming"). A data group's part: everything it read but
// did not deliver is read again from the earliest such record, without counting it (stats and
// diagnostics count from the resume on), and of those records the frames delivered before
// are dropped.

#include <algorithm>
#include <limits>
#include <utility>

#include <fmt/format.h>

#include "adapters/can/detail/mdf4_cursor.h"
#include "adapters/can/mdf4.h"

namespace fovea::adapters::can {

namespace mdf4 = detail::mdf4;
using mdf4::GroupKind;
using mdf4::PendingFrame;
using mdf4::VlsdState;

std::optional<ResumeCursor> Mdf4Reader::cursor_point(const Cursor& c) const {
    ResumeCursor part;
    part.reached = part.restart = c.stream ? c.stream->position() : 0;
    part.newest_ns = c.newest_ns;
    part.delivered_ns = c.delivered.first;
    part.delivered_at = c.delivered.second;
    part.done = c.done;
    part.records_of = c.records_of;
    part.reported.assign(c.reported.begin(), c.reported.end());
    const std::size_t groups = c.records_of.size();
    std::vector<VlsdState> from(groups);
    std::vector<std::uint64_t> earliest(groups, std::numeric_limits<std::uint64_t>::max());
    for (std::size_t g = 0; g < groups; ++g)
        if (c.variable[g]) from[g] = c.variable[g]->state();
    bool exact = true;
    const auto not_delivered = [&](const PendingFrame& p) {
        part.restart = std::min(part.restart, p.stream_at);
        // Its group's first frame read again fetches the first VLSD entry.
        if (p.group < groups && p.stream_at < earliest[p.group]) {
            earliest[p.group] = p.stream_at;
            from[p.group] = p.vlsd;
        }
        // Read again, a frame is told from a delivered one by its key alone (mdf4.h): that
        // fails only for an unsorted group's frame more than kReorderWindowNs late that the
        // merge holds behind another group's earlier frame.
        if (c.layout.id_size > 0 && p.key() <= c.delivered) exact = false;
    };
    if (c.has_head) not_delivered(c.head);
    for (const PendingFrame& p : c.pending) not_delivered(p);
    if (!exact) return std::nullopt;
    for (const VlsdState& v : from) {
        part.variable.push_back(v.position);
        part.variable.push_back(v.offset);
    }
    return part;
}

std::optional<ResumePoint> Mdf4Reader::resume_point() const {
    if (!structure_) return ResumePoint{};  // nothing to read: the start is where it ends
    ResumePoint point{.line = frames_before_ + stats_.frames};
    for (const auto& c : cursors_) {
        auto part = cursor_point(*c);
        if (!part) return std::nullopt;
        point.cursors.push_back(std::move(*part));
    }
    return point;
}

std::vector<std::uint64_t> Mdf4Reader::count_records(Cursor& c, std::uint64_t from,
                                                     std::uint64_t until) {
    std::vector<std::uint64_t> counts(c.records_of.size(), 0);
    auto& stream = *c.stream;
    const std::uint8_t id_size = c.layout.id_size;
    std::uint8_t bytes[8];
    stream.seek(from);
    while (stream.position() < until) {
        if (stream.read(bytes, id_size) != id_size) {
            // Lost bytes (mdf4_stream.h): counted as the reader counted them.
            if (stream.pass_gap()) continue;
            break;
        }
        const int g = c.layout.group(mdf4::load_id(bytes, id_size));
        if (g < 0) break;
        const auto& group = c.group->groups[static_cast<std::size_t>(g)];
        if (group.kind == GroupKind::VariableLength) {
            if (stream.read(bytes, 4) != 4 ||
                !stream.seek(stream.position() + detail::load_u32(bytes)))
                break;
            continue;
        }
        // A record counts once it is whole (next_record_frame()).
        if (id_size + group.record_size == 0 || stream.position() + group.record_size > until)
            break;
        stream.seek(stream.position() + group.record_size);
        ++counts[static_cast<std::size_t>(g)];
    }
    return counts;
}

void Mdf4Reader::replay(Cursor& c, const ResumeCursor& part) {
    c.reported.assign(part.reported.begin(), part.reported.end());
    c.delivered = {part.delivered_ns, part.delivered_at};
    c.newest_ns = part.newest_ns;
    if (!c.stream || (part.done && part.restart == part.reached)) {
        c.records_of = part.records_of;
        c.done = true;
        return;
    }
    // The records' indices (virtual channels' values) as they were at `restart`.
    const std::vector<std::uint64_t> later = count_records(c, part.restart, part.reached);
    for (std::size_t g = 0; g < later.size(); ++g)
        c.records_of[g] = part.records_of[g] - std::min(part.records_of[g], later[g]);
    for (std::size_t g = 0; g < c.variable.size(); ++g)
        if (c.variable[g]) c.variable[g]->restore({part.variable[2 * g], part.variable[2 * g + 1]});
    c.stream->seek(part.restart);
    c.replay_until = part.reached;
    if (c.layout.id_size > 0) c.drop_up_to = c.delivered;
    while (!c.done) {
        PendingFrame p;
        if (!next_record_frame(c, p)) break;
        if (c.layout.id_size == 0) {
            c.head = p;
            c.has_head = true;
        } else {
            push_pending(c, p);
        }
    }
    c.replay_until.reset();
    c.drop_up_to.reset();
    c.newest_ns = part.newest_ns;
    c.records_of = part.records_of;
    if (part.done) c.done = true;
}

models::Expected<void> Mdf4Reader::resume_at(ResumePoint point) {
    if (point == ResumePoint{} && stats_.frames == 0) return {};  // the start
    if (!structure_) return models::unexpected(cannot_resume("its structure cannot be read"));
    if (point.offset != 0)
        return models::unexpected(cannot_resume("an MDF4 resume point has no byte offset"));
    if (point.cursors.size() != cursors_.size())
        return models::unexpected(
            cannot_resume(fmt::format("the resume point holds {} data groups, the file {}",
                                      point.cursors.size(), cursors_.size())));
    for (std::size_t i = 0; i < cursors_.size(); ++i) {
        const Cursor& c = *cursors_[i];
        const ResumeCursor& part = point.cursors[i];
        const std::size_t groups = c.records_of.size();
        const std::uint64_t size = c.stream ? c.stream->size() : 0;
        if (part.records_of.size() != groups || part.variable.size() != 2 * groups ||
            part.reported.size() != groups || part.restart > part.reached || part.reached > size)
            return models::unexpected(cannot_resume(fmt::format(
                "the resume point does not fit data group {} (at offset {})", i, c.group->offset)));
    }
    // Read again without counting: the reader counts from `point` on.
    const LogStats counted = stats_;
    models::Diagnostics reported = std::move(diagnostics_);
    diagnostics_ = {};
    for (std::size_t i = 0; i < cursors_.size(); ++i) replay(*cursors_[i], point.cursors[i]);
    stats_ = counted;
    diagnostics_ = std::move(reported);
    frames_before_ = point.line;
    return {};
}

}  // namespace fovea::adapters::can
