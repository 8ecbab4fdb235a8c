#pragma once
// The ISA-101 look (docs/architecture.md, "Display conventions"): dark-grey context,
// saturated colour only for abnormal states by priority, every colour cue with a shape
// or text twin. One font, set explicitly, so renders are the same on every Debian 12
// machine (fonts-dejavu-core, in the Makefile's DEPS). GUI thread only.

#include <QColor>
#include <QFont>
#include <QFontMetricsF>
#include <QPainter>

#include "instruments/frame.h"

namespace fovea::instruments::style {

inline constexpr const char* kFontFamily = "DejaVu Sans";

// Context (normal operation) greys.
inline const QColor kPanel{0x2a, 0x2c, 0x2f};    // instrument background
inline const QColor kFrame{0x4a, 0x4d, 0x52};    // instrument border
inline const QColor kTrack{0x36, 0x39, 0x3d};    // empty bar track, gauge face ring
inline const QColor kScale{0x8c, 0x90, 0x96};    // ticks and scale line
inline const QColor kText{0xc4, 0xc7, 0xcb};     // captions and labels
inline const QColor kDimText{0x86, 0x8a, 0x90};  // units, secondary text
inline const QColor kValue{0xe6, 0xe8, 0xea};    // current value: bar fill, needle, read-out
inline const QColor kBarFill{0x9a, 0x9e, 0xa4};  // normal bar fill

// Abnormal, by alarm priority (ISA-101: critical and high red, medium amber, low yellow).
QColor alarm_color(models::AlarmPriority p);
// The current value's colour: kValue when normal, the alarm colour otherwise.
QColor value_color(models::AlarmPriority p);
// The priority's symbol, so colour is never alone: diamond "1" critical, square "2" high,
// triangle "3" medium, circle "4" low; filled (solid) while unacknowledged. The one
// code of the board, the alarm banner and the alarm list.
void paint_alarm_symbol(QPainter& p, QPointF centre, double size, models::AlarmPriority priority,
                        bool solid);
inline const QColor kWarning{0xe6, 0xd2, 0x00};  // valid-range warning sign (yellow)

// Distinct, non-alarm colours for the sources of multi-instruments and traces (blue,
// cyan and violet hues; never red, amber or yellow). Twinned by needle length, bar
// position, line style and the source label.
QColor source_color(std::size_t index);

// The one font, at a pixel size (crisp at any device pixel ratio). Cached per size.
const QFont& font(int pixel_size, bool bold = false);
// Its metrics, cached likewise (building a QFontMetricsF per text is measurable).
const QFontMetricsF& metrics(const QFont& font);

}  // namespace fovea::instruments::style
