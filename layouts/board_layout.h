#pragma once
// One frame of the focus+context board (thesis 7.3): levels of detail from DOI under
// the screen budget, anchors projected with the camera, instruments placed by the
// spring solver, plus the anchor dots and leader lines the painter draws.
//
// When the chosen levels cannot be laid out without overlap (the instruments do not
// fit, or the solver ends with overlaps after its separation passes), the board says
// so (BoardFrame::fallbacks, fits) and falls back to lower levels: it shrinks the area
// budget by fallback_factor and tries again, up to max_fallbacks times in the frame.
// The smaller budget is kept for later frames (so levels do not flicker between a
// layout that fits and one that does not) and is relaxed one step after
// recover_frames frames in a row without overlap.
//
// LOD budget areas include the minimum distance around each instrument, since that
// space is as unusable for others as the instrument itself.
// Thread contract: one BoardLayout per board, used by one thread (the GUI thread);
// time is counted in update() calls, never read from a clock.

#include <optional>
#include <span>
#include <string_view>
#include <vector>

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include "layouts/anchoring.h"
#include "layouts/lod_budget.h"
#include "layouts/rect.h"
#include "layouts/spring_solver.h"
#include "models/scene/camera.h"

namespace fovea::layouts {

struct BoardGroup {
    std::string_view name;
    float doi = 0.0f;
    std::span<const glm::vec2> level_sizes;  // px per level, coarse to fine; non-empty
    std::optional<glm::vec3> anchor;         // model coordinates; none: parked at the right edge
    float alarm_doi = 0.0f;  // the alarm part of doi: the level never falls below what it calls for
};

struct BoardConfig {
    LodConfig lod;         // available_area is taken from the screen each frame
    SpringConfig spring;   // screen is taken from update()
    int iterations = 200;  // spring iterations per frame (the solver stops earlier when stable)
    int max_fallbacks = 4;
    float fallback_factor = 0.75f;
    int recover_frames = 120;

    bool operator==(const BoardConfig&) const = default;
};

struct PlacedInstrument {
    int level = 0;
    float doi = 0.0f;
    Rect rect;
    bool anchored = false;
    models::scene::ScreenPoint anchor;  // the anchor dot (pixel, depth, visibility)
    LeaderLine leader;
};

struct BoardFrame {
    glm::vec2 size{0.0f};
    std::vector<PlacedInstrument> instruments;  // one per group, in the groups' order
    LodResult lod;
    SolveStatus solve;
    float budget_scale = 1.0f;  // the fallback's shrink of the fill, 1 when none
    int fallbacks = 0;          // in this frame
    bool fits = true;           // false: even the coarsest levels overlap; shown anyway
};

class BoardLayout {
  public:
    explicit BoardLayout(const BoardConfig& config = {});

    const BoardFrame& update(std::span<const BoardGroup> groups,
                             const models::scene::OrbitCamera& camera, glm::vec2 screen);
    const BoardFrame& frame() const { return frame_; }
    // Forget last frame: the next update lays out from scratch.
    void reset();
    // A group added at index `at` of the next update()'s groups (later ones move up), or
    // the group at `at` removed: the others keep their levels' history and positions
    // (SpringSolver::insert/erase) instead of the whole board being laid out anew.
    void insert_group(std::size_t at);
    void erase_group(std::size_t at);

  private:
    void choose_levels(std::span<const BoardGroup> groups, glm::vec2 screen);
    void place(std::span<const BoardGroup> groups);
    glm::vec2 parked_target(std::size_t nth, std::size_t count, glm::vec2 size,
                            glm::vec2 screen) const;

    BoardConfig config_;
    LodBudget lod_;
    SpringSolver solver_;
    BoardFrame frame_;
    glm::vec2 screen_{0.0f};
    float budget_scale_ = 1.0f;
    int frames_without_overlap_ = 0;
    std::vector<int> previous_levels_;
    std::vector<float> areas_;
    std::vector<LodGroup> lod_groups_;
    std::vector<glm::vec3> anchors_;
    std::vector<models::scene::ScreenPoint> projected_;
    std::vector<SpringInstrument> springs_;
};

}  // namespace fovea::layouts
