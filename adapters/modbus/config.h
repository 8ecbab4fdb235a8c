#pragma once
// Plain configuration of the Modbus poller: one serial line or TCP connection, the
// devices on it, their poll groups and register maps. The project loader fills these
// (runtime/project_devices.cpp); nothing here knows about TOML.
//
// Addresses are protocol (PDU) addresses, 0..65535, as on the wire (Modbus Application
// Protocol V1.1b3 §4.4): holding register "40001" in Modicon notation is address 0.

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "models/location.h"
#include "models/sample.h"

namespace fovea::adapters::modbus {

// The four data tables of MODBUS Application Protocol §4.3, read with FC 1, 2, 3, 4.
enum class Table : std::uint8_t { Coil, DiscreteInput, Holding, Input };

enum class DataType : std::uint8_t {
    Bool,  // one coil or discrete input
    Bit,   // one bit of a holding or input register
    Int16,
    UInt16,
    Int32,
    UInt32,
    Int64,
    UInt64,
    Float32,
    Float64,
};

// Word order: which register holds the most significant word of a 32/64-bit value
// (Big: the first, as the Modbus spec's big-endian rule suggests; Little: the last).
// Byte order: whether the two bytes of each register are swapped (Little) or not.
enum class Order : std::uint8_t { Big, Little };

std::string_view to_string(Table t);
std::string_view to_string(DataType t);
std::optional<Table> parse_table(std::string_view s);
std::optional<DataType> parse_data_type(std::string_view s);
// How many registers (or bits, for Bool) one value of this type occupies.
int width_of(DataType t);
bool is_bit_table(Table t);  // coils and discrete inputs

struct EnumLabel {
    std::int64_t value = 0;
    std::string label;

    bool operator==(const EnumLabel&) const = default;
};

// One signal read from the device.
struct PointConfig {
    std::string signal;
    models::SignalId id = models::kInvalidSignal;
    Table table = Table::Holding;
    int address = 0;  // 0..65535 (an int so that a map running past the end can be reported)
    DataType type = DataType::UInt16;
    std::uint8_t bit = 0;  // DataType::Bit: 0 (least significant) .. 15
    Order word_order = Order::Big;
    Order byte_order = Order::Big;
    double scale = 1.0;  // physical = raw * scale + offset
    double offset = 0.0;
    std::vector<EnumLabel> labels;  // empty: not an enumeration
    bool writable = false;          // writes are refused unless this is set

    bool operator==(const PointConfig&) const = default;
};

struct PollGroupConfig {
    std::string name;
    std::int64_t period_ns = 1'000'000'000;
    std::vector<PointConfig> points;

    bool operator==(const PollGroupConfig&) const = default;
};

struct DeviceConfig {
    std::string name;
    int unit_id = 1;
    std::int64_t response_timeout_ns = 500'000'000;  // first byte of the reply
    std::int64_t byte_timeout_ns = 100'000'000;      // between bytes of one reply
    int uncertain_after = 3;  // consecutive missed polls before Uncertain/last_usable
    int bad_after = 10;       // consecutive missed polls before Bad/no_communication
    std::int64_t backoff_min_ns = 100'000'000;  // first wait before reconnecting
    std::int64_t backoff_max_ns = 10'000'000'000;
    int max_registers = 125;          // per request, FC 3/4 (§6.3: 1..125)
    int max_bits = 2000;              // per request, FC 1/2 (§6.1: 1..2000)
    int max_gap = 0;                  // unused registers a request may span to join two blocks
    std::filesystem::path write_log;  // where writes are journalled; empty: stderr
    std::vector<PollGroupConfig> polls;

    bool operator==(const DeviceConfig&) const = default;
};

enum class Transport : std::uint8_t { Tcp, Rtu };

// How a line is reached: one TCP connection or one serial port.
struct LinkConfig {
    Transport transport = Transport::Tcp;
    std::string host = "127.0.0.1";  // tcp
    int port = 502;
    std::int64_t connect_timeout_ns = 2'000'000'000;
    std::string serial;  // rtu: "/dev/ttyUSB0"
    int baud = 19200;
    char parity = 'E';  // 'N', 'E', 'O'; even is the Modbus serial default (V1.02 §2.5.1)
    int data_bits = 8;
    int stop_bits = 1;

    bool operator==(const LinkConfig&) const = default;
};

// One connection (TCP) or one serial line (RTU) and the devices reached through it.
// Each line is polled by its own thread with its own libmodbus context.
struct LineConfig : LinkConfig {
    std::string name;  // shown in status and logs
    std::vector<DeviceConfig> devices;
};

// ---- the register map as a project writes it ([[device]], runtime/project_devices.cpp)

// [[device.poll.register]]: one entry. With count > 1 it stands for `count` consecutive
// points named signal0, signal1, ... (expand_device(), register_map.h).
struct RegisterEntry {
    models::Location where;
    PointConfig point;  // signal (or the name prefix), table, address, type ...
    int count = 1;
    std::string unit;
    std::string description;

    bool operator==(const RegisterEntry&) const = default;
};

// [[device.poll]]: registers read together every `period` (also their expected period).
struct PollEntry {
    models::Location where;
    std::string name;
    std::int64_t period_ns = 1'000'000'000;
    std::vector<RegisterEntry> registers;

    bool operator==(const PollEntry&) const = default;
};

// [[device]]: a Modbus device and the link it is reached through. `device` holds its
// name and settings (unit id, timeouts, quality thresholds, backoff, request limits,
// write log); its poll groups are `polls`, expanded into `device.polls` by
// expand_device().
struct DeviceEntry {
    models::Location where;
    LinkConfig link;
    DeviceConfig device;
    std::vector<PollEntry> polls;

    bool operator==(const DeviceEntry&) const = default;
};

}  // namespace fovea::adapters::modbus
