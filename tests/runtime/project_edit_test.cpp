// Saving in place (runtime/project_edit.h) on a commented project a person wrote
// (tests/data/edit/commented.toml): the edited file against a golden, every untouched
// byte kept, reload equal, the checks that refuse to write, and a write that fails half
// way leaving the old file whole.

#include "runtime/project_edit.h"

#include <gtest/gtest.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <csignal>
#include <cstdlib>
#include <fstream>

#include "runtime/project_writer.h"
#include "tests/support/files.h"

namespace fovea::runtime {
namespace {

namespace fs = std::filesystem;

const fs::path kData = fovea::testing::test_data() / "edit";

class ProjectEdit : public ::testing::Test {
  protected:
    void SetUp() override {
        fs::copy_file(kData / "commented.toml", file_);
        fs::copy_file(fs::path(FOVEA_SOURCE_DIR) / "models/demo/car.obj", dir_ / "car.obj");
        original_ = fovea::testing::read_file(file_);
        auto p = load_project(file_);
        ASSERT_TRUE(p) << p.error().str();
        loaded_ = *p;
    }

    // The edits of the golden file: a group edited, an anchor moved, an alarm removed
    // and one added.
    Project edited() const {
        Project p = loaded_;
        for (auto& g : p.groups)
            if (g.name == "tyres") {
                g.caption = "Tyres (kPa)";
                g.labels = {"front left", "front right", "rear left", "rear right"};
            }
        for (auto& a : p.anchors)
            if (a.name == "wheel_rl") a.position = {-1.4, 0.8, 0.3};
        std::erase_if(p.alarms,
                      [](const alarms::AlarmConfig& a) { return a.name == "BatteryLow"; });
        alarms::AlarmConfig oil;
        oil.name = "OilTempHigh";
        oil.kind = alarms::AlarmKind::Hi;
        oil.signals = {"oil_temp"};
        oil.limit = 130.0;
        oil.deadband = 3.0;
        oil.priority = models::AlarmPriority::High;
        oil.message = "Oil temperature high";
        p.alarms.push_back(oil);
        return p;
    }

    fovea::testing::TempDir dir_{"project_edit"};
    fs::path file_ = dir_ / "commented.toml";
    std::string original_;
    Project loaded_;
};

TEST_F(ProjectEdit, SavedFileIsTheGoldenAndKeepsEveryUntouchedByte) {
    const Project changed = edited();
    const auto saved = save_in_place(original_, loaded_, changed);
    ASSERT_TRUE(saved) << saved.error().str();
    const std::string text = fovea::testing::read_file(file_);
    EXPECT_EQ(text, *saved);
    EXPECT_EQ(text, fovea::testing::read_file(kData / "expected/commented_edited.toml"))
        << "saved:\n"
        << text;
    EXPECT_EQ(fovea::testing::read_file(backup_path(file_)), original_);
    EXPECT_FALSE(fs::exists(file_.string() + ".saving"));
    auto reread = load_project(file_);
    ASSERT_TRUE(reread) << reread.error().str();
    EXPECT_EQ(*reread, changed);
    // Comments above, beside and inside untouched tables, and after the last one.
    for (const char* kept :
         {"name = \"Commented car\"    # shown in the title bar", "deadband = 2.0   # degC",
          "position = [ 0.0, 0.0, 0.32 ]   # between the wheels", "# The left rear wheel hub.",
          "# Tyres: the slow puncture shows here first.",
          "# End of file: the comment after the last table stays too."})
        EXPECT_NE(text.find(kept), std::string::npos) << kept;
    // The removed alarm went with the comment above it and the one right after it.
    EXPECT_EQ(text.find("BatteryLow"), std::string::npos);
    EXPECT_EQ(text.find("cold start"), std::string::npos);
    EXPECT_EQ(text.find("winter tests"), std::string::npos);
}

TEST_F(ProjectEdit, NothingChangedWritesNothing) {
    const auto saved = save_in_place(original_, loaded_, loaded_);
    ASSERT_TRUE(saved) << saved.error().str();
    EXPECT_EQ(*saved, original_);
    EXPECT_FALSE(fs::exists(backup_path(file_)));
}

TEST_F(ProjectEdit, SavingTwiceEditsTheSavedText) {
    Project once = loaded_;
    once.groups.front().caption = "Temperatures";
    const auto first = save_in_place(original_, loaded_, once);
    ASSERT_TRUE(first) << first.error().str();
    Project twice = once;
    twice.groups.erase(twice.groups.begin() + 2);  // electrical
    const auto second = save_in_place(*first, once, twice);
    ASSERT_TRUE(second) << second.error().str();
    EXPECT_EQ(fovea::testing::read_file(backup_path(file_)), *first);
    EXPECT_EQ(second->find("name = \"electrical\""), std::string::npos);
    EXPECT_NE(second->find("caption = \"Temperatures\""), std::string::npos);
    // Removing the last group keeps the comment that ends the file.
    EXPECT_NE(second->find("# End of file"), std::string::npos);
    auto reread = load_project(file_);
    ASSERT_TRUE(reread) << reread.error().str();
    EXPECT_EQ(*reread, twice);
}

TEST_F(ProjectEdit, ATableTheFileDidNotHaveGoesToItsSectionsPlace) {
    Project p = loaded_;
    p.layout.lod.fill = 0.5;  // [layout]: written after [camera] and the anchors
    models::scene::Anchor gearbox;
    gearbox.name = "gearbox";
    gearbox.position = {0.9f, 0.0f, 0.45f};
    p.anchors.push_back(gearbox);
    const auto text = edit_project_text(original_, loaded_, p);
    ASSERT_TRUE(text) << text.error().str();
    const auto battery = text->find("name = \"battery\"");
    const auto gear = text->find("name = \"gearbox\"");
    const auto layout = text->find("[layout]");
    const auto groups = text->find("[[group]]");
    ASSERT_NE(gear, std::string::npos);
    EXPECT_LT(battery, gear);
    EXPECT_LT(gear, layout);
    EXPECT_LT(layout, groups);
}

TEST_F(ProjectEdit, AFileChangedOnDiskSinceItWasOpenedIsNotOverwritten) {
    const std::string theirs = original_ + "\n# someone else's edit\n";
    std::ofstream(file_, std::ios::binary) << theirs;
    const auto saved = save_in_place(original_, loaded_, edited());
    ASSERT_FALSE(saved);
    EXPECT_EQ(saved.error().file, file_.string());
    EXPECT_NE(saved.error().message.find("changed on disk since it was opened"), std::string::npos)
        << saved.error().message;
    EXPECT_EQ(fovea::testing::read_file(file_), theirs);
    EXPECT_FALSE(fs::exists(backup_path(file_)));
}

TEST_F(ProjectEdit, AnInlineTableThatChangedIsRefusedWithItsLine) {
    const std::string inline_text =
        "project = { name = \"inline\" }\n\n" + original_.substr(original_.find("[[bus]]"));
    std::ofstream(file_, std::ios::binary) << inline_text;
    auto p = load_project(file_);
    ASSERT_TRUE(p) << p.error().str();
    Project renamed = *p;
    renamed.name = "renamed";
    const auto saved = save_in_place(inline_text, *p, renamed);
    ASSERT_FALSE(saved);
    EXPECT_EQ(saved.error().line, 1);
    EXPECT_NE(saved.error().message.find("[project] is written as an inline table"),
              std::string::npos)
        << saved.error().message;
    EXPECT_EQ(fovea::testing::read_file(file_), inline_text);
    // An edit elsewhere still saves in place, the inline table kept as it was.
    Project other = *p;
    other.groups.front().caption = "Hot";
    const auto elsewhere = save_in_place(inline_text, *p, other);
    ASSERT_TRUE(elsewhere) << elsewhere.error().str();
    EXPECT_TRUE(elsewhere->starts_with("project = { name = \"inline\" }\n"));
}

TEST_F(ProjectEdit, AnUnwritableFolderIsAClearErrorAndTheFileStays) {
    const fs::path blocked = file_.string() + ".saving";
    fs::create_directory(blocked);  // the temporary file cannot be created (even by root)
    fs::create_directory(backup_path(file_).string() + ".saving");
    const auto saved = save_in_place(original_, loaded_, edited());
    ASSERT_FALSE(saved);
    EXPECT_NE(saved.error().message.find("nothing was written"), std::string::npos)
        << saved.error().message;
    EXPECT_NE(saved.error().message.find("creating"), std::string::npos) << saved.error().message;
    EXPECT_EQ(fovea::testing::read_file(file_), original_);
}

// The temporary file's write fails half way (the file size limit, as on a full disk):
// in a child process, so the limit binds nothing else. The limit lets the backup (the
// original's size) through and stops the longer new text. The old file stays whole.
TEST_F(ProjectEdit, AWriteThatFailsHalfWayLeavesTheOldFileWhole) {
    Project changed = edited();
    changed.description = std::string(4000, 'x');
    const rlimit limit{.rlim_cur = original_.size() + 1000, .rlim_max = RLIM_INFINITY};
    const pid_t child = ::fork();
    ASSERT_GE(child, 0);
    if (child == 0) {
        std::signal(SIGXFSZ, SIG_IGN);  // write() then fails with EFBIG instead
        ::setrlimit(RLIMIT_FSIZE, &limit);
        const auto saved = save_in_place(original_, loaded_, changed);
        const bool said = !saved && saved.error().message.find("writing") != std::string::npos;
        ::_exit(said ? 0 : 1);
    }
    int status = 0;
    ASSERT_EQ(::waitpid(child, &status, 0), child);
    ASSERT_TRUE(WIFEXITED(status));
    EXPECT_EQ(WEXITSTATUS(status), 0) << "the failed write was not reported as one";
    EXPECT_EQ(fovea::testing::read_file(file_), original_);
    EXPECT_EQ(fovea::testing::read_file(backup_path(file_)), original_);
    EXPECT_FALSE(fs::exists(file_.string() + ".saving"));
}

}  // namespace
}  // namespace fovea::runtime
