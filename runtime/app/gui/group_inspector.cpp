#include "runtime/app/gui/group_inspector.h"

#include <QComboBox>
#include <QFileDialog>
#include <QFormLayout>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QLineEdit>
#include <QListWidget>
#include <QPushButton>
#include <QSignalBlocker>
#include <QTableWidget>
#include <QVBoxLayout>
#include <cmath>
#include <filesystem>
#include <limits>

#include "runtime/app/gui/form_fields.h"
#include "runtime/app/gui/level_options_form.h"
#include "runtime/app/gui/project_editor.h"

namespace fovea::runtime::app::gui {

namespace {

namespace display = models::display;

constexpr double kInfinity = std::numeric_limits<double>::infinity();

QString number_text(std::optional<double> v) {
    return v && std::isfinite(*v) ? QString::number(*v, 'g', 12) : QString();
}

// A number field: empty is "not set"; anything else must be a number.
std::optional<std::optional<double>> read_number(const QLineEdit* field) {
    const QString text = field->text().trimmed();
    if (text.isEmpty()) return std::optional<double>();
    bool ok = false;
    const double v = text.toDouble(&ok);
    if (!ok || !std::isfinite(v)) return std::nullopt;
    return std::optional<double>(v);
}

QString level_text(const display::Level& level, const display::Options& group) {
    QString text = QString::fromUtf8(display::level_name(level).data(),
                                     static_cast<int>(display::level_name(level).size()));
    return level.options == group ? text : text + QStringLiteral("  (own options)");
}

}  // namespace

GroupInspector::GroupInspector(ProjectEditor& editor, QWidget* parent)
    : QWidget(parent), editor_(editor) {
    auto* column = new QVBoxLayout(this);
    title_ = new QLabel(this);
    title_->setObjectName("title");
    title_->setWordWrap(true);
    column->addWidget(title_);
    form_ = new QWidget(this);
    column->addWidget(form_, 1);
    message_ = message_label(this, "message");
    column->addWidget(message_);
    build_form();
    // Undo and redo change the group behind the fields.
    connect(&editor_.undo_stack(), &QUndoStack::indexChanged, this, [this] { refresh(); });
    show_group(std::nullopt);
}

void GroupInspector::build_form() {
    auto* form = new QFormLayout(form_);
    form->setContentsMargins(0, 0, 0, 0);
    caption_ = add_line_row(*form, tr("Caption"), "caption");
    connect(caption_, &QLineEdit::editingFinished, this,
            [this] { edit_text_key(caption_, tr("Caption")); });
    labels_ = new QTableWidget(0, 2, form_);
    labels_->setObjectName("labels");
    labels_->setHorizontalHeaderLabels({tr("Signal"), tr("Label")});
    labels_->horizontalHeader()->setStretchLastSection(true);
    labels_->verticalHeader()->hide();
    labels_->setMaximumHeight(130);
    form->addRow(tr("Labels"), labels_);
    connect(labels_, &QTableWidget::itemChanged, this, [this] { edit_labels(); });
    unit_ = add_line_row(*form, tr("Unit"), "unit", tr("the signals' unit"));
    connect(unit_, &QLineEdit::editingFinished, this, [this] { edit_text_key(unit_, tr("Unit")); });

    auto pair = [&](QLineEdit*& low, const char* low_name, QLineEdit*& high, const char* high_name,
                    const QString& label, const QString& placeholder) {
        auto* row = new QWidget(form_);
        auto* h = new QHBoxLayout(row);
        h->setContentsMargins(0, 0, 0, 0);
        low = line_field(row, low_name, placeholder);
        high = line_field(row, high_name, placeholder);
        h->addWidget(low);
        h->addWidget(new QLabel(QStringLiteral("to"), row));
        h->addWidget(high);
        form->addRow(label, row);
        for (QLineEdit* field : {low, high})
            connect(field, &QLineEdit::editingFinished, this,
                    [this, field, label] { edit_range(field, label); });
    };
    pair(min_, "min", max_, "max", tr("Scale range"), tr("the signals'"));
    pair(valid_min_, "valid_min", valid_max_, "valid_max", tr("Valid range"), tr("unbounded"));
    valid_message_ = add_line_row(*form, tr("Valid message"), "valid_message",
                                  tr("shown when a value leaves it"));
    connect(valid_message_, &QLineEdit::editingFinished, this,
            [this] { edit_text_key(valid_message_, tr("Valid message")); });

    auto* picture = new QWidget(form_);
    auto* h = new QHBoxLayout(picture);
    h->setContentsMargins(0, 0, 0, 0);
    background_ = line_field(picture, "background", tr("none"));
    auto* choose = new QPushButton(tr("Choose..."), picture);
    h->addWidget(background_, 1);
    h->addWidget(choose);
    form->addRow(tr("Background image"), picture);
    connect(background_, &QLineEdit::editingFinished, this,
            [this] { edit_background(background_->text().trimmed()); });
    connect(choose, &QPushButton::clicked, this, [this] {
        const QString file = QFileDialog::getOpenFileName(
            this, tr("Background image"), background_->text(), tr("Images (*.png *.jpg *.svg)"));
        if (!file.isEmpty()) edit_background(file);
    });
    auto* levels = new QWidget(form_);
    build_levels(levels);
    form->addRow(tr("Levels"), levels);
}

void GroupInspector::build_levels(QWidget* box) {
    auto* column = new QVBoxLayout(box);
    column->setContentsMargins(0, 0, 0, 0);
    levels_ = new QListWidget(box);
    levels_->setObjectName("levels");
    levels_->setMaximumHeight(130);
    column->addWidget(levels_);
    connect(levels_, &QListWidget::currentRowChanged, this, [this] { refresh_level_options(); });
    auto* buttons = new QHBoxLayout;
    new_kind_ = new QComboBox(box);
    new_kind_->setObjectName("new_kind");
    for (const auto& l : display::kLevelNames)
        new_kind_->addItem(QString::fromUtf8(l.name.data(), static_cast<int>(l.name.size())));
    buttons->addWidget(new_kind_, 1);
    auto button = [&](const char* name, const QString& text, auto action) {
        auto* b = new QPushButton(text, box);
        b->setObjectName(name);
        buttons->addWidget(b);
        connect(b, &QPushButton::clicked, this, action);
    };
    button("add_level", tr("Add"), [this] { add_level(); });
    button("remove_level", tr("Remove"), [this] { remove_level(); });
    button("level_up", tr("Up"), [this] { move_level(-1); });
    button("level_down", tr("Down"), [this] { move_level(+1); });
    column->addLayout(buttons);
    // The selected level's own options (the keys of its inline table in the file).
    level_options_ = new LevelOptionsForm(box);
    column->addWidget(level_options_);
    connect(level_options_, &LevelOptionsForm::edited, this,
            [this](const display::Options& options) { edit_level_options(options); });
    connect(level_options_, &LevelOptionsForm::refused, this,
            [this](const QString& message) { refuse(message); });
}

QString GroupInspector::message() const {
    return message_->text();
}

const display::GroupConfig* GroupInspector::current() const {
    const auto index = group_ ? editor_.group_index(*group_) : std::nullopt;
    return index ? &editor_.project().groups[*index] : nullptr;
}

void GroupInspector::show_group(std::optional<std::string> name) {
    group_ = std::move(name);
    message_->clear();
    refresh();
}

void GroupInspector::refresh() {
    const display::GroupConfig* g = current();
    form_->setVisible(g != nullptr);
    if (!g) {
        title_->setText(tr("Edit mode (Ctrl+E): click an instrument to inspect its group."));
        return;
    }
    refreshing_ = true;
    const QSignalBlocker quiet_labels(labels_);
    title_->setText(tr("Group <b>%1</b>").arg(QString::fromStdString(g->name).toHtmlEscaped()));
    caption_->setText(QString::fromStdString(g->caption));
    labels_->setRowCount(static_cast<int>(g->signals.size()));
    for (std::size_t i = 0; i < g->signals.size(); ++i) {
        auto* signal = new QTableWidgetItem(QString::fromStdString(g->signals[i]));
        signal->setFlags(signal->flags() & ~Qt::ItemIsEditable);
        labels_->setItem(static_cast<int>(i), 0, signal);
        const std::string& label = i < g->labels.size() ? g->labels[i] : g->signals[i];
        labels_->setItem(static_cast<int>(i), 1,
                         new QTableWidgetItem(QString::fromStdString(label)));
    }
    unit_->setText(QString::fromStdString(g->unit.value_or("")));
    min_->setText(number_text(g->min));
    max_->setText(number_text(g->max));
    valid_min_->setText(number_text(g->valid.min));
    valid_max_->setText(number_text(g->valid.max));
    valid_message_->setText(QString::fromStdString(g->valid.message));
    background_->setText(QString::fromStdString(g->options.background));
    const int row = levels_->currentRow();
    {
        const QSignalBlocker quiet(levels_);
        levels_->clear();
        for (const auto& l : g->lod) levels_->addItem(level_text(l.level, g->options));
        levels_->setCurrentRow(std::min(row, levels_->count() - 1));
    }
    refreshing_ = false;
    refresh_level_options();
}

void GroupInspector::refresh_level_options() {
    const display::GroupConfig* g = current();
    const auto level = selected_level();
    level_options_->show_level(g && level ? &g->lod[*level].level : nullptr);
}

std::optional<std::size_t> GroupInspector::selected_level() const {
    const display::GroupConfig* g = current();
    const int row = levels_->currentRow();
    if (!g || row < 0 || static_cast<std::size_t>(row) >= g->lod.size()) return std::nullopt;
    return static_cast<std::size_t>(row);
}

void GroupInspector::refuse(const QString& message) {
    message_->setText(message);
}

void GroupInspector::apply(display::GroupConfig edited, const QString& what) {
    const auto index = group_ ? editor_.group_index(*group_) : std::nullopt;
    if (!index) return;
    auto done = editor_.edit_group(*index, std::move(edited), what);
    if (!done) {
        // The loader's words; their line numbers are of the checked text, so left out.
        QStringList lines;
        for (const auto& d : done.error().items()) lines << QString::fromStdString(d.message);
        refuse(lines.join('\n'));
        return;
    }
    message_->clear();
    refresh();
}

void GroupInspector::edit_text_key(QLineEdit* field, const QString& what) {
    const display::GroupConfig* g = current();
    if (refreshing_ || !g) return;
    display::GroupConfig edited = *g;
    const std::string text = field->text().toStdString();
    if (field == caption_) edited.caption = text.empty() ? edited.name : text;
    if (field == unit_) edited.unit = text.empty() ? std::nullopt : std::optional(text);
    if (field == valid_message_) edited.valid.message = text;
    apply(std::move(edited), what);
}

void GroupInspector::edit_range(QLineEdit* field, const QString& what) {
    const display::GroupConfig* g = current();
    if (refreshing_ || !g) return;
    const auto number = read_number(field);
    if (!number)
        return refuse(tr("%1: '%2' is not a number (leave it empty for the default)")
                          .arg(what, field->text()));
    display::GroupConfig edited = *g;
    if (field == min_) edited.min = *number;
    if (field == max_) edited.max = *number;
    if (field == valid_min_) edited.valid.min = number->value_or(-kInfinity);
    if (field == valid_max_) edited.valid.max = number->value_or(kInfinity);
    apply(std::move(edited), what);
}

void GroupInspector::edit_labels() {
    const display::GroupConfig* g = current();
    if (refreshing_ || !g) return;
    display::GroupConfig edited = *g;
    edited.labels.clear();
    for (int i = 0; i < labels_->rowCount(); ++i)
        edited.labels.push_back(labels_->item(i, 1) ? labels_->item(i, 1)->text().toStdString()
                                                    : std::string());
    // Labels that only repeat the signal names are the default: left out of the file.
    if (edited.labels == edited.signals) edited.labels.clear();
    apply(std::move(edited), tr("Labels"));
}

void GroupInspector::edit_background(const QString& path) {
    const display::GroupConfig* g = current();
    if (refreshing_ || !g) return;
    display::GroupConfig edited = *g;
    const std::string before = edited.options.background;
    // A path typed relative is the project folder's, as in the file.
    std::filesystem::path picture(path.toStdString());
    if (!picture.empty() && picture.is_relative())
        picture = (editor_.project().file.parent_path() / picture).lexically_normal();
    edited.options.background = picture.string();
    // Levels that took the group's image (the loader starts every level from the
    // group's keys) take the new one.
    for (auto& l : edited.lod)
        if (l.level.options.background == before)
            l.level.options.background = edited.options.background;
    apply(std::move(edited), tr("Background image"));
}

void GroupInspector::add_level() {
    const display::GroupConfig* g = current();
    if (!g) return;
    const auto kind = display::level_from_name(new_kind_->currentText().toStdString());
    if (!kind) return;
    display::GroupConfig edited = *g;
    const std::size_t at = selected_level() ? *selected_level() + 1 : edited.lod.size();
    display::Level level{kind->kind, kind->per_source, g->options};
    // Icons and texts need intervals (the loader refuses them without): one to start
    // from, the whole range, which the level's options then divide.
    const bool needs_intervals =
        kind->kind == display::Kind::Icon || kind->kind == display::Kind::Text;
    if (needs_intervals && level.options.intervals.empty())
        level.options.intervals.push_back(
            kind->kind == display::Kind::Icon
                ? display::Interval{kInfinity, "", display::Icon::Circle}
                : display::Interval{kInfinity, g->caption, display::Icon::None});
    edited.lod.insert(edited.lod.begin() + static_cast<std::ptrdiff_t>(at),
                      {g->where, std::move(level)});
    apply(std::move(edited), tr("Add level"));
    if (message_->text().isEmpty()) levels_->setCurrentRow(static_cast<int>(at));
}

void GroupInspector::remove_level() {
    const display::GroupConfig* g = current();
    const auto level = selected_level();
    if (!g || !level) return;
    display::GroupConfig edited = *g;
    edited.lod.erase(edited.lod.begin() + static_cast<std::ptrdiff_t>(*level));
    apply(std::move(edited), tr("Remove level"));
}

void GroupInspector::move_level(int step) {
    const display::GroupConfig* g = current();
    const auto level = selected_level();
    if (!g || !level) return;
    const auto to = static_cast<std::ptrdiff_t>(*level) + step;
    if (to < 0 || to >= static_cast<std::ptrdiff_t>(g->lod.size())) return;
    display::GroupConfig edited = *g;
    std::swap(edited.lod[*level], edited.lod[static_cast<std::size_t>(to)]);
    apply(std::move(edited), tr("Reorder levels"));
    if (message_->text().isEmpty()) levels_->setCurrentRow(static_cast<int>(to));
}

void GroupInspector::edit_level_options(const display::Options& options) {
    const display::GroupConfig* g = current();
    const auto level = selected_level();
    if (refreshing_ || !g || !level) return;
    display::GroupConfig edited = *g;
    edited.lod[*level].level.options = options;
    apply(std::move(edited), tr("Level options"));
}

}  // namespace fovea::runtime::app::gui
