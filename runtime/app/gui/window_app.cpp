#include "runtime/app/gui/window_app.h"

#include <QApplication>
#include <QFont>
#include <cstdio>
#include <cstdlib>

#include <fmt/format.h>

#include "runtime/app/board/board_view.h"
#include "runtime/app/cli.h"
#include "runtime/app/gui/main_window.h"
#include "runtime/app/gui/palette.h"
#include "runtime/project.h"
#include "runtime/session.h"

namespace fovea::app::gui {

bool display_available() {
    return std::getenv("DISPLAY") || std::getenv("WAYLAND_DISPLAY") || std::getenv("QT_QPA_PLATFORM");
}

int open_window(const std::string& project_path, int argc, char** argv) {
    auto project = runtime::load_project(project_path);
    if (!project) {
        fmt::print(stderr, "{}", project.error().str());
        return kInputError;
    }
    auto created = runtime::Session::create(*project, {});
    if (!created) {
        fmt::print(stderr, "{}", created.error().str());
        return kInputError;
    }
    runtime::Session& session = **created;

    QApplication::setApplicationName("fovea");
    QApplication::setOrganizationName("Fovea");
    QApplication app(argc, argv);
    app.setStyle("Fusion");
    app.setPalette(control_room_palette());
    app.setFont(QFont("DejaVu Sans", 10));

    auto content = board::build_board_content(session.project(), session.registry());
    if (!content) {
        fmt::print(stderr, "{}", content.error().str());
        return kInputError;
    }
    auto* view = new board::BoardView(session.project(), std::move(*content),
                                      {&session.engine().model(), &session.alarms(), &session.doi()});
    MainWindow window(session, view);
    window.show();
    session.start();
    const int code = app.exec();
    session.stop();
    return code;
}

}  // namespace fovea::app::gui
