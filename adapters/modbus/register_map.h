#pragma once
// Register maps: checking them against the protocol's limits, and turning each poll
// group into the few requests that read it (adjacent registers coalesced).
// Thread contract: pure functions of their arguments; any thread.

#include <cstdint>
#include <string>
#include <vector>

#include "adapters/modbus/config.h"

namespace fovea::adapters::modbus {

// What is wrong with a device's configuration, and where: `poll` and `point` index
// DeviceConfig::polls and PollGroupConfig::points; -1 means the device (or the poll
// group) as a whole. The loader turns these into file:line:col diagnostics.
struct MapProblem {
    int poll = -1;
    int point = -1;
    std::string message;
};

// A device's register map as the poller reads it: the entry's poll groups with `count`
// expanded. Point k of a register entry is named signal + k and sits k widths (for type
// "bit": k bits) after the entry's address.
struct ExpandedDevice {
    DeviceConfig device;  // entry.device with its poll groups
    // origin[poll][point]: the register entry each point came from (units, messages).
    // Points into the entry.
    std::vector<std::vector<const RegisterEntry*>> origin;
};
ExpandedDevice expand_device(const DeviceEntry& entry);

// Every problem at once: limits (addresses, request sizes, unit id), types that do not
// fit the table, registers claimed twice (in any poll group of the device), signal names
// used twice, writes the protocol cannot do.
std::vector<MapProblem> check_device(const DeviceConfig& device, Transport transport);

// One read request: `count` registers (or bits) of `table` from `address`, and the
// points it feeds, by index into the poll group's points, in address order.
struct Request {
    Table table = Table::Holding;
    std::uint16_t address = 0;
    std::uint16_t count = 0;
    std::vector<std::uint32_t> points;
};

// The requests that read a poll group: points sorted by table and address, joined while
// the next one starts at most `max_gap` registers after the current request's end and the
// request stays within max_registers (FC 3/4) or max_bits (FC 1/2). Needs a device that
// passed check_device().
std::vector<Request> plan_group(const PollGroupConfig& group, const DeviceConfig& device);

}  // namespace fovea::adapters::modbus
