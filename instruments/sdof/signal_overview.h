#pragma once
// The overview of every signal of a process model, one tile per SignalId, blurred by
// the signal's DOI: what the overview dock shows at each display tick and what
// `fovea render --panel sdof` writes (render_overview()).
//
// Inputs per call: the DOI of every signal, indexed by SignalId (a DoiSnapshot's
// `signals`; missing entries, or NaN, count as relevant and are drawn sharp, so a
// short vector never hides a signal), the data time at the sparklines' right edge,
// and for animation the display time (a monotonic GUI clock, see depth_of_field.h).
// History windows are copied out of the model incrementally: each update reads only
// the samples that arrived since the last one (a data time that goes backwards, as
// after a replay seek, rereads everything).
// Thread contract: one thread (the GUI thread, or a headless render's) owns an
// instance; it reads the model through its lock-free const members, so the engine
// thread may keep appending. A QGuiApplication must exist (fonts).

#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <vector>

#include <QImage>
#include <QPoint>
#include <QRect>
#include <QSize>

#include "instruments/sdof/depth_of_field.h"
#include "instruments/sdof/overview.h"
#include "instruments/sdof/settings.h"
#include "models/process_model.h"

namespace fovea::instruments::sdof {

class SignalOverview {
  public:
    SignalOverview(const models::ProcessModel& model, const models::display::SdofSettings& settings,
                   const Calibration& calibration = {});

    // Reads `model` from the next update on (every window read afresh): a replay's new
    // session behind the same window.
    void set_model(const models::ProcessModel& model);
    // Both take effect at the next update, blur changes animated.
    void set_settings(const models::display::SdofSettings& settings);
    void set_calibration(const Calibration& calibration);
    const models::display::SdofSettings& settings() const { return settings_; }
    // Changed tiles painted per live tick at most (OverviewOptions::repaint_budget):
    // focus first, context catches up over the next ticks. 0: all, every tick.
    void set_repaint_per_tick(std::size_t tiles) { repaint_per_tick_ = tiles; }
    const Calibration& calibration() const { return calibration_; }

    // The operator did something (pointer, keys): restarts auto-focus's idle time.
    void note_activity(std::int64_t display_now_ns) { dof_.note_activity(display_now_ns); }

    // One display tick, animated (transition, auto-focus). An empty size renders
    // nothing and returns a null image; the blur animation still advances.
    QImage update(std::span<const float> doi, std::int64_t data_now_ns, std::int64_t display_now_ns,
                  QSize size);
    // A still picture: b = blur(DOI) adapted to the calibration, no animation, no
    // auto-focus (the headless render).
    QImage render_still(std::span<const float> doi, std::int64_t data_now_ns, QSize size);

    // True while some tile's blur is still moving: keep calling update().
    bool animating() const { return settings_.enabled && dof_.animating(); }
    bool auto_focused() const { return settings_.enabled && dof_.auto_focused(); }
    // Of the last render; index = SignalId.
    const std::vector<QRect>& tile_rects() const { return renderer_->tile_rects(); }
    std::optional<models::SignalId> signal_at(QPoint p) const;
    std::span<const float> blur() const { return blur_; }
    const CompositeStats& last_stats() const { return renderer_->last_stats(); }
    std::size_t tiles_painted() const { return renderer_->tiles_painted(); }
    std::size_t tiles_deferred() const { return renderer_->tiles_deferred(); }
    bool reused_frame() const { return renderer_->reused_frame(); }

  private:
    struct Window {
        std::vector<models::Sample> samples;  // sorted by time
        std::size_t begin = 0;                // samples before it fell out of the window
        std::uint64_t next_index = 0;         // ring index of the first sample not read
        std::uint64_t merges = 0;             // the ring's merges() when it was read
    };
    void read_model(std::int64_t data_now_ns);
    void make_tiles(std::span<const float> doi);
    OverviewOptions options(std::int64_t data_now_ns, QSize size) const;

    const models::ProcessModel* model_;
    models::display::SdofSettings settings_;
    std::size_t repaint_per_tick_ = 32;
    Calibration calibration_;
    DepthOfField dof_;
    std::unique_ptr<OverviewRenderer> renderer_;  // remade when threads or passes change
    std::vector<Window> windows_;                 // by SignalId
    std::vector<models::Sample> fresh_;
    std::optional<std::int64_t> read_until_ns_;  // data time the windows are complete to
    std::int64_t read_window_ns_ = 0;
    std::vector<SignalTile> tiles_;
    std::vector<float> relevance_;
    std::vector<float> blur_;
};

// `fovea render --panel sdof`: the overview of `model` at data time `data_now_ns`, as
// a still picture of `size` pixels (Format_RGBA8888_Premultiplied).
QImage render_overview(const models::ProcessModel& model, std::span<const float> doi,
                       std::int64_t data_now_ns, QSize size,
                       const models::display::SdofSettings& settings,
                       const Calibration& calibration = {});

}  // namespace fovea::instruments::sdof
