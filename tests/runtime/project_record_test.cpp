// [record] and [[bus]] kind = "socketcan" as the project loader and the session read them.

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "adapters/can/socketcan_source.h"
#include "runtime/project.h"
#include "runtime/session.h"
#include "tests/support/files.h"

namespace fovea::runtime {
namespace {

namespace fs = std::filesystem;

class RecordSection : public ::testing::Test {
  protected:
    fs::path write(const std::string& text) {
        const fs::path p = dir_ / "p.toml";
        std::ofstream(p) << text;
        return p;
    }
    std::string errors_of(const std::string& text) {
        const auto r = load_project(write(text));
        return r ? "no error" : r.error().str();
    }
    static std::string test_dbc(const std::string& name) {
        return (fovea::testing::test_data() / "can/dbc" / name).string();
    }

    fovea::testing::TempDir dir_{"record_test"};
};

constexpr const char* kBus =
    "[[bus]]\nname = \"body\"\nkind = \"socketcan\"\ninterface = \"vcan0\"\n";

TEST_F(RecordSection, DefaultsWhenAbsent) {
    const auto p = load_project(write(kBus));
    ASSERT_TRUE(p) << p.error().str();
    EXPECT_FALSE(p->record.dir);
    EXPECT_EQ(p->record.recorder.flush_ns, 1'000'000'000);
    EXPECT_EQ(p->record.recorder.rotate_bytes, 0u);
    EXPECT_EQ(p->record.recorder.rotate_ns, 0);
    EXPECT_FALSE(p->record.recorder.sync);
    ASSERT_EQ(p->buses.size(), 1u);
    EXPECT_TRUE(p->buses[0].record);
}

TEST_F(RecordSection, ReadsEveryKeyWithUnitsAndResolvesTheFolder) {
    const auto p = load_project(write(std::string(kBus) +
                                      "record = false\n"
                                      "[record]\ndir = \"rec\"\nflush = \"250ms\"\n"
                                      "rotate_size = \"1.5MiB\"\nrotate_every = \"10min\"\n"
                                      "sync = true\n"));
    ASSERT_TRUE(p) << p.error().str();
    ASSERT_TRUE(p->record.dir);
    EXPECT_EQ(*p->record.dir, dir_ / "rec");
    EXPECT_EQ(p->record.recorder.flush_ns, 250'000'000);
    EXPECT_EQ(p->record.recorder.rotate_bytes, 1572864u);
    EXPECT_EQ(p->record.recorder.rotate_ns, 600'000'000'000);
    EXPECT_TRUE(p->record.recorder.sync);
    EXPECT_FALSE(p->buses[0].record);
}

TEST_F(RecordSection, SizeAsBytesOrDecimalUnits) {
    auto p = load_project(write(std::string(kBus) + "[record]\nrotate_size = 65536\n"));
    ASSERT_TRUE(p) << p.error().str();
    EXPECT_EQ(p->record.recorder.rotate_bytes, 65536u);
    p = load_project(write(std::string(kBus) + "[record]\nrotate_size = \"64MB\"\n"));
    ASSERT_TRUE(p) << p.error().str();
    EXPECT_EQ(p->record.recorder.rotate_bytes, 64'000'000u);
}

TEST_F(RecordSection, BadValuesAreLocatedErrors) {
    std::string e = errors_of(std::string(kBus) + "[record]\nrotate_size = \"big\"\n");
    EXPECT_NE(e.find("p.toml:6:15: error: 'rotate_size' \"big\" is not a size"), std::string::npos)
        << e;
    e = errors_of(std::string(kBus) + "[record]\nrotate_size = 100\n");
    EXPECT_NE(e.find("p.toml:6:15: error: 'rotate_size' in [record] must be at least 4096 bytes"),
              std::string::npos)
        << e;
    e = errors_of(std::string(kBus) + "[record]\nflush = \"0s\"\n");
    EXPECT_NE(e.find("p.toml:6:9: error: 'flush' in [record] must be longer than zero"),
              std::string::npos)
        << e;
    e = errors_of(std::string(kBus) + "[record]\nrotate_every = \"10ms\"\n");
    EXPECT_NE(e.find("p.toml:6:16: error: 'rotate_every' in [record] must be at least 1s"),
              std::string::npos)
        << e;
    e = errors_of(std::string(kBus) + "[record]\nfolder = \"x\"\n");
    EXPECT_NE(e.find("p.toml:6:1: error: unknown key 'folder' in [record]"), std::string::npos)
        << e;
}

TEST_F(RecordSection, SessionGivesEachSocketCanBusHealthAndDbcSignals) {
    const auto p = load_project(
        write(std::string(kBus) + "dbc = \"" + test_dbc("cantools__motohawk.dbc") + "\"\n" +
              "[[bus]]\nname = \"chassis\"\nkind = \"socketcan\"\ninterface = \"vcan1\"\n"));
    ASSERT_TRUE(p) << p.error().str();
    auto session = Session::create(*p, {});
    ASSERT_TRUE(session) << session.error().str();
    const auto& registry = (*session)->registry();
    for (const char* name :
         {"body.bus_state", "body.tx_errors", "body.rx_errors", "body.frames_dropped",
          "chassis.bus_state", "Enable", "AverageRadius", "Temperature"})
        EXPECT_TRUE(registry.find(name)) << name;
    EXPECT_EQ(registry.info(*registry.find("body.bus_state")).source, "body");
    ASSERT_EQ((*session)->sources().size(), 2u);
    const auto* body =
        dynamic_cast<const adapters::can::SocketCanSource*>((*session)->sources()[0].get());
    ASSERT_NE(body, nullptr);
    EXPECT_EQ(body->name(), "body");
}

TEST_F(RecordSection, SessionReportsADbcWithErrorsAgainstTheBus) {
    const auto p = load_project(
        write(std::string(kBus) + "dbc = \"" + test_dbc("cantools__issue_199.dbc") + "\"\n"));
    ASSERT_TRUE(p) << p.error().str();
    // issue_199 has an 11-bit ID that needs more bits: a warning (that message is left
    // out), so the session builds; a DBC that cannot be read does not.
    auto session = Session::create(*p, {});
    EXPECT_TRUE(session) << session.error().str();
    fs::remove(dir_ / "gone.dbc");
    std::ofstream(dir_ / "gone.dbc") << "BO_ 1 X: 8 Y\n SG_ s : 0|8@1+ (1,0) [0|0] \"\" Y\n";
    const auto q = load_project(write(std::string(kBus) + "dbc = \"gone.dbc\"\n"));
    ASSERT_TRUE(q) << q.error().str();
    fs::remove(dir_ / "gone.dbc");
    auto failed = Session::create(*q, {});
    ASSERT_FALSE(failed);
    EXPECT_NE(failed.error().str().find("[[bus]] 'body': its DBC files have errors"),
              std::string::npos)
        << failed.error().str();
}

}  // namespace
}  // namespace fovea::runtime
