#pragma once
// The boards a project shows, one per [[view]] (the window's tabs), or one of every group
// when it has none, as before views existed. Each says what its board draws: its 3D model
// or 2D backdrop and opening camera (a view's own, else the project's) and which groups,
// by their index in Project::groups, which is also the DOI stage's group index.
// Plain data: any thread.

#include <cstddef>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "models/location.h"
#include "models/scene/camera.h"
#include "runtime/project.h"

namespace fovea::runtime {

struct ViewBoard {
    std::string name;  // the [[view]]'s; empty for a project without views
    std::optional<std::filesystem::path> model;
    std::optional<std::filesystem::path> backdrop;
    models::Location backdrop_where;
    models::scene::CameraSettings camera;
    bool planar = false;              // a 2D board: pan and zoom, no camera
    std::vector<std::size_t> groups;  // indices into Project::groups, in the view's order
};

std::vector<ViewBoard> view_boards(const Project& project);

// The index of the [[view]] called `name` among Project::views.
std::optional<std::size_t> find_view(const Project& project, std::string_view name);

}  // namespace fovea::runtime
