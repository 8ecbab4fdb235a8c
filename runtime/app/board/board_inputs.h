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
    // each signal. `alarms` may be null (a project without alarm rules).
    void gather(const models::ProcessModel& model, const alarms::AlarmSnapshot* alarms,
                std::span<const alarms::Rule> rules, std::int64_t now_ns);

    instruments::FrameInput frame(std::size_t group) const;
    std::int64_t now_ns() const { return now_ns_; }
    // The most severe alarm shown on any signal of the group (for the board's cues).
    models::AlarmPriority group_alarm(std::size_t group) const;

  private:
    void fit();  // one buffer per group and source of content_ as it is now
    const BoardContent& content_;
    std::int64_t now_ns_ = 0;
    std::vector<std::vector<instruments::SourceInput>> sources_;       // per group, per source
    std::vector<std::vector<std::vector<models::Sample>>> histories_;  // per group, per source
    std::vector<models::AlarmPriority> alarm_by_signal_;
    std::vector<char> unacknowledged_by_signal_;
};

}  // namespace fovea::runtime::app::board
