// [[bus]] kind = "sparkplug" as the project loader reads it: every key, the defaults,
// and located errors for what a user can get wrong. (The writer's round trip of every
// key is in tests/runtime/project_writer_test.cpp.)
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "runtime/project.h"
#include "tests/support/files.h"

namespace fovea::runtime {
namespace {

namespace fs = std::filesystem;
using adapters::sparkplug::SparkplugBusConfig;

class SparkplugBusSection : public ::testing::Test {
  protected:
    fs::path write(const std::string& text) {
        const fs::path p = dir_.path() / "p.toml";
        std::ofstream(p) << text;
        return p;
    }
    std::string errors_of(const std::string& more) {
        const auto r = load_project(write(std::string(kBus) + more));
        return r ? "no error" : r.error().str();
    }
    static constexpr const char* kBus =
        "[[bus]]\nname = \"plant\"\nkind = \"sparkplug\"\nbroker = \"mqtt://127.0.0.1:1883\"\n"
        "group = \"g\"\n";

    fovea::testing::TempDir dir_{"sparkplug_bus_test"};
};

TEST_F(SparkplugBusSection, DefaultsAndNoCanBus) {
    const auto p = load_project(write(kBus));
    ASSERT_TRUE(p) << p.error().str();
    EXPECT_TRUE(p->buses.empty());  // CAN buses stay as they are
    ASSERT_EQ(p->sparkplug_buses.size(), 1u);
    const SparkplugBusConfig& bus = p->sparkplug_buses[0];
    EXPECT_EQ(bus.name, "plant");
    EXPECT_EQ(bus.connection.broker, "mqtt://127.0.0.1:1883");
    EXPECT_EQ(bus.group, "g");
    EXPECT_TRUE(bus.nodes.empty());
    EXPECT_EQ(bus.time, SparkplugBusConfig::TimeBase::Wall);
    EXPECT_EQ(bus.connection.keepalive_ns, 10'000'000'000);
    EXPECT_EQ(bus.discovery_ns, 3'000'000'000);
    EXPECT_EQ(bus.where.line, 1);
}

TEST_F(SparkplugBusSection, ReadsEveryKeyAndResolvesFiles) {
    std::ofstream(dir_.path() / "ctl.pw") << "secret\n";
    std::ofstream(dir_.path() / "ca.crt") << "";
    const auto p = load_project(write(
        "[[bus]]\nname = \"plant\"\nkind = \"sparkplug\"\nbroker = \"mqtts://b:8883\"\n"
        "group = \"g\"\nnodes = [\"a\", \"b\"]\nusername = \"ctl\"\npassword_file = \"ctl.pw\"\n"
        "ca_file = \"ca.crt\"\nhost_id = \"ctl\"\ntime = \"data\"\nkeepalive = \"30s\"\n"
        "discovery = \"8s\"\n"));
    ASSERT_TRUE(p) << p.error().str();
    const SparkplugBusConfig& bus = p->sparkplug_buses.at(0);
    EXPECT_EQ(bus.nodes, (std::vector<std::string>{"a", "b"}));
    EXPECT_EQ(bus.connection.username, "ctl");
    EXPECT_EQ(bus.connection.password_file, dir_.path() / "ctl.pw");
    EXPECT_EQ(bus.connection.ca_file, dir_.path() / "ca.crt");
    EXPECT_EQ(bus.host_id, "ctl");
    EXPECT_EQ(bus.time, SparkplugBusConfig::TimeBase::Data);
    EXPECT_EQ(bus.connection.keepalive_ns, 30'000'000'000);
    EXPECT_EQ(bus.discovery_ns, 8'000'000'000);
}

TEST_F(SparkplugBusSection, MistakesAreLocatedErrors) {
    std::string e = errors_of("keepalive = \"2s\"\n");
    EXPECT_NE(e.find("p.toml:6:13: error:"), std::string::npos) << e;
    EXPECT_NE(e.find("whole seconds from 5s to 65535s"), std::string::npos) << e;
    e = errors_of("nodes = [\"a/b\"]\n");
    EXPECT_NE(e.find("p.toml:6:9: error:"), std::string::npos) << e;
    EXPECT_NE(e.find("node 'a/b' is not a topic level"), std::string::npos) << e;
    e = errors_of("password_file = \"gone.pw\"\n");
    EXPECT_NE(e.find("p.toml:6:17: error:"), std::string::npos) << e;
    EXPECT_NE(e.find("names no file"), std::string::npos) << e;
    std::ofstream(dir_.path() / "ca.crt") << "";
    e = errors_of("ca_file = \"ca.crt\"\n");
    EXPECT_NE(e.find("the broker must be mqtts://"), std::string::npos) << e;
    e = errors_of("topic = \"x\"\n");
    EXPECT_NE(e.find("p.toml:6:1: error: unknown key 'topic'"), std::string::npos) << e;
    const auto r =
        load_project(write("[[bus]]\nname = \"plant\"\nkind = \"sparkplug\"\nbroker = "
                           "\"http://x\"\ngroup = \"g+\"\n"));
    ASSERT_FALSE(r);
    e = r.error().str();
    EXPECT_NE(e.find("p.toml:4:10: error:"), std::string::npos) << e;
    EXPECT_NE(e.find("is not a broker URL"), std::string::npos) << e;
    EXPECT_NE(e.find("p.toml:5:9: error:"), std::string::npos) << e;
}

}  // namespace
}  // namespace fovea::runtime
