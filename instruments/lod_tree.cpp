#include "instruments/lod_tree.h"

#include <algorithm>

#include <QPainter>

namespace fovea::instruments {

LodTree::LodTree(GroupSpec spec) : spec_(std::move(spec)) {
    std::vector<Level> levels =
        spec_.levels.empty() ? models::display::default_levels(spec_.sources.size()) : spec_.levels;
    for (const Level& l : levels) {
        LevelInstruments li{l, {}};
        auto spec_of = [&](std::string caption, std::vector<SourceSpec> sources) {
            return InstrumentSpec{l.kind, std::move(caption), std::move(sources), spec_.valid,
                                  l.options};
        };
        if (l.per_source) {
            for (const SourceSpec& s : spec_.sources)
                li.instruments.emplace_back(spec_of(s.label, {s}));
        } else {
            li.instruments.emplace_back(spec_of(spec_.caption, spec_.sources));
        }
        levels_.push_back(std::move(li));
    }
}

QSizeF LodTree::preferred_size(std::size_t level) const {
    const auto& inst = levels_.at(level).instruments;
    QSizeF total(0, 0);
    for (const Instrument& i : inst) {
        const QSizeF s = i.preferred_size();
        total.setWidth(total.width() + s.width());
        total.setHeight(std::max(total.height(), s.height()));
    }
    if (inst.size() > 1)
        total.setWidth(total.width() + kGap * static_cast<double>(inst.size() - 1));
    return total;
}

double LodTree::area(std::size_t level) const {
    const QSizeF s = preferred_size(level);
    return s.width() * s.height();
}

std::vector<QSizeF> LodTree::preferred_sizes() const {
    std::vector<QSizeF> out;
    for (std::size_t i = 0; i < levels_.size(); ++i) out.push_back(preferred_size(i));
    return out;
}

void LodTree::paint(QPainter& painter, const QRectF& rect, const FrameInput& in,
                    std::size_t level) {
    auto& li = levels_.at(level);
    if (!li.level.per_source) {
        li.instruments.front().paint(painter, rect, in);
        return;
    }
    // One instrument per source side by side, widths in proportion to their preferred widths.
    const std::size_t n = li.instruments.size();
    const QSizeF want = preferred_size(level);
    const double gaps = kGap * static_cast<double>(n > 0 ? n - 1 : 0);
    const double scale = std::max(0.0, rect.width() - gaps) / std::max(1.0, want.width() - gaps);
    double x = rect.left();
    for (std::size_t i = 0; i < n; ++i) {
        const double w = li.instruments[i].preferred_size().width() * scale;
        const FrameInput one{in.now_ns, i < in.sources.size() ? in.sources.subspan(i, 1)
                                                              : std::span<const SourceInput>{}};
        li.instruments[i].paint(painter, QRectF(x, rect.top(), w, rect.height()), one);
        x += w + kGap;
    }
}

QSizeF LodTree::transition_size(QSizeF from, QSizeF to, double t) {
    const double s = std::clamp(t, 0.0, 1.0);
    const double e = s * s * (3 - 2 * s);
    return {from.width() + (to.width() - from.width()) * e,
            from.height() + (to.height() - from.height()) * e};
}

void LodTree::paint_transition(QPainter& painter, const QRectF& rect, const FrameInput& in,
                               std::size_t from, std::size_t to, double t) {
    const double s = std::clamp(t, 0.0, 1.0);
    const double e = s * s * (3 - 2 * s);
    auto draw = [&](std::size_t level, double opacity) {
        if (opacity <= 0.0) return;
        const QSizeF want = preferred_size(level);
        const double k = std::min(rect.width() / want.width(), rect.height() / want.height());
        painter.save();
        painter.setOpacity(painter.opacity() * opacity);
        painter.translate(rect.center().x() - want.width() * k / 2,
                          rect.center().y() - want.height() * k / 2);
        painter.scale(k, k);
        paint(painter, QRectF(QPointF(0, 0), want), in, level);
        painter.restore();
    };
    draw(from, 1.0 - e);
    draw(to, e);
}

bool LodTree::needs_repaint(const FrameInput& in, std::size_t level) const {
    const auto& li = levels_.at(level);
    if (!li.level.per_source) return li.instruments.front().needs_repaint(in);
    for (std::size_t i = 0; i < li.instruments.size(); ++i) {
        const FrameInput one{in.now_ns, i < in.sources.size() ? in.sources.subspan(i, 1)
                                                              : std::span<const SourceInput>{}};
        if (li.instruments[i].needs_repaint(one)) return true;
    }
    return false;
}

std::vector<RangeWarning> LodTree::range_warnings(std::size_t level) const {
    std::vector<RangeWarning> out;
    for (const Instrument& i : levels_.at(level).instruments)
        if (auto w = i.range_warning()) out.push_back(*w);
    return out;
}

}  // namespace fovea::instruments
