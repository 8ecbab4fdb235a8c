#pragma once
// The main window made for a session: the board, the docks and the panels (the volume
// and its objects linked to signals, the signal overview), all reading the session
// through its SessionView.
// Thread contract: GUI thread; needs a QApplication.

#include <memory>

#include "runtime/session_view.h"

namespace fovea::runtime::app::gui {

class MainWindow;

// The complete window for `session`, not shown yet; nullptr after printing the errors
// when the project's model or volume cannot be read.
std::unique_ptr<MainWindow> make_main_window(runtime::SessionView& session);

}  // namespace fovea::runtime::app::gui
