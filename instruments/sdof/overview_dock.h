#pragma once
// The SDOF overview as a dock's widget: every signal of a process model as a sparkline
// tile, blurred by its DOI. The application calls tick() on its display tick with the
// DOI per SignalId and the data and display times; the dock reads what is new in the
// model, animates the blur and repaints (paint itself only blits). It reports the
// signal under the pointer (for the DOI's pointer focus) and clicks, notes operator
// activity for auto-focus itself, and offers "Calibrate blur..." in its context menu
// (the result is announced by calibrationChanged(); store it with save_calibration()).
// GUI thread only; the model must outlive the dock (or its replacement by set_model()).

#include <cstdint>
#include <span>

#include <QWidget>

#include "instruments/sdof/signal_overview.h"

namespace fovea::instruments::sdof {

class OverviewPanel;

class OverviewDock : public QWidget {
    Q_OBJECT
  public:
    OverviewDock(const models::ProcessModel& model, const models::display::SdofSettings& settings,
                 const Calibration& calibration = {}, QWidget* parent = nullptr);

    // One display tick: `doi[id]` is signal id's DOI (missing entries are sharp).
    // Renders at the panel's size; does nothing while the dock is hidden.
    void tick(std::span<const float> doi, std::int64_t data_now_ns, std::int64_t display_now_ns);

    // Another model to show (the model must outlive the dock, or the next call).
    void set_model(const models::ProcessModel& model) { overview_.set_model(model); }
    void set_settings(const models::display::SdofSettings& settings) {
        overview_.set_settings(settings);
    }
    void set_calibration(const Calibration& calibration) { overview_.set_calibration(calibration); }
    Calibration calibration() const { return overview_.calibration(); }
    // True while a blur is moving: keep ticking even when no data arrives.
    bool animating() const { return overview_.animating(); }

    SignalOverview& overview() { return overview_; }
    OverviewPanel* panel() const { return panel_; }

  public Q_SLOTS:
    // Opens the calibration dialog (modal); on OK applies it and emits calibrationChanged().
    void calibrate();

  Q_SIGNALS:
    void signalHovered(int id);  // a SignalId, or -1 when the pointer leaves every tile
    void signalClicked(int id);
    void calibrationChanged();

  protected:
    void contextMenuEvent(QContextMenuEvent* event) override;

  private:
    SignalOverview overview_;
    OverviewPanel* panel_ = nullptr;
    bool activity_ = false;  // noted at the next tick, which brings the display time
};

}  // namespace fovea::instruments::sdof
