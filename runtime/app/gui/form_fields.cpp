#include "runtime/app/gui/form_fields.h"

#include <QFormLayout>
#include <QLabel>
#include <QLineEdit>

namespace fovea::runtime::app::gui {

QLineEdit* line_field(QWidget* parent, const char* name, const QString& placeholder) {
    auto* field = new QLineEdit(parent);
    field->setObjectName(name);
    field->setPlaceholderText(placeholder);
    return field;
}

QLineEdit* add_line_row(QFormLayout& form, const QString& label, const char* name,
                        const QString& placeholder) {
    QLineEdit* field = line_field(form.parentWidget(), name, placeholder);
    form.addRow(label, field);
    return field;
}

QLabel* message_label(QWidget* parent, const char* name) {
    auto* label = new QLabel(parent);
    label->setObjectName(name);
    label->setWordWrap(true);
    label->setStyleSheet(QStringLiteral("color: #b3261e"));
    return label;
}

}  // namespace fovea::runtime::app::gui
