#pragma once
// Where the operator's interest is on screen, for the DOI engine (thesis 7.3.3): a
// magic lens coupled to the pointer ("the area around the cursor is considered to
// have a high degree of interest, and the degree decreases with the distance from
// the cursor"), or a fixed focus region ("the area around the center of the screen,
// or area around the golden cut point"). Both are pure functions of the pointer
// position and the screen size, and both give an interest in [0, 1] for a point or
// an instrument's rectangle (measured at its point nearest the focus, so a large
// instrument under the pointer counts as focused).
// Interest is 1 inside the inner boundary and falls smoothly (smoothstep) to 0 at the
// outer one.
// Thread contract: pure functions and value types, any thread.

#include <glm/vec2.hpp>

#include "layouts/rect.h"

namespace fovea::layouts {

struct LensConfig {
    // Radii as fractions of the screen's smaller side, so the lens scales with the window.
    float radius = 0.12f;   // full interest inside
    float falloff = 0.20f;  // interest reaches 0 this much further out
};

struct MagicLens {
    glm::vec2 centre{0.0f};
    float inner_radius = 0.0f;  // px
    float outer_radius = 0.0f;  // px; what a painter draws as the lens's edge
};

MagicLens magic_lens(glm::vec2 pointer, glm::vec2 screen, const LensConfig& config = {});
float interest(const MagicLens& lens, glm::vec2 point);
float interest(const MagicLens& lens, const Rect& r);

enum class FocusPlace {
    Centre,     // the middle of the screen
    GoldenCut,  // (w / phi, h - h / phi): the upper-right golden-section point
};

struct RegionConfig {
    // Semi-axes of the inner ellipse as fractions of the screen's width and height.
    glm::vec2 radii{0.15f, 0.15f};
    float falloff = 1.5f;  // interest reaches 0 at (1 + falloff) times the inner ellipse
};

struct FocusRegion {
    glm::vec2 centre{0.0f};
    glm::vec2 radii{0.0f};  // px, inner ellipse
    float falloff = 0.0f;   // in units of the inner ellipse
};

FocusRegion focus_region(FocusPlace place, glm::vec2 screen, const RegionConfig& config = {});
// A region around any point, e.g. one the operator picked.
FocusRegion focus_region_at(glm::vec2 centre, glm::vec2 screen, const RegionConfig& config = {});
float interest(const FocusRegion& region, glm::vec2 point);
float interest(const FocusRegion& region, const Rect& r);

}  // namespace fovea::layouts
