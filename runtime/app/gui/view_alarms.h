#pragma once
// Which view holds which unacknowledged alarm: what the window's view tabs are marked
// with, and where Ctrl+Tab goes. A view holds an alarm when one of its groups shows a
// signal the alarm marks (the board's rule: a deviation alarm marks only its deciding
// sensor). Most important first by priority (ISA-18.2 section 10), then by age: of two
// alarms of one priority the one waiting longer for the operator goes first.
// Pure: any thread.

#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include "models/alarm_priority.h"
#include "models/sample.h"
#include "runtime/alarms/rule.h"
#include "runtime/alarms/snapshot.h"

namespace fovea::runtime::app::gui {

// A view's most important unacknowledged alarm (priority None: it holds none).
struct ViewAlarm {
    models::AlarmPriority priority = models::AlarmPriority::None;
    std::int64_t since_ns = 0;  // data time the alarm entered its state

    // More important: higher priority, then older.
    bool more_important_than(const ViewAlarm& other) const;
};

// `view_signals[v]`: the signals view v shows. `alarms` may be null (nothing published).
std::vector<ViewAlarm> view_alarms(std::span<const std::vector<models::SignalId>> view_signals,
                                   const alarms::AlarmSnapshot* alarms,
                                   std::span<const alarms::Rule> rules);

// The view of the most important of them; none when no view holds an unacknowledged alarm.
std::optional<std::size_t> most_important_view(std::span<const ViewAlarm> alarms);

}  // namespace fovea::runtime::app::gui
