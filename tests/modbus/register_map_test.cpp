#include "adapters/modbus/register_map.h"

#include <gtest/gtest.h>

#include <string>

namespace fovea::adapters::modbus {
namespace {

PointConfig reg(std::string signal, int address, DataType type = DataType::UInt16,
                Table table = Table::Holding) {
    PointConfig p;
    p.signal = std::move(signal);
    p.address = address;
    p.type = type;
    p.table = table;
    return p;
}

PointConfig bit(std::string signal, int address, int b) {
    PointConfig p = reg(std::move(signal), address, DataType::Bit);
    p.bit = static_cast<std::uint8_t>(b);
    return p;
}

DeviceConfig device(std::vector<PointConfig> points) {
    DeviceConfig d;
    d.name = "plc";
    d.polls.push_back({"fast", 100'000'000, std::move(points)});
    return d;
}

std::string messages(const std::vector<MapProblem>& problems) {
    std::string out;
    for (const auto& p : problems) out += p.message + "\n";
    return out;
}

TEST(ModbusRegisterMap, AdjacentRegistersOfMixedWidthsBecomeOneRequest) {
    const DeviceConfig d = device({reg("a", 0), reg("f", 1, DataType::Float32),
                                   reg("d", 3, DataType::Float64), reg("b", 7, DataType::Int16)});
    ASSERT_TRUE(check_device(d, Transport::Tcp).empty())
        << messages(check_device(d, Transport::Tcp));
    const auto plan = plan_group(d.polls[0], d);
    ASSERT_EQ(plan.size(), 1u);
    EXPECT_EQ(plan[0].address, 0);
    EXPECT_EQ(plan[0].count, 8);
    EXPECT_EQ(plan[0].points, (std::vector<std::uint32_t>{0, 1, 2, 3}));
}

TEST(ModbusRegisterMap, AGapSplitsTheRequestUnlessMaxGapAllowsIt) {
    DeviceConfig d = device({reg("a", 10), reg("b", 11), reg("c", 14), reg("d", 15)});
    auto plan = plan_group(d.polls[0], d);
    ASSERT_EQ(plan.size(), 2u);
    EXPECT_EQ(plan[0].address, 10);
    EXPECT_EQ(plan[0].count, 2);
    EXPECT_EQ(plan[1].address, 14);
    EXPECT_EQ(plan[1].count, 2);
    d.max_gap = 2;
    plan = plan_group(d.polls[0], d);
    ASSERT_EQ(plan.size(), 1u);
    EXPECT_EQ(plan[0].count, 6);
}

TEST(ModbusRegisterMap, RequestsStopAt125RegistersAnd2000Bits) {
    std::vector<PointConfig> points;
    for (int i = 0; i < 300; ++i) points.push_back(reg("r" + std::to_string(i), i));
    for (int i = 0; i < 4500; ++i)
        points.push_back(reg("c" + std::to_string(i), i, DataType::Bool, Table::Coil));
    const DeviceConfig d = device(points);
    ASSERT_TRUE(check_device(d, Transport::Tcp).empty());
    const auto plan = plan_group(d.polls[0], d);
    // Sorted by table: coils (2000 + 2000 + 500) before holding registers (125 + 125 + 50).
    ASSERT_EQ(plan.size(), 6u);
    EXPECT_EQ(plan[0].table, Table::Coil);
    EXPECT_EQ(plan[0].count, 2000);
    EXPECT_EQ(plan[1].count, 2000);
    EXPECT_EQ(plan[2].count, 500);
    EXPECT_EQ(plan[3].table, Table::Holding);
    EXPECT_EQ(plan[3].count, 125);
    EXPECT_EQ(plan[4].address, 125);
    EXPECT_EQ(plan[5].count, 50);
}

TEST(ModbusRegisterMap, AValueNeverStraddlesTwoRequests) {
    std::vector<PointConfig> points;
    for (int i = 0; i < 62; ++i)
        points.push_back(reg("f" + std::to_string(i), 2 * i, DataType::Float32));
    points.push_back(
        reg("g", 124, DataType::Float32));  // registers 124..125: the 126th does not fit
    const DeviceConfig d = device(points);
    const auto plan = plan_group(d.polls[0], d);
    ASSERT_EQ(plan.size(), 2u);
    EXPECT_EQ(plan[0].count, 124);
    EXPECT_EQ(plan[1].address, 124);
    EXPECT_EQ(plan[1].count, 2);
}

TEST(ModbusRegisterMap, DeviceLimitsBelowTheProtocolsAreHonoured) {
    DeviceConfig d = device({reg("a", 0), reg("b", 1), reg("c", 2), reg("d", 3)});
    d.max_registers = 3;
    const auto plan = plan_group(d.polls[0], d);
    ASSERT_EQ(plan.size(), 2u);
    EXPECT_EQ(plan[0].count, 3);
    EXPECT_EQ(plan[1].count, 1);
}

TEST(ModbusRegisterMap, TablesAreNeverMixedInOneRequest) {
    const DeviceConfig d = device({reg("h", 0), reg("i", 1, DataType::UInt16, Table::Input)});
    EXPECT_EQ(plan_group(d.polls[0], d).size(), 2u);
}

TEST(ModbusRegisterMap, BitsOfOneRegisterShareItAndItsRead) {
    const DeviceConfig d = device({bit("run", 5, 0), bit("fault", 5, 15), reg("next", 6)});
    ASSERT_TRUE(check_device(d, Transport::Tcp).empty())
        << messages(check_device(d, Transport::Tcp));
    const auto plan = plan_group(d.polls[0], d);
    ASSERT_EQ(plan.size(), 1u);
    EXPECT_EQ(plan[0].count, 2);
    EXPECT_EQ(plan[0].points.size(), 3u);
}

TEST(ModbusRegisterMap, OverlappingRegistersAreErrorsNamingBothSignals) {
    const DeviceConfig d = device({reg("hf", 10, DataType::Float32), reg("hr11", 11)});
    const auto problems = check_device(d, Transport::Tcp);
    ASSERT_EQ(problems.size(), 1u) << messages(problems);
    EXPECT_EQ(problems[0].poll, 0);
    EXPECT_EQ(problems[0].point, 1);
    EXPECT_EQ(problems[0].message,
              "'hr11' (uint16 holding 11) overlaps 'hf' (float32 holding 10..11): a register "
              "belongs to one signal");
}

TEST(ModbusRegisterMap, OverlapsAcrossPollGroupsAndSameBitTwiceAreErrors) {
    DeviceConfig d = device({bit("a", 3, 4)});
    d.polls.push_back(
        {"slow", 1'000'000'000, {bit("b", 3, 4), reg("c", 3, DataType::UInt16, Table::Input)}});
    d.polls.push_back({"slower", 5'000'000'000, {reg("w", 2, DataType::Int32)}});
    const auto problems = check_device(d, Transport::Tcp);
    ASSERT_EQ(problems.size(), 2u) << messages(problems);
    EXPECT_NE(problems[0].message.find("'b' (bit holding 3 bit 4) overlaps 'a'"),
              std::string::npos);
    EXPECT_NE(problems[1].message.find("'w' (int32 holding 2..3) overlaps 'a'"), std::string::npos);
    // The input register 3 is another table: no clash.
}

TEST(ModbusRegisterMap, ProtocolLimitsAreErrors) {
    DeviceConfig d = device({reg("end", 65535, DataType::Float32), reg("ok", 65534)});
    d.max_registers = 126;
    d.max_bits = 0;
    d.unit_id = 248;
    const auto problems = check_device(d, Transport::Tcp);
    const std::string all = messages(problems);
    EXPECT_NE(all.find("'unit' of a TCP device must be 0..247 or 255, not 248"), std::string::npos)
        << all;
    EXPECT_NE(all.find("'max_registers' must be 1..125"), std::string::npos) << all;
    EXPECT_NE(all.find("'max_bits' must be 1..2000"), std::string::npos) << all;
    EXPECT_NE(all.find("'end' (float32 holding 65535..65536) runs past the last address 65535"),
              std::string::npos)
        << all;
    EXPECT_EQ(problems.size(), 4u) << all;
}

TEST(ModbusRegisterMap, SerialUnitZeroIsBroadcastAndCannotBePolled) {
    DeviceConfig d = device({reg("a", 0)});
    d.unit_id = 0;
    EXPECT_TRUE(check_device(d, Transport::Tcp).empty());
    const auto problems = check_device(d, Transport::Rtu);
    ASSERT_EQ(problems.size(), 1u);
    EXPECT_NE(problems[0].message.find("1..247 (0 is broadcast"), std::string::npos);
}

TEST(ModbusRegisterMap, TypesMustFitTheirTable) {
    const DeviceConfig d =
        device({reg("c", 0, DataType::UInt16, Table::Coil), reg("h", 0, DataType::Bool)});
    const auto problems = check_device(d, Transport::Tcp);
    ASSERT_EQ(problems.size(), 2u) << messages(problems);
    EXPECT_EQ(problems[0].message,
              "coil is a one-bit table: its points have type \"bool\", not \"uint16\"");
    EXPECT_NE(problems[1].message.find("type \"bool\" is for coils and discrete inputs"),
              std::string::npos);
}

TEST(ModbusRegisterMap, WritesMustBePossibleInTheProtocol) {
    PointConfig input = reg("i", 0, DataType::UInt16, Table::Input);
    input.writable = true;
    PointConfig b = bit("b", 1, 3);
    b.writable = true;
    PointConfig h = reg("h", 2, DataType::Float32);
    h.writable = true;
    const auto problems = check_device(device({input, b, h}), Transport::Tcp);
    ASSERT_EQ(problems.size(), 2u) << messages(problems);
    EXPECT_EQ(problems[0].point, 0);
    EXPECT_EQ(problems[1].point, 1);
}

TEST(ModbusRegisterMap, EnumTablesNeedIntegersAndScaleMustNotBeZero) {
    PointConfig f = reg("f", 0, DataType::Float32);
    f.labels = {{0, "off"}};
    PointConfig z = reg("z", 2);
    z.scale = 0;
    const auto problems = check_device(device({f, z}), Transport::Tcp);
    ASSERT_EQ(problems.size(), 2u) << messages(problems);
    EXPECT_EQ(problems[0].message, "an 'enum' table needs an integer type, not \"float32\"");
    EXPECT_EQ(problems[1].message, "'scale' must be a finite number other than zero");
}

TEST(ModbusRegisterMap, ASignalReadTwiceIsAnError) {
    const auto problems = check_device(device({reg("x", 0), reg("x", 1)}), Transport::Tcp);
    ASSERT_EQ(problems.size(), 1u);
    EXPECT_EQ(problems[0].message, "signal 'x' is read twice by this device");
}

}  // namespace
}  // namespace fovea::adapters::modbus
