#pragma once
// A brush's DOI over time (issue #22 item 4): the focused intervals, each a run of
// consecutive items with DOI above 0, from the first item's time to the last one's,
// with the highest DOI in it. The replay timeline shows them and jumps between them;
// `fovea explore --intervals` prints them. Pure: any thread.

#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include "instruments/explore/item_table.h"

namespace fovea::instruments::explore {

struct FocusedInterval {
    std::int64_t from_ns = 0, to_ns = 0;  // grid times of the first and last item
    float doi_max = 0.0f;
    std::size_t first_item = 0, last_item = 0;
    bool operator==(const FocusedInterval&) const = default;
};

std::vector<FocusedInterval> focused_intervals(const ItemTable& table, std::span<const float> doi);

// The interval that holds data time t (from <= t < to + one grid period), if any.
std::optional<std::size_t> interval_at(std::span<const FocusedInterval> intervals,
                                       std::int64_t period_ns, std::int64_t t_ns);

// Jumps: the first interval starting after t (plus `grace`, so that a jump from an
// interval's start goes on to the next), and the last one starting before t - grace.
std::optional<std::int64_t> next_interval_start(std::span<const FocusedInterval> intervals,
                                                std::int64_t t_ns, std::int64_t grace_ns);
std::optional<std::int64_t> previous_interval_start(std::span<const FocusedInterval> intervals,
                                                    std::int64_t t_ns, std::int64_t grace_ns);

}  // namespace fovea::instruments::explore
