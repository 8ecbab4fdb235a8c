// Edits that change the number of groups in the window (offscreen QTest, edit mode, on
// tests/data/edit/commented.toml with its car driving): an instrument dragged onto
// another merges their groups, Delete and the instrument's menu delete one; each one
// undoable edit, saved in place with the comments kept, the undone edit saving the
// original text byte for byte.

#include <QDragEnterEvent>
#include <QDropEvent>
#include <QMimeData>
#include <memory>

#include "layouts/lod_budget.h"
#include "runtime/app/board/signal_drag.h"
#include "tests/board/edit_mode_fixture.h"

namespace fovea::runtime::app {
namespace {

namespace fs = std::filesystem;
using edit_mode_fixture::EditMode;

TEST_F(EditMode, DragAGroupOntoAnotherMergesThemAsOneEditUndoRedoAndSave) {
    open();
    keys(Qt::Key_E, Qt::ControlModifier);
    board_->tick(session_->engine().data_time());
    const std::size_t groups = board_->content().groups.size();
    const std::size_t electrical = board_group("electrical");
    const std::size_t coolant = board_group("coolant");
    ASSERT_LT(electrical, groups);
    ASSERT_LT(coolant, groups);
    // Carried by its instrument, away from its anchor's ring (a drag there moves the anchor).
    const auto from = board_->frame().instruments[electrical].rect;
    const QPointF ring = on_screen(board_anchor("electrical"));
    QPointF grip;
    for (QPointF corner :
         {QPointF(from.x + 4, from.y + 4), QPointF(from.x + from.w - 4, from.y + 4),
          QPointF(from.x + 4, from.y + from.h - 4),
          QPointF(from.x + from.w - 4, from.y + from.h - 4)})
        if (grip.isNull() || QLineF(corner, ring).length() > QLineF(grip, ring).length())
            grip = corner;
    const auto onto = board_->frame().instruments[coolant].rect;
    const glm::vec3 camera_before = board_->camera().eye();
    drag(grip, QPointF(onto.x + onto.w / 2, onto.y + onto.h / 2));

    ASSERT_EQ(window_->editor().undo_stack().count(), 1) << "one edit";
    EXPECT_EQ(board_->camera().eye(), camera_before) << "the view did not turn";
    const runtime::Project& edited = window_->editor().project();
    EXPECT_FALSE(window_->editor().group_index("electrical"));
    EXPECT_FALSE(models::scene::find_anchor(edited.anchors, "battery"));
    const auto& merged = edited.groups.at(*window_->editor().group_index("coolant"));
    EXPECT_EQ(merged.signals, (std::vector<std::string>{"coolant_temp", "oil_temp",
                                                        "battery_voltage", "alternator_current"}));
    EXPECT_EQ(merged.labels, (std::vector<std::string>{"coolant", "oil", "battery", "alternator"}));
    // Four numeric signals of three units: as `fovea new` shows them.
    EXPECT_EQ(merged.levels, (std::vector<std::string>{"led", "numerics", "trace"}));
    EXPECT_EQ(merged.anchor, "engine") << "the target keeps its anchor";
    EXPECT_EQ(board_->content().groups.size(), groups - 1);
    EXPECT_EQ(board_->content().groups[board_group("coolant")].signals.size(), 4u);
    board_->tick(session_->engine().data_time());
    const fs::path shot = fs::path(FOVEA_BINARY_DIR) / "tests/board_out/edit_mode_merged.png";
    fs::create_directories(shot.parent_path());
    board_->grab().save(QString::fromStdString(shot.string()));  // to look at, not compared

    keys(Qt::Key_Z, Qt::ControlModifier);
    EXPECT_EQ(window_->editor().project(), session_->project());
    EXPECT_EQ(board_group("electrical"), electrical);
    EXPECT_EQ(board_->content().groups[board_group("coolant")].signals.size(), 2u);
    keys(Qt::Key_S, Qt::ControlModifier);
    EXPECT_EQ(fovea::testing::read_file(file_), original_) << "undone: the file as it was";

    keys(Qt::Key_Z, Qt::ControlModifier | Qt::ShiftModifier);
    keys(Qt::Key_S, Qt::ControlModifier);
    auto saved = runtime::load_project(file_);
    ASSERT_TRUE(saved) << saved.error().str();
    EXPECT_EQ(*saved, window_->editor().project());
    EXPECT_TRUE(runtime::Session::create(*saved, {})) << "fovea check accepts it";
    const std::string text = fovea::testing::read_file(file_);
    for (const char* kept : {"# Coolant: warn at 105, then the hard limit.",
                             "# Tyres: the slow puncture shows here first.",
                             "# End of file: the comment after the last table stays too."})
        EXPECT_NE(text.find(kept), std::string::npos) << kept;
    EXPECT_EQ(text.find("name = \"electrical\""), std::string::npos);
}

// `text` without the block that starts at `first` and ends at the next blank line (that
// line too): a table with its comment above, as saving in place cuts it.
std::string without_block(std::string text, const std::string& first) {
    const auto from = text.find(first);
    if (from == std::string::npos) return text;
    const auto to = text.find("\n\n", from);
    return text.erase(from, to == std::string::npos ? std::string::npos : to + 2 - from);
}

TEST_F(EditMode, DeleteAGroupWithItsAnchorUndoRedoAndSaveInPlace) {
    open();
    keys(Qt::Key_E, Qt::ControlModifier);
    board_->tick(session_->engine().data_time());
    const std::size_t groups = board_->content().groups.size();
    const std::size_t tyres = board_group("tyres");
    const auto r = board_->frame().instruments[tyres].rect;
    click(QPointF(r.x + r.w / 2, r.y + r.h / 2));
    ASSERT_EQ(window_->inspector().group(), "tyres");
    const std::uint64_t appended = session_->engine_stats().appended;

    QTest::keyClick(board_, Qt::Key_Delete);
    const runtime::Project& edited = window_->editor().project();
    EXPECT_FALSE(window_->editor().group_index("tyres"));
    EXPECT_FALSE(models::scene::find_anchor(edited.anchors, "wheel_rl"))
        << "no other group uses the anchor";
    EXPECT_TRUE(models::scene::find_anchor(edited.anchors, "engine"));
    EXPECT_EQ(board_->content().groups.size(), groups - 1);
    EXPECT_EQ(board_group("tyres"), groups - 1) << "off the board";
    EXPECT_FALSE(board_->selected_group());
    EXPECT_FALSE(window_->findChild<QWidget*>("caption")->isVisible()) << "nothing inspected";
    EXPECT_EQ(session_->project().groups.size(), groups) << "the session is not touched";

    keys(Qt::Key_Z, Qt::ControlModifier);  // back where it was, and Ctrl+S writes nothing new
    EXPECT_EQ(board_group("tyres"), tyres);
    EXPECT_EQ(window_->editor().project(), session_->project());
    keys(Qt::Key_S, Qt::ControlModifier);
    EXPECT_EQ(fovea::testing::read_file(file_), original_);

    keys(Qt::Key_Z, Qt::ControlModifier | Qt::ShiftModifier);
    EXPECT_EQ(board_group("tyres"), board_->content().groups.size());
    keys(Qt::Key_S, Qt::ControlModifier);
    const std::string saved_text = fovea::testing::read_file(file_);
    EXPECT_EQ(saved_text, without_block(without_block(original_, "# Tyres: the slow puncture"),
                                        "# The left rear wheel hub."))
        << "only the group's and its anchor's tables (with their comments) are cut";
    auto saved = runtime::load_project(file_);
    ASSERT_TRUE(saved) << saved.error().str();
    EXPECT_EQ(*saved, window_->editor().project());
    EXPECT_TRUE(runtime::Session::create(*saved, {})) << "fovea check accepts it";

    keys(Qt::Key_Z, Qt::ControlModifier);
    keys(Qt::Key_S, Qt::ControlModifier);
    auto restored = runtime::load_project(file_);
    ASSERT_TRUE(restored) << restored.error().str();
    EXPECT_EQ(restored->groups, session_->project().groups) << "the group is back, as it was";
    EXPECT_EQ(restored->anchors.size(), session_->project().anchors.size());

    for (int i = 0; i < 100 && session_->engine_stats().appended == appended; ++i)
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
    EXPECT_GT(session_->engine_stats().appended, appended) << "the data ran on throughout";
}

TEST_F(EditMode, DeletingFromTheInstrumentsMenuAndOutsideEditMode) {
    open();
    const std::size_t groups = board_->content().groups.size();
    window_->delete_group("tyres");  // not in edit mode: nothing
    EXPECT_EQ(board_->content().groups.size(), groups);
    EXPECT_EQ(window_->editor().undo_stack().count(), 0);
    keys(Qt::Key_E, Qt::ControlModifier);
    window_->delete_group("no_such_group");
    EXPECT_EQ(window_->editor().undo_stack().count(), 0);
    EXPECT_NE(window_->statusBar()->currentMessage().indexOf("no group 'no_such_group'"), -1)
        << window_->statusBar()->currentMessage().toStdString();
    window_->delete_group("coolant");
    EXPECT_EQ(board_->content().groups.size(), groups - 1);
    EXPECT_EQ(board_group("coolant"), groups - 1);
}

// Signals dropped at `at` on the board, as the signal browser's drag carries them.
void drop_on(board::BoardView* board, QPointF at, const QStringList& names) {
    std::unique_ptr<QMimeData> data(board::signals_mime_data(names));
    QDragEnterEvent enter(at.toPoint(), Qt::CopyAction, data.get(), Qt::LeftButton, Qt::NoModifier);
    QApplication::sendEvent(board, &enter);
    QDropEvent drop(at, Qt::CopyAction, data.get(), Qt::LeftButton, Qt::NoModifier);
    QApplication::sendEvent(board, &drop);
}

// On the model: the corner of its wireframe nearest the board's centre.
QPointF model_point_near_centre(const board::BoardView& board,
                                const std::function<QPointF(glm::vec3)>& on_screen) {
    const QPointF centre(board.width() / 2.0, board.height() / 2.0);
    QPointF at(-1e9, -1e9);
    for (const auto& v : board.content().mesh.vertices)
        if (QLineF(on_screen(v), centre).length() < QLineF(at, centre).length()) at = on_screen(v);
    return at;
}

TEST_F(EditMode, TwoSignalsDroppedOnTheModelMakeAGroupThereUndoRedoAndSave) {
    open();
    keys(Qt::Key_E, Qt::ControlModifier);
    board_->tick(session_->engine().data_time());
    const std::size_t groups = board_->content().groups.size();
    // The browser's rows carry their names, once each, whichever cells are selected.
    auto& table = window_->findChild<gui::SignalBrowser*>()->table();
    const auto speed = *session_->registry().find("vehicle_speed");
    const auto engine = *session_->registry().find("engine_speed");
    const QModelIndexList cells{table.index(static_cast<int>(speed), 1),
                                table.index(static_cast<int>(speed), 2),
                                table.index(static_cast<int>(engine), 1)};
    std::unique_ptr<QMimeData> carried(table.mimeData(cells));
    const QStringList names = board::dragged_signals(*carried);
    ASSERT_EQ(names.size(), 2) << names.join(',').toStdString();

    const QPointF at =
        model_point_near_centre(*board_, [this](glm::vec3 v) { return on_screen(v); });
    drop_on(board_, at, names);
    ASSERT_EQ(window_->editor().undo_stack().count(), 1)
        << window_->statusBar()->currentMessage().toStdString();
    const runtime::Project& edited = window_->editor().project();
    ASSERT_EQ(edited.groups.size(), groups + 1);
    const auto& added = edited.groups.back();
    EXPECT_EQ(added.signals.size(), 2u);
    EXPECT_FALSE(added.lod.empty());
    const auto placed = models::scene::find_anchor(edited.anchors, added.anchor);
    ASSERT_TRUE(placed);
    const QPointF landed = on_screen(*placed);
    EXPECT_NEAR(landed.x(), at.x(), 1.0) << "anchored where it was dropped";
    EXPECT_NEAR(landed.y(), at.y(), 1.0);
    EXPECT_LT(board_group(added.name), board_->content().groups.size()) << "on the board";

    keys(Qt::Key_Z, Qt::ControlModifier);
    EXPECT_EQ(window_->editor().project(), session_->project());
    EXPECT_EQ(board_->content().groups.size(), groups);
    keys(Qt::Key_S, Qt::ControlModifier);
    EXPECT_EQ(fovea::testing::read_file(file_), original_);
    keys(Qt::Key_Z, Qt::ControlModifier | Qt::ShiftModifier);
    keys(Qt::Key_S, Qt::ControlModifier);
    auto saved = runtime::load_project(file_);
    ASSERT_TRUE(saved) << saved.error().str();
    EXPECT_EQ(*saved, window_->editor().project());
    auto checked = runtime::Session::create(*saved, {});
    ASSERT_TRUE(checked) << "fovea check accepts it: " << checked.error().str();
    auto content = board::build_board_content((*checked)->project(), (*checked)->registry());
    ASSERT_TRUE(content) << content.error().str();
    EXPECT_EQ(content->groups.back().name, added.name) << "it renders";
    EXPECT_NE(fovea::testing::read_file(file_).find("# End of file"), std::string::npos);
    board_->tick(session_->engine().data_time());
    const fs::path shot = fs::path(FOVEA_BINARY_DIR) / "tests/board_out/edit_mode_dropped.png";
    board_->grab().save(QString::fromStdString(shot.string()));  // to look at, not compared
}

TEST_F(EditMode, ADroppedGroupTakesItsSignalsAlarmDoiAndLevelAtOnce) {
    // Ten times real time: the car's slow puncture raises TyrePressureLowRL (medium)
    // after some 60 s of data.
    open("", 10.0);
    keys(Qt::Key_E, Qt::ControlModifier);
    board_->tick(session_->engine().data_time());
    const auto& rules = session_->alarm_rules();
    std::size_t puncture = rules.size();
    for (std::size_t r = 0; r < rules.size(); ++r)
        if (rules[r].name == "TyrePressureLowRL") puncture = r;
    ASSERT_LT(puncture, rules.size());

    drop_on(board_, model_point_near_centre(*board_, [this](glm::vec3 v) { return on_screen(v); }),
            {"tyre_pressure_rl"});
    ASSERT_EQ(window_->editor().undo_stack().count(), 1)
        << window_->statusBar()->currentMessage().toStdString();
    const std::string added = window_->editor().project().groups.back().name;
    const std::size_t stage = *window_->editor().group_index(added);
    ASSERT_EQ(stage, session_->project().groups.size()) << "a group the session did not open with";

    auto unacknowledged = [&] {
        const auto shown = session_->alarm_snapshot();
        return shown && puncture < shown->alarms.size() &&
               shown->alarms[puncture].state == alarms::AlarmState::Unacknowledged;
    };
    float stage_doi = 0.0f;
    for (int i = 0; i < 2400 && stage_doi < 0.5f; ++i) {  // 120 s at most, however loaded
        QTest::qWait(50);
        board_->tick(session_->engine().data_time());
        const auto doi = session_->doi_snapshot();
        if (unacknowledged() && doi && stage < doi->groups.size()) stage_doi = doi->groups[stage];
    }
    ASSERT_TRUE(unacknowledged()) << "the puncture's alarm, through the car's data";
    EXPECT_GE(stage_doi, 0.5f) << "the DOI stage follows the edited project's groups";
    const auto doi = session_->doi_snapshot();
    ASSERT_EQ(doi->groups.size(), window_->editor().project().groups.size());
    EXPECT_GE(doi->group_alarms[stage], 0.5f);
    board_->tick(session_->engine().data_time());
    const std::size_t g = board_group(added);
    ASSERT_LT(g, board_->content().groups.size());
    EXPECT_GE(board_->group_doi(g), 0.5f);
    const auto& shown = board_->layout_groups()[g];
    EXPECT_GE(shown.alarm_doi, 0.5f);
    const int levels = static_cast<int>(shown.level_sizes.size());
    EXPECT_GE(board_->frame().instruments[g].level,
              layouts::doi_level_cap(shown.alarm_doi, levels, 0, 0.0f))
        << "at least the level its alarm calls for";
    EXPECT_EQ(board_->frame().instruments[g].level, levels - 1) << "a medium alarm: the top";
    // The tyres group the session opened with keeps its own stage index and DOI.
    const std::size_t tyres = *window_->editor().group_index("tyres");
    EXPECT_GE(doi->groups[tyres], 0.5f);
    EXPECT_EQ(board_->content().groups[board_group("tyres")].project_group, tyres);
}

TEST_F(EditMode, SignalsDroppedOffTheModelChangeNothingAndSaySo) {
    open();
    keys(Qt::Key_E, Qt::ControlModifier);
    board_->tick(session_->engine().data_time());
    drop_on(board_, QPointF(3, 3), {"vehicle_speed"});
    EXPECT_EQ(window_->editor().undo_stack().count(), 0);
    EXPECT_EQ(window_->editor().project(), session_->project());
    EXPECT_NE(window_->statusBar()->currentMessage().indexOf("nothing was added"), -1)
        << window_->statusBar()->currentMessage().toStdString();
}

}  // namespace
}  // namespace fovea::runtime::app
