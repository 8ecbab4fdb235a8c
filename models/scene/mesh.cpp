#include "models/scene/mesh.h"

#include <algorithm>

#include <glm/geometric.hpp>

namespace fovea::models::scene {

void Bounds::add(const glm::vec3& p) {
    if (!valid) {
        min = max = p;
        valid = true;
        return;
    }
    min = glm::min(min, p);
    max = glm::max(max, p);
}

float Bounds::radius() const {
    return valid ? 0.5f * glm::length(max - min) : 0.0f;
}

Bounds Mesh::bounds() const {
    Bounds b;
    for (const glm::vec3& v : vertices) b.add(v);
    return b;
}

void EdgeBuilder::add(std::uint32_t a, std::uint32_t b) {
    if (a == b) {
        ++degenerate_;
        return;
    }
    edges_.push_back({std::min(a, b), std::max(a, b)});
}

std::size_t EdgeBuilder::finish(Mesh& mesh) {
    // Sort + unique rather than a hash set: one allocation, and the result is in a
    // canonical order, so two loads of the same file compare equal.
    std::sort(edges_.begin(), edges_.end());
    const auto last = std::unique(edges_.begin(), edges_.end());
    const std::size_t merged = static_cast<std::size_t>(edges_.end() - last);
    edges_.erase(last, edges_.end());
    mesh.edges = std::move(edges_);
    edges_.clear();
    return merged;
}

}  // namespace fovea::models::scene
