#pragma once
// A volume prepared for two-level rendering: intensities normalised to 16 bits, one
// object index per voxel (from the label map), gradients precomputed and quantised
// (thesis section 2.3.4 and 3.4.1: 8-bit components, interpolated when sampled), and
// 8^3 bricks that record value and gradient ranges and which objects they hold, so
// that empty space is skipped per object and per style.
// Thread contract: built once (build() uses `threads` workers), then immutable; any
// number of renders may read it at the same time.

#include <array>
#include <bit>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <glm/vec3.hpp>

#include "instruments/volume/style.h"
#include "models/expected.h"
#include "models/volume/volume.h"

namespace fovea::instruments::volume {

struct VolumeObject {
    int label = 0;           // the label value in the map
    std::string name;        // from the label table, else "label N"
    glm::vec3 colour{0.8f};  // from the label table, else a distinct hue
    std::size_t voxels = 0;
    float value_min = 0, value_max = 0;  // normalised intensity range of its voxels
    float sample_max =
        0;  // largest value a trilinear sample inside it can take (3^3 neighbourhood)
};

struct BuildOptions {
    GradientEstimator gradients = GradientEstimator::Regression;
    int threads = 2;
};

class RenderVolume {
  public:
    static constexpr int kBrick = 8;

    // `labels` may be null (one object, label 1, for every voxel above the minimum;
    // label 0 for the rest). With a label map, its grid must equal the intensity grid.
    static models::Expected<std::shared_ptr<const RenderVolume>, std::string> build(
        const models::volume::Volume& intensity, const models::volume::Volume* labels,
        const models::volume::LabelTable& table, const BuildOptions& options = {});

    glm::ivec3 dims() const { return dims_; }
    glm::vec3 spacing() const { return spacing_; }
    glm::vec3 extent() const { return glm::vec3(dims_) * spacing_; }  // world size of the box
    float value_min() const { return vmin_; }
    float value_max() const { return vmax_; }
    float to_value(float normalised) const { return vmin_ + normalised * (vmax_ - vmin_); }
    // World length of a gradient unit: |grad| = 1 means a full value range per ...
    float gradient_max() const { return gradient_max_; }  // in normalised units per mm
    const std::vector<VolumeObject>& objects() const { return objects_; }
    int object_index(int label) const;                      // -1 when the label is absent
    int find_object(std::string_view label_or_name) const;  // "3" or "liver"; -1 if none

    // Raw access for the renderer. The intensity and gradient grids carry a one-voxel
    // border that copies their faces, so a trilinear read anywhere in the box
    // [-0.5, n - 0.5]^3 needs no clamping and gives what clamping would; voxel(i, j, k)
    // is the index of a voxel (-1 and n address the border), stride_y() and stride_z()
    // the steps in j and k.
    const std::uint16_t* intensity() const { return intensity_.data(); }
    const std::int8_t* gradients() const { return gradients_.data(); }  // gx gy gz |g| per voxel
    // The largest |g| byte that a trilinear read can meet, per cell: entry v for the cell
    // whose lower corner is the bordered voxel v, the maximum over its eight corners. One
    // byte read instead of eight where contours only need to know that the gradient is
    // small.
    const std::uint8_t* gradient_bound() const { return gradient_bound_.data(); }
    std::size_t stride_y() const { return static_cast<std::size_t>(dims_.x) + 2; }
    std::size_t stride_z() const { return stride_y() * (static_cast<std::size_t>(dims_.y) + 2); }
    std::size_t voxel(int i, int j, int k) const {
        return static_cast<std::size_t>(i + 1) + static_cast<std::size_t>(j + 1) * stride_y() +
               static_cast<std::size_t>(k + 1) * stride_z();
    }
    struct Brick {
        std::uint16_t min = 0, max = 0;  // intensity over the brick and a one-voxel apron
        std::uint8_t gradient_max = 0;   // quantised magnitude, same region
        std::uint32_t first = 0;         // objects present: brick_objects()[first, first + count)
        std::uint16_t count = 0;
        // With two to four objects: its first label_masks() entry.
        std::uint32_t labels = kNoLabelMask;
    };
    // Which voxel of a brick of two to four objects holds which: the object's place in
    // the brick's list as bit planes, one bit per voxel (bit i + kBrick (j + kBrick k) for
    // voxel (i, j, k) from the brick's corner). Two objects have one plane (set: the
    // second object), three or four have two (place = plane 0 + 2 plane 1), in
    // consecutive entries. A brick's labels in a cache line or two, where the object map
    // takes up to 16.
    static constexpr int kMaxMaskedObjects = 4;
    static constexpr std::uint32_t kNoLabelMask = 0xffffffffu;
    using LabelMask = std::array<std::uint64_t, kBrick * kBrick * kBrick / 64>;
    const std::vector<LabelMask>& label_masks() const { return label_masks_; }
    glm::ivec3 brick_dims() const { return brick_dims_; }
    // The object index of every voxel, stored brick by brick: kBrickVoxels entries per
    // brick (i fastest; the far faces' partial bricks padded), so that the labels a ray
    // reads inside a brick lie in its kilobyte, where the rows of a linear grid would
    // take a cache line each. One spare entry at the end keeps a 32-bit read of the
    // last one inside. object_slot(i, j, k) is the entry of voxel (i, j, k) of the box.
    static constexpr int kBrickVoxels = kBrick * kBrick * kBrick;
    const std::uint16_t* objects_by_brick() const { return objects_map_.data(); }
    std::size_t object_slot(int i, int j, int k) const {
        return object_slot(i, j, k, brick_dims_.x, brick_dims_.x * brick_dims_.y);
    }
    static std::size_t object_slot(int i, int j, int k, int bricks_x, int bricks_xy) {
        constexpr int kLow = kBrick - 1, kShift = std::countr_zero(unsigned{kBrick});
        const int brick = (i >> kShift) + bricks_x * (j >> kShift) + bricks_xy * (k >> kShift);
        const int local = (i & kLow) + kBrick * ((j & kLow) + kBrick * (k & kLow));
        return static_cast<std::size_t>(brick) * kBrickVoxels + static_cast<std::size_t>(local);
    }
    std::uint16_t object_at(int i, int j, int k) const {
        return objects_map_[object_slot(i, j, k)];
    }
    const std::vector<Brick>& bricks() const { return bricks_; }
    const std::vector<std::uint16_t>& brick_objects() const { return brick_objects_; }

  private:
    glm::ivec3 dims_{0};
    glm::vec3 spacing_{1.0f};
    float vmin_ = 0, vmax_ = 1, gradient_max_ = 1;
    std::vector<std::uint16_t> intensity_;
    std::vector<std::uint16_t> objects_map_;
    std::vector<std::int8_t> gradients_;
    std::vector<std::uint8_t> gradient_bound_;
    std::vector<VolumeObject> objects_;
    glm::ivec3 brick_dims_{0};
    std::vector<Brick> bricks_;
    std::vector<std::uint16_t> brick_objects_;
    std::vector<LabelMask> label_masks_;

    void compute_gradients(GradientEstimator estimator, int threads);
    void compute_sample_maxima();
    void compute_bricks(int threads);
    void add_borders();
    void store_objects_by_brick();
};

}  // namespace fovea::instruments::volume
