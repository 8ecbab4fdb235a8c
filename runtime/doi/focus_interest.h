#pragma once
// The interest the operator's own focus gives a group: the magic lens around the
// pointer and the pins. One definition, shared by the DOI engine (which combines it
// with the alarms' interest and smooths it on data time) and ScreenDoi (which shows it
// at once, so hovering answers even while data time stands still).
// Pure: any thread.

#include <cstddef>
#include <span>
#include <string>
#include <vector>

#include <glm/vec2.hpp>

#include "layouts/focus.h"
#include "models/display/levels.h"
#include "models/sample.h"
#include "runtime/doi/doi_settings.h"
#include "runtime/doi/snapshot.h"

namespace fovea::runtime::doi {

struct GroupInfo {
    std::string name;
    std::vector<models::SignalId> signals;
    models::display::ValidRange valid;  // the group's valid range (none: unbounded)
};

// The project's magic lens ([doi] lens_inner, lens_radius) around a pointer position.
layouts::FocusArea magic_lens(glm::vec2 pointer, const DoiSettings& settings);

// The lens's interest in group `group` as `focus` places it (at the rectangle's point
// nearest the pointer); 0 while the pointer is off the board or the group is not shown.
float lens_interest(const FocusInput& focus, const DoiSettings& settings, std::size_t group);

// A group shows a pinned signal: a pin raises every group that shows it to 1.
bool shows_pinned(std::span<const models::SignalId> group_signals,
                  std::span<const models::SignalId> pinned);

// The interest of pin `index` of `focus` (FocusInput::pin_weights; 1 past their end).
float pin_weight(const FocusInput& focus, std::size_t index);
// The highest interest of the pins of signals a group shows (0: none).
float pinned_interest(std::span<const models::SignalId> group_signals, const FocusInput& focus);

}  // namespace fovea::runtime::doi
