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

// The ray through `pixel` from the near plane (nothing nearer is drawn) to past the
// far side of the faces' bounds, and its first face.
std::optional<glm::vec3> on_faces(const models::scene::TriangleBvh& faces,
                                  const models::scene::OrbitCamera& camera,
                                  const models::scene::Projector& p, glm::vec2 pixel) {
    const glm::vec3 eye = camera.eye();
    const glm::vec3 forward = camera.forward();
    const models::scene::Bounds& box = faces.bounds();
    const float near_depth = 0.05f * camera.distance;  // OrbitCamera's near plane
    const float far_depth =
        glm::dot((box.min + box.max) * 0.5f - eye, forward) + glm::distance(box.min, box.max);
    if (far_depth <= near_depth) return std::nullopt;  // the model is behind the camera
    const glm::vec3 from = p.at_pixel(pixel, eye + near_depth * forward);
    const glm::vec3 to = p.at_pixel(pixel, eye + far_depth * forward);
    const auto t = faces.first_hit(from, to);
    if (!t) return std::nullopt;
    return from + *t * (to - from);
}

std::optional<glm::vec3> on_edges(const models::scene::Mesh& mesh,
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
    if (const auto& faces = content.occlusion.model(); !faces.empty())
        return on_faces(faces, camera, projector, pixel);
    return on_edges(content.mesh, projector, pixel);
}

}  // namespace fovea::runtime::app::board
