#pragma once
// Turns a project's [volume] section into what the renderer and the panel use: the
// prepared volume, a FocusContext with each object's style (linked objects get their
// focus and context styles) and the global mode. Any thread; no Qt.

#include <memory>
#include <string>
#include <vector>

#include "instruments/volume/focus_context.h"
#include "instruments/volume/render_volume.h"
#include "models/expected.h"
#include "runtime/project.h"

namespace fovea::runtime::app {

struct VolumeSetup {
    std::shared_ptr<const instruments::volume::RenderVolume> volume;
    std::unique_ptr<instruments::volume::FocusContext> focus_context;
    instruments::volume::GlobalMode global = instruments::volume::GlobalMode::Dvr;
};

// Errors name the file and line of the offending [[volume.object]].
models::Expected<VolumeSetup, models::Diagnostic> setup_volume(
    const models::volume::VolumeConfig& config, int threads);

// A style from its project form, starting from the object's defaults.
instruments::volume::ObjectStyle to_style(const instruments::volume::RenderVolume& rv, int object,
                                          const models::volume::VolumeStyleConfig& c);

}  // namespace fovea::runtime::app
