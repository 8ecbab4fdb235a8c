// The inspector's per-level options (issue #20 item 5) in the window (offscreen QTest):
// for the selected level only the options its kind draws with, each change checked as
// the loader checks a file (its refusals shown, nothing changed), every edit undone and
// redone, saved in place with the other tables untouched, and the reloaded project
// laying out as the edited one did (the layout `fovea render --layout` writes).

#include <QCheckBox>

#include "layouts/layout_json.h"
#include "tests/board/edit_mode_fixture.h"

namespace fovea::runtime::app {
namespace {

namespace fs = std::filesystem;
namespace display = models::display;
using edit_mode_fixture::EditMode;

template <typename Field>
Field* field(QWidget& in, const char* name) {
    auto* f = in.findChild<Field*>(name);
    EXPECT_NE(f, nullptr) << name;
    return f;
}

void type_into(QLineEdit* line, const QString& text) {
    line->setText(text);
    QTest::keyClick(line, Qt::Key_Return);
}

void set_cell(QTableWidget* table, int row, int column, const QString& text) {
    if (!table->item(row, column)) table->setItem(row, column, new QTableWidgetItem);
    table->item(row, column)->setText(text);
}

// The layout `fovea render --layout` writes for `project` on the stopped session's data.
std::string layout_of(runtime::Session& session, const runtime::Project& project) {
    auto content = board::build_board_content(project, session.registry());
    EXPECT_TRUE(content) << content.error().str();
    board::BoardView view(session, std::move(*content));
    view.render_still(QSize(1280, 720), 1.0, session.engine().data_time());
    return layouts::layout_json(view.frame(), view.layout_groups());
}

TEST_F(EditMode, LevelOptionsOfEachKindAreEditedCheckedUndoneSavedAndReloadedAlike) {
    open();
    keys(Qt::Key_E, Qt::ControlModifier);
    board_->tick(session_->engine().data_time());
    const std::size_t tyres = board_group("tyres");
    ASSERT_LT(tyres, board_->content().groups.size());
    const auto& r = board_->frame().instruments[tyres].rect;
    click(QPointF(r.x + r.w / 2, r.y + r.h / 2));
    gui::GroupInspector& inspector = window_->inspector();
    ASSERT_EQ(inspector.group(), "tyres");
    const std::size_t index = *window_->editor().group_index("tyres");
    const auto group = [&] { return window_->editor().project().groups[index]; };
    const auto options = [&](std::size_t level) { return group().lod[level].level.options; };
    const display::GroupConfig opened = group();
    auto& stack = window_->editor().undo_stack();
    auto* levels = field<QListWidget>(inspector, "levels");
    const auto shown = [&](const char* name) {
        return field<QWidget>(inspector, name)->isVisibleTo(&inspector);
    };

    // The LED (level 1): its mode and threshold, and nothing of a bar's.
    levels->setCurrentRow(0);
    EXPECT_TRUE(shown("level_led"));
    EXPECT_FALSE(shown("level_scale"));
    EXPECT_FALSE(shown("level_intervals"));
    field<QComboBox>(inspector, "level_led")->setCurrentText("value");
    EXPECT_EQ(options(0).led, display::LedMode::Value);
    type_into(field<QLineEdit>(inspector, "level_led_threshold"), "high");
    EXPECT_NE(inspector.message().indexOf("'led_threshold' must be a number"), -1)
        << inspector.message().toStdString();
    type_into(field<QLineEdit>(inspector, "level_led_threshold"), "2.5");
    EXPECT_EQ(options(0).led_threshold, 2.5);
    EXPECT_TRUE(inspector.message().isEmpty()) << inspector.message().toStdString();

    // The numeric (level 2): base and zero-padded digits.
    levels->setCurrentRow(1);
    EXPECT_TRUE(shown("level_digits"));
    EXPECT_FALSE(shown("level_led"));
    field<QComboBox>(inspector, "level_base")->setCurrentText("hex");
    field<QSpinBox>(inspector, "level_digits")->setValue(4);
    EXPECT_EQ(options(1).base, display::NumberBase::Hexadecimal);
    EXPECT_EQ(options(1).digits, 4);

    // The multibar (level 3): scale, read-out and history marks; its neighbours keep theirs.
    levels->setCurrentRow(2);
    EXPECT_TRUE(shown("level_history_marks"));
    EXPECT_FALSE(shown("level_digits"));
    field<QCheckBox>(inspector, "level_scale")->setChecked(false);
    field<QCheckBox>(inspector, "level_actual_value")->setChecked(false);
    field<QSpinBox>(inspector, "level_history_marks")->setValue(5);
    EXPECT_FALSE(options(2).scale);
    EXPECT_FALSE(options(2).actual_value);
    EXPECT_EQ(options(2).history_marks, 5);
    EXPECT_TRUE(options(3).scale) << "the bars keep the group's scale";

    // A text level added last comes with one interval to edit.
    levels->setCurrentRow(3);
    field<QComboBox>(inspector, "new_kind")->setCurrentText("text");
    field<QPushButton>(inspector, "add_level")->click();
    ASSERT_EQ(group().lod.size(), 5u) << inspector.message().toStdString();
    ASSERT_EQ(levels->currentRow(), 4);
    EXPECT_TRUE(shown("level_intervals"));
    EXPECT_FALSE(shown("level_history"));
    auto* intervals = field<QTableWidget>(inspector, "level_intervals");
    ASSERT_EQ(intervals->rowCount(), 1);
    set_cell(intervals, 0, 0, "180");
    set_cell(intervals, 0, 1, "low");
    EXPECT_EQ(options(4).intervals.size(), 1u);
    EXPECT_EQ(options(4).intervals[0].below, 180.0);
    field<QPushButton>(inspector, "level_add_interval")->click();
    set_cell(intervals, 1, 1, "ok");
    set_cell(intervals, 1, 2, "no-such-icon");
    EXPECT_NE(inspector.message().indexOf("unknown icon \"no-such-icon\""), -1)
        << inspector.message().toStdString();
    set_cell(intervals, 1, 2, "traffic-green");
    ASSERT_EQ(options(4).intervals.size(), 2u) << inspector.message().toStdString();
    EXPECT_EQ(options(4).intervals[1].icon, display::Icon::TrafficGreen);
    EXPECT_EQ(options(4).intervals[1].text, "ok");
    // Refused as the loader refuses a file: a 'below' that does not ascend.
    set_cell(intervals, 1, 0, "150");
    EXPECT_NE(inspector.message().indexOf("must be greater than the previous interval's"), -1)
        << inspector.message().toStdString();
    EXPECT_FALSE(std::isfinite(options(4).intervals[1].below));
    set_cell(intervals, 1, 0, "");
    board_->tick(session_->engine().data_time());
    const fs::path shot = fs::path(FOVEA_BINARY_DIR) / "tests/board_out/edit_level_options.png";
    window_->grab().save(QString::fromStdString(shot.string()));  // to look at, not compared

    const display::GroupConfig edited = group();
    const int edits = stack.count();
    EXPECT_EQ(edits, 12);
    for (int i = 0; i < edits; ++i) keys(Qt::Key_Z, Qt::ControlModifier);
    EXPECT_EQ(group(), opened);
    levels->setCurrentRow(0);
    EXPECT_EQ(field<QComboBox>(inspector, "level_led")->currentText(), "ok") << "the form follows";
    for (int i = 0; i < edits; ++i) keys(Qt::Key_Z, Qt::ControlModifier | Qt::ShiftModifier);
    EXPECT_EQ(group(), edited);

    // Saved in place: the tables before and after the tyres' are untouched to the byte,
    // and the file reloads to the edited project, which lays out as it did.
    keys(Qt::Key_S, Qt::ControlModifier);
    EXPECT_TRUE(stack.isClean());
    const std::string text = fovea::testing::read_file(file_);
    const std::string tyres_table = "[[group]]\nname = \"tyres\"";
    const std::string electrical_table = "[[group]]\nname = \"electrical\"";
    const std::string head = original_.substr(0, original_.find(tyres_table));
    const std::string tail = original_.substr(original_.find(electrical_table));
    EXPECT_EQ(text.substr(0, head.size()), head);
    ASSERT_GE(text.size(), tail.size());
    EXPECT_EQ(text.substr(text.size() - tail.size()), tail);
    auto saved = runtime::load_project(file_);
    ASSERT_TRUE(saved) << saved.error().str();
    EXPECT_EQ(*saved, window_->editor().project());
    session_->stop();  // the same data for both layouts
    const std::string before = layout_of(*session_, window_->editor().project());
    EXPECT_NE(before.find("\"tyres\""), std::string::npos);
    EXPECT_EQ(layout_of(*session_, *saved), before);
}

}  // namespace
}  // namespace fovea::runtime::app
