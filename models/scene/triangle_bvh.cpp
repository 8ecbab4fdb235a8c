#include "models/scene/triangle_bvh.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include <glm/geometric.hpp>

namespace fovea::models::scene {

namespace {

// Few enough that a leaf's tests cost about what one more level of boxes would.
constexpr std::uint32_t kLeafTriangles = 4;
// A median split halves the triangles per level: 64 levels hold any uint32 count.
constexpr int kMaxDepth = 64;

// Slab test: does the segment from + t * direction, t in [0, t_max], touch `box`?
bool segment_touches(const Bounds& box, const glm::vec3& from, const glm::vec3& inverse_direction,
                     float t_max) {
    float t_enter = 0.0f;
    float t_exit = t_max;
    for (int axis = 0; axis < 3; ++axis) {
        // An axis the segment runs parallel to gives +-inf (or NaN at 0 * inf, which
        // the comparisons below ignore, so the other axes decide).
        float t0 = (box.min[axis] - from[axis]) * inverse_direction[axis];
        float t1 = (box.max[axis] - from[axis]) * inverse_direction[axis];
        if (t0 > t1) std::swap(t0, t1);
        if (t0 > t_enter) t_enter = t0;
        if (t1 < t_exit) t_exit = t1;
        if (t_enter > t_exit) return false;
    }
    return true;
}

}  // namespace

TriangleBvh::TriangleBvh(std::span<const glm::vec3> vertices,
                         std::span<const std::array<std::uint32_t, 3>> triangles) {
    std::vector<Triangle> source;
    std::vector<glm::vec3> centroids;
    source.reserve(triangles.size());
    centroids.reserve(triangles.size());
    for (const auto& t : triangles) {
        const glm::vec3& a = vertices[t[0]];
        const glm::vec3& b = vertices[t[1]];
        const glm::vec3& c = vertices[t[2]];
        const glm::vec3 edge1 = b - a;
        const glm::vec3 edge2 = c - a;
        if (glm::length(glm::cross(edge1, edge2)) <= 0.0f) continue;  // no area: hides nothing
        source.push_back({a, edge1, edge2});
        centroids.push_back((a + b + c) / 3.0f);
        bounds_.add(a);
        bounds_.add(b);
        bounds_.add(c);
    }
    if (source.empty()) return;
    std::vector<std::uint32_t> order(source.size());
    std::iota(order.begin(), order.end(), 0u);
    triangles_.reserve(source.size());
    nodes_.reserve(2 * source.size() / kLeafTriangles + 1);
    build(order, centroids, 0, static_cast<std::uint32_t>(order.size()), source);
}

std::uint32_t TriangleBvh::build(std::vector<std::uint32_t>& order,
                                 std::vector<glm::vec3>& centroids, std::uint32_t begin,
                                 std::uint32_t end, std::vector<Triangle>& source) {
    const auto index = static_cast<std::uint32_t>(nodes_.size());
    nodes_.emplace_back();
    Bounds box;
    Bounds centre_box;
    for (std::uint32_t i = begin; i < end; ++i) {
        const Triangle& t = source[order[i]];
        box.add(t.a);
        box.add(t.a + t.edge1);
        box.add(t.a + t.edge2);
        centre_box.add(centroids[order[i]]);
    }
    nodes_[index].box = box;
    const glm::vec3 extent = centre_box.max - centre_box.min;
    const int axis =
        extent.x >= extent.y && extent.x >= extent.z ? 0 : (extent.y >= extent.z ? 1 : 2);
    // A leaf when few are left, or when every centroid is the same point (no split
    // separates them).
    if (end - begin <= kLeafTriangles || extent[axis] <= 0.0f) {
        nodes_[index].first = static_cast<std::uint32_t>(triangles_.size());
        nodes_[index].count = end - begin;
        for (std::uint32_t i = begin; i < end; ++i) triangles_.push_back(source[order[i]]);
        return index;
    }
    const std::uint32_t middle = begin + (end - begin) / 2;
    std::nth_element(
        order.begin() + begin, order.begin() + middle, order.begin() + end,
        [&](std::uint32_t a, std::uint32_t b) { return centroids[a][axis] < centroids[b][axis]; });
    build(order, centroids, begin, middle, source);  // the left child: index + 1
    const std::uint32_t right = build(order, centroids, middle, end, source);
    nodes_[index].first = right;
    return index;
}

bool TriangleBvh::blocks(const glm::vec3& from, const glm::vec3& to, float end_margin) const {
    const float length = glm::length(to - from);
    if (!(length > end_margin)) return false;  // nothing left of the segment to hit
    return hit(from, to, 1.0f - end_margin / length, false).has_value();
}

std::optional<float> TriangleBvh::first_hit(const glm::vec3& from, const glm::vec3& to) const {
    return hit(from, to, 1.0f, true);
}

std::optional<float> TriangleBvh::hit(const glm::vec3& from, const glm::vec3& to, float t_max,
                                      bool nearest) const {
    if (nodes_.empty()) return std::nullopt;
    const glm::vec3 direction = to - from;
    const glm::vec3 inverse_direction = 1.0f / direction;
    std::optional<float> found;

    std::array<std::uint32_t, kMaxDepth> stack{};
    int top = 0;
    stack[top++] = 0;
    while (top > 0) {
        const std::uint32_t n = stack[--top];
        const Node& node = nodes_[n];
        // Once a hit is found, boxes beyond it cannot hold a nearer one.
        if (!segment_touches(node.box, from, inverse_direction, t_max)) continue;
        if (node.count == 0) {
            stack[top++] = node.first;
            stack[top++] = n + 1;
            continue;
        }
        for (std::uint32_t i = node.first; i < node.first + node.count; ++i) {
            // Moller-Trumbore: barycentric u, v and the segment's t in one solve.
            const Triangle& t = triangles_[i];
            const glm::vec3 p = glm::cross(direction, t.edge2);
            const float det = glm::dot(t.edge1, p);
            if (std::abs(det) < std::numeric_limits<float>::min()) continue;  // parallel
            const float inverse_det = 1.0f / det;
            const glm::vec3 s = from - t.a;
            const float u = glm::dot(s, p) * inverse_det;
            if (u < 0.0f || u > 1.0f) continue;
            const glm::vec3 q = glm::cross(s, t.edge1);
            const float v = glm::dot(direction, q) * inverse_det;
            if (v < 0.0f || u + v > 1.0f) continue;
            const float at = glm::dot(t.edge2, q) * inverse_det;
            if (at < 0.0f || at > t_max) continue;
            if (!nearest) return at;
            found = at;
            t_max = at;
        }
    }
    return found;
}

}  // namespace fovea::models::scene
