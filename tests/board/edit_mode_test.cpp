// Edit mode in the window (offscreen QTest) on a commented project a person wrote
// (tests/data/edit/commented.toml) whose simulated car keeps driving meanwhile: Ctrl+E,
// an anchor dragged on the board, undo and redo, Ctrl+S saving in place, and a project
// that locks edit mode; the inspector dock's edits of a clicked group, each checked as the
// loader checks a file, undone, redone, saved in place and reloaded equal; alarms added
// from a signal's context menu (the signal browser's and an instrument's).

#include "tests/board/edit_mode_fixture.h"

namespace fovea::runtime::app {
namespace {

namespace fs = std::filesystem;
using edit_mode_fixture::EditMode;

TEST_F(EditMode, DragAnAnchorUndoRedoAndSaveInPlaceWhileTheDataRuns) {
    open();
    const runtime::Project& opened = session_->project();
    const glm::vec3 before = anchor(opened, "wheel_rl");
    const QPointF grip = on_screen(before);
    const QPointF target = grip + QPointF(80, -30);

    drag(grip, target);  // outside edit mode: turns the view, moves nothing
    EXPECT_EQ(anchor(window_->editor().project(), "wheel_rl"), before);
    EXPECT_EQ(window_->editor().undo_stack().count(), 0);
    board_->reset_camera();

    keys(Qt::Key_E, Qt::ControlModifier);
    ASSERT_TRUE(window_->edit_mode());
    const std::uint64_t appended = session_->engine_stats().appended;
    drag(on_screen(before), target);
    const glm::vec3 moved = anchor(window_->editor().project(), "wheel_rl");
    EXPECT_NE(moved, before);
    const QPointF landed = on_screen(moved);
    EXPECT_NEAR(landed.x(), target.x(), 1.0);
    EXPECT_NEAR(landed.y(), target.y(), 1.0);
    EXPECT_EQ(board_anchor("tyres"), moved) << "the group at the anchor follows it";
    EXPECT_EQ(window_->editor().undo_stack().count(), 1);
    EXPECT_EQ(anchor(session_->project(), "wheel_rl"), before) << "the session is not touched";
    board_->tick(session_->engine().data_time());
    const fs::path shot = fs::path(FOVEA_BINARY_DIR) / "tests/board_out/edit_mode.png";
    fs::create_directories(shot.parent_path());
    board_->grab().save(QString::fromStdString(shot.string()));  // to look at, not compared

    keys(Qt::Key_Z, Qt::ControlModifier);
    EXPECT_EQ(anchor(window_->editor().project(), "wheel_rl"), before);
    EXPECT_EQ(board_anchor("tyres"), before);
    keys(Qt::Key_Z, Qt::ControlModifier | Qt::ShiftModifier);
    EXPECT_EQ(anchor(window_->editor().project(), "wheel_rl"), moved);
    EXPECT_EQ(board_anchor("tyres"), moved);

    keys(Qt::Key_S, Qt::ControlModifier);
    EXPECT_TRUE(window_->editor().undo_stack().isClean());
    EXPECT_EQ(fovea::testing::read_file(runtime::backup_path(file_)), original_);
    auto saved = runtime::load_project(file_);
    ASSERT_TRUE(saved) << saved.error().str();
    EXPECT_EQ(*saved, window_->editor().project());
    // Only the moved anchor's table was rewritten: the comments are all there.
    const std::string text = fovea::testing::read_file(file_);
    EXPECT_NE(text.find("position = [ 0.0, 0.0, 0.32 ]   # between the wheels"), std::string::npos);
    EXPECT_EQ(text.find("position = [-1.35, 0.78, 0.32]"), std::string::npos);

    // The car drove on through all of it, in the same session.
    for (int i = 0; i < 100 && session_->engine_stats().appended == appended; ++i)
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
    EXPECT_GT(session_->engine_stats().appended, appended);
    EXPECT_EQ(&window_->session(), session_.get());
}

TEST_F(EditMode, ADraggedAnchorIsPickedAgainOnTheModelsFaceUnderThePointer) {
    open();
    keys(Qt::Key_E, Qt::ControlModifier);
    board_->tick(session_->engine().data_time());
    const glm::vec3 before = anchor(session_->project(), "wheel_rl");
    const glm::vec3 eye = board_->camera().eye();
    const auto& faces = board_->content().occlusion.model();
    ASSERT_FALSE(faces.empty()) << "the car has faces";
    // The middle of the board, which shows the car's body there.
    const QPointF target(board_->width() / 2.0, board_->height() / 2.0);
    drag(on_screen(before), target);
    const glm::vec3 moved = anchor(window_->editor().project(), "wheel_rl");
    const QPointF landed = on_screen(moved);
    EXPECT_NEAR(landed.x(), target.x(), 1.0) << "under the pointer";
    EXPECT_NEAR(landed.y(), target.y(), 1.0);
    // On the surface: the ray from the eye through the anchor meets the model first there
    // (half way along a ray twice as long), not in the plane through the old place.
    const auto hit = faces.first_hit(eye, eye + 2.0f * (moved - eye));
    ASSERT_TRUE(hit);
    EXPECT_NEAR(*hit, 0.5f, 1e-3f);
    EXPECT_EQ(board_anchor("tyres"), moved);
}

TEST_F(EditMode, EditableFalseLocksEditMode) {
    open("editable = false\n");
    ASSERT_FALSE(session_->project().editable);
    keys(Qt::Key_E, Qt::ControlModifier);
    EXPECT_FALSE(window_->edit_mode());
    window_->set_edit_mode(true);
    EXPECT_FALSE(window_->edit_mode());
    const glm::vec3 before = anchor(session_->project(), "wheel_rl");
    window_->editor().move_anchor("wheel_rl", {before.x, before.y, before.z}, {0, 0, 0});
    EXPECT_EQ(window_->editor().undo_stack().count(), 0);
    EXPECT_EQ(anchor(window_->editor().project(), "wheel_rl"), before);
}

// The inspector's field `name`, typed into and confirmed with Return (editingFinished).
template <typename Field>
Field* field(gui::GroupInspector& inspector, const char* name) {
    auto* f = inspector.findChild<Field*>(name);
    EXPECT_NE(f, nullptr) << name;
    return f;
}

void type_into(QLineEdit* field, const QString& text) {
    field->setText(text);
    QTest::keyClick(field, Qt::Key_Return);
}

std::vector<std::string> kinds(const models::display::GroupConfig& g) {
    std::vector<std::string> out;
    for (const auto& l : g.lod) out.emplace_back(models::display::level_name(l.level));
    return out;
}

TEST_F(EditMode, InspectorEditsTheClickedGroupAsTheLoaderChecksThemUndoRedoAndSave) {
    open();
    keys(Qt::Key_E, Qt::ControlModifier);
    ASSERT_TRUE(window_->edit_mode());
    board_->tick(session_->engine().data_time());
    const std::size_t tyres = board_group("tyres");
    ASSERT_LT(tyres, board_->content().groups.size());
    const std::size_t index = *window_->editor().group_index("tyres");
    // The instrument's centre, over its own anchor's ring: a click there is no drag.
    const auto& r = board_->frame().instruments[tyres].rect;
    click(QPointF(r.x + r.w / 2, r.y + r.h / 2));
    EXPECT_EQ(window_->editor().undo_stack().count(), 0);
    gui::GroupInspector& inspector = window_->inspector();
    ASSERT_EQ(inspector.group(), "tyres") << "a click in edit mode selects the group";
    EXPECT_EQ(board_->selected_group(), tyres);
    EXPECT_TRUE(window_->findChild<QDockWidget*>("Inspector")->isVisible());
    EXPECT_EQ(field<QLineEdit>(inspector, "caption")->text(), "Tyre pressures");
    const auto group = [&] { return window_->editor().project().groups[index]; };
    const models::display::GroupConfig opened = group();
    auto& stack = window_->editor().undo_stack();

    type_into(field<QLineEdit>(inspector, "caption"), "Tyres");
    EXPECT_EQ(group().caption, "Tyres");
    EXPECT_TRUE(inspector.message().isEmpty()) << inspector.message().toStdString();
    type_into(field<QLineEdit>(inspector, "unit"), "kPa");
    EXPECT_EQ(group().unit, "kPa");
    auto* labels = field<QTableWidget>(inspector, "labels");
    labels->item(0, 1)->setText("front L");
    EXPECT_EQ(group().labels, (std::vector<std::string>{"front L", "FR", "RL", "RR"}));
    type_into(field<QLineEdit>(inspector, "max"), "400");
    type_into(field<QLineEdit>(inspector, "valid_min"), "180");
    type_into(field<QLineEdit>(inspector, "valid_message"), "tyre pressure out of range");
    EXPECT_EQ(group().max, 400.0);
    EXPECT_EQ(group().valid.min, 180.0);
    EXPECT_EQ(group().valid.message, "tyre pressure out of range");
    EXPECT_EQ(stack.count(), 6);

    // Refused as the loader refuses a file: its message in the dock, nothing changed.
    type_into(field<QLineEdit>(inspector, "min"), "500");
    EXPECT_NE(inspector.message().indexOf("'max' (400) must be greater than 'min' (500)"), -1)
        << inspector.message().toStdString();
    EXPECT_FALSE(group().min.has_value());
    EXPECT_EQ(stack.count(), 6);
    type_into(field<QLineEdit>(inspector, "background"), "no_such_face.png");
    EXPECT_NE(inspector.message().indexOf("does not exist"), -1)
        << inspector.message().toStdString();
    EXPECT_TRUE(group().options.background.empty());
    QImage face(64, 32, QImage::Format_RGB32);
    face.fill(QColor(40, 60, 80));
    ASSERT_TRUE(face.save(QString::fromStdString((dir_ / "face.png").string())));
    type_into(field<QLineEdit>(inspector, "background"), "face.png");
    EXPECT_TRUE(inspector.message().isEmpty()) << inspector.message().toStdString();
    EXPECT_EQ(fs::path(group().options.background).filename(), "face.png");
    for (const auto& l : group().lod)
        EXPECT_EQ(l.level.options.background, group().options.background) << "levels follow";

    // The level-of-detail tree: remove, add, reorder; the board shows each at once.
    auto* levels = field<QListWidget>(inspector, "levels");
    auto press = [&](const char* name) { field<QPushButton>(inspector, name)->click(); };
    levels->setCurrentRow(1);
    press("remove_level");
    EXPECT_EQ(kinds(group()), (std::vector<std::string>{"led", "multibar", "bars"}));
    EXPECT_EQ(board_->content().groups[tyres].tree->level_count(), 3u);
    levels->setCurrentRow(2);
    field<QComboBox>(inspector, "new_kind")->setCurrentText("trace");
    press("add_level");
    EXPECT_EQ(kinds(group()), (std::vector<std::string>{"led", "multibar", "bars", "trace"}));
    EXPECT_EQ(group().levels.back(), "trace") << "kept as the loader reads it back";
    EXPECT_EQ(board_->content().groups[tyres].tree->level_count(), 4u);
    EXPECT_EQ(levels->currentRow(), 3);
    type_into(field<QLineEdit>(inspector, "level_history"), "0");
    EXPECT_NE(inspector.message().indexOf("(trace) needs a 'history' longer than 0"), -1)
        << inspector.message().toStdString();
    type_into(field<QLineEdit>(inspector, "level_history"), "30s");
    EXPECT_EQ(group().lod[3].level.options.history_ns, 30'000'000'000);
    EXPECT_EQ(board_->content().groups[tyres].history_ns, 30'000'000'000);
    levels->setCurrentRow(0);
    press("level_down");
    EXPECT_EQ(kinds(group()), (std::vector<std::string>{"multibar", "led", "bars", "trace"}));
    EXPECT_EQ(levels->currentRow(), 1);
    field<QSpinBox>(inspector, "level_decimals")->setValue(3);
    EXPECT_EQ(group().lod[1].level.options.decimals, 3);
    board_->tick(session_->engine().data_time());
    const fs::path shot = fs::path(FOVEA_BINARY_DIR) / "tests/board_out/edit_inspector.png";
    window_->grab().save(QString::fromStdString(shot.string()));  // to look at, not compared

    // Every edit undone brings back the group as opened, and the board with it.
    const models::display::GroupConfig edited = group();
    const int edits = stack.count();
    EXPECT_EQ(edits, 12);
    for (int i = 0; i < edits; ++i) keys(Qt::Key_Z, Qt::ControlModifier);
    EXPECT_EQ(group(), opened);
    EXPECT_EQ(field<QLineEdit>(inspector, "caption")->text(), "Tyre pressures");
    EXPECT_EQ(board_->content().groups[tyres].tree->level_count(), 4u);
    for (int i = 0; i < edits; ++i) keys(Qt::Key_Z, Qt::ControlModifier | Qt::ShiftModifier);
    EXPECT_EQ(group(), edited);
    EXPECT_EQ(field<QLineEdit>(inspector, "caption")->text(), "Tyres");

    // Saved in place: only the tyres' table rewritten, and the file reloads equal.
    keys(Qt::Key_S, Qt::ControlModifier);
    EXPECT_TRUE(stack.isClean());
    auto saved = runtime::load_project(file_);
    ASSERT_TRUE(saved) << saved.error().str();
    EXPECT_EQ(*saved, window_->editor().project());
    const std::string text = fovea::testing::read_file(file_);
    EXPECT_NE(text.find("# The battery sags below 11.8 V"), std::string::npos);
    EXPECT_NE(text.find("# End of file: the comment after the last table stays too."),
              std::string::npos);
    EXPECT_NE(text.find("levels = [\"led\", \"numerics\", \"multibar\", \"bars\"]"),
              std::string::npos)
        << "the coolant group's table is untouched";
    EXPECT_NE(text.find("caption = \"Tyres\""), std::string::npos);
}

// Chooses the first entry of the context menu that `ask` pops up.
void choose_first_menu_entry(const std::function<void()>& ask) {
    bool chosen = false;
    QTimer::singleShot(0, [&] {
        auto* menu = qobject_cast<QMenu*>(QApplication::activePopupWidget());
        ASSERT_NE(menu, nullptr);
        menu->actions().first()->trigger();
        menu->close();
        chosen = true;
    });
    ask();
    EXPECT_TRUE(chosen);
}

// The one alarm dialog open, the loader's message of its last refusal.
gui::AlarmDialog* alarm_dialog(QWidget& window) {
    gui::AlarmDialog* open = nullptr;
    for (auto* d : window.findChildren<gui::AlarmDialog*>())
        if (d->isVisible()) open = d;
    return open;
}

TEST_F(EditMode, AlarmsAddedFromContextMenusAreCheckedAsTheLoaderChecksThemAndSaved) {
    open();
    EXPECT_EQ(window_->open_alarm_dialog("oil_temp"), nullptr) << "only in edit mode";
    keys(Qt::Key_E, Qt::ControlModifier);
    ASSERT_TRUE(window_->edit_mode());
    const std::size_t rules = session_->alarm_rules().size();
    const std::size_t alarms = window_->editor().project().alarms.size();
    auto& stack = window_->editor().undo_stack();

    // The signal browser's row of oil_temp, right-clicked.
    QTableView* view = window_->signal_browser().view();
    QModelIndex row;
    for (int r = 0; r < view->model()->rowCount(); ++r) {
        const QModelIndex name = view->model()->index(r, gui::SignalTableModel::Name);
        if (name.data().toString() == "oil_temp") row = name;
    }
    ASSERT_TRUE(row.isValid());
    choose_first_menu_entry(
        [&] { Q_EMIT view->customContextMenuRequested(view->visualRect(row).center()); });
    gui::AlarmDialog* dialog = alarm_dialog(*window_);
    ASSERT_NE(dialog, nullptr);
    auto set = [&](const char* name, const QString& text) {
        auto* f = dialog->findChild<QLineEdit*>(name);
        ASSERT_NE(f, nullptr) << name;
        f->setText(text);
    };
    dialog->findChild<QComboBox*>("kind")->setCurrentText("rate");
    EXPECT_EQ(dialog->findChild<QLineEdit*>("name")->text(), "oil_temp_rate");
    set("limit", "0");
    dialog->accept();
    EXPECT_NE(dialog->message().indexOf("'limit' of a \"rate\" alarm must be above zero"), -1)
        << dialog->message().toStdString();
    EXPECT_TRUE(dialog->isVisible()) << "a refused alarm keeps the dialog open";
    EXPECT_EQ(stack.count(), 0);
    set("limit", "2");
    set("deadband", "0.5");
    set("on_delay", "2s");
    dialog->findChild<QComboBox*>("priority")->setCurrentText("high");
    set("message", "Oil heating fast");
    dialog->accept();
    EXPECT_TRUE(dialog->message().isEmpty()) << dialog->message().toStdString();
    ASSERT_EQ(window_->editor().project().alarms.size(), alarms + 1);
    const alarms::AlarmConfig& rate = window_->editor().project().alarms.back();
    EXPECT_EQ(rate.name, "oil_temp_rate");
    EXPECT_EQ(rate.kind, alarms::AlarmKind::RateOfChange);
    EXPECT_EQ(rate.signals, std::vector<std::string>{"oil_temp"});
    EXPECT_EQ(rate.limit, 2.0);
    EXPECT_EQ(rate.deadband, 0.5);
    EXPECT_EQ(rate.on_delay_ns, 2'000'000'000);
    EXPECT_EQ(rate.priority, models::AlarmPriority::High);
    EXPECT_EQ(rate.message, "Oil heating fast");
    EXPECT_EQ(stack.count(), 1);

    // An instrument's context menu: one entry per signal of its group (coolant first).
    board_->tick(session_->engine().data_time());
    const auto& r = board_->frame().instruments[board_group("coolant")].rect;
    const QPoint at(static_cast<int>(r.x + r.w / 2), static_cast<int>(r.y + r.h / 2));
    choose_first_menu_entry([&] {
        QContextMenuEvent event(QContextMenuEvent::Mouse, at, board_->mapToGlobal(at));
        QApplication::sendEvent(board_, &event);
    });
    dialog = alarm_dialog(*window_);
    ASSERT_NE(dialog, nullptr);
    EXPECT_EQ(dialog->windowTitle(), "Add alarm on coolant_temp");
    set("name", "CoolantHigh");  // taken: refused as a file with two of it is
    set("limit", "100");
    dialog->accept();
    EXPECT_NE(dialog->message().indexOf("CoolantHigh"), -1) << dialog->message().toStdString();
    dialog->findChild<QComboBox*>("kind")->setCurrentText("stale");
    dialog->findChild<QComboBox*>("priority")->setCurrentText("low");
    dialog->accept();
    EXPECT_TRUE(dialog->message().isEmpty()) << dialog->message().toStdString();
    EXPECT_EQ(window_->editor().project().alarms.back().name, "coolant_temp_stale");
    EXPECT_EQ(window_->editor().project().alarms.back().kind, alarms::AlarmKind::Stale);
    EXPECT_EQ(session_->alarm_rules().size(), rules) << "the running session's rules stay";
    window_->activateWindow();  // the dialog had the keyboard
    ASSERT_TRUE(QTest::qWaitForWindowActive(window_.get()));

    keys(Qt::Key_Z, Qt::ControlModifier);
    EXPECT_EQ(window_->editor().project().alarms.size(), alarms + 1);
    keys(Qt::Key_Z, Qt::ControlModifier | Qt::ShiftModifier);
    EXPECT_EQ(window_->editor().project().alarms.size(), alarms + 2);
    keys(Qt::Key_S, Qt::ControlModifier);
    EXPECT_TRUE(stack.isClean());
    auto saved = runtime::load_project(file_);
    ASSERT_TRUE(saved) << saved.error().str();
    EXPECT_EQ(*saved, window_->editor().project());
    const std::string text = fovea::testing::read_file(file_);
    EXPECT_NE(text.find("name = \"oil_temp_rate\""), std::string::npos);
    EXPECT_NE(text.find("# (raised from 11.5 after the winter tests)"), std::string::npos);

    window_->set_control_room_mode(true);
    EXPECT_EQ(window_->open_alarm_dialog("oil_temp"), nullptr) << "no pop-ups over the board";
    window_->set_control_room_mode(false);
}

TEST_F(EditMode, AClickOutsideEditModePinsAndSelectsNothing) {
    open();
    board_->tick(session_->engine().data_time());
    const std::size_t tyres = board_group("tyres");
    const auto& r = board_->frame().instruments[tyres].rect;
    click(QPointF(r.x + r.w / 2, r.y + r.h / 2));
    EXPECT_FALSE(window_->inspector().group().has_value());
    EXPECT_FALSE(board_->selected_group().has_value());
    EXPECT_FALSE(window_->findChild<QDockWidget*>("Inspector")->isVisible());
}

}  // namespace
}  // namespace fovea::runtime::app
