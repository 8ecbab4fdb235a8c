#include "runtime/app/board/drop_point.h"

#include <algorithm>

#include <glm/geometric.hpp>

namespace fovea::runtime::app::board {

namespace {

std::optional<glm::vec3> on_plane(const BoardContent& content, const models::scene::Projector& p,
                                  glm::vec2 pixel) {
    glm::vec3 at = p.at_pixel(pixel, glm::vec3(0.0f));
    at.z = 0.0f;  // a 2D board's anchors stay in its plane
    if (const auto& backdrop = content.backdrop) {
        const auto w = static_cast<float>(backdrop->size.width());
        const auto h = static_cast<float>(backdrop->size.height());
        if (at.x < 0.0f || at.y < 0.0f || at.x > w || at.y > h) return std::nullopt;
    }
    return at;
}

std::optional<glm::vec3> on_model(const models::scene::Mesh& mesh,
                                  const models::scene::Projector& p, glm::vec2 pixel) {
    std::optional<glm::vec3> best;
    float best_depth = 0.0f;
    for (const auto& [a, b] : mesh.edges) {
        const auto pa = p.project(mesh.vertices[a]);
        const auto pb = p.project(mesh.vertices[b]);
        if (!pa.in_front || !pb.in_front) continue;
        const glm::vec2 d = pb.pixel - pa.pixel;
        const float length2 = glm::dot(d, d);
        const float t =
            length2 > 0.0f ? std::clamp(glm::dot(pixel - pa.pixel, d) / length2, 0.0f, 1.0f) : 0.0f;
        if (glm::distance(pa.pixel + t * d, pixel) > kPickRadiusPx) continue;
        const float depth = pa.depth + t * (pb.depth - pa.depth);
        if (best && depth >= best_depth) continue;
        best = mesh.vertices[a] + t * (mesh.vertices[b] - mesh.vertices[a]);
        best_depth = depth;
    }
    if (!best) return std::nullopt;
    return p.at_pixel(pixel, *best);
}

}  // namespace

std::optional<glm::vec3> drop_point(const BoardContent& content,
                                    const models::scene::OrbitCamera& camera, glm::vec2 screen,
                                    glm::vec2 pixel) {
    const models::scene::Projector projector(camera, screen);
    if (content.planar) return on_plane(content, projector, pixel);
    return on_model(content.mesh, projector, pixel);
}

}  // namespace fovea::runtime::app::board
