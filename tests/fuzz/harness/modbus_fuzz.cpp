// libFuzzer harness for what Fovea does with a Modbus device's answers: a register map
// drawn from the input is checked as the loader checks it; a map that passes is planned
// into read requests, which must read every point exactly once within the protocol's
// limits; the point's registers, taken from the input as a reply would bring them, are
// decoded, and a plain integer or finite float encodes back to the same registers.
// (libmodbus itself parses the frames; this covers the decoding Fovea adds on top.)
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <span>
#include <string>
#include <vector>

#include "adapters/modbus/decode.h"
#include "adapters/modbus/register_map.h"

namespace mb = fovea::adapters::modbus;

namespace {

class Input {
  public:
    Input(const std::uint8_t* data, std::size_t size) : data_(data), size_(size) {}
    std::uint8_t byte() { return at_ < size_ ? data_[at_++] : 0; }
    std::uint16_t word() { return static_cast<std::uint16_t>(byte() << 8 | byte()); }

  private:
    const std::uint8_t* data_;
    std::size_t size_;
    std::size_t at_ = 0;
};

mb::DeviceConfig device_from(Input& in) {
    mb::DeviceConfig device{.name = "d"};
    device.max_registers = 1 + in.byte() % 125;
    device.max_bits = 1 + in.word() % 2000;
    device.max_gap = in.byte() % 32;
    mb::PollGroupConfig group{.name = "g"};
    const int points = 1 + in.byte() % 24;
    constexpr double kScales[] = {1.0, 0.1, 0.01, 2.5, -1.0};
    for (int i = 0; i < points; ++i) {
        mb::PointConfig p{.signal = "p" + std::to_string(i)};
        p.table = static_cast<mb::Table>(in.byte() % 4);
        p.address = in.word();
        p.type = static_cast<mb::DataType>(in.byte() % 10);
        p.bit = in.byte() % 16;
        const std::uint8_t orders = in.byte();
        p.word_order = orders & 1 ? mb::Order::Little : mb::Order::Big;
        p.byte_order = orders & 2 ? mb::Order::Little : mb::Order::Big;
        p.scale = kScales[(orders >> 2) % 5];
        if (orders & 0x40) p.labels = {{0, "off"}, {1, "on"}};
        group.points.push_back(p);
    }
    device.polls.push_back(std::move(group));
    return device;
}

void check_plan(const mb::PollGroupConfig& group, const mb::DeviceConfig& device) {
    std::vector<int> reads(group.points.size(), 0);
    for (const auto& r : mb::plan_group(group, device)) {
        const int limit = mb::is_bit_table(r.table) ? device.max_bits : device.max_registers;
        if (r.count == 0 || r.count > limit || r.address + r.count > 65536) std::abort();
        for (std::uint32_t k : r.points) {
            if (k >= group.points.size()) std::abort();
            const auto& p = group.points[k];
            if (p.table != r.table || p.address < r.address ||
                p.address + mb::width_of(p.type) > r.address + r.count)
                std::abort();
            ++reads[k];
        }
    }
    for (int n : reads)
        if (n != 1) std::abort();
}

bool round_trips(mb::DataType t) {
    return t != mb::DataType::Bool && t != mb::DataType::Bit && t != mb::DataType::Int64 &&
           t != mb::DataType::UInt64;
}

void check_decode(const mb::PointConfig& p, Input& in) {
    if (mb::is_bit_table(p.table)) return;
    std::vector<std::uint16_t> words(static_cast<std::size_t>(mb::width_of(p.type)));
    for (auto& w : words) w = in.word();
    const double raw = mb::decode_raw(p, words);
    const double physical = mb::to_physical(p, raw);
    (void)mb::value_quality(p, raw);
    if (p.scale != 1.0 || !p.labels.empty() || !round_trips(p.type) || !std::isfinite(raw)) return;
    const auto back = mb::encode(p, physical);
    if (!back) std::abort();
    // -0.0 reads as the number 0 (the offset's addition, -0 + 0, gives +0) and is written
    // back as +0: the same number in other registers.
    const bool signed_zero = raw == 0 && physical == 0;
    if (*back != words && !signed_zero) std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    Input in(data, size);
    const mb::DeviceConfig device = device_from(in);
    if (!mb::check_device(device, mb::Transport::Tcp).empty()) return 0;
    const auto& group = device.polls.front();
    check_plan(group, device);
    for (const auto& p : group.points) check_decode(p, in);
    return 0;
}
