#include "runtime/app/gui/window_app.h"

#include <sys/stat.h>
#include <unistd.h>

#include <QApplication>
#include <QElapsedTimer>
#include <QFont>
#include <QSettings>
#include <cerrno>
#include <cstdio>
#include <cstdlib>

#include <fmt/format.h>

#include "instruments/sdof/calibration.h"
#include "instruments/sdof/overview_dock.h"
#include "instruments/sdof/settings.h"
#include "instruments/volume/panel/volume_panel.h"
#include "runtime/app/board/board_view.h"
#include "runtime/app/cli.h"
#include "runtime/app/gui/main_window.h"
#include "runtime/app/gui/palette.h"
#include "runtime/app/volume_project.h"
#include "runtime/project.h"
#include "runtime/session.h"

namespace fovea::runtime::app::gui {

namespace {

// The project's [volume] as a dock whose linked objects follow their signals' DOI
// (at most 10 times a second: a style change re-renders the volume).
bool add_volume_panel(MainWindow& window, runtime::Session& session) {
    const auto& config = session.project().volume;
    if (!config) return true;
    auto setup = setup_volume(*config, 2);
    if (!setup) {
        fmt::print(stderr, "{}\n", setup.error());
        return false;
    }
    auto* panel = new instruments::volume::VolumePanel(
        setup->volume, std::move(setup->focus_context), setup->global);
    window.add_panel(QObject::tr("Volume"), panel, Qt::LeftDockWidgetArea);
    std::vector<std::pair<std::string, models::SignalId>> linked;
    for (const auto& object : config->objects)
        for (const auto& name : object.signals)
            if (auto id = session.registry().find(name)) linked.emplace_back(name, *id);
    auto last = std::make_shared<std::int64_t>(0);
    window.on_tick([panel, linked, last, &session](std::int64_t data_time) {
        if (data_time - *last < 100'000'000 && data_time >= *last) return;
        *last = data_time;
        const auto doi = session.doi().snapshot();
        if (!doi) return;
        for (const auto& [name, id] : linked)
            if (id < doi->signals.size()) panel->set_signal_doi(name, doi->signals[id]);
    });
    return true;
}

// The signal overview: every signal as a sparkline tile, blurred by its DOI (semantic
// depth of field), with the user's blur calibration from the settings.
void add_signal_overview(MainWindow& window, runtime::Session& session) {
    QSettings settings;
    QString problem;
    const instruments::sdof::Calibration calibration =
        instruments::sdof::load_calibration(settings, &problem);
    if (!problem.isEmpty())
        fmt::print(stderr, "fovea: blur calibration in {}: {}\n", settings.fileName().toStdString(),
                   problem.toStdString());
    auto* dock = new instruments::sdof::OverviewDock(session.engine().model(),
                                                     session.project().sdof, calibration);
    window.add_panel(QObject::tr("Signal overview"), dock, Qt::RightDockWidgetArea);
    QObject::connect(dock, &instruments::sdof::OverviewDock::calibrationChanged, dock, [dock] {
        QSettings store;
        instruments::sdof::save_calibration(store, dock->calibration());
    });
    auto clock = std::make_shared<QElapsedTimer>();
    clock->start();
    window.on_tick([dock, clock, &session](std::int64_t data_time) {
        const auto doi = session.doi().snapshot();
        const std::span<const float> signals =
            doi ? std::span<const float>(doi->signals) : std::span<const float>();
        dock->tick(signals, data_time, clock->nsecsElapsed());
    });
}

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

std::unique_ptr<MainWindow> make_main_window(runtime::Session& session) {
    auto content = board::build_board_content(session.project(), session.registry());
    if (!content) {
        fmt::print(stderr, "{}", content.error().str());
        return nullptr;
    }
    auto* view =
        new board::BoardView(session.project(), std::move(*content),
                             {&session.engine().model(), &session.alarms(), &session.doi()});
    auto window = std::make_unique<MainWindow>(session, view);
    if (!add_volume_panel(*window, session)) return nullptr;
    add_signal_overview(*window, session);
    return window;
}

int open_window(const std::string& project_path, int argc, char** argv) {
    auto created = runtime::Session::open(project_path, {});
    if (!created) {
        fmt::print(stderr, "{}", created.error().str());
        return kInputError;
    }
    runtime::Session& session = **created;

    const auto app = make_application(argc, argv);
    auto window = make_main_window(session);
    if (!window) return kInputError;
    window->show();
    session.start();
    const int code = app->exec();
    session.stop();
    return code;
}

}  // namespace fovea::runtime::app::gui
