#pragma once
// [volume]: the segmented volume shown by the two-level volume rendering panel, its
// objects' styles, and the signals that put an object in focus (reference:
// docs/project-file.md). Style values are fractions of the volume's value range (window,
// iso) or of its largest gradient (gradient_window). The application turns these into
// the renderer's styles (runtime/app/volume_project.cpp). Plain data: any thread.

#include <array>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "models/location.h"

namespace fovea::models::volume {

struct VolumeStyleConfig {
    models::Location where;
    std::string mode;                             // dvr, mip, lmip, surface, xray, contour, hide
    std::optional<std::array<double, 3>> colour;  // 0..1, from "#rrggbb"
    std::optional<double> opacity;
    std::optional<std::array<double, 2>> window;  // DVR ramp / MIP and x-ray window
    std::optional<double> alpha;                  // DVR opacity per voxel at the top of the window
    std::optional<double> iso;                    // surface isovalue; absent: the label boundary
    std::optional<std::string> contour;           // mip, lmip, depth, blend
    std::optional<std::array<double, 2>> gradient_window;
    std::optional<int> exponent;
    std::optional<int> level_lines;
    std::optional<bool> shaded;

    bool operator==(const VolumeStyleConfig&) const = default;
};

struct VolumeObjectConfig {
    models::Location where;
    std::string object;                      // label value ("4") or name ("coolant_channels")
    std::vector<std::string> signals;        // linked signals: their DOI picks focus or context
    std::optional<VolumeStyleConfig> style;  // unlinked objects
    std::optional<VolumeStyleConfig> focus;  // linked objects
    std::optional<VolumeStyleConfig> context;

    bool operator==(const VolumeObjectConfig&) const = default;
};

struct VolumeConfig {
    models::Location where;
    std::optional<std::filesystem::path> file;  // a volume file, or
    int phantom = 0;                            // the engine phantom of this size
    std::optional<std::filesystem::path> labels;
    std::optional<std::filesystem::path> label_table;
    std::vector<double> thresholds;
    std::string global = "dvr";            // or "mip" (MIP of MIP)
    std::string gradients = "regression";  // or "central"
    std::vector<VolumeObjectConfig> objects;

    bool operator==(const VolumeConfig&) const = default;
};

}  // namespace fovea::models::volume
