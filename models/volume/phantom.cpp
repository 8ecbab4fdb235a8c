#include "models/volume/phantom.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <vector>

#include <glm/geometric.hpp>
#include <glm/vec3.hpp>

#include "models/parallel.h"

namespace fovea::models::volume {

namespace {

using glm::vec3;

// Signed distances (negative inside), in the phantom's [-1, 1]^3 frame.
float box(vec3 p, vec3 lo, vec3 hi) {
    const vec3 c = (lo + hi) * 0.5f, h = (hi - lo) * 0.5f;
    const vec3 q = glm::abs(p - c) - h;
    return glm::length(glm::max(q, vec3(0.0f))) + std::min(std::max(q.x, std::max(q.y, q.z)), 0.0f);
}
float cylinder_z(vec3 p, float cx, float cy, float r, float z0, float z1) {
    const float radial = std::hypot(p.x - cx, p.y - cy) - r;
    const float axial = std::max(z0 - p.z, p.z - z1);
    const float outside = std::hypot(std::max(radial, 0.0f), std::max(axial, 0.0f));
    return outside + std::min(std::max(radial, axial), 0.0f);
}
float segment_distance(vec3 p, vec3 a, vec3 b) {
    const vec3 ab = b - a;
    const float t = std::clamp(glm::dot(p - a, ab) / glm::dot(ab, ab), 0.0f, 1.0f);
    return glm::length(p - (a + t * ab));
}
struct Segment {
    vec3 a, b;
};
float polyline_distance(vec3 p, const std::vector<Segment>& segments) {
    float d = 1e9f;
    for (const Segment& s : segments) d = std::min(d, segment_distance(p, s.a, s.b));
    return d;
}

struct Part {
    int label;
    float value;
    vec3 lo, hi;  // bounding box (with margin) for culling
};

constexpr float kBoreX[4] = {-0.45f, -0.15f, 0.15f, 0.45f};

std::vector<Segment> manifold_path() {
    std::vector<Segment> s;
    for (float x : kBoreX) {
        const vec3 port(x, -0.40f, 0.29f), bend(x, -0.62f, 0.22f),
            join(x * 0.6f + 0.1f, -0.64f, 0.04f);
        s.push_back({port, bend});
        s.push_back({bend, join});
    }
    s.push_back({{-0.17f, -0.64f, 0.04f}, {0.72f, -0.64f, 0.04f}});  // collector
    s.push_back({{0.72f, -0.64f, 0.04f}, {0.72f, -0.64f, -0.70f}});  // down pipe
    return s;
}

std::vector<Segment> coolant_path() {
    std::vector<Segment> s;
    for (float y : {-0.29f, 0.29f}) {
        s.push_back({{-0.66f, y, -0.12f}, {0.66f, y, -0.12f}});  // galleries along the block
        for (float x : {-0.6f, -0.3f, 0.0f, 0.3f, 0.6f})
            s.push_back({{x, y, -0.12f}, {x, y, 0.33f}});    // risers
        s.push_back({{-0.6f, y, 0.33f}, {0.6f, y, 0.33f}});  // head gallery
    }
    s.push_back({{-0.66f, 0.29f, -0.12f}, {-0.92f, 0.29f, -0.12f}});  // hose to the radiator
    return s;
}

}  // namespace

Phantom make_engine_phantom(int size, int threads) {
    assert(size >= 16 && threads >= 1);
    Phantom ph;
    Volume& in = ph.intensity;
    in.dims = {size, size, size};
    in.spacing = {1, 1, 1};
    in.stored_type = VoxelType::UInt8;
    in.source = "engine phantom " + std::to_string(size) + "^3";
    in.voxels.assign(in.size(), 0.0f);
    ph.labels = in;
    ph.labels.stored_type = VoxelType::UInt8;
    ph.labels.source = in.source + " labels";

    const std::vector<Segment> manifold = manifold_path(), coolant = coolant_path();
    // Painter's order: later parts cover earlier ones (coolant runs inside block and head).
    const Part parts[4] = {{kBlock, 200, {-0.75f, -0.45f, -0.75f}, {0.75f, 0.45f, 0.2f}},
                           {kCylinderHead, 170, {-0.77f, -0.47f, 0.1f}, {0.77f, 0.47f, 0.5f}},
                           {kExhaustManifold, 240, {-0.6f, -0.8f, -0.8f}, {0.85f, -0.3f, 0.42f}},
                           {kCoolantChannels, 90, {-1.0f, -0.4f, -0.2f}, {0.72f, 0.4f, 0.42f}}};
    const float voxel = 2.0f / static_cast<float>(size);  // one voxel in the [-1, 1] frame
    auto distance = [&](int label, vec3 p) -> float {
        switch (label) {
            case kBlock: {
                float d = box(p, {-0.7f, -0.4f, -0.7f}, {0.7f, 0.4f, 0.15f});
                for (float x : kBoreX)
                    d = std::max(d, -cylinder_z(p, x, 0.0f, 0.13f, -0.25f, 0.3f));
                // a crankcase tunnel along x
                const float tunnel = std::hypot(p.y, p.z + 0.62f) - 0.2f;
                return std::max(d, -tunnel);
            }
            case kCylinderHead: {
                const float head = box(p, {-0.72f, -0.42f, 0.15f}, {0.72f, 0.42f, 0.40f});
                const float cover = box(p, {-0.6f, -0.25f, 0.40f}, {0.6f, 0.25f, 0.46f});
                float d = std::min(head, cover);
                for (float x : kBoreX)
                    d = std::max(d,
                                 -cylinder_z(p, x, 0.0f, 0.1f, 0.1f, 0.2f));  // combustion chambers
                return d;
            }
            case kExhaustManifold: {
                const float r = polyline_distance(p, manifold);
                return std::max(r - 0.075f, 0.045f - r);  // a hollow tube
            }
            default:
                return polyline_distance(p, coolant) - 0.045f;
        }
    };
    auto work = [&](int k0, int k1) {
        for (int k = k0; k < k1; ++k)
            for (int j = 0; j < size; ++j)
                for (int i = 0; i < size; ++i) {
                    const vec3 p((static_cast<float>(i) + 0.5f) * voxel - 1.0f,
                                 (static_cast<float>(j) + 0.5f) * voxel - 1.0f,
                                 (static_cast<float>(k) + 0.5f) * voxel - 1.0f);
                    float value = 0.0f;
                    int label = kAir;
                    for (const Part& part : parts) {
                        if (glm::any(glm::lessThan(p, part.lo)) ||
                            glm::any(glm::greaterThan(p, part.hi)))
                            continue;
                        // coverage of the voxel: 1 inside, 0 outside, linear over one voxel
                        const float cover =
                            std::clamp(0.5f - distance(part.label, p) / voxel, 0.0f, 1.0f);
                        if (cover <= 0.0f) continue;
                        value = value * (1.0f - cover) + part.value * cover;
                        if (cover >= 0.5f) label = part.label;
                    }
                    const std::size_t at = in.index(i, j, k);
                    in.voxels[at] = std::round(value);
                    ph.labels.voxels[at] = static_cast<float>(label);
                }
    };
    // Every voxel is computed on its own, so slices may go to any thread.
    models::parallel_for(static_cast<std::size_t>(size), threads, [&](std::size_t k, int) {
        work(static_cast<int>(k), static_cast<int>(k) + 1);
    });

    ph.table.add({kAir, "air", {0, 0, 0, 0}});
    ph.table.add({kBlock, "block", {150, 160, 175, 255}});
    ph.table.add({kCylinderHead, "cylinder_head", {90, 140, 200, 255}});
    ph.table.add({kExhaustManifold, "exhaust_manifold", {230, 120, 40, 255}});
    ph.table.add({kCoolantChannels, "coolant_channels", {40, 200, 230, 255}});
    return ph;
}

Phantom make_cube_phantom(int size, int lo, int hi, float value, double spacing) {
    assert(0 <= lo && lo <= hi && hi < size);
    Phantom ph;
    Volume& in = ph.intensity;
    in.dims = {size, size, size};
    in.spacing = {spacing, spacing, spacing};
    in.index_to_world = glm::dmat4(1.0);
    for (int d = 0; d < 3; ++d) in.index_to_world[d][d] = spacing;
    in.stored_type = VoxelType::Float32;
    in.source = "cube phantom";
    in.voxels.assign(in.size(), 0.0f);
    ph.labels = in;
    for (int k = lo; k <= hi; ++k)
        for (int j = lo; j <= hi; ++j)
            for (int i = lo; i <= hi; ++i) {
                in.voxels[in.index(i, j, k)] = value;
                ph.labels.voxels[in.index(i, j, k)] = 1.0f;
            }
    ph.table.add({0, "air", {0, 0, 0, 0}});
    ph.table.add({1, "cube", {255, 255, 255, 255}});
    return ph;
}

}  // namespace fovea::models::volume
