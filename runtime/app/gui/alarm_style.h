#pragma once
// How the alarm banner and the alarm list show an alarm (ISA-101, docs/architecture.md
// "Display conventions"): colour by priority from palette.h (critical and high red,
// medium amber, low yellow), and for every colour a shape and a number twin, the same
// as the instruments draw (diamond 1, square 2, triangle 3, circle 4); states and
// quality as words and symbols, never as colour alone.
// Thread contract: GUI thread only (QPainter, QPixmap).

#include <QColor>
#include <QPixmap>
#include <QString>
#include <cstdint>

#include "models/signal_registry.h"
#include "runtime/alarms/rule.h"
#include "runtime/alarms/snapshot.h"

namespace fovea::runtime::app::gui {

QColor priority_colour(models::AlarmPriority p);
// 0 for critical ... 3 for low: the sort order, most important first.
int priority_rank(models::AlarmPriority p);
// "1 Critical", "2 High", "3 Medium", "4 Low".
QString priority_text(models::AlarmPriority p);
// The priority's symbol (instruments::style::paint_alarm_symbol) as a small cached
// pixmap (table cells, buttons).
QPixmap priority_pixmap(models::AlarmPriority p, bool solid, int size = 14);

// "UNACK", "ACK", "RTN UNACK", "NORMAL", "SHELVED", "SUPPRESSED", "OUT OF SERVICE".
QString state_text(alarms::AlarmState s);
// The state as the list shows it: the state, plus whether a hidden alarm's condition is
// active and whether it chatters ("SHELVED, active").
QString state_cue(const alarms::AlarmView& view);
bool needs_acknowledgement(alarms::AlarmState s);  // unack or returned-unack
bool hidden_state(alarms::AlarmState s);           // shelved, suppressed, out of service

// Data time as the window shows it: seconds since the start for simulated and replayed
// data that starts at zero ("93.5 s"), local wall time for live data ("14:02:31").
QString format_data_time(std::int64_t t_ns);
// "6.5 s", "4 min 10 s", "2 h 5 min": how long ago, or for how long.
QString format_age(std::int64_t ns);
// The unit of the value an alarm rule reports: the signal's, per second for a rate.
QString alarm_unit(const alarms::Rule& rule, const models::SignalRegistry& registry);
// The value of an alarm as shown: "115.48 degC", "0.82 degC/s"; a questionable value
// is prefixed by "? " so the mark survives without colour.
QString format_alarm_value(const alarms::AlarmView& view, const QString& unit);
// "good"; "? uncertain/stale" for an input that is not good; for a questionable alarm
// "? questionable: stale" or "? questionable: bad/no_communication".
QString format_alarm_quality(const alarms::AlarmView& view);

}  // namespace fovea::runtime::app::gui
