#pragma once
// What one board shows, built once from a project's view (runtime/view_boards.h): the 3D
// model or the 2D backdrop, the opening camera and, per [[group]] of the view, its
// signals, its anchor and its level-of-detail tree with the size of each level.
// Thread contract: built and then used on the GUI thread (LodTree caches images).

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include "instruments/lod_tree.h"
#include "instruments/spec.h"
#include "models/diagnostic.h"
#include "models/expected.h"
#include "models/scene/mesh.h"
#include "models/signal_registry.h"
#include "runtime/app/board/anchor_occlusion.h"
#include "runtime/app/board/backdrop.h"
#include "runtime/project.h"
#include "runtime/view_boards.h"

namespace fovea::runtime::app::board {

struct GroupContent {
    std::string name;
    std::vector<models::SignalId> signals;  // in the group's order
    std::optional<glm::vec3> anchor;        // model coordinates
    std::string anchor_name;                // [[group]] anchor: edit mode moves anchors by name
    std::unique_ptr<instruments::LodTree> tree;
    std::vector<glm::vec2> level_sizes;          // logical px, coarse to fine
    std::int64_t history_ns = 0;                 // the longest history any level draws
    std::vector<std::int64_t> level_history_ns;  // per level: the history it draws (0: none)
    std::size_t project_group = 0;               // the DOI stage's index (in the groups it follows)
};

struct BoardContent {
    std::string view;  // the [[view]]'s name; empty for a project without views
    std::vector<GroupContent> groups;
    models::scene::Mesh mesh;              // empty without a model
    AnchorOcclusion occlusion;             // the model's faces, which hide anchors behind them
    std::optional<Backdrop> backdrop;      // the view's or [project] backdrop
    models::scene::CameraSettings camera;  // the opening camera of a 3D board
    bool planar = false;                   // a 2D board: pan and zoom (runtime::ViewBoard)
    std::size_t project_groups = 0;        // how many groups the project has in all
};

// The instrument description of a group: its keys, with the signal registry's unit
// and range where the group names none.
instruments::GroupSpec group_spec(const models::display::GroupConfig& group,
                                  const models::SignalRegistry& registry);

// The history window group `g` draws at `level` while a transition leaves `from` (< 0:
// none): bars, gauges, their multi-instruments and traces draw one, LEDs, numerics,
// icons and texts none. A level < 0 (none chosen yet): the longest of any level.
std::int64_t history_drawn(const GroupContent& g, int level, int from);

// Group `index` of `project` as a board shows it (a view's group, or an edited one);
// an unknown signal is an error in `diagnostics` and left out.
GroupContent group_content(const runtime::Project& project, std::size_t index,
                           const models::SignalRegistry& registry,
                           models::Diagnostics& diagnostics);

// The board of `view` (one of runtime::view_boards(project)). Fails with located errors
// when the 3D model or the backdrop cannot be read or a group names an unknown signal
// (which Session::create has normally reported already).
models::Expected<BoardContent, models::Diagnostics> build_board_content(
    const runtime::Project& project, const runtime::ViewBoard& view,
    const models::SignalRegistry& registry);
// The board of the project's first view: the whole board of a project without views.
models::Expected<BoardContent, models::Diagnostics> build_board_content(
    const runtime::Project& project, const models::SignalRegistry& registry);

}  // namespace fovea::runtime::app::board
