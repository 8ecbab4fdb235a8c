#include "runtime/app/gui/project_editor.h"

#include <QUndoCommand>
#include <fstream>
#include <sstream>

#include "runtime/authoring/generated_board.h"
#include "runtime/project_edit.h"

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
