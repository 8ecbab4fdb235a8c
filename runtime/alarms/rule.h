#pragma once
// An alarm rule as the engine evaluates it: the project's [[alarm]] table as written
// (alarm_config.h) with the signals it names resolved to ids. Immutable once built;
// safe to read from any thread.

#include <cstdint>
#include <vector>

#include "models/diagnostic.h"
#include "models/expected.h"
#include "models/sample.h"
#include "models/signal_registry.h"
#include "runtime/alarms/alarm_config.h"

namespace fovea::runtime::alarms {

// Rules are numbered in project order; this stands for "no rule" (a flood, a system row).
inline constexpr std::uint32_t kNoRule = 0xFFFFFFFFu;

// A suppress_when condition with its signal resolved.
struct Suppressor {
    models::SignalId signal = models::kInvalidSignal;
    SignalCondition condition;
};

// The configuration as written (name, kind, limits, delays, priority, message ...),
// with the ids of the signals it names.
struct Rule : AlarmConfig {
    std::vector<models::SignalId> signal_ids;  // `signals` resolved, in order
    std::vector<Suppressor> suppressors;       // `suppress_when` resolved, in order
    // kind = stale: raise when the signal has not been heard from at all this long after
    // the first data (the engine reports staleness only for signals it has heard); 0: never.
    // AlarmEngine::create() sets it to [project] stale_factor x the signal's period.
    std::int64_t silent_after_ns = 0;
};

// Resolves every signal an alarm names (watched and in suppress_when); errors point
// at the [[alarm]] table or the condition.
models::Expected<std::vector<Rule>, models::Diagnostics> compile_rules(
    const std::vector<AlarmConfig>& alarms, const models::SignalRegistry& registry);

}  // namespace fovea::runtime::alarms
