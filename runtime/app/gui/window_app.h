#pragma once
// Opening a project in the window: the Qt application, the session and the main
// window (window_setup.h), run until the window closes.

#include <memory>
#include <string>

#include "runtime/project_comments.h"

class QApplication;

namespace fovea::runtime {
class Session;
}

namespace fovea::runtime::app::gui {

// True when a window can be shown ($DISPLAY, $WAYLAND_DISPLAY or an explicit
// QT_QPA_PLATFORM such as offscreen).
bool display_available();

// The Qt application Fovea's windows and headless renders run in: its names (where
// the settings live), Fusion style, the control-room palette and font. On a machine
// without XDG_RUNTIME_DIR (CI, a server) it first makes a private runtime directory,
// as Qt would fall back to, so that Qt does not warn at every start. `argc` must
// outlive the application.
std::unique_ptr<QApplication> make_application(int& argc, char** argv);

// Loads the project, starts its session and shows the window; returns the exit code.
int open_window(const std::string& project_path, int argc, char** argv);
// Starts `session` (created, not started) and shows the window on it; `comments` are
// what File > Save project as... writes with the project. Returns the exit code.
int open_window(std::unique_ptr<runtime::Session> session, runtime::ProjectComments comments,
                int argc, char** argv);

}  // namespace fovea::runtime::app::gui
