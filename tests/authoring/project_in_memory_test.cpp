// A project made in memory from a DBC (`fovea open --dbc`): the window's File > Save
// project as... writes it through the project writer, with the comments `fovea new`
// would write, and the file reads back as the project the window showed. A project
// without [[group]] opens on a generated board, and the status bar says how to keep it.

#include <gtest/gtest.h>

#include <QAction>
#include <QLabel>
#include <QMenu>
#include <QMenuBar>
#include <filesystem>

#include "runtime/app/dbc_options.h"
#include "runtime/app/gui/main_window.h"
#include "runtime/app/gui/project_editor.h"
#include "runtime/app/gui/window_setup.h"
#include "runtime/project_writer.h"
#include "tests/support/files.h"
#include "tests/support/qt_application.h"

namespace fovea::runtime::app {
namespace {

namespace fs = std::filesystem;

const fs::path kDbc = fs::path(FOVEA_SOURCE_DIR) /
                      "tests/data/can/dbc/opendbc__honda_civic_hatchback_ex_2017_can_generated.dbc";

TEST(ProjectInMemory, SaveProjectAsWritesWhatTheWindowShows) {
    fovea::testing::qt_application("project_in_memory_test");
    DbcOptions dbc;
    dbc.dbc = {kDbc.string()};
    dbc.interface = "vcan0";
    runtime::ProjectComments comments;
    auto session = open_session("", dbc, {}, {}, &comments);
    ASSERT_TRUE(session) << session.error().str();
    const runtime::Project& shown = (*session)->project();
    EXPECT_EQ(shown.file.filename(), "opendbc__honda_civic_hatchback_ex_2017_can_generated.toml");
    EXPECT_EQ(shown.groups.size(), 43u);
    EXPECT_FALSE(comments.empty());

    auto window = gui::make_main_window(**session);
    ASSERT_TRUE(window);
    window->set_project_comments(comments);
    bool listed = false;
    for (QAction* action : window->menuBar()->actions())
        if (action->menu())
            for (QAction* item : action->menu()->actions())
                listed = listed || item->text() == "Save project &as...";
    EXPECT_TRUE(listed);

    fovea::testing::TempDir dir("in_memory");
    const fs::path file = dir.path() / "civic.toml";
    auto saved = window->save_project_as(file);
    ASSERT_TRUE(saved) << saved.error().str();
    const std::string text = fovea::testing::read_file(file);
    EXPECT_EQ(text.rfind("# Fovea project written by `fovea new`", 0), 0u) << text.substr(0, 200);
    auto again = runtime::load_project(file);
    ASSERT_TRUE(again) << again.error().str();
    EXPECT_EQ(write_project(*again, dir.path()), write_project(shown, dir.path()));
    EXPECT_EQ(again->buses.at(0).interface, "vcan0");

    const auto refused = window->save_project_as(dir.path() / "no/such/folder/civic.toml");
    EXPECT_FALSE(refused);
}

TEST(ProjectInMemory, AGeneratedBoardSaysSoInTheStatusBar) {
    fovea::testing::qt_application("project_in_memory_test");
    auto generated = runtime::Session::open(
        fs::path(FOVEA_SOURCE_DIR) / "tests/data/projects/modbus-loopback.toml", {});
    ASSERT_TRUE(generated) << generated.error().str();
    ASSERT_TRUE((*generated)->project().board_generated);
    auto window = gui::make_main_window(**generated);
    ASSERT_TRUE(window);
    const auto* note = window->findChild<QLabel*>("generated_board_note");
    ASSERT_NE(note, nullptr);
    EXPECT_TRUE(note->text().contains("File > Save project as..."));
    EXPECT_TRUE(note->text().contains("fovea new OUT.toml --from modbus-loopback.toml"))
        << note->text().toStdString();

    auto own = runtime::Session::open(fs::path(FOVEA_SOURCE_DIR) / "models/demo/demo.toml", {});
    ASSERT_TRUE(own) << own.error().str();
    auto demo = gui::make_main_window(**own);
    ASSERT_TRUE(demo);
    EXPECT_EQ(demo->findChild<QLabel*>("generated_board_note"), nullptr);
}

// Ctrl+S on a generated board keeps it: the file gets the board's [[anchor]] and [[group]]
// tables after its own, which stay byte for byte, and opens on the same board as written.
TEST(ProjectInMemory, SavingAGeneratedBoardInPlaceWritesIt) {
    fovea::testing::qt_application("project_in_memory_test");
    fovea::testing::TempDir dir("generated_save");
    const fs::path file = dir.path() / "loopback.toml";
    fs::copy_file(fs::path(FOVEA_SOURCE_DIR) / "tests/data/projects/modbus-loopback.toml", file);
    const std::string before = fovea::testing::read_file(file);
    auto session = runtime::Session::open(file, {});
    ASSERT_TRUE(session) << session.error().str();
    const runtime::Project& shown = (*session)->project();
    ASSERT_TRUE(shown.board_generated);
    gui::ProjectEditor editor(shown);
    const auto saved = editor.save();
    ASSERT_TRUE(saved) << saved.error().str();
    const std::string after = fovea::testing::read_file(file);
    EXPECT_EQ(after.rfind(before, 0), 0u);
    EXPECT_NE(after.find("[[group]]"), std::string::npos);
    auto again = runtime::Session::open(file, {});
    ASSERT_TRUE(again) << again.error().str();
    EXPECT_FALSE((*again)->project().board_generated);
    EXPECT_EQ((*again)->project().groups, shown.groups);
    EXPECT_EQ((*again)->project().anchors, shown.anchors);
}

}  // namespace
}  // namespace fovea::runtime::app
