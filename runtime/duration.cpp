#include "runtime/duration.h"

#include <charconv>
#include <cmath>
#include <utility>

#include <fmt/format.h>

namespace fovea::runtime {

std::optional<std::int64_t> parse_duration(std::string_view text) {
    while (!text.empty() && text.front() == ' ') text.remove_prefix(1);
    while (!text.empty() && text.back() == ' ') text.remove_suffix(1);
    double number = 0;
    const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), number);
    if (ec != std::errc{} || end == text.data()) return std::nullopt;
    std::string_view unit(end, static_cast<std::size_t>(text.data() + text.size() - end));
    while (!unit.empty() && unit.front() == ' ') unit.remove_prefix(1);
    constexpr std::pair<std::string_view, double> kUnits[] = {
        {"", 1e9},   {"s", 1e9},    {"ns", 1.0},   {"us", 1e3},
        {"ms", 1e6}, {"min", 60e9}, {"h", 3600e9}, {"d", 86400e9},
    };
    for (const auto& [name, scale] : kUnits) {
        if (unit != name) continue;
        const double ns = number * scale;
        if (!std::isfinite(ns) || ns < 0 || ns > 9.2e18) return std::nullopt;
        return static_cast<std::int64_t>(std::llround(ns));
    }
    return std::nullopt;
}

std::string format_duration(std::int64_t ns) {
    constexpr std::pair<std::int64_t, const char*> kUnits[] = {
        {3'600'000'000'000, "h"}, {60'000'000'000, "min"}, {1'000'000'000, "s"},
        {1'000'000, "ms"},        {1'000, "us"},
    };
    if (ns == 0) return "0s";
    for (const auto& [scale, name] : kUnits) {
        if (ns < scale) continue;
        if (ns % scale == 0) return fmt::format("{}{}", ns / scale, name);
        return fmt::format("{}{}", static_cast<double>(ns) / static_cast<double>(scale), name);
    }
    return fmt::format("{}ns", ns);
}

}  // namespace fovea::runtime
