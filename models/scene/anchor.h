#pragma once
// Anchors: named points of the 3D model that instruments attach to (thesis 7.3.1,
// "3D anchoring"), e.g. a wheel hub for the wheel-speed instrument. Model coordinates;
// the demo uses metres, x forward, y left, z up. On a 2D board (anchors written [x, y])
// they are planar: the board's pixels, origin top left, y down, z = 0.
// Plain data, read-only after the project is loaded (any thread).

#include <optional>
#include <span>
#include <string>
#include <string_view>

#include <glm/vec3.hpp>

#include "models/location.h"

namespace fovea::models::scene {

struct Anchor {
    std::string name;
    glm::vec3 position{0.0f};
    bool planar = false;  // a point of a 2D board, written [x, y]
    Location where;       // the [[anchor]] table that defines it, when it comes from a project

    bool operator==(const Anchor&) const = default;
};

// Linear search: projects have tens of anchors, looked up once when groups are bound.
inline std::optional<glm::vec3> find_anchor(std::span<const Anchor> anchors,
                                            std::string_view name) {
    for (const Anchor& a : anchors)
        if (a.name == name) return a.position;
    return std::nullopt;
}

}  // namespace fovea::models::scene
