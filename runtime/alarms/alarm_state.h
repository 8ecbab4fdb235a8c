#pragma once
// The ISA-18.2 / IEC 62682 alarm state model (the alarm state transition diagram):
// normal, unacknowledged, acknowledged, returned-to-normal unacknowledged, and the
// three ways an alarm is hidden from the operator: shelved (one-shot or timed),
// suppressed by design, out of service. Pure: no time, no I/O.
//
// An alarm keeps its condition (active or not) and each hiding reason as separate
// facts, so nothing is forgotten when reasons overlap (a shelved alarm that becomes
// suppressed is still shelved afterwards). The state shown is the strongest reason:
// out of service, then suppressed, then shelved, then the acknowledgement state.
// When the last reason goes, the alarm comes back unacknowledged if its condition
// is active (the operator has not seen this activation) and normal otherwise.

#include <cstddef>
#include <cstdint>
#include <string_view>

namespace fovea::runtime::alarms {

enum class AlarmState : std::uint8_t {
    Normal,                  // A: condition inactive, nothing to acknowledge
    Unacknowledged,          // B: active, the operator has not acknowledged it
    Acknowledged,            // C: active, acknowledged
    ReturnedUnacknowledged,  // D: inactive again, not acknowledged yet
    Shelved,                 // E: hidden by the operator (one-shot or for a time)
    SuppressedByDesign,      // F: hidden by a condition on other signals
    OutOfService,            // G: removed from service (maintenance)
};
inline constexpr std::size_t kStateCount = 7;

enum class AlarmEvent : std::uint8_t {
    Activate,           // the condition became active (after the on-delay)
    Clear,              // the condition became inactive (after the off-delay)
    Acknowledge,        // operator
    Realarm,            // an acknowledged alarm stayed active for its re-alarm time
    ShelveOneShot,      // operator: until the condition next returns to normal
    ShelveTimed,        // operator: for a time
    Unshelve,           // operator
    ShelveExpired,      // the shelving time ran out, or a one-shot condition cleared
    Suppress,           // the design condition began to hold
    Unsuppress,         // ... and stopped holding
    RemoveFromService,  // operator / maintenance
    ReturnToService,
};
inline constexpr std::size_t kEventCount = 12;

enum class ShelveKind : std::uint8_t { None, OneShot, Timed };

// Stable names for journals and messages: "normal", "unack", "ack", "rtn_unack",
// "shelved", "suppressed", "out_of_service"; events "activate", "clear", ...
std::string_view to_string(AlarmState s);
std::string_view to_string(AlarmEvent e);
std::string_view to_string(ShelveKind k);

struct AlarmStatus {
    bool active = false;                              // the condition, after on/off delays
    AlarmState acknowledgement = AlarmState::Normal;  // A-D; meaningful while not hidden
    ShelveKind shelve = ShelveKind::None;
    bool suppressed = false;
    bool out_of_service = false;

    bool hidden() const { return out_of_service || suppressed || shelve != ShelveKind::None; }
    AlarmState state() const;
};

struct Transition {
    bool accepted = false;
    AlarmState from = AlarmState::Normal;
    AlarmState to = AlarmState::Normal;
    std::string_view rejection;  // why not, when !accepted (a sentence for the operator)
};

// Applies one event. A rejected event leaves the status unchanged. An accepted event
// may leave the shown state unchanged (an activation while shelved is still recorded).
Transition apply(AlarmStatus& status, AlarmEvent event);

}  // namespace fovea::runtime::alarms
