// [[device]] in project files: what the loader reads, and every register-map error it
// reports with file, line and column; the Session's signals and pollers.

#include "runtime/project.h"

#include <gtest/gtest.h>

#include <fstream>

#include "adapters/modbus/modbus_source.h"
#include "runtime/session.h"
#include "tests/support/files.h"

namespace fovea::runtime {
namespace {

namespace fs = std::filesystem;
namespace modbus = adapters::modbus;

class DeviceSection : public ::testing::Test {
  protected:
    fs::path write(const std::string& text) {
        const fs::path p = dir_ / "p.toml";
        std::ofstream(p) << text;
        return p;
    }
    // Every error, one per line, as "line:col: message".
    std::string errors_of(const std::string& text) {
        const auto r = load_project(write(text));
        if (r) return "no error";
        std::string out;
        for (const auto& d : r.error().items()) {
            EXPECT_EQ(d.file, (dir_ / "p.toml").string());
            out +=
                std::to_string(d.line) + ":" + std::to_string(d.column) + ": " + d.message + "\n";
        }
        return out;
    }

    fovea::testing::TempDir dir_{"devices_test"};
};

constexpr const char* kDevice = R"([[device]]
name = "plc"
kind = "modbus-tcp"
host = "127.0.0.1"
port = 1502

[[device.poll]]
name = "fast"
period = "100ms"
)";

TEST_F(DeviceSection, ReadsARegisterMapWithEveryKey) {
    const auto p = load_project(write(std::string(R"([[device]]
name = "plc"
kind = "modbus-tcp"
host = "10.0.0.7"
port = 1502
unit = 255
response_timeout = "250ms"
byte_timeout = "20ms"
connect_timeout = "1s"
uncertain_after = 2
bad_after = 5
backoff_min = "50ms"
backoff_max = "5s"
max_registers = 60
max_bits = 800
max_gap = 3
write_log = "writes.log"

[[device.poll]]
name = "fast"
period = "250ms"

[[device.poll.register]]
signal = "state"
table = "holding"
address = 40
type = "uint16"
enum = { 0 = "stopped", 1 = "running", 2 = "fault" }
description = "pump state"

[[device.poll.register]]
signal = "flow"
address = 41
type = "float32"
word_order = "little"
byte_order = "little"
scale = 3.6
offset = -1
unit = "m3/h"
writable = true

[[device.poll]]
period = 2

[[device.poll.register]]
signal = "alarm"
table = "input"
address = 7
type = "bit"
bit = 12
)")));
    ASSERT_TRUE(p) << p.error().str();
    ASSERT_EQ(p->devices.size(), 1u);
    const adapters::modbus::DeviceEntry& d = p->devices[0];
    EXPECT_EQ(d.link.host, "10.0.0.7");
    EXPECT_EQ(d.link.port, 1502);
    EXPECT_EQ(d.link.connect_timeout_ns, 1'000'000'000);
    EXPECT_EQ(d.device.unit_id, 255);
    EXPECT_EQ(d.device.response_timeout_ns, 250'000'000);
    EXPECT_EQ(d.device.byte_timeout_ns, 20'000'000);
    EXPECT_EQ(d.device.uncertain_after, 2);
    EXPECT_EQ(d.device.bad_after, 5);
    EXPECT_EQ(d.device.backoff_min_ns, 50'000'000);
    EXPECT_EQ(d.device.backoff_max_ns, 5'000'000'000);
    EXPECT_EQ(d.device.max_registers, 60);
    EXPECT_EQ(d.device.max_bits, 800);
    EXPECT_EQ(d.device.max_gap, 3);
    EXPECT_EQ(d.device.write_log, dir_ / "writes.log");
    ASSERT_EQ(d.polls.size(), 2u);
    EXPECT_EQ(d.polls[0].period_ns, 250'000'000);
    EXPECT_EQ(d.polls[1].period_ns, 2'000'000'000);
    ASSERT_EQ(d.polls[0].registers.size(), 2u);
    const auto& state = d.polls[0].registers[0];
    EXPECT_EQ(state.point.address, 40);
    ASSERT_EQ(state.point.labels.size(), 3u);
    EXPECT_EQ(state.point.labels[2].value, 2);
    EXPECT_EQ(state.point.labels[2].label, "fault");
    EXPECT_EQ(state.description, "pump state");
    EXPECT_EQ(state.point.writable, false);
    const auto& flow = d.polls[0].registers[1];
    EXPECT_EQ(flow.point.table, modbus::Table::Holding);  // the default
    EXPECT_EQ(flow.point.type, modbus::DataType::Float32);
    EXPECT_EQ(flow.point.word_order, modbus::Order::Little);
    EXPECT_EQ(flow.point.byte_order, modbus::Order::Little);
    EXPECT_EQ(flow.point.scale, 3.6);
    EXPECT_EQ(flow.point.offset, -1);
    EXPECT_EQ(flow.unit, "m3/h");
    EXPECT_TRUE(flow.point.writable);
    const auto& alarm = d.polls[1].registers[0];
    EXPECT_EQ(alarm.point.table, modbus::Table::Input);
    EXPECT_EQ(alarm.point.type, modbus::DataType::Bit);
    EXPECT_EQ(alarm.point.bit, 12);
}

TEST_F(DeviceSection, AnUnknownTypeIsALocatedError) {
    EXPECT_EQ(
        errors_of(std::string(kDevice) +
                  "\n[[device.poll.register]]\nsignal = \"x\"\naddress = 0\ntype = \"float\"\n"),
        "14:8: 'type' in [[device.poll.register]] 'x' must be one of bool, bit, int16, uint16, "
        "int32, uint32, "
        "int64, uint64, float32, float64, not \"float\"\n");
}

TEST_F(DeviceSection, OverlappingRegistersAreALocatedError) {
    EXPECT_EQ(errors_of(std::string(kDevice) + R"(
[[device.poll.register]]
signal = "hf"
address = 10
type = "float32"

[[device.poll.register]]
signal = "hr11"
address = 11
)"),
              "16:1: [[device]] 'plc': 'hr11' (uint16 holding 11) overlaps 'hf' (float32 holding "
              "10..11): a register "
              "belongs to one signal\n");
}

TEST_F(DeviceSection, ProtocolLimitsAreLocatedErrors) {
    EXPECT_EQ(errors_of(std::string(kDevice) +
                        "\n[[device.poll.register]]\nsignal = \"x\"\naddress = 70000\n"),
              "13:11: 'address' in [[device.poll.register]] 'x' must be 0..65535, not 70000\n");
    // The seventh of seven consecutive registers from 65530 would be 65536.
    EXPECT_EQ(
        errors_of(std::string(kDevice) +
                  "\n[[device.poll.register]]\nsignal = \"x\"\naddress = 65530\ncount = 7\n"),
        "11:1: [[device]] 'plc': 'x6' (uint16 holding 65536) runs past the last address 65535\n");
    std::string device(kDevice);
    device.insert(device.find("\n[[device.poll]]"), "max_registers = 126\n");
    EXPECT_EQ(errors_of(device + "\n[[device.poll.register]]\nsignal = \"x\"\naddress = 0\n"),
              "6:17: 'max_registers' in [[device]] 'plc' must be 1..125, not 126\n");
}

TEST_F(DeviceSection, MistakesInARegisterEntryAreLocated) {
    const std::string errors = errors_of(std::string(kDevice) + R"(
[[device.poll.register]]
signal = "x"
adress = 3
bit = 4
enum = { one = "on" }
table = "coils"
)");
    EXPECT_NE(errors.find("11:1: [[device.poll.register]] 'x' needs 'address'"), std::string::npos)
        << errors;
    EXPECT_NE(errors.find("13:1: unknown key 'adress' in [[device.poll.register]] 'x'"),
              std::string::npos)
        << errors;
    EXPECT_NE(errors.find("14:7: 'bit' in [[device.poll.register]] 'x' needs type = \"bit\""),
              std::string::npos)
        << errors;
    EXPECT_NE(errors.find("15:16: 'enum' in [[device.poll.register]] 'x' maps integers to labels; "
                          "'one' is not an "
                          "integer"),
              std::string::npos)
        << errors;
    EXPECT_NE(
        errors.find(
            "16:9: 'table' in [[device.poll.register]] 'x' must be one of coil, discrete, holding, "
            "input, not \"coils\""),
        std::string::npos)
        << errors;
}

TEST_F(DeviceSection, TypesThatDoNotFitTheTableAndPollsWithoutPeriodAreErrors) {
    const std::string errors = errors_of(R"([[device]]
name = "plc"
kind = "modbus-tcp"
host = "127.0.0.1"

[[device.poll]]
name = "slow"

[[device.poll.register]]
signal = "c"
table = "coil"
address = 0
type = "uint16"
)");
    EXPECT_NE(errors.find("6:1: [[device.poll]] 'slow' of 'plc' needs 'period'"), std::string::npos)
        << errors;
    // The map is checked only once it parses, so the type mismatch waits for the period.
    EXPECT_EQ(errors_of(R"([[device]]
name = "plc"
kind = "modbus-tcp"
host = "127.0.0.1"

[[device.poll]]
period = "1s"

[[device.poll.register]]
signal = "c"
table = "coil"
address = 0
type = "uint16"
)"),
              "9:1: [[device]] 'plc': coil is a one-bit table: its points have type \"bool\", not "
              "\"uint16\"\n");
}

TEST_F(DeviceSection, SerialDevicesSharingAPortMustAgreeOnTheLine) {
    const std::string errors = errors_of(R"([[device]]
name = "a"
kind = "modbus-rtu"
serial = "/dev/ttyUSB0"
baud = 9600
unit = 1
[[device.poll]]
period = "1s"
[[device.poll.register]]
signal = "a0"
address = 0

[[device]]
name = "b"
kind = "modbus-rtu"
serial = "/dev/ttyUSB0"
unit = 1
[[device.poll]]
period = "1s"
[[device.poll.register]]
signal = "b0"
address = 0
)");
    EXPECT_NE(errors.find("13:1: [[device]] 'b' shares serial port /dev/ttyUSB0 with 'a' (line 1) "
                          "but not its line "
                          "settings"),
              std::string::npos)
        << errors;
    EXPECT_NE(
        errors.find(
            "13:1: [[device]] 'b' has the same unit 1 as 'a' (line 1) on serial port /dev/ttyUSB0"),
        std::string::npos)
        << errors;
}

TEST_F(DeviceSection, SessionRegistersTheExampleAndMakesOnePollerPerLine) {
    const auto p = load_project(fs::path(FOVEA_SOURCE_DIR) / "docs/examples/modbus-loopback.toml");
    ASSERT_TRUE(p) << p.error().str();
    auto session = Session::create(*p, {});
    ASSERT_TRUE(session) << session.error().str();
    const auto& registry = (*session)->registry();
    for (const char* name : {"hr0", "hr9", "hf", "ir0", "coil0"}) {
        const auto id = registry.find(name);
        ASSERT_TRUE(id) << name;
        EXPECT_EQ(registry.info(*id).source, "loopback");
        EXPECT_EQ(registry.info(*id).expected_period_ns, 100'000'000)
            << "the poll period is the expected period";
    }
    EXPECT_EQ(registry.size(), 13u);
    EXPECT_EQ(registry.info(*registry.find("coil0")).max, 1);
    ASSERT_EQ((*session)->sources().size(), 1u);
    const auto* poller = dynamic_cast<const modbus::ModbusSource*>((*session)->sources()[0].get());
    ASSERT_NE(poller, nullptr);
    EXPECT_EQ(poller->config().port, 1502);
    EXPECT_EQ(poller->config().devices[0].polls[0].points.size(), 13u);
}

TEST_F(DeviceSection, DevicesOnOneSerialPortShareOnePollerAndSignalNamesAreUnique) {
    const std::string two = R"([[device]]
name = "a"
kind = "modbus-rtu"
serial = "/dev/ttyUSB0"
unit = 1
[[device.poll]]
period = "1s"
[[device.poll.register]]
signal = "x"
address = 0

[[device]]
name = "b"
kind = "modbus-rtu"
serial = "/dev/ttyUSB0"
unit = 2
[[device.poll]]
period = "1s"
[[device.poll.register]]
signal = "SIGNAL"
address = 0
)";
    std::string ok = two;
    ok.replace(ok.find("SIGNAL"), 6, "y");
    auto p = load_project(write(ok));
    ASSERT_TRUE(p) << p.error().str();
    auto session = Session::create(*p, {});
    ASSERT_TRUE(session) << session.error().str();
    ASSERT_EQ((*session)->sources().size(), 1u) << "one serial line, one thread";
    EXPECT_EQ((*session)->sources()[0]->name(), "a+b");

    std::string clash = two;
    clash.replace(clash.find("SIGNAL"), 6, "x");
    p = load_project(write(clash));
    ASSERT_TRUE(p) << p.error().str();
    session = Session::create(*p, {});
    ASSERT_FALSE(session);
    const auto& d = session.error().items().at(0);
    EXPECT_EQ(d.line, 19);  // the second [[device.poll.register]]
    EXPECT_NE(d.message.find("[[device]] 'b': "), std::string::npos) << d.message;
}

}  // namespace
}  // namespace fovea::runtime
