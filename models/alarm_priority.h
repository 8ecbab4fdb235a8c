#pragma once
// The priority of an alarm (ISA-18.2 section 10; ISA-101 colours and shapes): one scale
// for the alarm rules, the journal, the board and the alarm list. Ordered by severity,
// so that max() of two priorities is the more severe; None is "no alarm" on a display.

#include <cstdint>
#include <optional>
#include <string_view>

namespace fovea::models {

enum class AlarmPriority : std::uint8_t { None, Low, Medium, High, Critical };

// The number operators read beside the shape: 1 critical, 2 high, 3 medium, 4 low
// (0 for None).
constexpr int priority_number(AlarmPriority p) {
    return p == AlarmPriority::None
               ? 0
               : 1 + static_cast<int>(AlarmPriority::Critical) - static_cast<int>(p);
}

// "critical", "high", "medium", "low" (and "none"): the project file's and the journal's words.
constexpr std::string_view to_string(AlarmPriority p) {
    switch (p) {
        case AlarmPriority::None:
            return "none";
        case AlarmPriority::Low:
            return "low";
        case AlarmPriority::Medium:
            return "medium";
        case AlarmPriority::High:
            return "high";
        case AlarmPriority::Critical:
            return "critical";
    }
    return "invalid";
}

// The priorities an alarm rule may have, most severe first.
inline constexpr AlarmPriority kRulePriorities[] = {AlarmPriority::Critical, AlarmPriority::High,
                                                    AlarmPriority::Medium, AlarmPriority::Low};

constexpr std::optional<AlarmPriority> parse_rule_priority(std::string_view s) {
    for (AlarmPriority p : kRulePriorities)
        if (to_string(p) == s) return p;
    return std::nullopt;
}

}  // namespace fovea::models
