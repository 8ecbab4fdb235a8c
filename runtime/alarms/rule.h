#pragma once
// An alarm rule as the engine evaluates it: the project's [[alarm]] table with its
// signal names resolved to ids. Immutable once built; safe to read from any thread.

#include <cstdint>
#include <string>
#include <vector>

#include "models/diagnostic.h"
#include "models/expected.h"
#include "models/sample.h"
#include "models/signal_registry.h"
#include "runtime/project.h"

namespace fovea::runtime::alarms {

using runtime::AlarmKind;
using runtime::AlarmPriority;

// Rules are numbered in project order; this stands for "no rule" (a flood, a system row).
inline constexpr std::uint32_t kNoRule = 0xFFFFFFFFu;

struct SuppressCondition {
    models::SignalId signal = models::kInvalidSignal;
    runtime::SignalCondition::Op op = runtime::SignalCondition::Op::Less;
    double value = 0.0;

    bool holds(double v) const;
};

struct Rule {
    std::string name;
    AlarmKind kind = AlarmKind::Hi;
    std::vector<models::SignalId> signals;  // one; the redundant set for a deviation alarm
    double limit = 0.0;
    double deadband = 0.0;
    int bit = -1;  // kind = state: the bit that is abnormal when set; -1: value == limit
    runtime::AlarmConfig::Direction direction = runtime::AlarmConfig::Direction::Either;
    std::int64_t rate_window_ns = 1'000'000'000;
    std::int64_t on_delay_ns = 0;
    std::int64_t off_delay_ns = 0;
    std::int64_t realarm_ns = 0;
    AlarmPriority priority = AlarmPriority::Medium;
    std::string message;
    std::vector<SuppressCondition> suppress_when;
    std::int64_t suppress_hold_ns = 0;
    bool starts_out_of_service = false;
    // kind = stale: raise when the signal has not been heard from at all this long after
    // the first data (the engine reports staleness only for signals it has heard); 0: never.
    // AlarmEngine::create() sets it to [project] stale_factor x the signal's period.
    std::int64_t silent_after_ns = 0;
};

// Resolves every signal an alarm names (watched and in suppress_when); errors point
// at the [[alarm]] table or the condition.
models::Expected<std::vector<Rule>, models::Diagnostics> compile_rules(
    const std::vector<runtime::AlarmConfig>& alarms, const models::SignalRegistry& registry);

}  // namespace fovea::runtime::alarms
