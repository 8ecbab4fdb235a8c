#pragma once
// The group inspector's fields for one level of the level-of-detail tree: the options
// its kind draws with, as a level's inline table in the project file sets them
// (docs/project-file.md, [[group]] instrument options) - a LED's mode and threshold, a
// numeric's base, decimals and digits, a bar's or gauge's scale, read-out, history and
// history marks, a trace's scale, read-out and window, an icon's or text's intervals.
// Rows a kind does not draw with are hidden. Each change gives the level's whole
// options (edited()) for the inspector to check as the loader checks a file; what no
// option can hold (a duration or number that does not parse, an unknown icon) is
// refused here with its reason (refused()).
// Thread contract: GUI thread only.

#include <QString>
#include <QWidget>

#include "models/display/levels.h"

class QCheckBox;
class QComboBox;
class QFormLayout;
class QLineEdit;
class QSpinBox;
class QTableWidget;

namespace fovea::runtime::app::gui {

class LevelOptionsForm final : public QWidget {
    Q_OBJECT
  public:
    explicit LevelOptionsForm(QWidget* parent = nullptr);

    // The fields of `level` (none: every field disabled), without emitting edited().
    void show_level(const models::display::Level* level);

  Q_SIGNALS:
    void edited(const models::display::Options& options);
    void refused(const QString& message);

  private:
    void build_intervals();
    void show_rows(models::display::Kind kind);
    void fill_intervals(const std::vector<models::display::Interval>& intervals);
    // The fields read into the shown level's options; a field that cannot: refused().
    void read_fields();
    bool read_intervals(std::vector<models::display::Interval>& out);

    QFormLayout* form_ = nullptr;
    models::display::Level shown_;
    bool has_level_ = false;
    bool filling_ = false;  // fields set from the level, not by the user
    QComboBox* led_ = nullptr;
    QLineEdit* led_threshold_ = nullptr;
    QComboBox* base_ = nullptr;
    QSpinBox* decimals_ = nullptr;
    QSpinBox* digits_ = nullptr;
    QCheckBox* scale_ = nullptr;
    QCheckBox* actual_value_ = nullptr;
    QLineEdit* history_ = nullptr;
    QSpinBox* history_marks_ = nullptr;
    QWidget* intervals_box_ = nullptr;
    QTableWidget* intervals_ = nullptr;
};

}  // namespace fovea::runtime::app::gui
