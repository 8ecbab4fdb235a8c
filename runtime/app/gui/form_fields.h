#pragma once
// The fields edit mode's forms are made of (the alarm dialog, the group inspector): a
// text field named for the tests that find it, a labelled row of one, and the red line
// a refused edit's message shows in. One definition, so the forms look and read alike.
// Thread contract: GUI thread only.

#include <QString>

class QFormLayout;
class QLabel;
class QLineEdit;
class QWidget;

namespace fovea::runtime::app::gui {

// A text field with object name `name` (what QTest finds it by) and a hint shown while
// it is empty.
QLineEdit* line_field(QWidget* parent, const char* name, const QString& placeholder = {});

// A row "label  [field]" added to `form`, its field made by line_field() with the form's
// parent widget as parent.
QLineEdit* add_line_row(QFormLayout& form, const QString& label, const char* name,
                        const QString& placeholder = {});

// The wrapping label, in the error colour, where a form shows why an edit was refused.
QLabel* message_label(QWidget* parent, const char* name);

}  // namespace fovea::runtime::app::gui
