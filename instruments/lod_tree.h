#pragma once
// A group's level-of-detail tree (thesis 7.2.3, figure 7.5): the same signals drawn by
// instruments of growing size and information, e.g. four redundant sensors as an LED
// (collective ok / not ok) -> a numeric (their mean) -> a multi-bar (all four) -> four
// single bars. Each level reports the area it wants; which level to draw is an input
// (the layouts module picks it from the areas and the degree of interest), and a
// change of level can be animated by cross-fading the two levels while the caller
// interpolates the rectangle (transition_size()).
//
// Thread contract: GUI thread only, like Instrument.

#include <cstddef>
#include <vector>

#include <QRectF>
#include <QSizeF>

#include "instruments/instrument.h"

class QPainter;

namespace fovea::instruments {

class LodTree {
  public:
    // An empty `levels` list gets default_levels(spec.sources.size()).
    explicit LodTree(GroupSpec spec);

    std::size_t level_count() const { return levels_.size(); }
    const Level& level(std::size_t i) const { return levels_[i].level; }

    // Logical pixels each level wants, coarse to fine; areas grow with the level.
    QSizeF preferred_size(std::size_t level) const;
    double area(std::size_t level) const;
    std::vector<QSizeF> preferred_sizes() const;

    // Draws one level into rect. `in` holds every source of the group in spec order.
    void paint(QPainter& painter, const QRectF& rect, const FrameInput& in, std::size_t level);

    // Draws the change from level `from` to `to` at t in [0, 1]: each level at its own
    // preferred size, fitted into rect (aspect kept, centred), `from` fading out as
    // `to` fades in (smoothstep in t). The application runs t from 0 to 1 in at most
    // 300 ms and grows rect with transition_size().
    void paint_transition(QPainter& painter, const QRectF& rect, const FrameInput& in,
                          std::size_t from, std::size_t to, double t);
    static QSizeF transition_size(QSizeF from, QSizeF to, double t);

    bool needs_repaint(const FrameInput& in, std::size_t level) const;
    // Valid-range warnings of the instruments of one level (for an alarm or message list).
    std::vector<RangeWarning> range_warnings(std::size_t level) const;

    // The instruments of one level (one, or one per source for "bars", "gauges", ...).
    std::vector<Instrument>& instruments(std::size_t level) { return levels_[level].instruments; }

  private:
    struct LevelInstruments {
        Level level;
        std::vector<Instrument> instruments;
    };
    static constexpr double kGap = 6.0;  // between the instruments of a per-source level

    GroupSpec spec_;
    std::vector<LevelInstruments> levels_;
};

}  // namespace fovea::instruments
