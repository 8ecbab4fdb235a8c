#include "adapters/modbus/register_map.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <tuple>

#include <fmt/format.h>

namespace fovea::adapters::modbus {

ExpandedDevice expand_device(const DeviceEntry& entry) {
    ExpandedDevice out;
    out.device = entry.device;
    out.device.polls.clear();
    for (const PollEntry& poll : entry.polls) {
        PollGroupConfig group{.name = poll.name, .period_ns = poll.period_ns};
        auto& origin = out.origin.emplace_back();
        for (const RegisterEntry& reg : poll.registers) {
            const int width = width_of(reg.point.type);
            for (int k = 0; k < reg.count; ++k) {
                PointConfig p = reg.point;
                if (reg.count > 1) p.signal += std::to_string(k);
                if (p.type == DataType::Bit) {
                    const int bit = reg.point.bit + k;
                    p.address = reg.point.address + bit / 16;
                    p.bit = static_cast<std::uint8_t>(bit % 16);
                } else {
                    p.address =
                        reg.point.address + k * width;  // past 65535: check_device() says so
                }
                group.points.push_back(std::move(p));
                origin.push_back(&reg);
            }
        }
        out.device.polls.push_back(std::move(group));
    }
    return out;
}

namespace {

// MODBUS Application Protocol V1.1b3 §6.1-6.4: quantities per read request.
constexpr int kMaxReadRegisters = 125;
constexpr int kMaxReadBits = 2000;

bool is_integer_type(DataType t) {
    return t != DataType::Float32 && t != DataType::Float64;
}

std::string describe(const PointConfig& p) {
    const int last = p.address + width_of(p.type) - 1;
    std::string where = last > p.address
                            ? fmt::format("{} {}..{}", to_string(p.table), p.address, last)
                            : fmt::format("{} {}", to_string(p.table), p.address);
    if (p.type == DataType::Bit) where += fmt::format(" bit {}", p.bit);
    return fmt::format("'{}' ({} {})", p.signal, to_string(p.type), where);
}

void check_device_limits(const DeviceConfig& d, Transport transport, std::vector<MapProblem>& out) {
    auto problem = [&](std::string m) { out.push_back({-1, -1, std::move(m)}); };
    // Serial line §2.2: 0 is broadcast (no reply, so it cannot be polled), 248..255 reserved.
    // TCP §4.4 of the Messaging Implementation Guide: the unit id is only routed by gateways,
    // and 255 is the usual "this device" value.
    if (transport == Transport::Rtu && (d.unit_id < 1 || d.unit_id > 247))
        problem(
            fmt::format("'unit' of a serial device must be 1..247 (0 is broadcast, which never "
                        "answers), not {}",
                        d.unit_id));
    if (transport == Transport::Tcp && (d.unit_id < 0 || (d.unit_id > 247 && d.unit_id != 255)))
        problem(fmt::format("'unit' of a TCP device must be 0..247 or 255, not {}", d.unit_id));
    if (d.max_registers < 1 || d.max_registers > kMaxReadRegisters)
        problem(fmt::format("'max_registers' must be 1..{} (the protocol's limit per read), not {}",
                            kMaxReadRegisters, d.max_registers));
    if (d.max_bits < 1 || d.max_bits > kMaxReadBits)
        problem(fmt::format("'max_bits' must be 1..{} (the protocol's limit per read), not {}",
                            kMaxReadBits, d.max_bits));
    if (d.max_gap < 0 || d.max_gap >= kMaxReadRegisters)
        problem(fmt::format("'max_gap' must be 0..{}, not {}", kMaxReadRegisters - 1, d.max_gap));
    if (d.uncertain_after < 1)
        problem(fmt::format("'uncertain_after' must be at least 1, not {}", d.uncertain_after));
    if (d.bad_after < d.uncertain_after)
        problem(fmt::format("'bad_after' ({}) must not be below 'uncertain_after' ({})",
                            d.bad_after, d.uncertain_after));
    if (d.response_timeout_ns <= 0) problem("'response_timeout' must be longer than zero");
    if (d.byte_timeout_ns <= 0) problem("'byte_timeout' must be longer than zero");
    if (d.backoff_min_ns <= 0) problem("'backoff_min' must be longer than zero");
    if (d.backoff_max_ns < d.backoff_min_ns)
        problem("'backoff_max' must not be shorter than 'backoff_min'");
    if (d.polls.empty())
        problem("the device has no [[device.poll]] group, so nothing would be read");
}

void check_point(const DeviceConfig& d, const PointConfig& p, int poll, int point,
                 std::vector<MapProblem>& out) {
    auto problem = [&](std::string m) { out.push_back({poll, point, std::move(m)}); };
    const int width = width_of(p.type);
    if (is_bit_table(p.table) != (p.type == DataType::Bool)) {
        problem(
            is_bit_table(p.table)
                ? fmt::format("{} is a one-bit table: its points have type \"bool\", not \"{}\"",
                              to_string(p.table), to_string(p.type))
                : fmt::format(
                      "type \"bool\" is for coils and discrete inputs; a bit of a {} register is "
                      "type \"bit\" with 'bit' = 0..15",
                      to_string(p.table)));
        return;
    }
    if (p.type == DataType::Bit && p.bit > 15)
        problem(fmt::format("'bit' must be 0..15, not {}", p.bit));
    if (p.address < 0 || p.address + width - 1 > 0xFFFF)
        problem(fmt::format("{} runs past the last address 65535", describe(p)));
    const int limit = is_bit_table(p.table) ? d.max_bits : d.max_registers;
    if (width > limit)
        problem(fmt::format("{} needs {} registers but the device reads at most {} per request",
                            describe(p), width, limit));
    if (!std::isfinite(p.scale) || p.scale == 0.0)
        problem("'scale' must be a finite number other than zero");
    if (!std::isfinite(p.offset)) problem("'offset' must be a finite number");
    if (!p.labels.empty() && !is_integer_type(p.type))
        problem(
            fmt::format("an 'enum' table needs an integer type, not \"{}\"", to_string(p.type)));
    if (p.writable) {
        if (p.table == Table::DiscreteInput || p.table == Table::Input)
            problem(fmt::format(
                "{} registers are read-only in the protocol; 'writable' needs a coil or a "
                "holding register",
                to_string(p.table)));
        else if (p.type == DataType::Bit)
            problem(
                "a single bit of a register cannot be written without a read-modify-write race; "
                "'writable' is not supported for type \"bit\"");
    }
    if (p.signal.empty()) problem("a register needs a 'signal' name");
}

// Which point owns each register (word types) or each bit of a register (type bit).
struct Owner {
    int poll = -1, point = -1;  // a word type: the whole register
    std::map<int, std::pair<int, int>> bits;
};

void check_overlaps(const DeviceConfig& d, std::vector<MapProblem>& out) {
    std::map<std::pair<Table, int>, Owner> owners;
    auto name_of = [&](int poll, int point) { return describe(d.polls[poll].points[point]); };
    for (int g = 0; g < static_cast<int>(d.polls.size()); ++g) {
        for (int i = 0; i < static_cast<int>(d.polls[g].points.size()); ++i) {
            const PointConfig& p = d.polls[g].points[i];
            const int width = width_of(p.type);
            for (int a = p.address; a < p.address + width && a <= 0xFFFF; ++a) {
                Owner& o = owners[{p.table, a}];
                std::optional<std::pair<int, int>> clash;
                if (o.poll >= 0)
                    clash = {o.poll, o.point};
                else if (p.type == DataType::Bit && o.bits.contains(p.bit))
                    clash = o.bits[p.bit];
                else if (p.type != DataType::Bit && !o.bits.empty())
                    clash = o.bits.begin()->second;
                if (clash) {
                    out.push_back({g, i,
                                   fmt::format("{} overlaps {}: a register belongs to one signal",
                                               describe(p), name_of(clash->first, clash->second))});
                    break;
                }
                if (p.type == DataType::Bit)
                    o.bits[p.bit] = {g, i};
                else
                    o.poll = g, o.point = i;
            }
        }
    }
}

}  // namespace

std::vector<MapProblem> check_device(const DeviceConfig& device, Transport transport) {
    std::vector<MapProblem> out;
    check_device_limits(device, transport, out);
    std::map<std::string, std::pair<int, int>> names;
    for (int g = 0; g < static_cast<int>(device.polls.size()); ++g) {
        const PollGroupConfig& group = device.polls[g];
        if (group.period_ns <= 0) out.push_back({g, -1, "'period' must be longer than zero"});
        if (group.points.empty())
            out.push_back({g, -1, "the poll group has no [[device.poll.register]]"});
        for (int i = 0; i < static_cast<int>(group.points.size()); ++i) {
            const PointConfig& p = group.points[i];
            check_point(device, p, g, i, out);
            if (p.signal.empty()) continue;
            const auto [it, inserted] = names.emplace(p.signal, std::pair{g, i});
            if (!inserted)
                out.push_back(
                    {g, i, fmt::format("signal '{}' is read twice by this device", p.signal)});
        }
    }
    check_overlaps(device, out);
    return out;
}

std::vector<Request> plan_group(const PollGroupConfig& group, const DeviceConfig& device) {
    std::vector<std::uint32_t> order(group.points.size());
    for (std::uint32_t i = 0; i < order.size(); ++i) order[i] = i;
    auto key = [&](std::uint32_t i) {
        const PointConfig& p = group.points[i];
        return std::tuple(p.table, p.address, p.bit);
    };
    std::stable_sort(order.begin(), order.end(), [&](auto a, auto b) { return key(a) < key(b); });

    std::vector<Request> out;
    int end = -1;  // last address the current request reads
    for (std::uint32_t i : order) {
        const PointConfig& p = group.points[i];
        const int last = p.address + width_of(p.type) - 1;
        const int limit = is_bit_table(p.table) ? device.max_bits : device.max_registers;
        const bool joins = !out.empty() && out.back().table == p.table &&
                           p.address <= end + 1 + device.max_gap &&
                           std::max(end, last) - out.back().address + 1 <= limit;
        if (!joins) {
            out.push_back({p.table, static_cast<std::uint16_t>(p.address), 0, {}});
            end = -1;
        }
        Request& r = out.back();
        end = std::max(end, last);
        r.count = static_cast<std::uint16_t>(end - r.address + 1);
        r.points.push_back(i);
    }
    return out;
}

}  // namespace fovea::adapters::modbus
