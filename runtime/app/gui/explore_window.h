#pragma once
// `fovea explore ... --window`: the interactive explore panel (instruments/explore/panel)
// on a log's items in a window of its own, with the list of brushes (the project's
// [[brush]] tables first, then those drawn), the linked scatterplot of two columns chosen
// above it (its rectangles become brushes), the current brush's focused intervals in
// the status bar, and File > Save brushes (Ctrl+S) writing the list back to the project
// in place (runtime/project_edit.h: only the [[brush]] tables change).
// Thread contract: GUI thread only.

#include <QMainWindow>
#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

#include "instruments/explore/item_table.h"
#include "runtime/project.h"

class QComboBox;
class QListWidget;

namespace fovea::instruments::explore {
class ExploreView;
class ScatterView;
}  // namespace fovea::instruments::explore

namespace fovea::runtime::app::gui {

class ProjectEditor;

class ExploreWindow final : public QMainWindow {
    Q_OBJECT
  public:
    // `project` as its file holds it (not a session's, whose board may be generated).
    ExploreWindow(const runtime::Project& project,
                  std::shared_ptr<const instruments::explore::ItemTable> items,
                  QWidget* parent = nullptr);
    ~ExploreWindow() override;

    instruments::explore::ExploreView& view() { return *view_; }
    QListWidget& brush_list() { return *list_; }
    instruments::explore::ScatterView& scatter() { return *scatter_; }
    // The brushes as [[brush]] tables: those unchanged keep their place in the file.
    std::vector<models::display::BrushConfig> brush_tables() const;
    // File > Save brushes; false (and a message box unless offscreen) on an error.
    bool save_brushes();
    // The text the status bar shows (tests).
    QString status_text() const;

  private:
    void add_scatter_dock();
    void refresh_list();
    void refresh_status();

    std::shared_ptr<const instruments::explore::ItemTable> items_;
    std::unique_ptr<ProjectEditor> editor_;
    instruments::explore::ExploreView* view_ = nullptr;
    QListWidget* list_ = nullptr;
    instruments::explore::ScatterView* scatter_ = nullptr;
    QComboBox *x_choice_ = nullptr, *y_choice_ = nullptr;
    bool updating_list_ = false;
    std::optional<std::int64_t> cursor_ns_;  // where the interval jumps went
};

// Shows the window and runs until it closes; returns the exit code.
int run_explore_window(const runtime::Project& project,
                       std::shared_ptr<const instruments::explore::ItemTable> items, int argc,
                       char** argv);

}  // namespace fovea::runtime::app::gui
