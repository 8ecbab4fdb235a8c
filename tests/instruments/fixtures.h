#pragma once
// Builders for instrument specs and per-frame inputs used by the instrument tests.

#include <cmath>
#include <functional>
#include <string>
#include <vector>

#include "instruments/frame.h"
#include "instruments/instrument.h"
#include "instruments/spec.h"
#include "tests/instruments/golden.h"

namespace fovea::instruments::test {

inline constexpr std::int64_t kNow = 100'000'000'000;  // 100 s of data time
inline constexpr std::int64_t kSecond = 1'000'000'000;

inline SourceSpec source(std::string label, std::string unit = "°C", double min = 0,
                         double max = 100) {
    return {std::move(label), std::move(unit), min, max};
}

inline InstrumentSpec spec(Kind kind, std::string caption, std::vector<SourceSpec> sources,
                           Options options = {}) {
    InstrumentSpec s;
    s.kind = kind;
    s.caption = std::move(caption);
    s.sources = std::move(sources);
    s.options = std::move(options);
    return s;
}

inline Options no_history() {
    Options o;
    o.history_ns = 0;
    return o;
}

// Samples every 100 ms over the 12 s before `now`, value f(seconds before now).
inline std::vector<models::Sample> history_of(const std::function<double(double)>& f,
                                              std::int64_t now = kNow) {
    std::vector<models::Sample> out;
    for (int j = 120; j >= 0; --j) {
        const double ago = j * 0.1;
        out.push_back({now - static_cast<std::int64_t>(j) * (kSecond / 10), f(ago), 0, {}});
    }
    return out;
}

// The inputs of one frame; owns what the spans point to.
struct Inputs {
    std::vector<SourceInput> sources;
    std::vector<std::vector<models::Sample>> histories;
    std::int64_t now = kNow;

    Inputs& add(double value, models::Quality q = {},
                models::AlarmPriority alarm = models::AlarmPriority::None,
                bool unacknowledged = false) {
        sources.push_back({value, q, alarm, unacknowledged, {}});
        histories.emplace_back();
        return *this;
    }
    Inputs& with_history(std::vector<models::Sample> h) {
        histories.back() = std::move(h);
        return *this;
    }
    FrameInput frame() {
        for (std::size_t i = 0; i < sources.size(); ++i) sources[i].history = histories[i];
        return {now, sources};
    }
};

// Renders an instrument at its preferred size (or `size`) with a 4 px margin.
inline QImage draw(Instrument& inst, Inputs& in, double dpr = 1.0, QSizeF size = {}) {
    if (size.isEmpty()) size = inst.preferred_size();
    const FrameInput f = in.frame();
    return render(static_cast<int>(size.width()) + 8, static_cast<int>(size.height()) + 8, dpr,
                  [&](QPainter& p) { inst.paint(p, QRectF(QPointF(4, 4), size), f); });
}

}  // namespace fovea::instruments::test
