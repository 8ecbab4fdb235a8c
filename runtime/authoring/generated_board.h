#pragma once
// A board for a project that has none (issue #25, item 1): a project file without
// [[group]] opens on the groups `fovea new` would write for its sources, by the same
// rules (dbc_project.h, instrument_choice.h):
//   - one group per CAN message that carries data, on each SocketCAN bus with DBCs;
//     the messages of one sending node on one bus are a block of the grid;
//   - one group per Modbus poll group ([[device.poll]]), captioned "device.poll",
//     labelled from the register map (a register's description, else its signal);
//     coils, discrete inputs and register bits are two-state (an LED), enumerations
//     text; the poll groups of one device are a block;
//   - anchors on the generated grid (board_placement.h): a 2D board of its own, or over
//     the top of the project's model.
// A project that has a [[group]] is never changed. Session::open() completes every
// project it loads this way, so `open`, `run`, `replay` and `render` show the same
// board; `fovea new --from` writes it into the file.
// Thread contract: one thread at a time (reads the DBC and model files).

#include "models/diagnostic.h"
#include "models/expected.h"
#include "runtime/project.h"

namespace fovea::runtime::authoring {

// Adds the generated groups, and an anchor for each, to a project without [[group]]
// and sets `board_generated` when there was anything to show; leaves a project with
// groups as it is. Errors, located: a model that does not load, and what the
// project's session would refuse.
models::Expected<void, models::Diagnostics> complete_board(Project& project);

}  // namespace fovea::runtime::authoring
