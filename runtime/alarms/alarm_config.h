#pragma once
// The alarm rules as a project writes them ([[alarm]] tables and the [alarms] table;
// reference: docs/project-file.md). The loader fills these (runtime/project_alarms.cpp),
// the writer writes them back, and the alarm engine compiles them against the signal
// registry (rule.h). Plain data: any thread.

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "models/alarm_priority.h"
#include "models/location.h"

namespace fovea::runtime::alarms {

enum class AlarmKind { HiHi, Hi, Lo, LoLo, RateOfChange, Deviation, State, Stale, BadQuality };

// The project file's name of each kind ("hihi", "rate", "bad", ...).
std::string_view to_string(AlarmKind k);
std::optional<AlarmKind> parse_alarm_kind(std::string_view s);

// A condition on a signal, written "vehicle_speed < 3" (suppression by design).
struct SignalCondition {
    enum class Op { Less, LessEqual, Greater, GreaterEqual, Equal, NotEqual };
    models::Location where;
    std::string signal;
    Op op = Op::Less;
    double value = 0.0;

    bool holds(double v) const;
    bool operator==(const SignalCondition&) const = default;
};

// "<", "<=", ">", ">=", "==", "!=".
std::string_view to_string(SignalCondition::Op op);

struct AlarmConfig {
    enum class Direction { Either, Rising, Falling };

    models::Location where;
    std::string name;
    AlarmKind kind = AlarmKind::Hi;
    std::vector<std::string> signals;  // one, or the redundant set for kind = "deviation"
    double limit = 0.0;                // threshold, rate per second, deviation or state value
    double deadband = 0.0;
    std::int64_t on_delay_ns = 0;
    std::int64_t off_delay_ns = 0;
    std::int64_t realarm_ns = 0;  // 0: no re-alarm
    models::AlarmPriority priority = models::AlarmPriority::Medium;
    std::string message;
    // kind = "state": active while bit N of the (integer) value is set, instead of value == limit.
    std::optional<int> bit;
    // kind = "rate": which way counts, and over how long the change is measured.
    Direction direction = Direction::Either;
    std::int64_t rate_window_ns = 1'000'000'000;
    // Suppressed by design while any of these holds (and suppress_hold after).
    std::vector<SignalCondition> suppress_when;
    std::int64_t suppress_hold_ns = 0;
    bool out_of_service = false;  // starts removed from service

    bool operator==(const AlarmConfig&) const = default;
};

// "either", "rising", "falling".
std::string_view to_string(AlarmConfig::Direction d);

// [alarms]: what applies to every alarm (shelving persistence, EEMUA 191 KPI thresholds).
struct AlarmSettings {
    std::optional<std::filesystem::path> shelving_file;       // none: shelving is not persisted
    std::int64_t max_shelve_ns = 8 * 3'600'000'000'000;       // longest timed shelving allowed
    std::int64_t kpi_window_ns = 600'000'000'000;             // "alarms per 10 minutes"
    int flood_start = 10;                                     // more than this in the window: flood
    int flood_end = 5;                                        // fewer than this: the flood is over
    int chatter_count = 3;                                    // this many activations ...
    std::int64_t chatter_window_ns = 60'000'000'000;          // ... within this long: chattering
    std::int64_t standing_after_ns = 24 * 3'600'000'000'000;  // active this long: long-standing
    models::Location where;

    bool operator==(const AlarmSettings&) const = default;
};

}  // namespace fovea::runtime::alarms
