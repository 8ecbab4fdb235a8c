#pragma once
// The inspector dock of edit mode (issue #20 item 5): the keys of the group selected on
// the board (a click on its instrument) as the project file has them - caption, labels,
// unit, scale range, valid range and message, background image and the level-of-detail
// tree (add, remove and reorder kinds; the selected level's options, level_options_form.h).
// Each change is one edit on the editor's undo stack (ProjectEditor::edit_group), checked
// as the loader checks a file: a refused one shows the loader's message here and changes
// nothing. The dock follows undo and redo.
// Thread contract: GUI thread only.

#include <QString>
#include <QWidget>
#include <cstddef>
#include <optional>
#include <string>

#include "models/display/group_config.h"

class QComboBox;
class QLabel;
class QLineEdit;
class QListWidget;
class QPushButton;
class QTableWidget;

namespace fovea::runtime::app::gui {

class LevelOptionsForm;
class ProjectEditor;

class GroupInspector final : public QWidget {
    Q_OBJECT
  public:
    explicit GroupInspector(ProjectEditor& editor, QWidget* parent = nullptr);

    // Shows the editor's group named `name` (none, or a group no longer in the project:
    // a hint to select one). By name, so the fields follow the group when edits add or
    // remove others.
    void show_group(std::optional<std::string> name);
    const std::optional<std::string>& group() const { return group_; }
    // The loader's message for the last refused edit; empty after an accepted one.
    QString message() const;

  private:
    void build_form();
    void build_levels(QWidget* box);
    // The fields from the editor's project (after an edit, an undo or a redo).
    void refresh();
    void refresh_level_options();
    const models::display::GroupConfig* current() const;
    // `edited` (the current group with one change) through the editor; `what` names the
    // edit on the undo stack.
    void apply(models::display::GroupConfig edited, const QString& what);
    void refuse(const QString& message);
    // The level selected in the list, if any.
    std::optional<std::size_t> selected_level() const;
    void edit_text_key(QLineEdit* field, const QString& what);
    void edit_range(QLineEdit* field, const QString& what);
    void edit_labels();
    void edit_background(const QString& path);
    void add_level();
    void remove_level();
    void move_level(int step);
    void edit_level_options(const models::display::Options& options);

    ProjectEditor& editor_;
    std::optional<std::string> group_;
    bool refreshing_ = false;  // fields set from the project, not by the user
    QLabel* title_ = nullptr;
    QWidget* form_ = nullptr;
    QLineEdit* caption_ = nullptr;
    QTableWidget* labels_ = nullptr;
    QLineEdit* unit_ = nullptr;
    QLineEdit* min_ = nullptr;
    QLineEdit* max_ = nullptr;
    QLineEdit* valid_min_ = nullptr;
    QLineEdit* valid_max_ = nullptr;
    QLineEdit* valid_message_ = nullptr;
    QLineEdit* background_ = nullptr;
    QListWidget* levels_ = nullptr;
    QComboBox* new_kind_ = nullptr;
    LevelOptionsForm* level_options_ = nullptr;
    QLabel* message_ = nullptr;
};

}  // namespace fovea::runtime::app::gui
