// What the window remembers between runs, per project file (QSettings): its geometry,
// its docks, and each view's camera.
#include <QCryptographicHash>
#include <QDockWidget>
#include <QSettings>
#include <filesystem>

#include "runtime/app/board/board_view.h"
#include "runtime/app/gui/main_window.h"

namespace fovea::runtime::app::gui {

QString MainWindow::settings_group() const {
    // One group per project file, keyed by its absolute path.
    const QByteArray path =
        QString::fromStdString(std::filesystem::absolute(session_->project().file).string())
            .toUtf8();
    return QStringLiteral("projects/") +
           QString::fromLatin1(
               QCryptographicHash::hash(path, QCryptographicHash::Sha1).toHex().left(16));
}

void MainWindow::restore_settings() {
    QSettings settings;
    settings.beginGroup(settings_group());
    restoreGeometry(settings.value("geometry").toByteArray());
    if (!restoreState(settings.value("state").toByteArray())) {
        // First open: the board gets most of the width. On the right the signal browser
        // gets three fifths of the height: Qt would share it by size hints, and the
        // overview's large one left the browser four rows of 41 signals at 1600x900.
        QList<QDockWidget*> docks, right;
        QList<int> widths, heights;
        for (auto* d : findChildren<QDockWidget*>()) {
            if (d->isHidden()) continue;
            docks.append(d), widths.append(440);
            if (dockWidgetArea(d) == Qt::RightDockWidgetArea) right.append(d);
        }
        resizeDocks(docks, widths, Qt::Horizontal);
        if (right.size() > 1 && right.contains(signals_dock_)) {
            const int others = static_cast<int>(right.size()) - 1;
            for (auto* d : right)
                heights.append(d == signals_dock_ ? height() * 3 / 5 : height() * 2 / 5 / others);
            resizeDocks(right, heights, Qt::Vertical);
        }
    }
    restore_camera(settings);
    settings.endGroup();
}

namespace {
// Each view keeps its own camera: "camera/..." for a project without views.
QString camera_key(const board::BoardView& board, const char* key) {
    const std::string& view = board.content().view;
    return view.empty()
               ? QStringLiteral("camera/%1").arg(key)
               : QStringLiteral("views/%1/camera/%2").arg(QString::fromStdString(view), key);
}
}  // namespace

void MainWindow::save_camera(QSettings& settings) const {
    for (auto* board : boards_) {
        const auto& c = board->camera();
        settings.setValue(camera_key(*board, "azimuth"), c.azimuth_deg);
        settings.setValue(camera_key(*board, "elevation"), c.elevation_deg);
        settings.setValue(camera_key(*board, "distance"), c.distance);
        settings.setValue(camera_key(*board, "target"),
                          QList<QVariant>{c.target.x, c.target.y, c.target.z});
        settings.setValue(camera_key(*board, "orthographic"),
                          c.projection == models::scene::Projection::Orthographic);
    }
}

void MainWindow::restore_camera(const QSettings& settings) {
    for (auto* board : boards_) {
        if (!settings.contains(camera_key(*board, "distance"))) continue;
        auto& c = board->camera();
        c.azimuth_deg = settings.value(camera_key(*board, "azimuth")).toFloat();
        c.elevation_deg = settings.value(camera_key(*board, "elevation")).toFloat();
        c.distance = settings.value(camera_key(*board, "distance")).toFloat();
        const auto target = settings.value(camera_key(*board, "target")).toList();
        if (target.size() == 3)
            c.target = glm::vec3(target[0].toFloat(), target[1].toFloat(), target[2].toFloat());
        c.projection = settings.value(camera_key(*board, "orthographic")).toBool()
                           ? models::scene::Projection::Orthographic
                           : models::scene::Projection::Perspective;
    }
}

void MainWindow::save_settings() {
    QSettings settings;
    settings.beginGroup(settings_group());
    settings.setValue("project", QString::fromStdString(session_->project().file.string()));
    settings.setValue("geometry", saveGeometry());
    settings.setValue("state", control_room_ ? state_before_control_room_ : saveState());
    save_camera(settings);
    settings.endGroup();
}

}  // namespace fovea::runtime::app::gui
