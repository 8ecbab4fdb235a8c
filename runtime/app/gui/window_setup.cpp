#include "runtime/app/gui/window_setup.h"

#include <QElapsedTimer>
#include <QSettings>
#include <cstdio>
#include <utility>
#include <vector>

#include <fmt/format.h>

#include "instruments/sdof/calibration.h"
#include "instruments/sdof/overview_dock.h"
#include "instruments/sdof/settings.h"
#include "instruments/volume/panel/volume_panel.h"
#include "runtime/app/board/board_view.h"
#include "runtime/app/gui/main_window.h"
#include "runtime/app/volume_project.h"
#include "runtime/view_boards.h"

namespace fovea::runtime::app::gui {

namespace {

// The project's [volume] as a dock whose linked objects follow their signals' DOI
// (at most 10 times a second: a style change re-renders the volume).
bool add_volume_panel(MainWindow& window) {
    const runtime::SessionView& session = window.session();
    const auto& config = session.project().volume;
    if (!config) return true;
    auto setup = setup_volume(*config, 2);
    if (!setup) {
        fmt::print(stderr, "{}\n", setup.error().str());
        return false;
    }
    auto* panel = new instruments::volume::VolumePanel(
        setup->volume, std::move(setup->focus_context), setup->global);
    window.add_panel(QObject::tr("Volume"), panel, Qt::LeftDockWidgetArea);
    auto last = std::make_shared<std::int64_t>(0);
    window.on_tick([panel, last, &window](std::int64_t data_time) {
        if (data_time - *last < 100'000'000 && data_time >= *last) return;
        *last = data_time;
        const auto doi = window.session().doi_snapshot();
        if (!doi) return;
        const models::SignalRegistry& registry = window.session().registry();
        panel->set_signal_doi([&](std::string_view name) -> std::optional<float> {
            const auto id = registry.find(std::string(name));
            if (!id || *id >= doi->signals.size()) return std::nullopt;
            return doi->signals[*id];
        });
    });
    return true;
}

// The signal overview: every signal as a sparkline tile, blurred by its DOI (semantic
// depth of field), with the user's blur calibration from the settings; the board's
// context blur uses the same calibration (it describes the display, not the panel), on
// every view's board.
void add_signal_overview(MainWindow& window) {
    const runtime::SessionView& session = window.session();
    QSettings settings;
    QString problem;
    const instruments::sdof::Calibration calibration =
        instruments::sdof::load_calibration(settings, &problem);
    if (!problem.isEmpty())
        fmt::print(stderr, "fovea: blur calibration in {}: {}\n", settings.fileName().toStdString(),
                   problem.toStdString());
    auto* dock =
        new instruments::sdof::OverviewDock(session.model(), session.project().sdof, calibration);
    window.add_panel(QObject::tr("Signal overview"), dock, Qt::RightDockWidgetArea);
    for (auto* board : window.boards()) board->set_blur_calibration(calibration);
    QObject::connect(dock, &instruments::sdof::OverviewDock::calibrationChanged, &window,
                     [dock, &window] {
                         QSettings store;
                         instruments::sdof::save_calibration(store, dock->calibration());
                         for (auto* board : window.boards())
                             board->set_blur_calibration(dock->calibration());
                     });
    QObject::connect(&window, &MainWindow::session_replaced, dock,
                     [dock, &window] { dock->set_model(window.session().model()); });
    auto clock = std::make_shared<QElapsedTimer>();
    clock->start();
    window.on_tick([dock, clock, &window](std::int64_t data_time) {
        const auto doi = window.session().doi_snapshot();
        const std::span<const float> signals =
            doi ? std::span<const float>(doi->signals) : std::span<const float>();
        dock->tick(signals, data_time, clock->nsecsElapsed());
    });
}

}  // namespace

std::unique_ptr<MainWindow> make_main_window(runtime::SessionView& session) {
    std::vector<board::BoardView*> boards;
    for (const auto& view : runtime::view_boards(session.project())) {
        auto content = board::build_board_content(session.project(), view, session.registry());
        if (!content) {
            fmt::print(stderr, "{}", content.error().str());
            for (auto* board : boards) delete board;
            return nullptr;
        }
        boards.push_back(new board::BoardView(session, std::move(*content)));
    }
    auto window = std::make_unique<MainWindow>(session, boards);
    if (!add_volume_panel(*window)) return nullptr;
    add_signal_overview(*window);
    return window;
}

}  // namespace fovea::runtime::app::gui
