#include "instruments/explore/intervals.h"

#include <algorithm>

namespace fovea::instruments::explore {

std::vector<FocusedInterval> focused_intervals(const ItemTable& table, std::span<const float> doi) {
    std::vector<FocusedInterval> out;
    const std::size_t n = std::min(table.size(), doi.size());
    for (std::size_t i = 0; i < n; ++i) {
        if (!(doi[i] > 0.0f)) continue;
        FocusedInterval f{.from_ns = table.time(i), .doi_max = doi[i], .first_item = i};
        std::size_t j = i;
        while (j + 1 < n && doi[j + 1] > 0.0f) f.doi_max = std::max(f.doi_max, doi[++j]);
        f.to_ns = table.time(j);
        f.last_item = j;
        out.push_back(f);
        i = j;
    }
    return out;
}

std::optional<std::size_t> interval_at(std::span<const FocusedInterval> intervals,
                                       std::int64_t period_ns, std::int64_t t_ns) {
    // The first interval ending after t.
    const auto it = std::upper_bound(
        intervals.begin(), intervals.end(), t_ns,
        [period_ns](std::int64_t t, const FocusedInterval& f) { return t < f.to_ns + period_ns; });
    if (it == intervals.end() || t_ns < it->from_ns) return std::nullopt;
    return static_cast<std::size_t>(it - intervals.begin());
}

std::optional<std::int64_t> next_interval_start(std::span<const FocusedInterval> intervals,
                                                std::int64_t t_ns, std::int64_t grace_ns) {
    const auto it =
        std::upper_bound(intervals.begin(), intervals.end(), t_ns + grace_ns,
                         [](std::int64_t t, const FocusedInterval& f) { return t < f.from_ns; });
    if (it == intervals.end()) return std::nullopt;
    return it->from_ns;
}

std::optional<std::int64_t> previous_interval_start(std::span<const FocusedInterval> intervals,
                                                    std::int64_t t_ns, std::int64_t grace_ns) {
    const auto it =
        std::lower_bound(intervals.begin(), intervals.end(), t_ns - grace_ns,
                         [](const FocusedInterval& f, std::int64_t t) { return f.from_ns < t; });
    if (it == intervals.begin()) return std::nullopt;
    return std::prev(it)->from_ns;
}

}  // namespace fovea::instruments::explore
