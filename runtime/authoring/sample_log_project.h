#pragma once
// A project for sample logs that come without one (issue #25, item 3): `fovea replay
// --log samples.csv` and `fovea render --log samples.csv` on what `fovea run --samples`
// wrote (adapters/replay/sample_log_format.h). The log is all there is, so:
//   - a [[signal]] per signal it names, with the unit it gives and the range of the
//     values it holds (the qualities are replayed as logged);
//   - a generated board: one group per signal-name prefix, "prefix.rest" (everything
//     before the last '.', a CAN message's name) or "prefix_rest" (before the first
//     '_'); names with neither share one group, "signals". Levels by the rules of
//     `fovea new` (instrument_choice.h): a signal without a unit that is only ever 0
//     or 1 is two-state; the groups lie on the generated 2D grid (board_placement.h).
// Thread contract: one thread at a time (reads files; no shared state).

#include <filesystem>
#include <string>
#include <vector>

#include "models/diagnostic.h"
#include "models/expected.h"
#include "runtime/project.h"

namespace fovea::runtime::authoring {

// The group a signal goes to: its name's prefix, or "" for a name without one.
std::string signal_prefix(const std::string& name);

// The project, to live at `file` (its stem names it). Errors, located: a file that
// cannot be read or is not a sample log (its first line), and logs that hold no sample.
// Rows that are not samples are left to the replay, which reports each.
models::Expected<Project, models::Diagnostics> project_from_sample_logs(
    const std::vector<std::filesystem::path>& logs, const std::filesystem::path& file);

}  // namespace fovea::runtime::authoring
