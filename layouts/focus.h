#pragma once
// Where the operator's interest is on screen, for the DOI engine (thesis 7.3.3): a
// magic lens coupled to the pointer ("the area around the cursor is considered to
// have a high degree of interest, and the degree decreases with the distance from
// the cursor"), or a fixed focus region ("the area around the center of the screen,
// or area around the golden cut point"). Both are a FocusArea: interest 1 within
// `inner_radius` of its centre, falling smoothly (smoothstep) to 0 at `outer_radius`.
// An instrument's rectangle is measured at its point nearest the centre, so a large
// instrument under the pointer counts as focused.
// Thread contract: pure functions and value types, any thread.

#include <glm/vec2.hpp>

#include "layouts/rect.h"

namespace fovea::layouts {

struct FocusArea {
    glm::vec2 centre{0.0f};
    float inner_radius = 0.0f;  // px
    float outer_radius = 0.0f;  // px; what a painter draws as a lens's edge
};

float interest(const FocusArea& area, glm::vec2 point);
float interest(const FocusArea& area, const Rect& r);

enum class FocusPlace {
    Centre,     // the middle of the screen
    GoldenCut,  // 1 - 1/phi of the way across and down: the upper-left golden-section point
};

glm::vec2 focus_point(FocusPlace place, glm::vec2 screen);

}  // namespace fovea::layouts
