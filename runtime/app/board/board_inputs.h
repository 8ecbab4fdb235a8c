#pragma once
// The board's per-frame input: what each instrument group draws at one data time,
// copied out of the process model (lock-free ring reads) and the alarm snapshot.
// The groups are read from the content at each gather(), so the board may add and remove
// groups between frames (edit mode).
// Thread contract: GUI thread; buffers are reused from frame to frame.

#include <cstdint>
#include <span>
#include <vector>

#include "instruments/frame.h"
#include "models/process_model.h"
#include "runtime/alarms/rule.h"
#include "runtime/alarms/snapshot.h"
#include "runtime/app/board/board_content.h"

namespace fovea::runtime::app::board {

class BoardInputs {
  public:
    explicit BoardInputs(const BoardContent& content);

    // Each source's newest value, current quality and history window, and the most
    // severe shown (unacknowledged, acknowledged or returned-unacknowledged) alarm on
    // each signal. `alarms` may be null (a project without alarm rules). `history_ns`
    // per group: the window its instruments draw this frame (history_drawn(); 0: none
    // is copied, as for a LED); a group past its end reads its content's history_ns.
    void gather(const models::ProcessModel& model, const alarms::AlarmSnapshot* alarms,
                std::span<const alarms::Rule> rules, std::int64_t now_ns,
                std::span<const std::int64_t> history_ns = {});
    // Group `group`'s history read again for `history_ns` if gather() read less (the
    // layout chose a level that draws more).
    void widen_history(const models::ProcessModel& model, std::size_t group,
                       std::int64_t history_ns);

    instruments::FrameInput frame(std::size_t group) const;
    std::int64_t now_ns() const { return now_ns_; }
    // The most severe alarm shown on any signal of the group (for the board's cues).
    models::AlarmPriority group_alarm(std::size_t group) const;

  private:
    void fit();  // one buffer per group and source of content_ as it is now
    void read_history(const models::ProcessModel& model, std::size_t group,
                      std::int64_t history_ns);
    const BoardContent& content_;
    std::int64_t now_ns_ = 0;
    std::vector<std::vector<instruments::SourceInput>> sources_;       // per group, per source
    std::vector<std::vector<std::vector<models::Sample>>> histories_;  // per group, per source
    std::vector<std::int64_t> history_read_ns_;                        // per group
    std::vector<models::AlarmPriority> alarm_by_signal_;
    std::vector<char> unacknowledged_by_signal_;
};

}  // namespace fovea::runtime::app::board
