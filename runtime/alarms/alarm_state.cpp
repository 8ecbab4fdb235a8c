#include "runtime/alarms/alarm_state.h"

namespace fovea::runtime::alarms {

std::string_view to_string(AlarmState s) {
    switch (s) {
        case AlarmState::Normal:
            return "normal";
        case AlarmState::Unacknowledged:
            return "unack";
        case AlarmState::Acknowledged:
            return "ack";
        case AlarmState::ReturnedUnacknowledged:
            return "rtn_unack";
        case AlarmState::Shelved:
            return "shelved";
        case AlarmState::SuppressedByDesign:
            return "suppressed";
        case AlarmState::OutOfService:
            return "out_of_service";
    }
    return "invalid";
}

std::string_view to_string(AlarmEvent e) {
    switch (e) {
        case AlarmEvent::Activate:
            return "activate";
        case AlarmEvent::Clear:
            return "clear";
        case AlarmEvent::Acknowledge:
            return "acknowledge";
        case AlarmEvent::Realarm:
            return "realarm";
        case AlarmEvent::ShelveOneShot:
            return "shelve_one_shot";
        case AlarmEvent::ShelveTimed:
            return "shelve_timed";
        case AlarmEvent::Unshelve:
            return "unshelve";
        case AlarmEvent::ShelveExpired:
            return "shelve_expired";
        case AlarmEvent::Suppress:
            return "suppress";
        case AlarmEvent::Unsuppress:
            return "unsuppress";
        case AlarmEvent::RemoveFromService:
            return "out_of_service";
        case AlarmEvent::ReturnToService:
            return "return_to_service";
    }
    return "invalid";
}

std::string_view to_string(ShelveKind k) {
    switch (k) {
        case ShelveKind::None:
            return "none";
        case ShelveKind::OneShot:
            return "one_shot";
        case ShelveKind::Timed:
            return "timed";
    }
    return "invalid";
}

AlarmState AlarmStatus::state() const {
    if (out_of_service) return AlarmState::OutOfService;
    if (suppressed) return AlarmState::SuppressedByDesign;
    if (shelve != ShelveKind::None) return AlarmState::Shelved;
    return acknowledgement;
}

namespace {

std::string_view hidden_reason(const AlarmStatus& s) {
    if (s.out_of_service) return "the alarm is out of service";
    if (s.suppressed) return "the alarm is suppressed by design";
    return "the alarm is shelved";
}

// The event's effect on the status, or the reason it does not apply.
std::string_view change(AlarmStatus& s, AlarmEvent e) {
    const AlarmState shown = s.state();
    switch (e) {
        case AlarmEvent::Activate:
            if (s.active) return "the condition is already active";
            s.active = true;
            s.acknowledgement = AlarmState::Unacknowledged;  // also from D: a new activation
            return {};
        case AlarmEvent::Clear:
            if (!s.active) return "the condition is not active";
            s.active = false;
            // B -> D, C -> A in the ISA-18.2 state diagram.
            s.acknowledgement = s.acknowledgement == AlarmState::Acknowledged
                                    ? AlarmState::Normal
                                    : AlarmState::ReturnedUnacknowledged;
            // One-shot shelving ends when the alarm returns to inactive (OPC UA Part 9, 5.8.17).
            if (s.shelve == ShelveKind::OneShot) s.shelve = ShelveKind::None;
            return {};
        case AlarmEvent::Acknowledge:
            if (s.hidden()) return hidden_reason(s);
            if (shown == AlarmState::Normal) return "there is nothing to acknowledge";
            if (shown == AlarmState::Acknowledged) return "the alarm is already acknowledged";
            s.acknowledgement =
                shown == AlarmState::Unacknowledged ? AlarmState::Acknowledged : AlarmState::Normal;
            return {};
        case AlarmEvent::Realarm:
            if (shown != AlarmState::Acknowledged)
                return "only an acknowledged active alarm re-alarms";
            s.acknowledgement = AlarmState::Unacknowledged;
            return {};
        case AlarmEvent::ShelveOneShot:
        case AlarmEvent::ShelveTimed:
            if (s.shelve != ShelveKind::None)
                return "the alarm is already shelved; unshelve it first";
            if (s.hidden()) return hidden_reason(s);
            s.shelve = e == AlarmEvent::ShelveOneShot ? ShelveKind::OneShot : ShelveKind::Timed;
            return {};
        case AlarmEvent::Unshelve:
        case AlarmEvent::ShelveExpired:
            if (s.shelve == ShelveKind::None) return "the alarm is not shelved";
            s.shelve = ShelveKind::None;
            return {};
        case AlarmEvent::Suppress:
            if (s.suppressed) return "the alarm is already suppressed";
            s.suppressed = true;
            return {};
        case AlarmEvent::Unsuppress:
            if (!s.suppressed) return "the alarm is not suppressed";
            s.suppressed = false;
            return {};
        case AlarmEvent::RemoveFromService:
            if (s.out_of_service) return "the alarm is already out of service";
            s.out_of_service = true;
            return {};
        case AlarmEvent::ReturnToService:
            if (!s.out_of_service) return "the alarm is in service";
            s.out_of_service = false;
            return {};
    }
    return "unknown event";
}

}  // namespace

Transition apply(AlarmStatus& status, AlarmEvent event) {
    const AlarmStatus before = status;
    Transition t;
    t.from = before.state();
    t.rejection = change(status, event);
    if (!t.rejection.empty()) {
        status = before;
        t.to = t.from;
        return t;
    }
    // Back in view: an active condition is a new alarm for the operator.
    if (before.hidden() && !status.hidden())
        status.acknowledgement = status.active ? AlarmState::Unacknowledged : AlarmState::Normal;
    t.accepted = true;
    t.to = status.state();
    return t;
}

}  // namespace fovea::runtime::alarms
