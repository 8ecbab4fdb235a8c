#pragma once
// One virtual instrument (thesis chapter 7): a kind from instruments/spec.h drawn with
// QPainter into any paint device. The static layer (panel, background image, caption,
// scale, ticks, labels) is rendered once per size and device pixel ratio into an image
// and reused; each frame draws only the dynamic part (values, history marks, needles,
// actual-value displays, alarm, quality and valid-range cues) over it.
//
// Thread contract: GUI thread only (owns a QImage cache and per-frame state). The
// FrameInput spans must stay valid during the call that receives them.

#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <QImage>
#include <QRectF>
#include <QSizeF>

#include "instruments/detail/layer_cache.h"
#include "instruments/frame.h"
#include "instruments/spec.h"

class QPainter;

namespace fovea::instruments {

namespace detail {
struct Collective;
}

// The value has left the valid range (thesis 7.4): what to tell the operator and since
// when (data time of the first frame outside).
struct RangeWarning {
    std::string message;
    std::int64_t since_ns = 0;
};

class Instrument {
  public:
    explicit Instrument(InstrumentSpec spec);

    const InstrumentSpec& spec() const { return spec_; }

    // Logical pixels the kind wants at DOI 1; it draws legibly into any rect down to
    // about half of it (text scales with the rect).
    QSizeF preferred_size() const;

    // Advances the running averages of the actual-value displays and the valid-range
    // clock to in.now_ns, then draws into `rect` (logical coordinates of the painter).
    void paint(QPainter& painter, const QRectF& rect, const FrameInput& in);

    // Whether paint(in) would draw anything different from the last paint: the board
    // repaints only the dirty rectangles of instruments for which this is true.
    bool needs_repaint(const FrameInput& in) const;

    std::optional<RangeWarning> range_warning() const;

    // Off: every paint redraws the static layer (the naive baseline of the benchmark).
    void set_static_cache(bool enabled) { cache_enabled_ = enabled; }
    // How often the static layer has been rendered (cache misses), for tests.
    std::size_t static_renders() const { return static_renders_; }
    // Non-empty when the background image could not be read (drawn without it).
    const std::string& background_error() const { return background_error_; }

    // Where the actual-value displays of a multi-instrument were last drawn (local
    // coordinates), for tests of overlap avoidance.
    const std::vector<QRectF>& value_display_rects() const { return display_rects_; }

  private:
    void advance(const FrameInput& in);
    void ensure_static(QSizeF size, qreal dpr);
    void render_static(QPainter& p, QSizeF size);
    void paint_dynamic_layer(QPainter& p, QSizeF size, const FrameInput& in,
                             const detail::Collective& c);
    std::uint64_t visual_key(const FrameInput& in, const detail::Collective& c) const;

    InstrumentSpec spec_;
    double lo_ = 0.0, hi_ = 100.0;  // common scale range
    // Static layer cache.
    bool cache_enabled_ = true;
    QImage static_;
    QSize static_size_;
    qreal static_dpr_ = 0.0;
    std::size_t static_renders_ = 0;
    std::vector<std::pair<std::uint64_t, QImage>>
        composites_;                    // led, icon, text: whole pictures per state
    detail::LayerCache history_layer_;  // bar and gauge history marks
    QImage background_;
    bool background_loaded_ = false;
    std::string background_error_;
    // Per-frame state, advanced by paint().
    std::vector<double> smoothed_;  // running average per source (actual-value display position)
    std::int64_t last_now_ns_ = 0;
    bool started_ = false;
    std::optional<std::int64_t> out_of_range_since_;
    std::string out_of_range_text_;
    std::uint64_t painted_key_ = 0;
    bool painted_ = false;
    std::vector<QRectF> display_rects_;
};

}  // namespace fovea::instruments
