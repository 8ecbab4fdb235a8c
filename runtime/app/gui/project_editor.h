#pragma once
// Edit mode's model (issue #20 item 5): the project as the window edits it, beside the
// session's project it was opened as, every edit an undoable command on one QUndoStack,
// and Ctrl+S saving the edits in place (runtime/project_edit.h) into the file's text as
// it was read when the window opened. Edits change only the board's description (an
// anchor's position, a group's keys), so the session, its data and its alarms run on
// untouched.
// Thread contract: GUI thread only.

#include <QObject>
#include <QString>
#include <QUndoStack>
#include <QVector3D>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "models/diagnostic.h"
#include "models/expected.h"
#include "models/signal_registry.h"
#include "runtime/project.h"

namespace fovea::runtime::app::gui {

class ProjectEditor final : public QObject {
    Q_OBJECT
  public:
    // `opened`: the session's project. Its file (if any) is read now: the text that
    // saving in place edits and checks the file against. On a generated board (the file
    // has no [[group]]) the first save writes the board into the file.
    explicit ProjectEditor(const runtime::Project& opened, QObject* parent = nullptr);

    // [project] editable is not false.
    bool editable() const { return edited_.editable; }
    // The project with every edit on the stack done.
    const runtime::Project& project() const { return edited_; }
    QUndoStack& undo_stack() { return undo_; }
    // What shows an anchor's new place (the board's move_anchor()); called by each edit
    // of an anchor, its undo and redo.
    void on_anchor_moved(std::function<void(const std::string&, QVector3D)> show) {
        show_anchor_ = std::move(show);
    }

    // What shows a group's new keys (the boards' replace_group()); called by each edit
    // of a group, its undo and redo, with the group's index in project().groups.
    void on_group_changed(std::function<void(std::size_t)> show) { show_group_ = std::move(show); }

    // What shows groups added or removed (the boards follow the project's groups by
    // name); called by each such edit, its undo and redo, with the names of the groups
    // it added, removed or changed.
    void on_groups_changed(std::function<void(const std::vector<std::string>&)> show) {
        show_groups_ = std::move(show);
    }

    // The index in project().groups of the group named `name`, if there is one.
    std::optional<std::size_t> group_index(const std::string& name) const;

    // The group named `name` deleted, as one undoable edit: with it its anchor (unless
    // another group uses it) and its name in every [[view]]'s groups. Checked as the
    // loader checks a file; not editable or no such group: an error, nothing changes.
    models::Expected<void, models::Diagnostics> remove_group(const std::string& name);

    // A new group of `signals` (dropped on a board) anchored at `at` (model or backdrop
    // coordinates), as one undoable edit: named and captioned after the first signal's
    // message (the registry's group, else the signal), its levels chosen as `fovea new`
    // chooses them (authoring/instrument_choice.h, authoring/signal_natures.h), a new
    // [[anchor]] of its name, and in the groups of [[view]] `view` when the project has
    // views. Checked as the loader checks a file; on an error nothing changes.
    models::Expected<void, models::Diagnostics> add_group(const std::vector<std::string>& signals,
                                                          QVector3D at, const std::string& view,
                                                          const models::SignalRegistry& registry);

    // Group `dragged` merged into group `target` (a group dragged onto another), as one
    // undoable edit: `target` takes the signals of `dragged` it lacks (with their labels,
    // after its own, none repeated), its unit, scale and valid range cover them all and
    // its levels are chosen again for all its signals as `fovea new` chooses them
    // (authoring/group_merge.h); its other keys, anchor and views stay. `dragged` is
    // deleted as remove_group() deletes it. Checked as the loader checks a file.
    models::Expected<void, models::Diagnostics> merge_groups(
        const std::string& dragged, const std::string& target,
        const models::SignalRegistry& registry);

    // Anchor `name` moved from `from` to `to`, as one undoable edit (the board shows `to`
    // already). Not editable, or no such anchor: nothing.
    void move_anchor(const QString& name, QVector3D from, QVector3D to);

    // Group `index` of project() given the keys of `group` (the inspector's edit), as one
    // undoable edit. Checked as the loader checks a file (project_check.h): on an error
    // nothing changes and the loader's messages come back. The group is kept as the
    // loader reads it back (e.g. its level names follow its levels).
    models::Expected<void, models::Diagnostics> edit_group(std::size_t index,
                                                           models::display::GroupConfig group,
                                                           const QString& what);

    // The [[brush]] tables replaced (the explore window's brushes), not on the undo
    // stack: the explore panel keeps its own list.
    void replace_brushes(std::vector<models::display::BrushConfig> brushes) {
        edited_.brushes = std::move(brushes);
    }

    // An [[alarm]] added (a signal's "Add alarm..."), as one undoable edit, checked as
    // the loader checks a file; on an error nothing changes. The session's rules stay
    // as they started (alarm_dialog.h): the alarm runs once the saved project is opened.
    models::Expected<void, models::Diagnostics> add_alarm(alarms::AlarmConfig alarm);

    // Ctrl+S: the edits saved in place; then the stack is clean. A project with no file
    // (made in memory) has no place: the error says to use Save as.
    models::Expected<void, models::Diagnostic> save();

  private:
    friend class MoveAnchorCommand;
    friend class EditGroupCommand;
    friend class AddAlarmCommand;
    friend class BoardTablesCommand;
    void set_anchor(const std::string& name, QVector3D position);
    void set_group(std::size_t index, const models::display::GroupConfig& group);

    runtime::Project saved_;   // what the file holds (as of opening or the last save)
    runtime::Project edited_;  // saved_ with the stack's edits
    std::string text_;         // the file's text saved_ was read from
    bool text_read_ = false;
    QUndoStack undo_;
    std::function<void(const std::string&, QVector3D)> show_anchor_;
    std::function<void(std::size_t)> show_group_;
    std::function<void(const std::vector<std::string>&)> show_groups_;
};

}  // namespace fovea::runtime::app::gui
