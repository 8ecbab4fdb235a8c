#pragma once
// A board following the project's groups after an edit that adds, removes or merges
// groups (edit mode, issue #20 item 5): the touched groups, by name, are taken off the
// board and put back where the board's view now lists them (every group for a project
// without views), built from the edited project; the board's other groups, the session,
// its data and its alarms stay as they are.
// Thread contract: GUI thread only.

#include <span>
#include <string>

#include "models/signal_registry.h"
#include "runtime/app/board/board_view.h"
#include "runtime/project.h"

namespace fovea::runtime::app::board {

// `board` shows `project`'s groups named in `touched` as its view lists them now.
void follow_groups(BoardView& board, const runtime::Project& project,
                   const models::SignalRegistry& registry, std::span<const std::string> touched);

}  // namespace fovea::runtime::app::board
