#pragma once
// A project file as loaded: what to listen to, what each signal means, which alarms
// to raise and how to show it. Reference: docs/project-file.md.
// Plain data; relative paths are already resolved against the project's folder.

#include <array>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "adapters/modbus/config.h"
#include "instruments/spec.h"
#include "models/diagnostic.h"
#include "models/expected.h"

namespace fovea::runtime {

// Where something was written, for messages that point back into the file.
struct Location {
    std::string file;
    int line = 0;
    int column = 0;
};

struct BusConfig {
    enum class Kind { Sim, SocketCan };
    Location where;
    std::string name;
    Kind kind = Kind::Sim;
    // kind = "sim"
    std::uint64_t seed = 1;
    double speed = 1.0;  // 0 = as fast as possible
    // kind = "socketcan"
    std::string interface;
    std::vector<std::filesystem::path> dbc;
    bool fd = false;
    bool transmit = false;  // listen-only unless the project says so
    bool j1939 = false;
    bool record = true;  // recorded whenever recording is on ([record], --record)
};

// [record]: recording of live CAN buses as candump logs (adapters/can/recorder.h). On
// when `dir` is set or `fovea run --record DIR` asks (the command line wins).
struct RecordConfig {
    Location where;
    std::optional<std::filesystem::path> dir;
    std::int64_t flush_ns = 1'000'000'000;  // at most this much data at risk on a crash
    std::uint64_t rotate_bytes = 0;         // start a new file beyond this size (0: never)
    std::int64_t rotate_ns = 0;             // ... or after this long (0: never)
    bool sync = false;                      // fdatasync every flush (power-loss safety)
};

// [[device.poll.register]]: one register-map entry (runtime/project_devices.cpp). With
// count > 1 it stands for `count` consecutive points named signal0, signal1, ...
struct ModbusRegisterConfig {
    Location where;
    adapters::modbus::PointConfig point;  // signal (or the name prefix), table, address, type ...
    int count = 1;
    std::string unit;
    std::string description;
};

// [[device.poll]]: registers read together every `period` (also their expected period).
struct ModbusPollConfig {
    Location where;
    std::string name;
    std::int64_t period_ns = 1'000'000'000;
    std::vector<ModbusRegisterConfig> registers;
};

// [[device]]: a Modbus device. The Session turns it into the poller's plain configs
// (adapters/modbus/config.h) in runtime::detail::make_modbus_sources().
struct DeviceConfig {
    enum class Kind { ModbusTcp, ModbusRtu };
    Location where;
    std::string name;
    Kind kind = Kind::ModbusTcp;
    std::string host;  // modbus-tcp
    int port = 502;
    std::int64_t connect_timeout_ns = 2'000'000'000;
    std::string serial;  // modbus-rtu: /dev/ttyUSB0
    int baud = 19200;
    char parity = 'E';
    int data_bits = 8;
    int stop_bits = 1;
    // Unit id, timeouts, quality thresholds, backoff, request limits, write log; `polls` unused
    // here.
    adapters::modbus::DeviceConfig settings;
    std::vector<ModbusPollConfig> polls;
};

// Declares a signal or overrides what its source says about it.
struct SignalConfig {
    Location where;
    std::string name;
    std::optional<std::string> unit;
    std::optional<double> min;
    std::optional<double> max;
    std::optional<std::int64_t> period_ns;
    std::optional<std::string> description;
};

// A condition on a signal, written "vehicle_speed < 3" (suppression by design).
struct SignalCondition {
    enum class Op { Less, LessEqual, Greater, GreaterEqual, Equal, NotEqual };
    Location where;
    std::string signal;
    Op op = Op::Less;
    double value = 0.0;
};

enum class AlarmKind { HiHi, Hi, Lo, LoLo, RateOfChange, Deviation, State, Stale, BadQuality };
enum class AlarmPriority { Critical, High, Medium, Low };

struct AlarmConfig {
    Location where;
    std::string name;
    AlarmKind kind = AlarmKind::Hi;
    std::vector<std::string> signals;  // one, or the redundant set for kind = "deviation"
    double limit = 0.0;                // threshold, rate per second, deviation or state value
    double deadband = 0.0;
    std::int64_t on_delay_ns = 0;
    std::int64_t off_delay_ns = 0;
    std::int64_t realarm_ns = 0;  // 0: no re-alarm
    AlarmPriority priority = AlarmPriority::Medium;
    std::string message;
    // kind = "state": active while bit N of the (integer) value is set, instead of value == limit.
    std::optional<int> bit;
    // kind = "rate": which way counts, and over how long the change is measured.
    enum class Direction { Either, Rising, Falling };
    Direction direction = Direction::Either;
    std::int64_t rate_window_ns = 1'000'000'000;
    // Suppressed by design while any of these holds (and suppress_hold after).
    std::vector<SignalCondition> suppress_when;
    std::int64_t suppress_hold_ns = 0;
    bool out_of_service = false;  // starts removed from service
};

// [alarms]: what applies to every alarm (shelving persistence, EEMUA 191 KPI thresholds).
struct AlarmSettings {
    std::optional<std::filesystem::path> shelving_file;       // none: shelving is not persisted
    std::int64_t max_shelve_ns = 8 * 3'600'000'000'000;       // longest timed shelving allowed
    std::int64_t kpi_window_ns = 600'000'000'000;             // "alarms per 10 minutes"
    int flood_start = 10;                                     // more than this in the window: flood
    int flood_end = 5;                                        // fewer than this: the flood is over
    int chatter_count = 3;                                    // this many activations ...
    std::int64_t chatter_window_ns = 60'000'000'000;          // ... within this long: chattering
    std::int64_t standing_after_ns = 24 * 3'600'000'000'000;  // active this long: long-standing
};

// [doi]: how alarm state, pointer, focus region and pins become a degree of interest.
struct DoiSettings {
    enum class Region { None, Centre, Golden };
    double unacknowledged = 1.0;  // DOI of an unacknowledged alarm (before priority weighting)
    double returned_unacknowledged = 0.85;
    double acknowledged = 0.6;
    std::int64_t fade_ns = 30'000'000'000;  // after return to normal, fades to 0 over this long
    double lens_radius_px = 240;            // the pointer's magic lens reaches this far ...
    double lens_inner_px = 48;              // ... and gives full interest within this
    Region region = Region::None;           // a fixed focus area on screen
    double region_radius_px = 200;
    double region_weight = 0.5;
    double flood_attenuation = 0.7;      // during a flood, alarms other than first-out
    std::int64_t rise_ns = 150'000'000;  // smoothing time constants
    std::int64_t fall_ns = 800'000'000;
    double max_rate = 2.0;  // largest DOI change per second
};

struct AnchorConfig {
    Location where;
    std::string name;
    std::array<double, 3> position{};
};

// [camera]: the view the board opens with (models/scene/camera.h, runtime/project_scene.cpp).
// Without `distance` or `target` the camera frames the model.
struct CameraConfig {
    Location where;
    double azimuth_deg = 35.0;    // about z, from +x
    double elevation_deg = 25.0;  // above the x-y plane
    double fov_deg = 35.0;
    bool orthographic = false;
    std::optional<double> distance;
    std::optional<std::array<double, 3>> target;
};

// [layout]: the LOD budget and the spring solver (layouts/, runtime/project_scene.cpp).
struct LayoutConfig {
    Location where;
    double fill = 0.4;             // fraction of the board instruments may cover
    double min_distance_px = 6.0;  // instruments repel below this gap
    double hysteresis = 0.05;      // bonus per unit DOI for keeping a level
    bool doi_caps_level = true;    // a group rises only to the level its DOI calls for
};

// One level of a group's level-of-detail tree: its kind and every instrument option,
// the group's keys overridden by the level's own (instruments/spec.h, Qt-free).
struct LevelConfig {
    Location where;
    instruments::Level level;
};

struct GroupConfig {
    Location where;
    std::string name;
    std::string caption;
    std::vector<std::string> signals;
    std::string anchor;               // name of an [[anchor]]; empty: unanchored
    std::vector<std::string> levels;  // level of detail tree, coarse to fine: the kinds' names
    std::vector<LevelConfig>
        lod;  // the same levels with their options (the default tree if none given)
    std::vector<std::string>
        labels;  // short label per signal for multi-instruments; empty: signal names
    std::optional<std::string> unit;  // overrides the signals' unit
    std::optional<double> min, max;   // scale range; default: the signals' ranges
    instruments::ValidRange valid;    // valid_min, valid_max, valid_message
};

// [volume]: the segmented volume shown by the two-level volume rendering panel.
// Style values are fractions of the volume's value range (window, iso) or of its
// largest gradient (gradient_window); see docs/project-file.md.
struct VolumeStyleConfig {
    Location where;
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
};

struct VolumeObjectConfig {
    Location where;
    std::string object;                      // label value ("4") or name ("coolant_channels")
    std::vector<std::string> signals;        // linked signals: their DOI picks focus or context
    std::optional<VolumeStyleConfig> style;  // unlinked objects
    std::optional<VolumeStyleConfig> focus;  // linked objects
    std::optional<VolumeStyleConfig> context;
};

struct VolumeConfig {
    Location where;
    std::optional<std::filesystem::path> file;  // a volume file, or
    int phantom = 0;                            // the engine phantom of this size
    std::optional<std::filesystem::path> labels;
    std::optional<std::filesystem::path> label_table;
    std::vector<double> thresholds;
    std::string global = "dvr";            // or "mip" (MIP of MIP)
    std::string gradients = "regression";  // or "central"
    std::vector<VolumeObjectConfig> objects;
};

// [sdof]: semantic depth of field (instruments/sdof, thesis chapter 6). Blurs are in
// pixels; relevance is the signal's DOI. The display calibration is not here: it is
// the user's setting (QSettings), because it depends on the screen, not the plant.
struct SdofConfig {
    Location where;
    bool present = false;    // the file has an [sdof] table
    bool enabled = true;     // blur the overview panel by relevance
    bool board = false;      // also blur the board's context instruments by their DOI
    double threshold = 0.5;  // t: relevance at or above it is sharp
    double step = 2.0;       // h: the blur just below t
    double max_blur = 8.0;   // b_max: the blur at relevance 0
    std::int64_t transition_ns = 400'000'000;  // blur changes are animated this long
    bool auto_focus = true;                    // all sharp after an idle time
    std::int64_t auto_focus_after_ns = 10'000'000'000;
    std::int64_t window_ns = 60'000'000'000;  // what an overview sparkline spans
    int passes = 3;  // box passes: 1 box, 2 triangle, 3 close to a Gaussian
    double reduce_above =
        10.0;  // blurs above this (px) are filtered at reduced resolution; 0: never
};

struct Project {
    std::filesystem::path file;
    std::filesystem::path dir;
    std::string name;
    std::string description;
    std::int64_t history_ns = 600'000'000'000;
    double stale_factor = 3.0;
    std::optional<std::filesystem::path> model;  // 3D model (OBJ)
    std::vector<BusConfig> buses;
    std::vector<DeviceConfig> devices;
    std::vector<SignalConfig> signals;
    std::vector<AlarmConfig> alarms;
    AlarmSettings alarm_settings;
    DoiSettings doi;
    std::vector<AnchorConfig> anchors;
    CameraConfig camera;
    LayoutConfig layout;
    std::vector<GroupConfig> groups;
    RecordConfig record;
    std::optional<VolumeConfig> volume;  // [volume]
    SdofConfig sdof;                     // [sdof]
};

// Parses and checks one project file on its own (syntax, keys, types, values, names
// unique). Whether the signals it names exist is checked when a Session is built,
// because sources define signals too.
models::Expected<Project, models::Diagnostics> load_project(const std::filesystem::path& file);

std::string_view to_string(AlarmKind k);
std::string_view to_string(AlarmPriority p);

}  // namespace fovea::runtime
