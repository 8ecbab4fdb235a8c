// Shelving survives a restart: the file format, and an engine restored from it.

#include "runtime/alarms/shelving_store.h"

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "runtime/project.h"
#include "tests/alarms/harness.h"
#include "tests/support/files.h"

namespace fovea::runtime::alarms {
namespace {

using namespace fovea::runtime::alarms::testing;
namespace fs = std::filesystem;
using Action = OperatorCommand::Action;

class ShelvingFile : public ::testing::Test {
  protected:
    void SetUp() override { file = dir / "shelved.tsv"; }
    std::string text() const {
        std::ifstream in(file);
        std::stringstream s;
        s << in.rdbuf();
        return s.str();
    }
    // One engine "run": a signal, one rule, shelving persisted to `file`.
    void build(Harness& h) {
        h.signal("temp");
        h.rule("High", alarms::AlarmKind::Hi, {"temp"}, 100.0);
        auto restored = load_shelving(file);
        ASSERT_TRUE(restored) << restored.error().str();
        h.build(alarms::AlarmSettings{.shelving_file = file}, std::move(*restored));
    }
    fovea::testing::TempDir dir{"shelving"};
    fs::path file;
};

TEST_F(ShelvingFile, RoundTripsEveryFieldIncludingAwkwardReasons) {
    const std::vector<ShelvedRecord> records{
        {"High", ShelveKind::Timed, 5'000'000'000, false, 1'000'000'000, "anna",
         "tab\there\nand a line\\break"},
        {"Low", ShelveKind::OneShot, 0, true, 2'000'000'000, "", ""}};
    ASSERT_EQ(save_shelving(file, records), "");
    const auto loaded = load_shelving(file);
    ASSERT_TRUE(loaded) << loaded.error().str();
    ASSERT_EQ(loaded->size(), 2u);
    EXPECT_EQ((*loaded)[0].reason, records[0].reason);
    EXPECT_EQ((*loaded)[0].until_ns, 5'000'000'000);
    EXPECT_EQ((*loaded)[1].kind, ShelveKind::OneShot);
    EXPECT_TRUE((*loaded)[1].active);
    EXPECT_FALSE(fs::exists(dir / "shelved.tsv.saving"))
        << "the temporary file was renamed into place";
}

// A symbolic link at the temporary's name (left there by someone who can write the
// folder) is not written through: the file it names keeps its bytes, and the shelving
// file is a regular file of its own afterwards.
TEST_F(ShelvingFile, ALinkAtTheTemporarysNameIsNotWrittenThrough) {
    fovea::testing::TempDir elsewhere{"shelving_target"};
    const fs::path target = elsewhere / "precious.txt";
    std::ofstream(target) << "precious\n";
    fs::create_symlink(target, dir / "shelved.tsv.saving");
    const std::vector<ShelvedRecord> records{
        {"High", ShelveKind::OneShot, 0, true, 1'000'000'000, "anna", "pump"}};
    ASSERT_EQ(save_shelving(file, records), "");
    EXPECT_EQ(fovea::testing::read_file(target), "precious\n");
    EXPECT_FALSE(fs::is_symlink(file));
    const auto loaded = load_shelving(file);
    ASSERT_TRUE(loaded) << loaded.error().str();
    ASSERT_EQ(loaded->size(), 1u);
    EXPECT_EQ((*loaded)[0].reason, "pump");
}

TEST_F(ShelvingFile, AMissingFileIsNoShelvingAndABadLineIsALocatedError) {
    auto none = load_shelving(file);
    ASSERT_TRUE(none);
    EXPECT_TRUE(none->empty());
    std::ofstream(file)
        << "# comment\nHigh\ttimed\t5\t0\t1\tanna\tok\nHigh\tforever\t5\t0\t1\tanna\tok\n";
    const auto bad = load_shelving(file);
    ASSERT_FALSE(bad);
    EXPECT_EQ(bad.error().items().front().str(),
              file.string() + ":3:1: error: kind must be timed or one_shot, not \"forever\"");
}

TEST_F(ShelvingFile, ATimedShelvingIsRestoredAfterARestartAndStillExpiresOnTime) {
    {
        Harness first;
        build(first);
        first.feed(0, 0, 50);
        ASSERT_TRUE(
            first.command(Action::ShelveTimed, "High", 10 * kS, 60 * kS, "bypass for repair")
                .accepted);
        EXPECT_NE(
            text().find("High\ttimed\t70000000000\t0\t10000000000\ttester\tbypass for repair"),
            std::string::npos)
            << text();
    }
    Harness second;  // fovea restarted
    build(second);
    second.feed(0, 20 * kS, 120);
    EXPECT_EQ(second.state("High"), AlarmState::Shelved);
    EXPECT_EQ(second.journal.rows.front().note,
              "restored from shelved.tsv: tester: bypass for repair");
    second.tick(70 * kS);
    EXPECT_EQ(second.state("High"), AlarmState::Unacknowledged);
    EXPECT_EQ(second.events().back(), "70.000 High shelved->unack shelve_expired");
    EXPECT_EQ(text().find("High\t"), std::string::npos) << "unshelved alarms leave the file";
}

TEST_F(ShelvingFile, ATimedShelvingThatRanOutWhileStoppedEndsAtStart) {
    ASSERT_EQ(save_shelving(file, {{"High", ShelveKind::Timed, 5 * kS, false, 0, "anna", "x"}}),
              "");
    Harness h;
    build(h);
    h.feed(0, 10 * kS, 120);
    EXPECT_EQ(h.events(), (std::vector<std::string>{"10.000 High normal->shelved shelve_timed",
                                                    "10.000 High shelved->normal shelve_expired",
                                                    "10.000 High normal->unack activate"}));
}

TEST_F(ShelvingFile, AOneShotShelvingOfAnActiveAlarmEndsIfItReturnedToNormalMeanwhile) {
    ASSERT_EQ(save_shelving(file, {{"High", ShelveKind::OneShot, 0, true, 0, "anna", "known"}}),
              "");
    Harness h;
    build(h);
    h.feed(0, 1 * kS, 50);  // no longer high
    EXPECT_EQ(h.state("High"), AlarmState::Normal);
    EXPECT_EQ(h.journal.rows.back().note, "returned to normal while fovea was not running");
}

TEST_F(ShelvingFile, AFileNamingAnAlarmTheProjectNoLongerHasIsAnError) {
    ASSERT_EQ(save_shelving(file, {{"Gone", ShelveKind::Timed, 5 * kS, false, 0, "anna", "x"}}),
              "");
    runtime::Project p;
    p.alarm_settings.shelving_file = file;
    models::SignalRegistry registry;
    const auto created = AlarmEngine::create(p.alarms, p.alarm_settings, p.stale_factor, registry);
    ASSERT_FALSE(created);
    EXPECT_NE(created.error().str().find("shelved alarm 'Gone' is not in the project any more"),
              std::string::npos);
}

}  // namespace
}  // namespace fovea::runtime::alarms
