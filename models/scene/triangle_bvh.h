#pragma once
// A bounding volume hierarchy over a model's triangles, built once when the model is
// loaded, for one question: does anything of the model lie on the segment between two
// points (the camera and an anchor)? Board anchors hidden behind the model are drawn as
// hidden (thesis 7.3.1; issue #20 item 7). And where does a ray from the camera first
// meet the model? Signals dropped on the board are anchored there (issue #20 item 5).
//
// Why a BVH rather than a uniform grid: OBJ models put their triangles very unevenly
// (a detailed wheel beside a flat body panel), which a grid only handles with a
// resolution tuned per model; a BVH split at the centroid median of the longest axis
// adapts by itself, needs no tuning and bounds a query by the tree's depth. Embree
// (libembree-dev) answers the same query, but Debian 12 builds it for amd64 and arm64
// only and it pulls in TBB for a few hundred segments per camera move.
// Segment-triangle test: Moller and Trumbore, "Fast, minimum storage ray/triangle
// intersection", JGT 2(1), 1997. Slab test for boxes: Kay and Kajiya, SIGGRAPH 1986.
// Thread contract: immutable after construction; queries from any thread.

#include <array>
#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include <glm/vec3.hpp>

#include "models/scene/mesh.h"

namespace fovea::models::scene {

class TriangleBvh {
  public:
    TriangleBvh() = default;
    // `triangles` index `vertices`; degenerate triangles (zero area) are left out.
    TriangleBvh(std::span<const glm::vec3> vertices,
                std::span<const std::array<std::uint32_t, 3>> triangles);

    bool empty() const { return triangles_.empty(); }
    std::size_t triangle_count() const { return triangles_.size(); }
    const Bounds& bounds() const { return bounds_; }

    // True when a triangle crosses the segment from `from` to `to` short of its last
    // `end_margin` world units, so a point lying on a face (an anchor picked on the
    // surface) is not hidden by that face. Hits at `from` itself count.
    bool blocks(const glm::vec3& from, const glm::vec3& to, float end_margin) const;
    // Where the segment from `from` to `to` first meets a triangle, as the fraction of
    // the way (0 at `from`, 1 at `to`); none: it meets none. What a drop on the model
    // picks (the face nearest the camera under the pointer).
    std::optional<float> first_hit(const glm::vec3& from, const glm::vec3& to) const;

  private:
    struct Triangle {
        glm::vec3 a, edge1, edge2;  // a, b - a, c - a: what the intersection test needs
    };
    struct Node {
        Bounds box;
        std::uint32_t first = 0;  // leaf: first triangle; inner: the right child
        std::uint32_t count = 0;  // triangles in a leaf; 0 for an inner node
    };
    // The segment's hit with the smallest fraction in [0, t_max] (`nearest`), or any
    // hit in it (the first found).
    std::optional<float> hit(const glm::vec3& from, const glm::vec3& to, float t_max,
                             bool nearest) const;
    std::uint32_t build(std::vector<std::uint32_t>& order, std::vector<glm::vec3>& centroids,
                        std::uint32_t begin, std::uint32_t end, std::vector<Triangle>& source);

    std::vector<Triangle> triangles_;  // in leaf order
    std::vector<Node> nodes_;          // depth first: an inner node's left child follows it
    Bounds bounds_;
};

}  // namespace fovea::models::scene
