#include "runtime/app/board/anchor_occlusion.h"

#include <algorithm>
#include <utility>

#include <glm/geometric.hpp>

namespace fovea::runtime::app::board {

AnchorOcclusion::AnchorOcclusion(models::scene::TriangleBvh model) : model_(std::move(model)) {}

bool AnchorOcclusion::same_as_cached(const models::scene::OrbitCamera& camera,
                                     std::span<const std::optional<glm::vec3>> anchors) const {
    return computed_ && camera.projection == projection_ && camera.eye() == eye_ &&
           camera.forward() == forward_ &&
           std::equal(anchors.begin(), anchors.end(), anchors_.begin(), anchors_.end());
}

const std::vector<char>& AnchorOcclusion::hidden(
    const models::scene::OrbitCamera& camera, std::span<const std::optional<glm::vec3>> anchors) {
    if (same_as_cached(camera, anchors)) return hidden_;
    computed_ = true;
    eye_ = camera.eye();
    forward_ = camera.forward();
    projection_ = camera.projection;
    anchors_.assign(anchors.begin(), anchors.end());
    hidden_.assign(anchors.size(), 0);
    if (model_.empty()) return hidden_;
    ++recomputations_;
    const float margin = kSurfaceMargin * model_.bounds().radius();
    for (std::size_t i = 0; i < anchors.size(); ++i) {
        if (!anchors[i]) continue;
        const glm::vec3& anchor = *anchors[i];
        // Orthographic rays are parallel to the view direction: the one through the
        // anchor starts in the eye's plane.
        const glm::vec3 from = projection_ == models::scene::Projection::Perspective
                                   ? eye_
                                   : anchor - forward_ * glm::dot(anchor - eye_, forward_);
        hidden_[i] = model_.blocks(from, anchor, margin) ? 1 : 0;
    }
    return hidden_;
}

}  // namespace fovea::runtime::app::board
