#pragma once
// Which anchors of a board the 3D model hides from the camera (issue #20 item 7): the
// painter draws those as hidden (a dashed leader, a hollow dot), while the layout places
// their instruments exactly as for visible ones. The answer is cached: it is asked every
// frame but recomputed only when the camera or an anchor moved.
// Thread contract: GUI thread (the board's painter); the model's BVH is immutable.

#include <cstddef>
#include <optional>
#include <span>
#include <vector>

#include <glm/vec3.hpp>

#include "models/scene/camera.h"
#include "models/scene/triangle_bvh.h"

namespace fovea::runtime::app::board {

class AnchorOcclusion {
  public:
    // An anchor this close in front of a face, as a fraction of the model's bounding
    // radius, counts as on it: anchors are picked on (or written by hand onto) the
    // surface, and their own face must not hide them.
    static constexpr float kSurfaceMargin = 0.005f;

    AnchorOcclusion() = default;  // no model (a 2D board): nothing is hidden
    explicit AnchorOcclusion(models::scene::TriangleBvh model);

    // One flag per anchor (1: hidden). Perspective looks from the eye, orthographic
    // along the view direction. A missing anchor is never hidden.
    const std::vector<char>& hidden(const models::scene::OrbitCamera& camera,
                                    std::span<const std::optional<glm::vec3>> anchors);
    // How often hidden() had to test the anchors against the model (not the cache).
    std::size_t recomputations() const { return recomputations_; }
    const models::scene::TriangleBvh& model() const { return model_; }

  private:
    bool same_as_cached(const models::scene::OrbitCamera& camera,
                        std::span<const std::optional<glm::vec3>> anchors) const;

    models::scene::TriangleBvh model_;
    std::vector<char> hidden_;
    std::vector<std::optional<glm::vec3>> anchors_;  // what hidden_ was computed for
    glm::vec3 eye_{0.0f};
    glm::vec3 forward_{0.0f};
    models::scene::Projection projection_ = models::scene::Projection::Perspective;
    bool computed_ = false;
    std::size_t recomputations_ = 0;
};

}  // namespace fovea::runtime::app::board
