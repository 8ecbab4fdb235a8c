// The stable names of alarm kinds and priorities (declared in runtime/project.h), kept
// apart from the loader so code that only evaluates alarms does not pull in toml++.

#include "runtime/project.h"

namespace fovea::runtime {

std::string_view to_string(AlarmKind k) {
    switch (k) {
        case AlarmKind::HiHi:
            return "hihi";
        case AlarmKind::Hi:
            return "hi";
        case AlarmKind::Lo:
            return "lo";
        case AlarmKind::LoLo:
            return "lolo";
        case AlarmKind::RateOfChange:
            return "rate";
        case AlarmKind::Deviation:
            return "deviation";
        case AlarmKind::State:
            return "state";
        case AlarmKind::Stale:
            return "stale";
        case AlarmKind::BadQuality:
            return "bad";
    }
    return "invalid";
}

std::string_view to_string(AlarmPriority p) {
    switch (p) {
        case AlarmPriority::Critical:
            return "critical";
        case AlarmPriority::High:
            return "high";
        case AlarmPriority::Medium:
            return "medium";
        case AlarmPriority::Low:
            return "low";
    }
    return "invalid";
}

}  // namespace fovea::runtime
