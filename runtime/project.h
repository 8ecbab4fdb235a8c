#pragma once
// A project file as loaded: what to listen to, what each signal means, which alarms to
// raise and how to show it (reference: docs/project-file.md). Each module owns the
// settings it runs on; a Project only bundles them, so the loader fills them and the
// writer writes them without copies in between. Relative paths are already resolved
// against the project's folder. Plain data: any thread.

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "adapters/can/bus_config.h"
#include "adapters/can/recorder.h"
#include "adapters/modbus/config.h"
#include "adapters/sparkplug/bus_config.h"
#include "layouts/board_layout.h"
#include "models/diagnostic.h"
#include "models/display/brush_config.h"
#include "models/display/group_config.h"
#include "models/display/sdof_settings.h"
#include "models/expected.h"
#include "models/scene/anchor.h"
#include "models/scene/camera.h"
#include "models/scene/view.h"
#include "models/signal_config.h"
#include "models/volume/volume_config.h"
#include "runtime/alarms/alarm_config.h"
#include "runtime/doi/doi_settings.h"

namespace fovea::runtime {

struct Project {
    std::filesystem::path file;
    std::filesystem::path dir;
    // [project]
    std::string name;
    std::string description;
    std::int64_t history_ns = 600'000'000'000;
    double stale_factor = 3.0;
    std::optional<std::filesystem::path> model;  // 3D model (OBJ)
    // A 2D board's picture (SVG, PNG or JPEG), exclusive with `model`: anchors are
    // written [x, y] in its pixels. Where it was written, for the errors of its loading.
    std::optional<std::filesystem::path> backdrop;
    models::Location backdrop_where;
    bool editable = true;  // false: the window's edit mode is locked (a control room's board)
    // Relative paths may lead out of the file's folder (docs/project-file.md "Paths").
    bool allow_outside = false;

    std::vector<adapters::can::BusConfig> buses;  // [[bus]] (CAN and simulated)
    // [[bus]] kind = "sparkplug" (a control room's brokers)
    std::vector<adapters::sparkplug::SparkplugBusConfig> sparkplug_buses;
    adapters::can::RecordSettings record;                // [record]
    std::vector<adapters::modbus::DeviceEntry> devices;  // [[device]]
    std::vector<models::SignalConfig> signals;           // [[signal]]
    std::vector<alarms::AlarmConfig> alarms;             // [[alarm]]
    alarms::AlarmSettings alarm_settings;                // [alarms]
    doi::DoiSettings doi;                                // [doi]
    std::vector<models::scene::Anchor> anchors;          // [[anchor]]
    models::scene::CameraSettings camera;                // [camera]
    layouts::BoardConfig layout;                         // [layout]
    std::vector<models::display::GroupConfig> groups;    // [[group]]
    std::optional<models::volume::VolumeConfig> volume;  // [volume]
    models::display::SdofSettings sdof;                  // [sdof]
    std::vector<models::display::BrushConfig> brushes;   // [[brush]]
    // [[view]]: the window's tabs; none: one board of every group (runtime/project_views.h)
    std::vector<models::scene::View> views;
    // Not in the file: the file has no [[group]] and the groups and their anchors were
    // generated when it was opened (runtime/authoring/generated_board.h).
    bool board_generated = false;

    // Equal when they say the same; where each value was written does not count
    // (models::Location), the file's own path does.
    bool operator==(const Project&) const = default;
};

// A 2D board (a backdrop, or anchors written [x, y]): pan and zoom instead of orbit. A
// project with [[view]] tables decides this per view (runtime/project_views.h).
bool planar_board(const Project& project);

// Parses and checks one project file on its own (syntax, keys, types, values, names
// unique). Whether the signals it names exist is checked when a Session is built,
// because sources define signals too.
models::Expected<Project, models::Diagnostics> load_project(const std::filesystem::path& file);

// The same for the text of a project file that is not (or not yet) on disk: `file` names
// it in messages and its folder resolves relative paths (saving in place checks the text
// it is about to write this way, project_edit.h).
models::Expected<Project, models::Diagnostics> load_project_text(std::string_view text,
                                                                 const std::filesystem::path& file);

}  // namespace fovea::runtime
