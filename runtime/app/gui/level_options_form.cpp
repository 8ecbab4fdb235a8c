#include "runtime/app/gui/level_options_form.h"

#include <QCheckBox>
#include <QComboBox>
#include <QFormLayout>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QLineEdit>
#include <QPushButton>
#include <QSignalBlocker>
#include <QSpinBox>
#include <QTableWidget>
#include <QVBoxLayout>
#include <cmath>
#include <initializer_list>
#include <limits>

#include "runtime/app/gui/form_fields.h"
#include "runtime/duration.h"

namespace fovea::runtime::app::gui {

namespace {

namespace display = models::display;

QString from_view(std::string_view text) {
    return QString::fromUtf8(text.data(), static_cast<int>(text.size()));
}

QString known_icons() {
    QStringList names;
    for (const auto& i : display::kIconNames) names << from_view(i.name);
    return names.join(QStringLiteral(", "));
}

// What each kind draws with (instruments/detail/paint_*.cpp), so the form shows only
// the options that change its picture.
bool draws_scale(display::Kind k) {
    using display::Kind;
    return k == Kind::Bar || k == Kind::Gauge || k == Kind::MultiBar || k == Kind::MultiGauge ||
           k == Kind::Trace;
}
bool draws_history_marks(display::Kind k) {
    return draws_scale(k) && k != display::Kind::Trace;
}
bool draws_number(display::Kind k) {
    return k == display::Kind::Numeric;
}
bool draws_intervals(display::Kind k) {
    return k == display::Kind::Icon || k == display::Kind::Text;
}

enum Column { kBelow, kText, kIcon };

}  // namespace

LevelOptionsForm::LevelOptionsForm(QWidget* parent) : QWidget(parent) {
    form_ = new QFormLayout(this);
    form_->setContentsMargins(0, 0, 0, 0);
    led_ = new QComboBox(this);
    led_->setObjectName("level_led");
    led_->addItems({QStringLiteral("ok"), QStringLiteral("value")});
    form_->addRow(tr("LED shows"), led_);
    led_threshold_ = add_line_row(*form_, tr("LED threshold"), "level_led_threshold",
                                  tr("on at or above; default 0.5"));
    base_ = new QComboBox(this);
    base_->setObjectName("level_base");
    base_->addItems({QStringLiteral("dec"), QStringLiteral("hex"), QStringLiteral("bin")});
    form_->addRow(tr("Number base"), base_);
    decimals_ = new QSpinBox(this);
    decimals_->setObjectName("level_decimals");
    decimals_->setRange(0, 9);  // the loader's range (project_groups.cpp)
    form_->addRow(tr("Decimals"), decimals_);
    digits_ = new QSpinBox(this);
    digits_->setObjectName("level_digits");
    digits_->setRange(0, 64);
    form_->addRow(tr("Digits (hex, bin)"), digits_);
    scale_ = new QCheckBox(tr("ticks and labels"), this);
    scale_->setObjectName("level_scale");
    form_->addRow(tr("Scale"), scale_);
    actual_value_ = new QCheckBox(tr("numeric read-out"), this);
    actual_value_->setObjectName("level_actual_value");
    form_->addRow(tr("Actual value"), actual_value_);
    history_ = add_line_row(*form_, tr("History"), "level_history", tr("e.g. 10s, 0 for none"));
    history_marks_ = new QSpinBox(this);
    history_marks_->setObjectName("level_history_marks");
    history_marks_->setRange(2, 64);
    form_->addRow(tr("History marks"), history_marks_);
    build_intervals();

    for (QComboBox* c : {led_, base_})
        connect(c, &QComboBox::currentIndexChanged, this, [this] { read_fields(); });
    for (QSpinBox* s : {decimals_, digits_, history_marks_})
        connect(s, &QSpinBox::valueChanged, this, [this] { read_fields(); });
    for (QCheckBox* c : {scale_, actual_value_})
        connect(c, &QCheckBox::toggled, this, [this] { read_fields(); });
    for (QLineEdit* l : {led_threshold_, history_})
        connect(l, &QLineEdit::editingFinished, this, [this] { read_fields(); });
    show_level(nullptr);
}

void LevelOptionsForm::build_intervals() {
    intervals_box_ = new QWidget(this);
    auto* column = new QVBoxLayout(intervals_box_);
    column->setContentsMargins(0, 0, 0, 0);
    intervals_ = new QTableWidget(0, 3, intervals_box_);
    intervals_->setObjectName("level_intervals");
    intervals_->setHorizontalHeaderLabels({tr("Below"), tr("Text"), tr("Icon")});
    intervals_->horizontalHeader()->setStretchLastSection(true);
    intervals_->verticalHeader()->hide();
    intervals_->setMaximumHeight(130);
    intervals_->setToolTip(tr("ascending 'below'; only the last interval may leave it empty. "
                              "Icons: %1")
                               .arg(known_icons()));
    column->addWidget(intervals_);
    auto* buttons = new QHBoxLayout;
    auto* add = new QPushButton(tr("Add interval"), intervals_box_);
    add->setObjectName("level_add_interval");
    auto* remove = new QPushButton(tr("Remove interval"), intervals_box_);
    remove->setObjectName("level_remove_interval");
    buttons->addWidget(add);
    buttons->addWidget(remove);
    column->addLayout(buttons);
    form_->addRow(tr("Intervals"), intervals_box_);
    connect(intervals_, &QTableWidget::itemChanged, this, [this] { read_fields(); });
    // A new row is the user's to fill: it is read with the next change of a cell.
    connect(add, &QPushButton::clicked, this, [this] {
        const QSignalBlocker quiet(intervals_);
        const int row = intervals_->rowCount();
        intervals_->insertRow(row);
        for (int c : {kBelow, kText, kIcon}) intervals_->setItem(row, c, new QTableWidgetItem);
        intervals_->setCurrentCell(row, kText);
    });
    connect(remove, &QPushButton::clicked, this, [this] {
        const int row = intervals_->currentRow();
        if (row < 0 || intervals_->rowCount() <= 1) return;  // icons and texts need one
        intervals_->removeRow(row);
        read_fields();
    });
}

void LevelOptionsForm::show_level(const display::Level* level) {
    has_level_ = level != nullptr;
    if (level) shown_ = *level;
    setEnabled(has_level_);
    filling_ = true;
    const display::Options& o = shown_.options;
    led_->setCurrentIndex(o.led == display::LedMode::Value ? 1 : 0);
    led_threshold_->setText(QString::number(o.led_threshold, 'g', 12));
    base_->setCurrentIndex(static_cast<int>(o.base));
    decimals_->setValue(o.decimals);
    digits_->setValue(o.digits);
    scale_->setChecked(o.scale);
    actual_value_->setChecked(o.actual_value);
    history_->setText(QString::fromStdString(runtime::format_duration(o.history_ns)));
    history_marks_->setValue(o.history_marks);
    fill_intervals(o.intervals);
    filling_ = false;
    show_rows(shown_.kind);
}

void LevelOptionsForm::show_rows(display::Kind kind) {
    const bool all = !has_level_;  // nothing selected: the rows stay, disabled
    form_->setRowVisible(led_, all || kind == display::Kind::Led);
    form_->setRowVisible(led_threshold_, all || kind == display::Kind::Led);
    form_->setRowVisible(base_, all || draws_number(kind));
    form_->setRowVisible(digits_, all || draws_number(kind));
    form_->setRowVisible(decimals_, all || draws_number(kind) || draws_scale(kind));
    form_->setRowVisible(scale_, all || draws_scale(kind));
    form_->setRowVisible(actual_value_, all || draws_scale(kind));
    form_->setRowVisible(history_, all || draws_scale(kind));
    form_->setRowVisible(history_marks_, all || draws_history_marks(kind));
    form_->setRowVisible(intervals_box_, all || draws_intervals(kind));
}

void LevelOptionsForm::fill_intervals(const std::vector<display::Interval>& intervals) {
    const QSignalBlocker quiet(intervals_);
    intervals_->setRowCount(static_cast<int>(intervals.size()));
    for (std::size_t i = 0; i < intervals.size(); ++i) {
        const auto row = static_cast<int>(i);
        const display::Interval& in = intervals[i];
        intervals_->setItem(
            row, kBelow,
            new QTableWidgetItem(std::isfinite(in.below) ? QString::number(in.below, 'g', 12)
                                                         : QString()));
        intervals_->setItem(row, kText, new QTableWidgetItem(QString::fromStdString(in.text)));
        QString icon;
        for (const auto& name : display::kIconNames)
            if (name.icon == in.icon && in.icon != display::Icon::None) icon = from_view(name.name);
        intervals_->setItem(row, kIcon, new QTableWidgetItem(icon));
    }
}

bool LevelOptionsForm::read_intervals(std::vector<display::Interval>& out) {
    out.clear();
    const auto cell = [&](int row, int column) {
        const QTableWidgetItem* item = intervals_->item(row, column);
        return item ? item->text().trimmed() : QString();
    };
    for (int row = 0; row < intervals_->rowCount(); ++row) {
        display::Interval interval;
        if (const QString below = cell(row, kBelow); !below.isEmpty()) {
            bool ok = false;
            interval.below = below.toDouble(&ok);
            if (!ok || !std::isfinite(interval.below)) {
                Q_EMIT refused(tr("interval %1: 'below' must be a number (empty: the rest, "
                                  "for the last interval only)")
                                   .arg(row + 1));
                return false;
            }
        }
        interval.text = cell(row, kText).toStdString();
        if (const QString icon = cell(row, kIcon); !icon.isEmpty()) {
            const auto parsed = display::icon_from_name(icon.toStdString());
            if (!parsed) {
                Q_EMIT refused(tr("interval %1: unknown icon \"%2\" (known: %3)")
                                   .arg(row + 1)
                                   .arg(icon, known_icons()));
                return false;
            }
            interval.icon = *parsed;
        }
        out.push_back(std::move(interval));
    }
    return true;
}

void LevelOptionsForm::read_fields() {
    if (filling_ || !has_level_) return;
    display::Options o = shown_.options;
    const auto history = runtime::parse_duration(history_->text().trimmed().toStdString());
    if (!history)
        return Q_EMIT refused(
            tr("'history' is not a duration; write it like \"250ms\", \"1.5s\" or "
               "\"2min\" (0 for none)"));
    bool ok = false;
    const double threshold = led_threshold_->text().trimmed().toDouble(&ok);
    if (!ok || !std::isfinite(threshold))
        return Q_EMIT refused(tr("'led_threshold' must be a number"));
    if (draws_intervals(shown_.kind) && !read_intervals(o.intervals)) return;
    o.led = led_->currentIndex() == 1 ? display::LedMode::Value : display::LedMode::Ok;
    o.led_threshold = threshold;
    o.base = static_cast<display::NumberBase>(base_->currentIndex());
    o.decimals = decimals_->value();
    o.digits = digits_->value();
    o.scale = scale_->isChecked();
    o.actual_value = actual_value_->isChecked();
    o.history_ns = *history;
    o.history_marks = history_marks_->value();
    Q_EMIT edited(o);
}

}  // namespace fovea::runtime::app::gui
