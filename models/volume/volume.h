#pragma once
// A scalar volume on a regular grid, and the label tables that name the objects of a
// label map. Plain data: loaders fill it once, then any thread may read it.

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <glm/mat4x4.hpp>

namespace fovea::models::volume {

// The voxel type as stored in the file; values are held as float after loading
// (exact for every integer type up to 24 bits, which covers all label maps seen).
enum class VoxelType { UInt8, Int8, UInt16, Int16, UInt32, Int32, Float32, Float64 };
std::string_view to_string(VoxelType t);
std::size_t voxel_bytes(VoxelType t);

// Which header fields gave the index-to-world transform.
enum class Geometry {
    Spacing,  // spacing (and origin) only, axes aligned with the world
    Qform,    // NIfTI qform (quaternion)
    Sform,    // NIfTI sform (affine rows), or a full direction matrix (NRRD, MetaImage)
};

struct Volume {
    std::array<int, 3> dims{};               // voxels along i, j, k (i fastest in memory)
    std::array<double, 3> spacing{1, 1, 1};  // voxel size along i, j, k (mm for scans)
    glm::dmat4 index_to_world{1.0};          // (i, j, k, 1) -> world position (column-major)
    Geometry geometry = Geometry::Spacing;
    VoxelType stored_type = VoxelType::Float32;
    std::vector<float> voxels;  // scaled values (NIfTI scl_slope applied)
    std::string source;         // the file it came from, for messages

    std::size_t size() const {
        return static_cast<std::size_t>(dims[0]) * static_cast<std::size_t>(dims[1]) *
               static_cast<std::size_t>(dims[2]);
    }
    std::size_t index(int i, int j, int k) const {
        return (static_cast<std::size_t>(k) * static_cast<std::size_t>(dims[1]) +
                static_cast<std::size_t>(j)) *
                   static_cast<std::size_t>(dims[0]) +
               static_cast<std::size_t>(i);
    }
    float at(int i, int j, int k) const { return voxels[index(i, j, k)]; }
    // Smallest and largest voxel value ({0, 0} when empty).
    std::pair<float, float> range() const;
    bool same_grid(const Volume& other) const { return dims == other.dims; }
};

struct Label {
    int value = 0;
    std::string name;
    std::array<std::uint8_t, 4> rgba{200, 200, 200, 255};
};

// Names and colours of label values. Sparse values are fine (an atlas uses 0..1606).
class LabelTable {
  public:
    void add(Label label);
    const Label* find(int value) const;
    const Label* find(std::string_view name) const;
    const std::vector<Label>& all() const { return labels_; }
    bool empty() const { return labels_.empty(); }
    std::size_t size() const { return labels_.size(); }

  private:
    std::vector<Label> labels_;  // sorted by value
};

// The distinct values of a label map, ascending (0, the background, included if present).
std::vector<int> distinct_labels(const Volume& labels);

// Threshold segmentation (thesis section 2.4.3): voxels below thresholds[0] get label 0,
// voxels in [thresholds[n-1], thresholds[n]) label n. `thresholds` must be ascending.
Volume threshold_segmentation(const Volume& intensity, const std::vector<float>& thresholds);

}  // namespace fovea::models::volume
