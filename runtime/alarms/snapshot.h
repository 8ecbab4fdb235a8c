#pragma once
// What the GUI sees of the alarm engine (an immutable snapshot) and what it may ask
// of it (operator commands, queued to the engine thread).

#include <cstdint>
#include <string>
#include <vector>

#include "models/quality.h"
#include "models/sample.h"
#include "runtime/alarms/alarm_state.h"
#include "runtime/alarms/kpi.h"

namespace fovea::runtime::alarms {

// The live state of one alarm. Static facts (name, message, priority, signals) are in
// AlarmEngine::rules(), in the same order.
struct AlarmView {
    AlarmState state = AlarmState::Normal;
    AlarmState previous_state = AlarmState::Normal;
    std::int64_t since_ns = 0;  // data time of the last change of `state`
    bool active = false;        // the condition (also while hidden)
    bool questionable = false;  // an input is not Good: shown as questionable, never as cleared
    bool first_out = false;     // first alarm of the current flood
    bool chattering = false;
    ShelveKind shelve = ShelveKind::None;
    std::int64_t shelved_until_ns = 0;  // timed shelving
    bool suppressed = false;
    bool out_of_service = false;
    double value = 0.0;  // at the last evaluation: value, rate or deviation
    models::Quality quality;
    models::SignalId signal = models::kInvalidSignal;  // the deciding input
    std::int64_t activated_ns = -1;  // last activation of the condition (-1: never)
    std::int64_t cleared_ns = -1;
    std::uint64_t activations = 0;    // condition activations, hidden ones included
    std::uint64_t annunciations = 0;  // times it reached the operator unacknowledged
    std::string operator_note;        // who shelved / removed it, and why
};

struct AlarmSnapshot {
    std::int64_t t_ns = 0;       // data time it describes
    std::uint64_t sequence = 0;  // increases with every published change
    std::vector<AlarmView> alarms;
    KpiView kpis;
    std::uint32_t standing = 0;       // active and shown (unack or ack) now
    std::uint32_t long_standing = 0;  // ... for longer than [alarms] standing_after
    std::uint64_t commands_applied = 0;
    std::uint64_t commands_rejected = 0;
    std::string
        last_rejection;  // "CoolantHigh: cannot acknowledge: there is nothing to acknowledge"
    std::uint64_t shelving_write_errors = 0;
    std::string last_shelving_error;
};

struct OperatorCommand {
    enum class Action : std::uint8_t {
        Acknowledge,
        ShelveOneShot,
        ShelveTimed,
        Unshelve,
        RemoveFromService,
        ReturnToService
    };
    Action action = Action::Acknowledge;
    std::string alarm;             // rule name
    std::int64_t duration_ns = 0;  // ShelveTimed
    std::string user;
    std::string reason;  // required to shelve and to remove from service
};

}  // namespace fovea::runtime::alarms
