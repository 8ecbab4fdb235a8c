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
};

struct DeviceConfig {
    enum class Kind { ModbusTcp, ModbusRtu };
    Location where;
    std::string name;
    Kind kind = Kind::ModbusTcp;
    std::string host;             // modbus-tcp
    int port = 502;
    std::string serial;           // modbus-rtu: /dev/ttyUSB0
    int baud = 19200;
    int unit_id = 1;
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

enum class AlarmKind { HiHi, Hi, Lo, LoLo, RateOfChange, Deviation, State, Stale };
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
    std::int64_t realarm_ns = 0;       // 0: no re-alarm
    AlarmPriority priority = AlarmPriority::Medium;
    std::string message;
};

struct AnchorConfig {
    Location where;
    std::string name;
    std::array<double, 3> position{};
};

struct GroupConfig {
    Location where;
    std::string name;
    std::string caption;
    std::vector<std::string> signals;
    std::string anchor;               // name of an [[anchor]]; empty: unanchored
    std::vector<std::string> levels;  // level of detail tree, coarse to fine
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
    std::vector<AnchorConfig> anchors;
    std::vector<GroupConfig> groups;
};

// Parses and checks one project file on its own (syntax, keys, types, values, names
// unique). Whether the signals it names exist is checked when a Session is built,
// because sources define signals too.
models::Expected<Project, models::Diagnostics> load_project(const std::filesystem::path& file);

std::string_view to_string(AlarmKind k);
std::string_view to_string(AlarmPriority p);

}  // namespace fovea::runtime
