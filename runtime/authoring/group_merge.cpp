#include "runtime/authoring/group_merge.h"

#include <algorithm>
#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include "runtime/authoring/instrument_choice.h"
#include "runtime/authoring/signal_natures.h"

namespace fovea::runtime::authoring {

namespace {

using models::display::GroupConfig;

std::vector<std::string> labels_of(const GroupConfig& g) {
    std::vector<std::string> labels = g.labels;
    for (std::size_t i = labels.size(); i < g.signals.size(); ++i) labels.push_back(g.signals[i]);
    return labels;
}

const models::SignalInfo* info_of(const models::SignalRegistry& registry,
                                  const std::string& signal) {
    const auto id = registry.find(signal);
    return id ? &registry.info(*id) : nullptr;
}

// The unit each signal of `g` is shown with: the group's override, else its own.
std::vector<std::string> shown_units(const GroupConfig& g, const models::SignalRegistry& registry) {
    std::vector<std::string> units;
    for (const auto& s : g.signals) {
        const auto* info = info_of(registry, s);
        units.push_back(g.unit.value_or(info ? info->unit : std::string()));
    }
    return units;
}

// The lowest (`low`) or highest bound any signal of `groups` is shown with: each
// group's override, else the signal's declared bound; none when no bound is finite.
std::optional<double> shown_bound(std::initializer_list<const GroupConfig*> groups,
                                  const models::SignalRegistry& registry, bool low) {
    std::optional<double> bound;
    for (const GroupConfig* g : groups)
        for (const auto& s : g->signals) {
            const auto* info = info_of(registry, s);
            const std::optional<double> own =
                info ? std::optional<double>(low ? info->min : info->max) : std::nullopt;
            const std::optional<double> shown =
                low ? (g->min ? g->min : own) : (g->max ? g->max : own);
            if (!shown || !std::isfinite(*shown)) continue;
            bound = !bound ? *shown : (low ? std::min(*bound, *shown) : std::max(*bound, *shown));
        }
    return bound;
}

}  // namespace

void merge_group_into(GroupConfig& target, const GroupConfig& from, const Project& project,
                      const models::SignalRegistry& registry) {
    const std::vector<std::string> before_units = shown_units(target, registry);
    const std::vector<std::string> from_units = shown_units(from, registry);
    const bool override_unit = target.unit || from.unit;
    const bool override_min = target.min || from.min;
    const bool override_max = target.max || from.max;
    const auto min = shown_bound({&target, &from}, registry, true);
    const auto max = shown_bound({&target, &from}, registry, false);

    std::vector<std::string> labels = labels_of(target);
    std::vector<std::string> units = before_units;
    const std::vector<std::string> from_labels = labels_of(from);
    for (std::size_t i = 0; i < from.signals.size(); ++i) {
        const std::string& signal = from.signals[i];
        if (std::find(target.signals.begin(), target.signals.end(), signal) != target.signals.end())
            continue;
        target.signals.push_back(signal);
        const bool taken = std::find(labels.begin(), labels.end(), from_labels[i]) != labels.end();
        labels.push_back(taken ? signal : from_labels[i]);
        units.push_back(from_units[i]);
    }
    target.labels = labels == target.signals ? std::vector<std::string>() : labels;

    if (override_unit) {
        const bool one_unit =
            std::adjacent_find(units.begin(), units.end(), std::not_equal_to<>()) == units.end();
        target.unit =
            one_unit && !units.empty() ? std::optional<std::string>(units.front()) : std::nullopt;
    }
    if (override_min) target.min = min;
    if (override_max) target.max = max;
    target.valid.min = std::min(target.valid.min, from.valid.min);
    target.valid.max = std::max(target.valid.max, from.valid.max);
    if (!target.valid.bounded()) target.valid.message.clear();

    set_chosen_levels(target, signal_natures(project, registry, target.signals), target.where);
}

}  // namespace fovea::runtime::authoring
