#pragma once
// [[group]]: an instrument group as a project writes it: its signals, the anchor it is
// attached to, its level-of-detail tree (levels.h) and its scale and valid range
// (reference: docs/project-file.md). The board binds it to the signal registry
// (runtime/app/board/board_content.cpp). Plain data: any thread.

#include <optional>
#include <string>
#include <vector>

#include "models/display/levels.h"
#include "models/location.h"

namespace fovea::models::display {

// One level of a group's tree, with the group's keys overridden by the level's own.
struct LevelConfig {
    models::Location where;
    Level level;

    bool operator==(const LevelConfig&) const = default;
};

struct GroupConfig {
    models::Location where;
    std::string name;
    std::string caption;
    std::vector<std::string> signals;
    std::string anchor;               // name of an [[anchor]]; empty: unanchored
    std::vector<std::string> levels;  // the tree, coarse to fine: the kinds' names
    std::vector<LevelConfig>
        lod;  // the same levels with their options (the default tree if none given)
    std::vector<std::string>
        labels;  // short label per signal for multi-instruments; empty: signal names
    std::optional<std::string> unit;  // overrides the signals' unit
    std::optional<double> min, max;   // scale range; default: the signals' ranges
    ValidRange valid;                 // valid_min, valid_max, valid_message
    Options options;  // the group's own instrument keys (every level starts from them)

    bool operator==(const GroupConfig&) const = default;
};

}  // namespace fovea::models::display
