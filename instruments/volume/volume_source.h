#pragma once
// Where a rendered volume comes from: a file (any format models/volume reads) or the
// built-in engine phantom, an optional label map with its table (from the map's NIfTI
// extension, a JSON table beside it, or one given explicitly), or a threshold
// segmentation when there is no map. Shared by `fovea volume`, the panel and the
// project's [volume] section. Any thread.

#include <memory>
#include <string>
#include <vector>

#include "instruments/volume/render_volume.h"
#include "models/expected.h"

namespace fovea::instruments::volume {

struct VolumeSource {
    std::string volume;       // a path, or "phantom" / "phantom:SIZE" (engine phantom, default 128)
    std::string labels;       // label map path (same grid); empty: none
    std::string label_table;  // JSON or Caret XML table; empty: from the map or beside it
    std::vector<float> thresholds;  // threshold segmentation (data values) when there is no map
    BuildOptions build;
};

// Errors name the file and, for headers, where in it ("ct.nii.gz: error: byte 70
// (datatype): ...").
models::Expected<std::shared_ptr<const RenderVolume>, models::Diagnostic> open_volume(
    const VolumeSource& source);

}  // namespace fovea::instruments::volume
