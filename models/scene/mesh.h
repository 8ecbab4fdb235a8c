#pragma once
// A wireframe mesh: the 3D model the board draws behind the instruments.
// Plain data; built once when a project is loaded, then only read (any thread).

#include <array>
#include <cstdint>
#include <vector>

#include <glm/vec3.hpp>

namespace fovea::models::scene {

// Axis-aligned bounds; empty() until a point is added.
struct Bounds {
    glm::vec3 min{0.0f};
    glm::vec3 max{0.0f};
    bool valid = false;

    void add(const glm::vec3& p);
    bool empty() const { return !valid; }
    glm::vec3 centre() const { return (min + max) * 0.5f; }
    // Half the diagonal: the radius of a sphere around centre() holding the box.
    float radius() const;
};

struct Mesh {
    std::vector<glm::vec3> vertices;
    // Each undirected edge once, as (lower index, higher index), sorted.
    std::vector<std::array<std::uint32_t, 2>> edges;

    Bounds bounds() const;
};

// Adds edges and keeps Mesh::edges canonical (deduplicated, sorted) once finish() runs.
// Degenerate edges (a vertex to itself) are counted and dropped.
class EdgeBuilder {
  public:
    void add(std::uint32_t a, std::uint32_t b);
    // Moves the deduplicated edges into `mesh` and returns how many duplicates were merged.
    std::size_t finish(Mesh& mesh);
    std::size_t degenerate() const { return degenerate_; }

  private:
    std::vector<std::array<std::uint32_t, 2>> edges_;
    std::size_t degenerate_ = 0;
};

}  // namespace fovea::models::scene
