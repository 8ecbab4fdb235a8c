#include "instruments/instrument.h"

#include <algorithm>
#include <bit>
#include <cmath>

#include <fmt/format.h>
#include <QPaintDevice>
#include <QPainter>

#include "instruments/detail/painters.h"
#include "instruments/detail/sprites.h"
#include "instruments/scale.h"

namespace fovea::instruments {

namespace {

// Running average of the actual-value displays' positions (thesis 7.2.2): time constant
// short enough to follow a real change, long enough to calm an oscillating value.
constexpr double kSmoothingSeconds = 0.4;
// Unacknowledged alarm cues flash at 1 Hz (ISA-101 / ISA-18.2 practice).
constexpr std::int64_t kFlashHalfPeriodNs = 500'000'000;

bool flash_on(std::int64_t now_ns) {
    return ((now_ns / kFlashHalfPeriodNs) & 1) == 0;
}

struct Hasher {
    std::uint64_t h = 1469598103934665603ull;
    void add(std::uint64_t v) {
        for (int i = 0; i < 8; ++i) {
            h ^= (v >> (8 * i)) & 0xff;
            h *= 1099511628211ull;
        }
    }
    void add(double v) { add(std::bit_cast<std::uint64_t>(v)); }
};

std::string range_message(const ValidRange& valid, double value, const Options& o) {
    if (!valid.message.empty()) return valid.message;
    if (value > valid.max)
        return fmt::format("above valid range (max {})",
                           format_value(valid.max, NumberBase::Decimal, o.decimals));
    return fmt::format("below valid range (min {})",
                       format_value(valid.min, NumberBase::Decimal, o.decimals));
}

}  // namespace

Instrument::Instrument(InstrumentSpec spec) : spec_(std::move(spec)) {
    if (!spec_.sources.empty()) {
        lo_ = spec_.sources[0].min;
        hi_ = spec_.sources[0].max;
        for (const SourceSpec& s :
             spec_.sources) {  // one scale over every source (multi-instruments)
            lo_ = std::min(lo_, s.min);
            hi_ = std::max(hi_, s.max);
        }
    }
    if (!(hi_ > lo_)) hi_ = lo_ + 1.0;
    smoothed_.assign(spec_.sources.size(), std::numeric_limits<double>::quiet_NaN());
}

QSizeF Instrument::preferred_size() const {
    return detail::preferred_size(spec_);
}

void Instrument::advance(const FrameInput& in) {
    const double dt = started_ ? static_cast<double>(in.now_ns - last_now_ns_) * 1e-9 : 0.0;
    const double a = dt > 0 ? 1.0 - std::exp(-dt / kSmoothingSeconds) : 0.0;
    smoothed_.resize(in.sources.size(), std::numeric_limits<double>::quiet_NaN());
    for (std::size_t i = 0; i < in.sources.size(); ++i) {
        const double v = in.sources[i].value;
        if (std::isnan(smoothed_[i]) || std::isnan(v))
            smoothed_[i] = v;
        else
            smoothed_[i] += a * (v - smoothed_[i]);
    }
    last_now_ns_ = in.now_ns;
    started_ = true;
    // Valid range: remember when the first usable value left it.
    const double* outside = nullptr;
    for (const SourceInput& s : in.sources)
        if (!s.quality.is_bad() && !std::isnan(s.value) && !spec_.valid.contains(s.value)) {
            outside = &s.value;
            break;
        }
    if (!outside) {
        out_of_range_since_.reset();
        out_of_range_text_.clear();
    } else {
        if (!out_of_range_since_) out_of_range_since_ = in.now_ns;
        out_of_range_text_ = range_message(spec_.valid, *outside, spec_.options);
    }
}

std::optional<RangeWarning> Instrument::range_warning() const {
    if (!out_of_range_since_) return std::nullopt;
    return RangeWarning{out_of_range_text_, *out_of_range_since_};
}

void Instrument::ensure_static(QSizeF size, qreal dpr) {
    const QSize pixels(static_cast<int>(std::ceil(size.width() * dpr)),
                       static_cast<int>(std::ceil(size.height() * dpr)));
    if (!static_.isNull() && pixels == static_size_ && dpr == static_dpr_) return;
    // Opaque (the panel covers every pixel), so RGB32: blitting it is a plain copy.
    static_ = QImage(pixels, QImage::Format_RGB32);
    static_.setDevicePixelRatio(dpr);
    static_size_ = pixels;
    static_dpr_ = dpr;
    composites_.clear();
    QPainter p(&static_);
    render_static(p, QSizeF(pixels.width() / dpr, pixels.height() / dpr));
}

void Instrument::render_static(QPainter& p, QSizeF size) {
    ++static_renders_;
    if (!background_loaded_ && !spec_.options.background.empty()) {
        background_loaded_ = true;
        background_ = QImage(QString::fromStdString(spec_.options.background));
        if (background_.isNull())
            background_error_ = "cannot read background image '" + spec_.options.background + "'";
    }
    p.save();
    p.setRenderHint(QPainter::Antialiasing, false);
    p.setRenderHint(QPainter::TextAntialiasing, true);
    detail::paint_panel(p, size, background_);
    detail::paint_static(p, size, spec_, lo_, hi_);
    p.restore();
}

namespace {

// Kinds whose picture takes only a few distinct states: the whole instrument is kept
// per state and blitted.
bool discrete(Kind k) {
    return k == Kind::Led || k == Kind::Icon || k == Kind::Text;
}
constexpr std::size_t kCompositesKept = 4;

}  // namespace

void Instrument::paint(QPainter& painter, const QRectF& rect, const FrameInput& in) {
    advance(in);
    const detail::UncachedSprites naive(!cache_enabled_);
    const qreal dpr = painter.device() ? painter.device()->devicePixelRatioF() : 1.0;
    // Snap to device pixels so the cached layer is blitted, not resampled.
    const QPointF origin(std::round(rect.left() * dpr) / dpr, std::round(rect.top() * dpr) / dpr);
    const QSizeF size(std::max(8.0, std::round(rect.width() * dpr) / dpr),
                      std::max(8.0, std::round(rect.height() * dpr) / dpr));
    const detail::Collective collective = detail::collect(in.sources, spec_.valid);
    const std::uint64_t key = visual_key(in, collective);
    painted_key_ = key;
    painted_ = true;
    display_rects_.clear();
    if (cache_enabled_ && discrete(spec_.kind)) {
        ensure_static(size, dpr);
        auto it = std::find_if(composites_.begin(), composites_.end(),
                               [&](const auto& c) { return c.first == key; });
        if (it == composites_.end()) {
            if (composites_.size() >= kCompositesKept) composites_.erase(composites_.begin());
            composites_.emplace_back(key, static_.copy());
            it = composites_.end() - 1;
            QPainter p(&it->second);
            paint_dynamic_layer(p, size, in, collective);
        }
        painter.drawImage(origin, it->second);
        return;
    }
    painter.save();
    painter.translate(origin);
    // Nothing leaks onto a neighbour, whatever the size (symbols have a minimum size).
    painter.setClipRect(QRectF(QPointF(0, 0), size), Qt::IntersectClip);
    if (cache_enabled_) {
        ensure_static(size, dpr);
        painter.drawImage(QPointF(0, 0), static_);
    } else {
        render_static(painter, size);
    }
    paint_dynamic_layer(painter, size, in, collective);
    painter.restore();
}

void Instrument::paint_dynamic_layer(QPainter& painter, QSizeF size, const FrameInput& in,
                                     const detail::Collective& collective) {
    const detail::Dynamic d{spec_,
                            lo_,
                            hi_,
                            in.sources,
                            collective,
                            smoothed_,
                            in.now_ns,
                            flash_on(in.now_ns),
                            &display_rects_,
                            cache_enabled_ ? &history_layer_ : nullptr};
    painter.setRenderHint(QPainter::TextAntialiasing, true);
    detail::paint_dynamic(painter, size, d);
    std::string range_text;
    if (out_of_range_since_) {
        const double ago = static_cast<double>(in.now_ns - *out_of_range_since_) * 1e-9;
        range_text = fmt::format("{} ({:.1f} s ago)", out_of_range_text_, ago);
    }
    detail::paint_overlays(painter, size, d, range_text);
}

// What the picture depends on, hashed: two frames with the same key look the same, so
// dirty tracking skips them and discrete kinds reuse their composite.
std::uint64_t Instrument::visual_key(const FrameInput& in, const detail::Collective& c) const {
    Hasher h;
    bool flashing = false;
    for (const SourceInput& s : in.sources) {
        h.add(static_cast<std::uint64_t>(s.quality.severity) |
              static_cast<std::uint64_t>(s.quality.reason) << 8 |
              static_cast<std::uint64_t>(s.alarm) << 16 |
              static_cast<std::uint64_t>(s.unacknowledged) << 24 |
              static_cast<std::uint64_t>(s.value > spec_.valid.max) << 32 |
              static_cast<std::uint64_t>(s.value < spec_.valid.min) << 33);
        flashing = flashing || (s.unacknowledged && s.alarm != models::AlarmPriority::None);
    }
    if (flashing) h.add(static_cast<std::uint64_t>(flash_on(in.now_ns)));
    const Options& o = spec_.options;
    auto add_text = [&](double v, NumberBase base) {
        const std::string t = format_value(v, base, o.decimals, o.digits);
        for (char ch : t) h.add(static_cast<std::uint64_t>(static_cast<unsigned char>(ch)));
    };
    switch (spec_.kind) {
        case Kind::Led: {
            const bool on = o.led == LedMode::Value
                                ? !std::isnan(c.value) && c.value >= o.led_threshold
                                : c.ok();
            h.add(static_cast<std::uint64_t>(on));
            break;
        }
        case Kind::Icon:
        case Kind::Text: {
            std::uint64_t index = o.intervals.size();
            for (std::size_t i = 0; i < o.intervals.size(); ++i)
                if (!std::isnan(c.value) && c.value < o.intervals[i].below) {
                    index = i;
                    break;
                }
            h.add(index);
            break;
        }
        case Kind::Numeric:
            add_text(c.value, o.base);
            break;
        case Kind::Bar:
        case Kind::Gauge:
            // A thousandth of the scale is below a pixel on any sensible size.
            h.add(
                static_cast<std::uint64_t>(std::lround(value_fraction(c.value, lo_, hi_) * 4096)));
            h.add(static_cast<std::uint64_t>(std::isnan(c.value)));
            if (o.actual_value) add_text(c.value, NumberBase::Decimal);
            if (o.history_ns > 0 && o.history_marks > 1)
                h.add(static_cast<std::uint64_t>(
                    detail::history_step_index(in.now_ns, o.history_ns, o.history_marks)));
            break;
        case Kind::MultiBar:
        case Kind::MultiGauge:
            for (const SourceInput& s : in.sources) h.add(s.value);
            break;
        case Kind::Trace: {
            for (const SourceInput& s : in.sources) {
                h.add(s.value);
                h.add(static_cast<std::uint64_t>(s.history.empty() ? 0 : s.history.back().t_ns));
            }
            // The trace scrolls by one pixel per window / width.
            const double width = std::max(1.0, preferred_size().width() - 40.0);
            h.add(static_cast<std::uint64_t>(static_cast<double>(in.now_ns) /
                                             (static_cast<double>(o.history_ns) / width)));
            break;
        }
    }
    // The warning's "s ago" text changes every tenth of a second.
    if (out_of_range_since_)
        h.add(static_cast<std::uint64_t>((in.now_ns - *out_of_range_since_) / 100'000'000));
    return h.h;
}

bool Instrument::needs_repaint(const FrameInput& in) const {
    if (!painted_) return true;
    // Actual-value displays still gliding towards their value.
    if (spec_.kind == Kind::MultiBar || spec_.kind == Kind::MultiGauge) {
        const double tolerance = (hi_ - lo_) * 1e-3;
        for (std::size_t i = 0; i < in.sources.size() && i < smoothed_.size(); ++i)
            if (std::abs(smoothed_[i] - in.sources[i].value) > tolerance) return true;
    }
    // Entering or leaving the valid range changes the warning.
    bool outside = false;
    for (const SourceInput& s : in.sources)
        outside = outside ||
                  (!s.quality.is_bad() && !std::isnan(s.value) && !spec_.valid.contains(s.value));
    if (outside != out_of_range_since_.has_value()) return true;
    return visual_key(in, detail::collect(in.sources, spec_.valid)) != painted_key_;
}

}  // namespace fovea::instruments
