#pragma once
// What one instrument draws: its kind and options (the level-of-detail vocabulary of
// models/display/levels.h, shared with the project loader), its sources' labels and
// scales, and its valid range. Plain, Qt-free structs.

#include <string>
#include <vector>

#include "models/display/levels.h"

namespace fovea::instruments {

// The description types are the project's (models/display); the instruments use them
// as their own vocabulary.
using models::display::Icon;
using models::display::Interval;
using models::display::Kind;
using models::display::LedMode;
using models::display::Level;
using models::display::NumberBase;
using models::display::Options;
using models::display::ValidRange;

// One signal as an instrument labels and scales it (from the signal registry, with
// the group's overrides).
struct SourceSpec {
    std::string label;  // short name in multi-instruments and traces
    std::string unit;
    double min = 0.0;  // scale range
    double max = 100.0;
};

// Everything one instrument needs to draw its static layer and read its input.
// Single-value kinds (led, numeric, bar, gauge, icon, text) given several sources show
// their collective value (mean of the usable ones, worst quality, highest alarm);
// multi-bar and multi-gauge share one scale spanning all sources' ranges; a trace has
// one scale per source.
struct InstrumentSpec {
    Kind kind = Kind::Numeric;
    std::string caption;
    std::vector<SourceSpec> sources;
    ValidRange valid;
    Options options;
};

// A group: its signals and its level-of-detail tree, coarse to fine.
struct GroupSpec {
    std::string caption;
    std::vector<SourceSpec> sources;
    ValidRange valid;
    std::vector<Level> levels;
};

}  // namespace fovea::instruments
