#include "runtime/app/gui/alarm_dialog.h"

#include <QComboBox>
#include <QDialogButtonBox>
#include <QFormLayout>
#include <QLabel>
#include <QLineEdit>
#include <QVBoxLayout>
#include <cmath>
#include <tuple>

#include "runtime/app/gui/form_fields.h"
#include "runtime/duration.h"

namespace fovea::runtime::app::gui {

namespace {

using alarms::AlarmKind;

// The kinds this dialog offers, in the file's words: the limit, rate and stale alarms.
constexpr AlarmKind kKinds[] = {AlarmKind::Hi,   AlarmKind::HiHi,         AlarmKind::Lo,
                                AlarmKind::LoLo, AlarmKind::RateOfChange, AlarmKind::Stale};

QString word(std::string_view s) {
    return QString::fromUtf8(s.data(), static_cast<int>(s.size()));
}

}  // namespace

AlarmDialog::AlarmDialog(const QString& signal, Add add, QWidget* parent)
    : QDialog(parent), signal_(signal), add_(std::move(add)) {
    setWindowTitle(tr("Add alarm on %1").arg(signal));
    auto* column = new QVBoxLayout(this);
    auto* form = new QFormLayout;
    column->addLayout(form);  // first, so the rows' fields are the dialog's
    name_ = add_line_row(*form, tr("Name"), "name");
    kind_ = new QComboBox(this);
    kind_->setObjectName("kind");
    for (AlarmKind k : kKinds) kind_->addItem(word(alarms::to_string(k)));
    form->addRow(tr("Kind"), kind_);
    limit_ = add_line_row(*form, tr("Limit"), "limit", tr("per second for a rate alarm"));
    deadband_ = add_line_row(*form, tr("Deadband"), "deadband", QStringLiteral("0"));
    on_delay_ = add_line_row(*form, tr("On delay"), "on_delay", QStringLiteral("0s"));
    off_delay_ = add_line_row(*form, tr("Off delay"), "off_delay", QStringLiteral("0s"));
    priority_ = new QComboBox(this);
    priority_->setObjectName("priority");
    for (auto p : {models::AlarmPriority::Critical, models::AlarmPriority::High,
                   models::AlarmPriority::Medium, models::AlarmPriority::Low})
        priority_->addItem(word(models::to_string(p)));
    priority_->setCurrentText(QStringLiteral("medium"));
    form->addRow(tr("Priority"), priority_);
    text_ = add_line_row(*form, tr("Message"), "message", tr("what the operator reads"));
    auto* note = new QLabel(
        tr("Saved with the project (Ctrl+S); evaluated from the next time the project is "
           "opened - the running session keeps the alarms it started with."),
        this);
    note->setWordWrap(true);
    column->addWidget(note);
    message_ = message_label(this, "message_label");
    column->addWidget(message_);
    auto* buttons = new QDialogButtonBox(QDialogButtonBox::Ok | QDialogButtonBox::Cancel, this);
    connect(buttons, &QDialogButtonBox::accepted, this, &AlarmDialog::accept);
    connect(buttons, &QDialogButtonBox::rejected, this, &QDialog::reject);
    column->addWidget(buttons);
    connect(kind_, &QComboBox::currentIndexChanged, this, [this] { kind_changed(); });
    kind_changed();
}

QString AlarmDialog::message() const {
    return message_->text();
}

void AlarmDialog::kind_changed() {
    const bool stale = kind_->currentText() == word(alarms::to_string(AlarmKind::Stale));
    // A stale alarm has no limit: the loader refuses one ("has no meaning").
    limit_->setEnabled(!stale);
    deadband_->setEnabled(!stale);
    name_->setText(QStringLiteral("%1_%2").arg(signal_, kind_->currentText()));
}

models::Expected<alarms::AlarmConfig, QString> AlarmDialog::read_fields() const {
    alarms::AlarmConfig a;
    a.name = name_->text().trimmed().toStdString();
    a.kind = *alarms::parse_alarm_kind(kind_->currentText().toStdString());
    a.signals = {signal_.toStdString()};
    if (a.kind != AlarmKind::Stale) {
        bool ok = false;
        a.limit = limit_->text().trimmed().toDouble(&ok);
        if (!ok || !std::isfinite(a.limit))
            return models::unexpected(tr("'limit' is not a number: '%1'").arg(limit_->text()));
        const QString deadband = deadband_->text().trimmed();
        a.deadband = deadband.isEmpty() ? 0.0 : deadband.toDouble(&ok);
        if (!ok) return models::unexpected(tr("'deadband' is not a number: '%1'").arg(deadband));
    }
    for (auto [field, key, out] : {std::tuple{on_delay_, "on_delay", &a.on_delay_ns},
                                   std::tuple{off_delay_, "off_delay", &a.off_delay_ns}}) {
        const QString text = field->text().trimmed();
        const auto ns = text.isEmpty() ? std::optional<std::int64_t>(0)
                                       : runtime::parse_duration(text.toStdString());
        if (!ns)
            return models::unexpected(
                tr("'%1' is not a duration; write it like \"250ms\", \"1.5s\" or \"2min\"")
                    .arg(key));
        *out = *ns;
    }
    a.priority = *models::parse_rule_priority(priority_->currentText().toStdString());
    a.message = text_->text().toStdString();
    return a;
}

void AlarmDialog::accept() {
    auto alarm = read_fields();
    if (!alarm) {
        message_->setText(alarm.error());
        return;
    }
    auto added = add_(std::move(*alarm));
    if (!added) {
        QStringList lines;
        for (const auto& d : added.error().items()) lines << QString::fromStdString(d.message);
        message_->setText(lines.join('\n'));
        return;
    }
    message_->clear();
    QDialog::accept();
}

}  // namespace fovea::runtime::app::gui
