#include "runtime/project.h"

#include <gtest/gtest.h>

#include <fstream>

#include "runtime/duration.h"
#include "runtime/session.h"
#include "tests/support/files.h"

namespace fovea::runtime {
namespace {

namespace fs = std::filesystem;

class ProjectFile : public ::testing::Test {
  protected:
    fs::path write(const std::string& text, const std::string& name = "p.toml") {
        const fs::path p = dir_ / name;
        std::ofstream(p) << text;
        return p;
    }
    // The single error the file produces, as "line:col: message" (no file name).
    std::string error_of(const std::string& text) {
        const auto r = load_project(write(text));
        if (r) return "no error";
        const auto& items = r.error().items();
        EXPECT_EQ(items.size(), 1u) << r.error().str();
        const auto& d = items.front();
        EXPECT_EQ(d.file, (dir_ / "p.toml").string());
        return std::to_string(d.line) + ":" + std::to_string(d.column) + ": " + d.message;
    }

    fovea::testing::TempDir dir_{"project_test"};
};

constexpr const char* kSimBus = "[[bus]]\nname = \"car\"\nkind = \"sim\"\n";

TEST_F(ProjectFile, LoadsAMinimalProject) {
    const auto r =
        load_project(write(std::string("[project]\nname = \"x\"\nhistory = \"1min\"\n") + kSimBus));
    ASSERT_TRUE(r) << r.error().str();
    EXPECT_EQ(r->name, "x");
    EXPECT_EQ(r->history_ns, 60'000'000'000);
    ASSERT_EQ(r->buses.size(), 1u);
    EXPECT_EQ(r->buses[0].kind, adapters::can::BusConfig::Kind::Sim);
    EXPECT_EQ(r->buses[0].where.line, 4);
}

TEST_F(ProjectFile, SyntaxErrorNamesLineAndColumn) {
    const std::string e = error_of("[project]\nname = \"x\"\nhistory = = 3\n");
    EXPECT_TRUE(e.starts_with("3:11: ")) << e;
}

TEST_F(ProjectFile, UnknownKeyIsAnErrorAtTheKey) {
    EXPECT_EQ(error_of("[project]\nname = \"x\"\n  colour = \"red\"\n"),
              "3:3: unknown key 'colour' in [project] (known keys: allow_outside, backdrop, "
              "description, editable, history, "
              "model, name, stale_factor)");
}

TEST_F(ProjectFile, UnknownTopLevelTableIsAnError) {
    const std::string e = error_of("[projekt]\nname = \"x\"\n");
    EXPECT_TRUE(e.starts_with("1:2: unknown key 'projekt' in the project file")) << e;
}

TEST_F(ProjectFile, WrongTypeIsAnErrorAtTheValue) {
    EXPECT_EQ(error_of("[project]\nname = 42\n"),
              "2:8: 'name' in [project] must be a string, not an integer");
    EXPECT_EQ(error_of("[project]\nstale_factor = \"3\"\n"),
              "2:16: 'stale_factor' in [project] must be a number, not a string");
}

TEST_F(ProjectFile, MissingRequiredKeyPointsAtTheTable) {
    EXPECT_EQ(error_of("[[bus]]\nkind = \"sim\"\n"), "1:1: [[bus]] needs 'name'");
}

TEST_F(ProjectFile, BadChoiceListsTheChoices) {
    EXPECT_EQ(
        error_of("[[bus]]\nname = \"b\"\nkind = \"flexray\"\n"),
        "3:8: 'kind' in [[bus]] 'b' must be one of sim, socketcan, sparkplug, not \"flexray\"");
}

TEST_F(ProjectFile, BadDurationExplainsTheForm) {
    EXPECT_EQ(error_of("[project]\nhistory = \"ten minutes\"\n"),
              "2:11: 'history' in [project] is not a duration; write it like \"250ms\", \"1.5s\", "
              "\"2min\" or "
              "a number of seconds");
}

TEST_F(ProjectFile, DuplicateNamesPointBackToTheFirst) {
    EXPECT_EQ(error_of(std::string(kSimBus) + kSimBus),
              "4:1: bus 'car' is defined twice (first at line 1)");
}

TEST_F(ProjectFile, SingleTableWhereAnArrayIsExpected) {
    EXPECT_EQ(error_of("[bus]\nname = \"b\"\n"),
              "1:1: 'bus' must be written as one or more [[bus]] tables");
}

TEST_F(ProjectFile, KeysOfAnotherKindAreUnknown) {
    const std::string e = error_of(std::string(kSimBus) + "interface = \"vcan0\"\n");
    EXPECT_TRUE(e.starts_with("4:1: unknown key 'interface' in [[bus]] 'car'")) << e;
}

TEST_F(ProjectFile, MinAboveMaxIsAnError) {
    EXPECT_EQ(error_of("[[signal]]\nname = \"s\"\nmin = 5\nmax = 1\n"),
              "1:1: [[signal]] 's': 'min' (5) is above 'max' (1)");
}

TEST_F(ProjectFile, GroupAnchorMustExist) {
    EXPECT_EQ(error_of("[[group]]\nname = \"g\"\nsignals = [\"a\"]\nanchor = \"nowhere\"\n"),
              "4:10: [[group]] 'g' is anchored to 'nowhere', which no [[anchor]] defines");
}

TEST_F(ProjectFile, MissingDbcFileIsReported) {
    const std::string e = error_of(
        "[[bus]]\nname = \"b\"\nkind = \"socketcan\"\ninterface = \"vcan0\"\ndbc = "
        "\"missing.dbc\"\n");
    EXPECT_EQ(
        e, "5:7: [[bus]] 'b': DBC file '" + (dir_ / "missing.dbc").string() + "' does not exist");
}

TEST_F(ProjectFile, MissingFileIsReported) {
    const auto r = load_project(dir_ / "absent.toml");
    ASSERT_FALSE(r);
    EXPECT_EQ(r.error().str(), (dir_ / "absent.toml").string() + ": error: no such file\n");
}

TEST_F(ProjectFile, ReportsEveryErrorNotJustTheFirst) {
    const auto r = load_project(write("[project]\nname = 1\nhistory = \"x\"\nfoo = 2\n"));
    ASSERT_FALSE(r);
    EXPECT_EQ(r.error().error_count(), 3u) << r.error().str();
}

TEST_F(ProjectFile, SessionChecksThatNamedSignalsExist) {
    const auto p = load_project(
        write(std::string(kSimBus) +
              "[[alarm]]\nname = \"A\"\nkind = \"hi\"\nsignal = \"coolant_tmp\"\nlimit = 1\n"));
    ASSERT_TRUE(p) << p.error().str();
    const auto s = Session::create(*p, {});
    ASSERT_FALSE(s);
    ASSERT_EQ(s.error().items().size(), 1u);
    const auto& d = s.error().items()[0];
    EXPECT_EQ(d.line, 4);
    EXPECT_EQ(
        d.message,
        "[[alarm]] 'A' names signal 'coolant_tmp', which no bus, device or [[signal]] defines");
}

TEST_F(ProjectFile, SignalTablesOverrideWhatTheSourceSays) {
    const auto p = load_project(write(std::string(kSimBus) +
                                      "[[signal]]\nname = \"coolant_temp\"\nunit = \"K\"\n"
                                      "[[signal]]\nname = \"extra\"\nperiod = \"1s\"\n"));
    ASSERT_TRUE(p) << p.error().str();
    const auto s = Session::create(*p, {});
    ASSERT_TRUE(s) << s.error().str();
    const auto& reg = (*s)->registry();
    EXPECT_EQ(reg.info(*reg.find("coolant_temp")).unit, "K");
    EXPECT_EQ(reg.info(*reg.find("extra")).expected_period_ns, 1'000'000'000);
}

TEST(Duration, ParsesUnitsAndBareSeconds) {
    EXPECT_EQ(parse_duration("100ms"), 100'000'000);
    EXPECT_EQ(parse_duration("1.5s"), 1'500'000'000);
    EXPECT_EQ(parse_duration("2min"), 120'000'000'000);
    EXPECT_EQ(parse_duration("250us"), 250'000);
    EXPECT_EQ(parse_duration("3"), 3'000'000'000);
    EXPECT_EQ(parse_duration(" 1h "), 3'600'000'000'000);
    EXPECT_FALSE(parse_duration("-1s"));
    EXPECT_FALSE(parse_duration("10 parsecs"));
    EXPECT_FALSE(parse_duration(""));
    EXPECT_EQ(format_duration(1'500'000'000), "1.5s");
    EXPECT_EQ(format_duration(100'000'000), "100ms");
}

}  // namespace
}  // namespace fovea::runtime
