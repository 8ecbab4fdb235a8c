#pragma once
// The explore panel's items from the live history (issue #22 item 1): the history the
// window already keeps (the process model's rings, runtime/session_view.h) of each chosen
// signal, up to the data time the build starts at, merged in time order and resampled
// on the grid `fovea explore` uses (instruments/explore/grid.h). `fovea open`'s Explore
// dock builds its items with it when the operator presses Refresh.
// Thread contract: any thread (the rings are read lock-free while the engine writes).

#include <cstdint>
#include <string>
#include <vector>

#include "instruments/explore/item_table.h"
#include "models/expected.h"
#include "runtime/session_view.h"

namespace fovea::runtime::app {

// Errors: a signal the project does not have, or no item yet (no grid time at which
// every chosen signal has had a sample).
models::Expected<instruments::explore::ItemTable, std::string> history_items(
    const runtime::SessionView& session, const std::vector<std::string>& signals,
    std::int64_t period_ns);

}  // namespace fovea::runtime::app
