#include "runtime/app/gui/project_editor.h"

#include <QUndoCommand>
#include <algorithm>
#include <fstream>
#include <set>
#include <sstream>

#include "runtime/authoring/detail/message_groups.h"
#include "runtime/authoring/generated_board.h"
#include "runtime/authoring/group_merge.h"
#include "runtime/authoring/instrument_choice.h"
#include "runtime/authoring/signal_natures.h"
#include "runtime/project_check.h"
#include "runtime/project_edit.h"
#include "runtime/view_boards.h"

namespace fovea::runtime::app::gui {

class MoveAnchorCommand final : public QUndoCommand {
  public:
    MoveAnchorCommand(ProjectEditor& editor, std::string name, QVector3D from, QVector3D to)
        : editor_(editor), name_(std::move(name)), from_(from), to_(to) {
        setText(QObject::tr("Move anchor %1").arg(QString::fromStdString(name_)));
    }
    void redo() override { editor_.set_anchor(name_, to_); }
    void undo() override { editor_.set_anchor(name_, from_); }

  private:
    ProjectEditor& editor_;
    std::string name_;
    QVector3D from_, to_;
};

class EditGroupCommand final : public QUndoCommand {
  public:
    EditGroupCommand(ProjectEditor& editor, std::size_t index, models::display::GroupConfig from,
                     models::display::GroupConfig to, const QString& what)
        : editor_(editor), index_(index), from_(std::move(from)), to_(std::move(to)) {
        setText(QObject::tr("%1 of group %2").arg(what, QString::fromStdString(to_.name)));
    }
    void redo() override { editor_.set_group(index_, to_); }
    void undo() override { editor_.set_group(index_, from_); }

  private:
    ProjectEditor& editor_;
    std::size_t index_;
    models::display::GroupConfig from_, to_;
};

class AddAlarmCommand final : public QUndoCommand {
  public:
    AddAlarmCommand(ProjectEditor& editor, alarms::AlarmConfig alarm)
        : editor_(editor), alarm_(std::move(alarm)) {
        setText(QObject::tr("Add alarm %1").arg(QString::fromStdString(alarm_.name)));
    }
    void redo() override { editor_.edited_.alarms.push_back(alarm_); }
    void undo() override {
        auto& alarms = editor_.edited_.alarms;
        std::erase_if(alarms, [&](const auto& a) { return a.name == alarm_.name; });
    }

  private:
    ProjectEditor& editor_;
    alarms::AlarmConfig alarm_;
};

// The tables an edit that adds or removes groups changes together: the groups, the
// anchors only they use and the views that list them.
struct BoardTables {
    std::vector<models::display::GroupConfig> groups;
    std::vector<models::scene::Anchor> anchors;
    std::vector<models::scene::View> views;

    static BoardTables of(const runtime::Project& p) { return {p.groups, p.anchors, p.views}; }
    void into(runtime::Project& p) const {
        p.groups = groups;
        p.anchors = anchors;
        p.views = views;
    }
};

class BoardTablesCommand final : public QUndoCommand {
  public:
    BoardTablesCommand(ProjectEditor& editor, BoardTables before, BoardTables after,
                       std::vector<std::string> touched, const QString& text)
        : editor_(editor),
          before_(std::move(before)),
          after_(std::move(after)),
          touched_(std::move(touched)) {
        setText(text);
    }
    void redo() override { show(after_); }
    void undo() override { show(before_); }

  private:
    void show(const BoardTables& tables) {
        tables.into(editor_.edited_);
        if (editor_.show_groups_) editor_.show_groups_(touched_);
    }
    ProjectEditor& editor_;
    BoardTables before_, after_;
    std::vector<std::string> touched_;
};

namespace {

models::Diagnostics locked() {
    models::Diagnostics refused;
    refused.error("", 0, 0, "this project cannot be edited ([project] editable = false)");
    return refused;
}

models::Diagnostics no_group(const std::string& name, const char* to) {
    models::Diagnostics refused;
    refused.error("", 0, 0, "there is no group '" + name + "' to " + to);
    return refused;
}

// Group `index` out of `p`: its anchor too unless another group uses it, and its name out
// of every view's list.
void erase_group(runtime::Project& p, std::size_t index) {
    const std::string name = p.groups[index].name;
    const std::string anchor = p.groups[index].anchor;
    p.groups.erase(p.groups.begin() + static_cast<std::ptrdiff_t>(index));
    const bool anchor_used = std::any_of(p.groups.begin(), p.groups.end(),
                                         [&](const auto& g) { return g.anchor == anchor; });
    if (!anchor.empty() && !anchor_used)
        std::erase_if(p.anchors, [&](const auto& a) { return a.name == anchor; });
    for (auto& view : p.views) std::erase(view.groups, name);
}

}  // namespace

ProjectEditor::ProjectEditor(const runtime::Project& opened, QObject* parent)
    : QObject(parent), saved_(opened), edited_(opened) {
    if (opened.file.empty()) return;
    std::ifstream in(opened.file, std::ios::binary);
    if (!in) return;
    std::stringstream text;
    text << in.rdbuf();
    // Read after the session loaded it: a file changed in between does not load to the
    // opened project, and saving in place refuses.
    auto again = runtime::load_project_text(text.str(), opened.file);
    if (!again) return;
    if (opened.board_generated) {
        // The file has no board: saving in place adds the generated one, with its edits,
        // as `fovea new --from` would (the file's own tables stay as they are).
        runtime::Project completed = *again;
        if (!authoring::complete_board(completed) || !(completed == opened)) return;
        saved_ = std::move(*again);
        edited_.board_generated = false;
    } else if (!(*again == opened)) {
        return;
    }
    text_ = text.str();
    text_read_ = true;
}

void ProjectEditor::set_anchor(const std::string& name, QVector3D position) {
    for (auto& a : edited_.anchors)
        if (a.name == name) a.position = {position.x(), position.y(), position.z()};
    if (show_anchor_) show_anchor_(name, position);
}

void ProjectEditor::move_anchor(const QString& name, QVector3D from, QVector3D to) {
    const std::string key = name.toStdString();
    if (!editable() || !models::scene::find_anchor(edited_.anchors, key)) return;
    undo_.push(new MoveAnchorCommand(*this, key, from, to));
}

void ProjectEditor::set_group(std::size_t index, const models::display::GroupConfig& group) {
    edited_.groups.at(index) = group;
    if (show_group_) show_group_(index);
}

models::Expected<void, models::Diagnostics> ProjectEditor::edit_group(
    std::size_t index, models::display::GroupConfig group, const QString& what) {
    models::Diagnostics refused;
    if (!editable() || index >= edited_.groups.size()) {
        refused.error("", 0, 0, "this project cannot be edited ([project] editable = false)");
        return models::unexpected(std::move(refused));
    }
    runtime::Project candidate = edited_;
    candidate.groups[index] = std::move(group);
    auto checked = runtime::reread_project(candidate);
    if (!checked) return models::unexpected(std::move(checked.error()));
    models::display::GroupConfig after = std::move(checked->groups[index]);
    after.where = edited_.groups[index].where;  // the user's file's, not the written text's
    if (after == edited_.groups[index]) return {};
    undo_.push(new EditGroupCommand(*this, index, edited_.groups[index], std::move(after), what));
    return {};
}

std::optional<std::size_t> ProjectEditor::group_index(const std::string& name) const {
    for (std::size_t g = 0; g < edited_.groups.size(); ++g)
        if (edited_.groups[g].name == name) return g;
    return std::nullopt;
}

models::Expected<void, models::Diagnostics> ProjectEditor::remove_group(const std::string& name) {
    if (!editable()) return models::unexpected(locked());
    const auto index = group_index(name);
    if (!index) return models::unexpected(no_group(name, "delete"));
    runtime::Project candidate = edited_;
    erase_group(candidate, *index);
    if (auto checked = runtime::reread_project(candidate); !checked)
        return models::unexpected(std::move(checked.error()));
    undo_.push(new BoardTablesCommand(*this, BoardTables::of(edited_), BoardTables::of(candidate),
                                      {name},
                                      tr("Delete group %1").arg(QString::fromStdString(name))));
    return {};
}

models::Expected<void, models::Diagnostics> ProjectEditor::add_group(
    const std::vector<std::string>& signals, QVector3D at, const std::string& view,
    const models::SignalRegistry& registry) {
    if (!editable()) return models::unexpected(locked());
    std::vector<std::string> names;
    for (const auto& s : signals)
        if (registry.find(s) && std::find(names.begin(), names.end(), s) == names.end())
            names.push_back(s);
    if (names.empty()) {
        models::Diagnostics refused;
        refused.error("", 0, 0, "nothing to add: the drop carried no signal of this project");
        return models::unexpected(std::move(refused));
    }
    runtime::Project candidate = edited_;
    std::set<std::string> taken;
    for (const auto& g : candidate.groups) taken.insert(g.name);
    for (const auto& a : candidate.anchors) taken.insert(a.name);
    const std::string& message = registry.info(*registry.find(names.front())).group;
    models::display::GroupConfig group;
    group.caption = message.empty() ? names.front() : message;
    group.name = authoring::detail::group_name(group.caption, taken);
    group.signals = names;
    group.anchor = group.name;  // groups and anchors share names, as `fovea new` writes them
    authoring::set_chosen_levels(group, authoring::signal_natures(candidate, registry, names));
    // A point of a 2D board is written [x, y], as the view's other anchors.
    bool planar = false;
    for (const auto& board : runtime::view_boards(candidate))
        if (board.name == view) planar = board.planar;
    candidate.anchors.push_back({group.name, {at.x(), at.y(), at.z()}, planar, {}});
    const std::string name = group.name;
    candidate.groups.push_back(std::move(group));
    if (const auto v = runtime::find_view(candidate, view))
        candidate.views[*v].groups.push_back(name);
    auto checked = runtime::reread_project(candidate);
    if (!checked) return models::unexpected(std::move(checked.error()));
    candidate.groups.back() = checked->groups.back();  // as the loader reads it back
    undo_.push(new BoardTablesCommand(*this, BoardTables::of(edited_), BoardTables::of(candidate),
                                      {name},
                                      tr("Add group %1").arg(QString::fromStdString(name))));
    return {};
}

models::Expected<void, models::Diagnostics> ProjectEditor::merge_groups(
    const std::string& dragged, const std::string& target, const models::SignalRegistry& registry) {
    if (!editable()) return models::unexpected(locked());
    const auto from = group_index(dragged);
    const auto into = group_index(target);
    if (!from) return models::unexpected(no_group(dragged, "merge"));
    if (!into) return models::unexpected(no_group(target, "merge into"));
    if (*from == *into) return {};
    runtime::Project candidate = edited_;
    authoring::merge_group_into(candidate.groups[*into], candidate.groups[*from], candidate,
                                registry);
    erase_group(candidate, *from);
    auto checked = runtime::reread_project(candidate);
    if (!checked) return models::unexpected(std::move(checked.error()));
    // Kept as it loads back, at the user's file's location.
    const std::size_t merged = *into - (*from < *into ? 1 : 0);
    checked->groups[merged].where = candidate.groups[merged].where;
    candidate.groups[merged] = checked->groups[merged];
    undo_.push(new BoardTablesCommand(
        *this, BoardTables::of(edited_), BoardTables::of(candidate), {dragged, target},
        tr("Merge group %1 into %2")
            .arg(QString::fromStdString(dragged), QString::fromStdString(target))));
    return {};
}

models::Expected<void, models::Diagnostics> ProjectEditor::add_alarm(alarms::AlarmConfig alarm) {
    if (!editable()) {
        models::Diagnostics refused;
        refused.error("", 0, 0, "this project cannot be edited ([project] editable = false)");
        return models::unexpected(std::move(refused));
    }
    runtime::Project candidate = edited_;
    candidate.alarms.push_back(std::move(alarm));
    auto checked = runtime::reread_project(candidate);
    if (!checked) return models::unexpected(std::move(checked.error()));
    undo_.push(new AddAlarmCommand(*this, std::move(checked->alarms.back())));
    return {};
}

models::Expected<void, models::Diagnostic> ProjectEditor::save() {
    if (saved_.file.empty())
        return models::unexpected(models::Diagnostic{
            .message = "this project has no file yet: use File > Save project as..."});
    if (!text_read_)
        return models::unexpected(models::Diagnostic{
            .file = saved_.file.string(),
            .message = "cannot save in place: the file changed on disk while the window "
                       "opened it; nothing was written: use File > Save project as..."});
    auto text = runtime::save_in_place(text_, saved_, edited_);
    if (!text) return models::unexpected(text.error());
    text_ = std::move(*text);
    saved_ = edited_;
    undo_.setClean();
    return {};
}

}  // namespace fovea::runtime::app::gui
