// The project generator's choices (runtime/authoring): which signals are bookkeeping,
// which levels a group gets, the grid of anchors, and a whole project from a real DBC
// that the writer and the loader agree on.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>

#include "runtime/authoring/board_grid.h"
#include "runtime/authoring/bookkeeping.h"
#include "runtime/authoring/dbc_project.h"
#include "runtime/authoring/instrument_choice.h"
#include "runtime/project_writer.h"
#include "tests/support/files.h"

namespace fovea::runtime::authoring {
namespace {

namespace fs = std::filesystem;

const fs::path kDbc = fs::path(FOVEA_SOURCE_DIR) / "tests/data/can/dbc";

std::vector<std::string> names_of(const std::vector<models::display::Level>& levels) {
    std::vector<std::string> out;
    for (const auto& l : levels) out.emplace_back(models::display::level_name(l));
    return out;
}

TEST(Bookkeeping, CountersAndChecksumsByName) {
    for (const char* name : {"COUNTER", "CHECKSUM", "CRC", "Counter_1", "WHL_SPD_AliveCounter",
                             "ESP_02_BZ", "STEER_CNT", "ALIVE", "XCHECKSUM", "CRC_MSB",
                             "Zaehler_Motor_6", "MsgCounter_3", "reserved", "Reserved_2", "sid"})
        EXPECT_TRUE(bookkeeping_name(name)) << name;
    for (const char* name : {"ENGINE_RPM", "COUNTRY_CODE", "CRUISE_SPEED", "AccountId", "CRCK_POS",
                             "Alive_Time", "WHEEL_SPEED_FL", "SIDE_MIRROR", "ReservedSpeed", ""})
        EXPECT_FALSE(bookkeeping_name(name)) << name;
}

TEST(Bookkeeping, ByTheDbcsOwnAttributes) {
    adapters::can::DbcSignal s;
    s.name = "SeqNo";
    EXPECT_FALSE(is_bookkeeping(s));
    s.attributes["SigType"].text = "MessageCounter";
    EXPECT_TRUE(is_bookkeeping(s));
    s.attributes.clear();
    s.attributes["GenSigFuncType"].text = "CHK";
    EXPECT_TRUE(is_bookkeeping(s));
}

TEST(InstrumentChoice, LevelsFollowWhatTheSignalsAre) {
    const SignalNature speed{.bits = 16, .labels = {}, .unit = "km/h"};
    const SignalNature rpm{.bits = 16, .labels = {}, .unit = "rpm"};
    const SignalNature flag{.bits = 1, .labels = {}, .unit = ""};
    const SignalNature gear{
        .bits = 3, .labels = {{0, "P"}, {1, "R"}, {2, "N"}, {3, "D"}}, .unit = ""};
    using V = std::vector<std::string>;
    EXPECT_EQ(names_of(choose_levels(std::vector{speed})), (V{"led", "numeric", "bar"}));
    EXPECT_EQ(names_of(choose_levels(std::vector{speed, speed})),
              (V{"led", "numeric", "multibar", "bars"}));
    EXPECT_EQ(names_of(choose_levels(std::vector{speed, rpm})), (V{"led", "numerics", "trace"}));
    EXPECT_EQ(names_of(choose_levels(std::vector{flag})), (V{"led"}));
    EXPECT_EQ(names_of(choose_levels(std::vector{gear})), (V{"led", "text"}));
    EXPECT_EQ(names_of(choose_levels(std::vector{flag, flag})), (V{"led", "leds"}));
    // Wider than a screen is no level of detail: no bars side by side for 12 signals.
    EXPECT_EQ(names_of(choose_levels(std::vector<SignalNature>(12, speed))),
              (V{"led", "numeric", "multibar"}));
}

TEST(InstrumentChoice, AValueTableBecomesIntervalsHalfWayBetweenValues) {
    const auto intervals = label_intervals({{3, "D"}, {0, "P"}, {1, "R"}, {1, "again"}});
    ASSERT_EQ(intervals.size(), 3u);
    EXPECT_EQ(intervals[0].text, "P");
    EXPECT_EQ(intervals[0].below, 0.5);
    EXPECT_EQ(intervals[1].text, "R");
    EXPECT_EQ(intervals[1].below, 2.0);
    EXPECT_EQ(intervals[2].text, "D");
    EXPECT_TRUE(std::isinf(intervals[2].below));  // open ended
}

TEST(BoardGrid, BlocksStayTogetherAndNoTwoCellsShareAPlace) {
    const std::vector<std::size_t> blocks{7, 1, 12, 3, 30, 2};
    const GridLayout grid = grid_layout(blocks, 16.0f / 9.0f, 190.0f / 60.0f);
    ASSERT_EQ(grid.centres.size(), 55u);
    for (std::size_t a = 0; a < grid.centres.size(); ++a)
        for (std::size_t b = a + 1; b < grid.centres.size(); ++b) {
            const glm::vec2 d = glm::abs(grid.centres[a] - grid.centres[b]);
            EXPECT_TRUE(d.x >= 1.0f - 1e-4f || d.y >= 1.0f - 1e-4f) << a << " and " << b;
        }
    // Drawn with cells 190 x 60, the grid is about as wide for its height as the screen.
    const float drawn = grid.extent.x * 190.0f / (grid.extent.y * 60.0f);
    EXPECT_GT(drawn, 16.0f / 9.0f / 2.0f);
    EXPECT_LT(drawn, 16.0f / 9.0f * 2.0f);
    // Each item lies inside its block's cells, right of and below the block's corner.
    std::size_t item = 0;
    for (std::size_t b = 0; b < blocks.size(); ++b)
        for (std::size_t i = 0; i < blocks[b]; ++i, ++item) {
            EXPECT_GE(grid.centres[item].x, grid.block_at[b].x);
            EXPECT_GE(grid.centres[item].y, grid.block_at[b].y);
        }
}

class DbcProject : public ::testing::Test {
  protected:
    GeneratedProject generate(const char* dbc) {
        DbcProjectRequest request;
        request.file = dir_.path() / "car.toml";
        request.dbc = {kDbc / dbc};
        auto out = project_from_dbc(request);
        EXPECT_TRUE(out) << (out ? "" : out.error().str());
        return out ? std::move(*out) : GeneratedProject{};
    }
    fovea::testing::TempDir dir_{"authoring"};
};

TEST(BoardGrid, ASingleBlockTakesTheScreensAspect) {
    const std::vector<std::size_t> one{23};
    const GridLayout grid = grid_layout(one, 16.0f / 9.0f, 190.0f / 60.0f);
    const float drawn = grid.extent.x * 190.0f / (grid.extent.y * 60.0f);
    EXPECT_GT(drawn, 16.0f / 9.0f / 1.3f) << grid.extent.x << " x " << grid.extent.y;
    EXPECT_LT(drawn, 16.0f / 9.0f * 1.3f) << grid.extent.x << " x " << grid.extent.y;
}

TEST_F(DbcProject, HondaCountersAndChecksumsAreDecodedButNotShown) {
    const GeneratedProject out =
        generate("opendbc__honda_civic_hatchback_ex_2017_can_generated.dbc");
    EXPECT_EQ(out.project.groups.size(), 43u);
    EXPECT_EQ(out.bookkeeping, 86u);
    for (const auto& g : out.project.groups) {
        ASSERT_FALSE(g.levels.empty()) << g.name;
        EXPECT_EQ(g.levels.front(), "led") << g.name;
        EXPECT_EQ(g.anchor, g.name);
        for (const auto& s : g.signals) {
            EXPECT_EQ(s.find("COUNTER"), std::string::npos) << g.name << ": " << s;
            EXPECT_EQ(s.find("CHECKSUM"), std::string::npos) << g.name << ": " << s;
        }
    }
    ASSERT_EQ(out.project.anchors.size(), 43u);
    for (const auto& a : out.project.anchors) EXPECT_TRUE(a.planar) << a.name;
    EXPECT_TRUE(planar_board(out.project));
    ASSERT_EQ(out.project.buses.size(), 1u);
    EXPECT_EQ(out.project.buses[0].interface, "can0");
    EXPECT_FALSE(out.project.buses[0].transmit);  // listen-only
}

TEST_F(DbcProject, WrittenWithCommentsAndReadBackAsWritten) {
    const GeneratedProject out = generate("opendbc__toyota_nodsu_pt_generated.dbc");
    const fs::path file = dir_.path() / "car.toml";
    ASSERT_TRUE(save_project(out.project, file, &out.comments));
    const std::string text = fovea::testing::read_file(file);
    EXPECT_EQ(text.rfind("# Fovea project written by `fovea new`", 0), 0u) << text.substr(0, 200);
    EXPECT_NE(text.find("# One CAN bus, listen-only"), std::string::npos);
    EXPECT_NE(text.find("not on instruments (counters and checksums)"), std::string::npos);
    EXPECT_NE(text.find("position = ["), std::string::npos);
    auto again = load_project(file);
    ASSERT_TRUE(again) << again.error().str();
    EXPECT_EQ(again->groups.size(), out.project.groups.size());
    ASSERT_EQ(again->anchors.size(), out.project.anchors.size());
    for (std::size_t i = 0; i < again->anchors.size(); ++i) {
        EXPECT_TRUE(again->anchors[i].planar);
        EXPECT_EQ(again->anchors[i].position, out.project.anchors[i].position);
    }
    // The same project written again gives the same text, comments aside.
    EXPECT_EQ(write_project(*again, dir_.path()), write_project(out.project, dir_.path()));
}

TEST_F(DbcProject, ADbcWithoutMessagesIsRefusedWithItsName) {
    DbcProjectRequest request;
    request.file = dir_.path() / "x.toml";
    request.dbc = {kDbc / "cantools__issue_199.dbc"};
    const auto out = project_from_dbc(request);
    ASSERT_FALSE(out);
    EXPECT_NE(out.error().str().find("cantools__issue_199.dbc"), std::string::npos)
        << out.error().str();
    EXPECT_NE(out.error().str().find("defines no message"), std::string::npos);
}

}  // namespace
}  // namespace fovea::runtime::authoring
