#pragma once
// What one level of an instrument group's level-of-detail tree shows: the instrument
// kinds of thesis chapter 7 and every option a project file sets on them. Plain,
// Qt-free description structs, filled by the project loader from [[group]] tables
// (runtime/project_groups.cpp), written back by the project writer, and drawn by the
// instruments (instruments/). Reference: docs/project-file.md ([[group]]).

#include <array>
#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace fovea::models::display {

// The instrument kinds of thesis section 7.4 (TTPView: bar, gauge, trace, led,
// numerical, icon, text) plus the multi-instruments of section 7.2.2.
enum class Kind : std::uint8_t {
    Led,
    Numeric,
    Bar,
    Gauge,
    Icon,
    Text,
    Trace,
    MultiBar,
    MultiGauge
};

enum class NumberBase : std::uint8_t { Decimal, Hexadecimal, Binary };

// Icons drawn with QPainter (no SVG in Debian 12's Qt): a traffic light with one lamp
// lit (the lamp's position is the shape twin of its colour), and plain symbols.
enum class Icon : std::uint8_t {
    None,
    TrafficOff,
    TrafficGreen,
    TrafficAmber,
    TrafficRed,
    Check,
    Cross,
    ArrowUp,
    ArrowDown,
    Circle
};

// LED: Ok is the collective state of every source (no alarm, inside the valid range, no
// Bad quality; an uncertain or stale value keeps its state, marked by the quality
// symbol); Value is a two-state signal, on when value >= led_threshold.
enum class LedMode : std::uint8_t { Ok, Value };

// One interval of an icon or text instrument: values below `below` (and at or above
// the previous interval's bound) show `text` and `icon`. Intervals are ascending; the
// last one may leave `below` infinite to take the rest.
struct Interval {
    double below = std::numeric_limits<double>::infinity();
    std::string text;
    Icon icon = Icon::None;

    bool operator==(const Interval&) const = default;
};

// How an instrument is drawn. Every level of a group has its own copy; the loader
// fills it from the group's keys overridden by the level's keys.
struct Options {
    bool scale = true;         // ticks and labels
    bool actual_value = true;  // the numeric read-out of bar, gauge, trace and multi-instruments
    std::string background;    // path of an image drawn behind the instrument; empty: none
    NumberBase base = NumberBase::Decimal;  // numeric instruments
    int decimals = 1;                       // decimal read-outs
    int digits = 0;  // minimum digits of hexadecimal and binary read-outs (zero-padded)
    // History encoding (bar, gauge) and the time span of a trace; 0 turns history off.
    std::int64_t history_ns = 10'000'000'000;
    int history_marks = 10;  // bar history lines / gauge needle tips, the current one included
    std::vector<Interval> intervals;  // icon and text instruments
    LedMode led = LedMode::Ok;
    double led_threshold = 0.5;

    bool operator==(const Options&) const = default;
};

// A range of admissible values (thesis 7.4): outside it the instrument shows a warning
// sign and `message` (or a generated one) with how long ago the value left it.
struct ValidRange {
    double min = -std::numeric_limits<double>::infinity();
    double max = std::numeric_limits<double>::infinity();
    std::string message;

    bool contains(double v) const { return v >= min && v <= max; }
    bool bounded() const {
        return min > -std::numeric_limits<double>::infinity() ||
               max < std::numeric_limits<double>::infinity();
    }
    bool operator==(const ValidRange&) const = default;
};

// One level of a group's tree. `per_source` levels ("bars", "gauges", ...) show one
// instrument of `kind` per signal; the others show all signals in one instrument
// (multi-instruments and traces) or their collective value (led, numeric, bar, ...).
struct Level {
    Kind kind = Kind::Numeric;
    bool per_source = false;
    Options options;

    bool operator==(const Level&) const = default;
};

// ---- names used in project files ---------------------------------------------------

struct LevelName {
    std::string_view name;
    Kind kind;
    bool per_source;
};
inline constexpr std::array<LevelName, 15> kLevelNames{{
    {"led", Kind::Led, false},
    {"numeric", Kind::Numeric, false},
    {"bar", Kind::Bar, false},
    {"gauge", Kind::Gauge, false},
    {"icon", Kind::Icon, false},
    {"text", Kind::Text, false},
    {"trace", Kind::Trace, false},
    {"multibar", Kind::MultiBar, false},
    {"multigauge", Kind::MultiGauge, false},
    {"leds", Kind::Led, true},
    {"numerics", Kind::Numeric, true},
    {"bars", Kind::Bar, true},
    {"gauges", Kind::Gauge, true},
    {"icons", Kind::Icon, true},
    {"texts", Kind::Text, true},
}};

inline std::optional<LevelName> level_from_name(std::string_view name) {
    for (const LevelName& l : kLevelNames)
        if (l.name == name) return l;
    return std::nullopt;
}

inline std::string_view level_name(const Level& level) {
    for (const LevelName& l : kLevelNames)
        if (l.kind == level.kind && l.per_source == level.per_source) return l.name;
    return "?";
}

struct IconName {
    std::string_view name;
    Icon icon;
};
inline constexpr std::array<IconName, 10> kIconNames{{
    {"none", Icon::None},
    {"traffic-off", Icon::TrafficOff},
    {"traffic-green", Icon::TrafficGreen},
    {"traffic-amber", Icon::TrafficAmber},
    {"traffic-red", Icon::TrafficRed},
    {"check", Icon::Check},
    {"cross", Icon::Cross},
    {"arrow-up", Icon::ArrowUp},
    {"arrow-down", Icon::ArrowDown},
    {"circle", Icon::Circle},
}};

inline std::optional<Icon> icon_from_name(std::string_view name) {
    for (const IconName& i : kIconNames)
        if (i.name == name) return i.icon;
    return std::nullopt;
}

// The default tree when a group names no levels: LED -> numeric -> bar for one signal,
// LED -> numeric (mean) -> multi-bar -> one bar each for several (thesis figure 7.5).
inline std::vector<Level> default_levels(std::size_t signal_count, const Options& options = {}) {
    std::vector<Level> out{{Kind::Led, false, options}, {Kind::Numeric, false, options}};
    if (signal_count <= 1) {
        out.push_back({Kind::Bar, false, options});
    } else {
        out.push_back({Kind::MultiBar, false, options});
        out.push_back({Kind::Bar, true, options});
    }
    return out;
}

}  // namespace fovea::models::display
