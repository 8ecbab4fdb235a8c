// The [[alarm]], [alarms] and [doi] keys: what they load to, and every mistake as a
// located error.

#include "runtime/project.h"

#include <gtest/gtest.h>

#include <fstream>

#include "runtime/session.h"
#include "tests/support/files.h"

namespace fovea::runtime {
namespace {

namespace fs = std::filesystem;

class AlarmKeys : public ::testing::Test {
  protected:
    fs::path write(const std::string& text) {
        const fs::path p = dir_ / "p.toml";
        std::ofstream(p) << kBus << text;
        return p;
    }
    // Every error as "line:col: message", lines counted from the text after the bus.
    std::vector<std::string> errors_of(const std::string& text) {
        const auto r = load_project(write(text));
        std::vector<std::string> out;
        if (r) return out;
        for (const auto& d : r.error().items())
            out.push_back(std::to_string(d.line - kBusLines) + ":" + std::to_string(d.column) +
                          ": " + d.message);
        return out;
    }
    static constexpr const char* kBus = "[[bus]]\nname = \"car\"\nkind = \"sim\"\n";
    static constexpr int kBusLines = 3;
    fovea::testing::TempDir dir_{"alarm_keys"};
};

TEST_F(AlarmKeys, EveryKindAndKeyLoads) {
    const auto r = load_project(write(R"(
[alarms]
shelving_file = "shelved.tsv"
max_shelve = "2h"
flood_start = 20
flood_end = 8
chatter_count = 4
chatter_window = "30s"
standing_after = "1h"
kpi_window = "5min"

[doi]
fade = "10s"
focus_region = "golden"
lens_radius = 300
lens_inner = 20
max_rate = 4

[[alarm]]
name = "RisingFast"
kind = "rate"
signal = "coolant_temp"
limit = 0.8
deadband = 0.2
direction = "rising"
window = "5s"

[[alarm]]
name = "Flag"
kind = "state"
signal = "turn_signal"
bit = 1
suppress_when = ["vehicle_speed < 3", "engine_speed<=400"]
suppress_hold = "2s"
out_of_service = true

[[alarm]]
name = "OilBad"
kind = "bad"
signal = "oil_pressure"
)"));
    ASSERT_TRUE(r) << r.error().str();
    EXPECT_EQ(r->alarm_settings.shelving_file, dir_ / "shelved.tsv");
    EXPECT_EQ(r->alarm_settings.max_shelve_ns, 7'200'000'000'000);
    EXPECT_EQ(r->alarm_settings.flood_start, 20);
    EXPECT_EQ(r->alarm_settings.chatter_window_ns, 30'000'000'000);
    EXPECT_EQ(r->alarm_settings.kpi_window_ns, 300'000'000'000);
    EXPECT_EQ(r->doi.region, doi::DoiSettings::Region::Golden);
    EXPECT_EQ(r->doi.fade_ns, 10'000'000'000);
    EXPECT_EQ(r->doi.max_rate, 4.0);
    ASSERT_EQ(r->alarms.size(), 3u);
    EXPECT_EQ(r->alarms[0].direction, alarms::AlarmConfig::Direction::Rising);
    EXPECT_EQ(r->alarms[0].rate_window_ns, 5'000'000'000);
    EXPECT_EQ(r->alarms[1].bit, 1);
    ASSERT_EQ(r->alarms[1].suppress_when.size(), 2u);
    EXPECT_EQ(r->alarms[1].suppress_when[1].signal, "engine_speed");
    EXPECT_EQ(r->alarms[1].suppress_when[1].op, alarms::SignalCondition::Op::LessEqual);
    EXPECT_EQ(r->alarms[1].suppress_when[1].value, 400.0);
    EXPECT_TRUE(r->alarms[1].out_of_service);
    EXPECT_EQ(r->alarms[2].kind, alarms::AlarmKind::BadQuality);
    // The session resolves the suppression signals and builds the alarm engine.
    auto session = Session::create(*r, {});
    ASSERT_TRUE(session) << session.error().str();
    EXPECT_EQ((*session)->alarms().rules()[1].suppress_when.size(), 2u);
}

TEST_F(AlarmKeys, KindSpecificMistakesSayWhatIsWrongAndWhere) {
    EXPECT_EQ(errors_of("[[alarm]]\nname = \"A\"\nkind = \"state\"\nsignal = \"gear\"\n"),
              std::vector<std::string>{
                  "1:1: [[alarm]] 'A': a \"state\" alarm needs exactly one of 'limit' (the value "
                  "that is abnormal) or 'bit' (the bit that is abnormal when set)"});
    EXPECT_EQ(errors_of("[[alarm]]\nname = \"A\"\nkind = \"state\"\nsignal = \"gear\"\nbit = 64\n"),
              std::vector<std::string>{"5:7: 'bit' must be 0 to 63, got 64"});
    EXPECT_EQ(
        errors_of("[[alarm]]\nname = \"A\"\nkind = \"stale\"\nsignal = \"gear\"\ndeadband = 1\n"),
        std::vector<std::string>{
            "5:12: 'deadband' has no meaning for a \"stale\" alarm ([[alarm]] 'A')"});
    EXPECT_EQ(errors_of("[[alarm]]\nname = \"A\"\nkind = \"hi\"\nsignal = \"gear\"\nlimit = "
                        "1\nwindow = \"1s\"\n"),
              std::vector<std::string>{
                  "6:10: 'window' has no meaning for a \"hi\" alarm ([[alarm]] 'A')"});
    EXPECT_EQ(errors_of("[[alarm]]\nname = \"A\"\nkind = \"deviation\"\nsignal = [\"a\", \"b\", "
                        "\"c\"]\nlimit = 2\n"
                        "deadband = 2\n"),
              std::vector<std::string>{
                  "6:12: 'deadband' (2) must be smaller than 'limit' (2), or the alarm could "
                  "never clear"});
    EXPECT_EQ(
        errors_of("[[alarm]]\nname = \"A\"\nkind = \"rate\"\nsignal = \"gear\"\nlimit = -1\n"),
        std::vector<std::string>{"5:9: 'limit' of a \"rate\" alarm must be above zero, got -1"});
}

TEST_F(AlarmKeys, ASuppressionConditionMustReadLikeOne) {
    const auto e = errors_of(
        "[[alarm]]\nname = \"A\"\nkind = \"hi\"\nsignal = \"gear\"\nlimit = 1\n"
        "suppress_when = [\"speed < 3\", \"speed is slow\"]\n");
    ASSERT_EQ(e.size(), 1u);
    EXPECT_EQ(e[0].substr(0, 6), "6:31: ");
    EXPECT_NE(e[0].find("\"speed is slow\" is not a condition"), std::string::npos) << e[0];
}

TEST_F(AlarmKeys, SettingsAreChecked) {
    EXPECT_EQ(errors_of("[alarms]\nflood_start = 10\nflood_end = 12\n"),
              std::vector<std::string>{
                  "3:13: 'flood_end' (12) must not exceed 'flood_start' + 1 (11): a flood could "
                  "end the moment it began"});
    EXPECT_EQ(
        errors_of("[doi]\nfocus_region = \"left\"\n"),
        std::vector<std::string>{
            "2:16: 'focus_region' in [doi] must be one of none, centre, golden, not \"left\""});
    EXPECT_EQ(
        errors_of("[doi]\nlens_inner = 500\n"),
        std::vector<std::string>{"2:14: 'lens_inner' (500) must not exceed 'lens_radius' (240)"});
    EXPECT_EQ(errors_of("[alarms]\ncolour = 1\n").size(), 1u);
}

TEST_F(AlarmKeys, AnUnknownSuppressionSignalIsReportedWhereTheConditionIs) {
    const auto p =
        load_project(write("[[alarm]]\nname = \"A\"\nkind = \"hi\"\nsignal = \"gear\"\nlimit = 1\n"
                           "suppress_when = \"warp_factor > 9\"\n"));
    ASSERT_TRUE(p) << p.error().str();
    const auto s = Session::create(*p, {});
    ASSERT_FALSE(s);
    ASSERT_EQ(s.error().items().size(), 1u);
    const auto& d = s.error().items()[0];
    EXPECT_EQ(d.line, 6 + kBusLines);
    EXPECT_EQ(d.column, 17);
    EXPECT_EQ(d.message,
              "[[alarm]] 'A' is suppressed by signal 'warp_factor', which no bus, device or "
              "[[signal]] defines");
}

TEST_F(AlarmKeys, AnUnknownWatchedSignalIsReportedOnce) {
    const auto p = load_project(
        write("[[alarm]]\nname = \"A\"\nkind = \"hi\"\nsignal = \"nope\"\nlimit = 1\n"));
    ASSERT_TRUE(p);
    const auto s = Session::create(*p, {});
    ASSERT_FALSE(s);
    EXPECT_EQ(s.error().items().size(), 1u) << s.error().str();
}

}  // namespace
}  // namespace fovea::runtime
