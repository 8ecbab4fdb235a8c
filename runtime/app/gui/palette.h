#pragma once
// The control-room look (ISA-101 high-performance HMI): muted greys for everything
// normal, saturated colour only for abnormal states, by alarm priority. Every colour
// cue in the window has a shape or text twin (see docs/architecture.md).

#include <QColor>
#include <QPalette>

#include "instruments/style.h"

namespace fovea::runtime::app::gui {

struct Colours {
    static QColor background() { return {0x22, 0x24, 0x27}; }
    static QColor panel() { return {0x2c, 0x2f, 0x33}; }
    static QColor context() { return {0x8a, 0x8f, 0x96}; }  // normal values, lines
    static QColor text() { return {0xd6, 0xd8, 0xdb}; }
    static QColor dim_text() { return {0x8a, 0x8f, 0x96}; }
    // The alarm colours are the instruments' (one code on the board and in the lists).
    static QColor critical() {  // critical and high
        return instruments::style::alarm_color(models::AlarmPriority::Critical);
    }
    static QColor medium() {
        return instruments::style::alarm_color(models::AlarmPriority::Medium);
    }
    static QColor low() { return instruments::style::alarm_color(models::AlarmPriority::Low); }
    static QColor questionable() {
        return {0xb3, 0x9d, 0xdb};
    }  // bad or stale input, with a symbol
};

// The dark palette applied to the whole application.
QPalette control_room_palette();

}  // namespace fovea::runtime::app::gui
