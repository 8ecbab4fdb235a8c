#include "models/volume/volume.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <set>

namespace fovea::models::volume {

std::string_view to_string(VoxelType t) {
    switch (t) {
        case VoxelType::UInt8:
            return "uint8";
        case VoxelType::Int8:
            return "int8";
        case VoxelType::UInt16:
            return "uint16";
        case VoxelType::Int16:
            return "int16";
        case VoxelType::UInt32:
            return "uint32";
        case VoxelType::Int32:
            return "int32";
        case VoxelType::Float32:
            return "float";
        case VoxelType::Float64:
            return "double";
    }
    return "?";
}

std::size_t voxel_bytes(VoxelType t) {
    switch (t) {
        case VoxelType::UInt8:
        case VoxelType::Int8:
            return 1;
        case VoxelType::UInt16:
        case VoxelType::Int16:
            return 2;
        case VoxelType::UInt32:
        case VoxelType::Int32:
        case VoxelType::Float32:
            return 4;
        case VoxelType::Float64:
            return 8;
    }
    return 0;
}

std::pair<float, float> Volume::range() const {
    if (voxels.empty()) return {0.0f, 0.0f};
    const auto [lo, hi] = std::minmax_element(voxels.begin(), voxels.end());
    return {*lo, *hi};
}

void LabelTable::add(Label label) {
    const auto it = std::lower_bound(labels_.begin(), labels_.end(), label.value,
                                     [](const Label& l, int v) { return l.value < v; });
    if (it != labels_.end() && it->value == label.value)
        *it = std::move(label);
    else
        labels_.insert(it, std::move(label));
}

const Label* LabelTable::find(int value) const {
    const auto it = std::lower_bound(labels_.begin(), labels_.end(), value,
                                     [](const Label& l, int v) { return l.value < v; });
    return it != labels_.end() && it->value == value ? &*it : nullptr;
}

const Label* LabelTable::find(std::string_view name) const {
    for (const Label& l : labels_)
        if (l.name == name) return &l;
    return nullptr;
}

std::vector<int> distinct_labels(const Volume& labels) {
    // Label maps hold integers; a histogram over the value range is faster than a set
    // for the usual dense ranges, a set handles anything else.
    const auto [lo, hi] = labels.range();
    std::vector<int> out;
    if (labels.voxels.empty()) return out;
    if (hi - lo < 1 << 20) {
        std::vector<bool> seen(static_cast<std::size_t>(hi - lo) + 1);
        for (float v : labels.voxels) seen[static_cast<std::size_t>(std::lround(v - lo))] = true;
        for (std::size_t i = 0; i < seen.size(); ++i)
            if (seen[i]) out.push_back(static_cast<int>(lo) + static_cast<int>(i));
        return out;
    }
    std::set<int> s;
    for (float v : labels.voxels) s.insert(static_cast<int>(std::lround(v)));
    return {s.begin(), s.end()};
}

Volume threshold_segmentation(const Volume& intensity, const std::vector<float>& thresholds) {
    assert(std::is_sorted(thresholds.begin(), thresholds.end()));
    Volume out;
    out.dims = intensity.dims;
    out.spacing = intensity.spacing;
    out.index_to_world = intensity.index_to_world;
    out.geometry = intensity.geometry;
    out.stored_type = VoxelType::UInt16;
    out.source = intensity.source + " (threshold segmentation)";
    out.voxels.resize(intensity.voxels.size());
    for (std::size_t i = 0; i < intensity.voxels.size(); ++i) {
        const auto it = std::upper_bound(thresholds.begin(), thresholds.end(), intensity.voxels[i]);
        out.voxels[i] = static_cast<float>(it - thresholds.begin());
    }
    return out;
}

}  // namespace fovea::models::volume
