#pragma once
// The project loader, one function per section of the file, so each part of the
// schema lives beside the feature it configures. All of them report into the same
// Diagnostics and keep going after an error.

#include <filesystem>
#include <map>
#include <string>
#include <system_error>

#include <toml++/toml.h>

#include "models/diagnostic.h"
#include "runtime/detail/toml_reader.h"
#include "runtime/project.h"

namespace fovea::runtime::detail {

// The settings types the sections fill, by their short names (loader-private).
using adapters::can::BusConfig;
using adapters::modbus::DeviceEntry;
using adapters::modbus::PollEntry;
using adapters::modbus::RegisterEntry;
using adapters::sparkplug::SparkplugBusConfig;
using alarms::AlarmConfig;
using alarms::AlarmKind;
using alarms::AlarmSettings;
using alarms::SignalCondition;
using doi::DoiSettings;
using models::Location;
using models::SignalConfig;
using models::display::GroupConfig;
using models::display::SdofSettings;
using models::volume::VolumeConfig;
using models::volume::VolumeObjectConfig;
using models::volume::VolumeStyleConfig;

// std::filesystem::exists() and is_regular_file() throw where the file system cannot
// answer (a name over NAME_MAX, a loop of links); the loader asks without throwing, and
// such a path is refused by LoadContext::resolve() before it is asked about.
inline bool path_exists(const std::filesystem::path& path) {
    std::error_code ec;
    return std::filesystem::exists(path, ec);
}
inline bool is_file(const std::filesystem::path& path) {
    std::error_code ec;
    return std::filesystem::is_regular_file(path, ec);
}
// What keeps `path` from being a file to read, as the end of a sentence ("does not exist",
// "is a folder, not a file"); empty when it is one. `model = ""` names the project's folder:
// read as a file, a folder threw from the stream and ended the program.
inline std::string file_problem(const std::filesystem::path& path) {
    std::error_code ec;
    const auto status = std::filesystem::status(path, ec);
    if (std::filesystem::is_regular_file(status)) return {};
    if (std::filesystem::is_directory(status)) return "is a folder, not a file";
    return std::filesystem::exists(status) ? "is not a regular file" : "does not exist";
}

struct LoadContext {
    std::string file;
    std::filesystem::path dir;
    models::Diagnostics& diagnostics;
    bool allow_outside = false;  // [project] allow_outside

    // The path `written` for `key` at `at`, relative to the project file's folder. One
    // that leads out of the folder (models/written_path.h) is an error at `at` unless it
    // was written absolute or the project allows it (docs/project-file.md "Paths"):
    // nullopt then, its error given, so that the caller adds no second one ("does not
    // exist") for the same value.
    std::optional<std::filesystem::path> resolve(const toml::node& at, std::string_view key,
                                                 const std::string& written) const;
    void error(const Location& at, std::string message) const {
        diagnostics.error(at, std::move(message));
    }
};

// Names must be unique within their kind; the second one is the error, pointing back
// at the first.
class UniqueNames {
  public:
    UniqueNames(std::string kind, const LoadContext& ctx) : kind_(std::move(kind)), ctx_(ctx) {}
    void add(const std::string& name, const Location& where);

  private:
    std::string kind_;
    const LoadContext& ctx_;
    std::map<std::string, Location> seen_;
};

// Reads 'name' (required, restricted characters) and renames the reader to
// "[[kind]] 'name'" so later messages say which table they are about.
std::string read_name(TomlReader& r, const char* kind);

// `top` is the reader of the file's root table; each function takes its keys from it.
void read_project(TomlReader& top, Project& p, const LoadContext& ctx);  // [project]
void read_buses(TomlReader& top, Project& p, const LoadContext& ctx);    // [[bus]]
void read_record(TomlReader& top, Project& p, const LoadContext& ctx);   // [record]
void read_devices(TomlReader& top, Project& p, const LoadContext& ctx);  // [[device]]
void read_signals(TomlReader& top, Project& p, const LoadContext& ctx);  // [[signal]]
void read_alarms(TomlReader& top, Project& p, const LoadContext& ctx);   // [[alarm]], [alarms]
void read_doi(TomlReader& top, Project& p, const LoadContext& ctx);      // [doi]
void read_scene(TomlReader& top, Project& p, const LoadContext& ctx);    // [[anchor]]
void read_groups(TomlReader& top, Project& p, const LoadContext& ctx);   // [[group]]
void read_volume(TomlReader& top, Project& p,
                 const LoadContext& ctx);  // [volume], project_volume.cpp
void read_sdof(TomlReader& top, Project& p, const LoadContext& ctx);  // [sdof], project_sdof.cpp
void read_brushes(TomlReader& top, Project& p,
                  const LoadContext& ctx);  // [[brush]], project_brushes.cpp
void read_views(TomlReader& top, Project& p, const LoadContext& ctx);  // [[view]]
// What ties [[view]] to groups and anchors; after read_groups (project_views.cpp).
void check_views(const Project& p, const LoadContext& ctx);
// The keys of [camera], also a view's camera = { ... } (project_scene.cpp).
void read_camera_keys(TomlReader& r, const toml::table& t, models::scene::CameraSettings& c);

}  // namespace fovea::runtime::detail
