#include "runtime/app/gui/palette.h"

namespace fovea::runtime::app::gui {

QPalette control_room_palette() {
    QPalette p;
    p.setColor(QPalette::Window, Colours::background());
    p.setColor(QPalette::WindowText, Colours::text());
    p.setColor(QPalette::Base, Colours::panel());
    p.setColor(QPalette::AlternateBase, Colours::background());
    p.setColor(QPalette::Text, Colours::text());
    p.setColor(QPalette::Button, Colours::panel());
    p.setColor(QPalette::ButtonText, Colours::text());
    p.setColor(QPalette::ToolTipBase, Colours::panel());
    p.setColor(QPalette::ToolTipText, Colours::text());
    p.setColor(QPalette::Highlight,
               QColor(0x4a, 0x55, 0x62));  // selection stays grey: not an alarm
    p.setColor(QPalette::HighlightedText, Colours::text());
    p.setColor(QPalette::PlaceholderText, Colours::dim_text());
    p.setColor(QPalette::Disabled, QPalette::Text, Colours::dim_text());
    p.setColor(QPalette::Disabled, QPalette::ButtonText, Colours::dim_text());
    return p;
}

}  // namespace fovea::runtime::app::gui
