#include "runtime/app/gui/window_app.h"

#include <sys/stat.h>
#include <unistd.h>

#include <QApplication>
#include <QFont>
#include <cerrno>
#include <cstdio>
#include <cstdlib>

#include <fmt/format.h>

#include "runtime/app/cli.h"
#include "runtime/app/gui/explore_dock.h"
#include "runtime/app/gui/main_window.h"
#include "runtime/app/gui/palette.h"
#include "runtime/app/gui/window_setup.h"
#include "runtime/project.h"
#include "runtime/session.h"

namespace fovea::runtime::app::gui {

namespace {

void ensure_runtime_dir() {
    if (std::getenv("XDG_RUNTIME_DIR")) return;
    const std::string dir = "/tmp/fovea-runtime-" + std::to_string(::getuid());
    if (::mkdir(dir.c_str(), 0700) != 0 && errno != EEXIST) return;
    struct stat st {};
    if (::stat(dir.c_str(), &st) != 0 || st.st_uid != ::getuid() || (st.st_mode & 0777) != 0700)
        return;  // not ours: leave it to Qt
    setenv("XDG_RUNTIME_DIR", dir.c_str(), 1);
}

}  // namespace

std::unique_ptr<QApplication> make_application(int& argc, char** argv) {
    ensure_runtime_dir();
    QApplication::setApplicationName("fovea");
    QApplication::setOrganizationName("Fovea");
    auto app = std::make_unique<QApplication>(argc, argv);
    app->setStyle("Fusion");
    app->setPalette(control_room_palette());
    app->setFont(QFont("DejaVu Sans", 10));
    return app;
}

bool display_available() {
    return std::getenv("DISPLAY") || std::getenv("WAYLAND_DISPLAY") ||
           std::getenv("QT_QPA_PLATFORM");
}

int open_window(const std::string& project_path, int argc, char** argv) {
    auto created = runtime::Session::open(project_path, {});
    if (!created) {
        fmt::print(stderr, "{}", created.error().str());
        return kInputError;
    }
    return open_window(std::move(*created), {}, argc, argv);
}

int open_window(std::unique_ptr<runtime::Session> opened, runtime::ProjectComments comments,
                int argc, char** argv) {
    runtime::Session& session = *opened;
    const auto app = make_application(argc, argv);
    auto window = make_main_window(session);
    if (!window) return kInputError;
    window->set_project_comments(std::move(comments));
    add_history_explore_dock(*window);
    window->show();
    session.start();
    const int code = app->exec();
    session.stop();
    return code;
}

}  // namespace fovea::runtime::app::gui
