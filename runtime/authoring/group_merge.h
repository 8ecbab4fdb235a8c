#pragma once
// Two groups merged into one (edit mode's drag of a group onto another, issue #20 item 5):
// the target takes the signals of the other it lacks, and its keys are made to cover
// them all rather than only its own signals:
//   - labels: the other's labels follow its signals; a label the merged group already
//     shows is replaced by the signal's name, so no label is repeated;
//   - unit: an override ([[group]] unit) is kept when every signal then shows that unit
//     (the override or the signal's own); when they differ it is dropped, so each signal
//     shows its own, and the levels are chosen as for signals of different units (a
//     trace, instrument_choice.h);
//   - scale range: where either group overrides min (max), the merged one is the lowest
//     min (highest max) any of their signals is shown with, so every signal stays on
//     the scale; without overrides each signal keeps its own range;
//   - valid range: the union (unbounded where either is), so no signal of either group
//     raises its DOI for values its own group called valid; the target's message stays;
//   - levels: chosen again for all the signals as `fovea new` chooses them.
// Thread contract: pure, any thread.

#include "models/display/group_config.h"
#include "models/signal_registry.h"
#include "runtime/project.h"

namespace fovea::runtime::authoring {

// `target` with `from` merged into it (the other keys of `target` stay); `project` and
// `registry` give the signals' natures, units and ranges.
void merge_group_into(models::display::GroupConfig& target,
                      const models::display::GroupConfig& from, const Project& project,
                      const models::SignalRegistry& registry);

}  // namespace fovea::runtime::authoring
