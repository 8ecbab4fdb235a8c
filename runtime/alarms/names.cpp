// The stable names of alarm kinds, directions and conditions (alarm_config.h), kept apart
// from the loader so code that only evaluates alarms does not pull in toml++.

#include <array>
#include <utility>

#include "runtime/alarms/alarm_config.h"

namespace fovea::runtime::alarms {

namespace {

constexpr std::array<std::pair<AlarmKind, std::string_view>, 9> kKindNames{{
    {AlarmKind::HiHi, "hihi"},
    {AlarmKind::Hi, "hi"},
    {AlarmKind::Lo, "lo"},
    {AlarmKind::LoLo, "lolo"},
    {AlarmKind::RateOfChange, "rate"},
    {AlarmKind::Deviation, "deviation"},
    {AlarmKind::State, "state"},
    {AlarmKind::Stale, "stale"},
    {AlarmKind::BadQuality, "bad"},
}};

}  // namespace

std::string_view to_string(AlarmKind k) {
    for (const auto& [kind, name] : kKindNames)
        if (kind == k) return name;
    return "invalid";
}

std::optional<AlarmKind> parse_alarm_kind(std::string_view s) {
    for (const auto& [kind, name] : kKindNames)
        if (name == s) return kind;
    return std::nullopt;
}

std::string_view to_string(SignalCondition::Op op) {
    using Op = SignalCondition::Op;
    switch (op) {
        case Op::Less:
            return "<";
        case Op::LessEqual:
            return "<=";
        case Op::Greater:
            return ">";
        case Op::GreaterEqual:
            return ">=";
        case Op::Equal:
            return "==";
        case Op::NotEqual:
            return "!=";
    }
    return "?";
}

bool SignalCondition::holds(double v) const {
    switch (op) {
        case Op::Less:
            return v < value;
        case Op::LessEqual:
            return v <= value;
        case Op::Greater:
            return v > value;
        case Op::GreaterEqual:
            return v >= value;
        case Op::Equal:
            return v == value;
        case Op::NotEqual:
            return v != value;
    }
    return false;
}

std::string_view to_string(AlarmConfig::Direction d) {
    switch (d) {
        case AlarmConfig::Direction::Either:
            return "either";
        case AlarmConfig::Direction::Rising:
            return "rising";
        case AlarmConfig::Direction::Falling:
            return "falling";
    }
    return "either";
}

}  // namespace fovea::runtime::alarms
