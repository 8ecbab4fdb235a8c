#include "instruments/sdof/overview_dock.h"

#include <QContextMenuEvent>
#include <QMenu>
#include <QVBoxLayout>

#include "instruments/sdof/calibration.h"
#include "instruments/sdof/overview_panel.h"

namespace fovea::instruments::sdof {

OverviewDock::OverviewDock(const models::ProcessModel& model,
                           const models::display::SdofSettings& settings,
                           const Calibration& calibration, QWidget* parent)
    : QWidget(parent), overview_(model, settings, calibration), panel_(new OverviewPanel(this)) {
    setObjectName("sdof_overview");
    auto* layout = new QVBoxLayout(this);
    layout->setContentsMargins(0, 0, 0, 0);
    layout->addWidget(panel_);
    // Tile index is SignalId: the overview has one tile per signal, in id order.
    connect(panel_, &OverviewPanel::tileHovered, this, &OverviewDock::signalHovered);
    connect(panel_, &OverviewPanel::tileClicked, this, &OverviewDock::signalClicked);
    connect(panel_, &OverviewPanel::activity, this, [this] { activity_ = true; });
}

void OverviewDock::tick(std::span<const float> doi, std::int64_t data_now_ns,
                        std::int64_t display_now_ns) {
    if (activity_) {
        overview_.note_activity(display_now_ns);
        activity_ = false;
    }
    const QSize size = isVisible() ? panel_->size() : QSize();
    QImage image = overview_.update(doi, data_now_ns, display_now_ns, size);
    if (!image.isNull()) panel_->set_image(std::move(image), overview_.tile_rects());
}

void OverviewDock::calibrate() {
    CalibrationDialog dialog(overview_.calibration(), this);
    if (dialog.exec() != QDialog::Accepted) return;
    overview_.set_calibration(dialog.calibration());
    Q_EMIT calibrationChanged();
}

void OverviewDock::contextMenuEvent(QContextMenuEvent* event) {
    activity_ = true;
    QMenu menu(this);
    menu.addAction(tr("Calibrate blur..."), this, &OverviewDock::calibrate);
    menu.exec(event->globalPos());
}

}  // namespace fovea::instruments::sdof
