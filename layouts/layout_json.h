#pragma once
// The headless view of a layout, so layouts can be checked without pixels
// (`fovea render ... --layout out.json`):
//   {"size": [w, h], "instruments": [{"group": name, "level": n, "doi": d,
//     "rect": [x, y, w, h], "anchor": [x, y]}, ...]}
// Pixels with the origin top-left; "anchor" is the projected anchor point, null for a
// group without one. Numbers are written in their shortest exact form, so the same
// layout always gives the same bytes. Non-finite numbers become null.
// Thread contract: pure functions, any thread.

#include <ostream>
#include <span>
#include <string>
#include <string_view>

#include <glm/vec2.hpp>

#include "layouts/board_layout.h"
#include "layouts/rect.h"

namespace fovea::layouts {

struct LayoutEntry {
    std::string_view group;
    int level = 0;
    float doi = 0.0f;
    Rect rect;
    bool has_anchor = false;
    glm::vec2 anchor{0.0f};
};

void write_layout_json(std::ostream& out, glm::vec2 size, std::span<const LayoutEntry> entries);
std::string layout_json(glm::vec2 size, std::span<const LayoutEntry> entries);

// A frame of a BoardLayout with the groups it was computed from (for the names).
std::string layout_json(const BoardFrame& frame, std::span<const BoardGroup> groups);

}  // namespace fovea::layouts
