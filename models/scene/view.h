#pragma once
// A view: one board of the window, a tab of its own ([[view]] in a project file). It
// shows some of the project's groups over its own 3D model or 2D backdrop with its own
// opening camera; the session, the DOI and the alarms underneath are the project's,
// shared by every view. What a view leaves out ([project] model or backdrop, [camera])
// it takes from the project (runtime/project_views.h resolves that).
// Plain data, read-only after the project is loaded (any thread).

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "models/location.h"
#include "models/scene/camera.h"

namespace fovea::models::scene {

struct View {
    std::string name;
    std::optional<std::filesystem::path> model;     // 3D model (OBJ), exclusive with backdrop
    std::optional<std::filesystem::path> backdrop;  // SVG, PNG or JPEG
    Location backdrop_where;                        // for the errors of its loading
    std::optional<CameraSettings> camera;           // camera = { ... }; none: [camera]
    std::vector<std::string> groups;                // [[group]] names, in the tab's order
    Location where;                                 // the [[view]] table

    bool operator==(const View&) const = default;
};

}  // namespace fovea::models::scene
