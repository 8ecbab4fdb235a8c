#include "runtime/app/gui/alarm_list.h"

#include <QAction>
#include <QComboBox>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QIcon>
#include <QItemSelectionModel>
#include <QLabel>
#include <QLineEdit>
#include <QPushButton>
#include <QTableView>
#include <QToolButton>
#include <QVBoxLayout>

#include "runtime/app/gui/alarm_feed.h"
#include "runtime/app/gui/alarm_style.h"
#include "runtime/app/gui/palette.h"
#include "runtime/duration.h"

namespace fovea::runtime::app::gui {

using alarms::AlarmState;

namespace {

const QString kOneShot = QStringLiteral("one-shot: until it returns to normal");

QAction* key_action(QWidget* owner, const QString& text, const QKeySequence& keys,
                    Qt::ShortcutContext context) {
    auto* a = new QAction(text, owner);
    a->setShortcut(keys);
    a->setShortcutContext(context);
    owner->addAction(a);
    return a;
}

QPushButton* button(const QString& text, const QString& tip, QWidget* parent) {
    auto* b = new QPushButton(text, parent);
    b->setToolTip(tip);
    b->setFocusPolicy(Qt::TabFocus);
    return b;
}

}  // namespace

AlarmList::AlarmList(AlarmFeed& feed, QWidget* parent)
    : QWidget(parent), feed_(feed), table_(feed), filter_(feed) {
    setObjectName(QStringLiteral("AlarmList"));
    filter_.setSourceModel(&table_);
    view_ = new QTableView(this);
    view_->setObjectName(QStringLiteral("AlarmListView"));
    view_->setModel(&filter_);
    view_->setSortingEnabled(true);
    view_->sortByColumn(AlarmTableModel::Priority, Qt::AscendingOrder);
    view_->setSelectionBehavior(QAbstractItemView::SelectRows);
    view_->setSelectionMode(QAbstractItemView::ExtendedSelection);
    view_->setEditTriggers(QAbstractItemView::NoEditTriggers);
    view_->setWordWrap(false);
    view_->verticalHeader()->hide();
    view_->verticalHeader()->setDefaultSectionSize(22);
    view_->horizontalHeader()->setStretchLastSection(true);
    static constexpr int kWidths[] = {108, 110, 180, 200, 120, 160, 150, 140};
    for (int c = 0; c < static_cast<int>(std::size(kWidths)); ++c)
        view_->setColumnWidth(c, kWidths[c]);

    // Keys on the table: A acknowledges the selection, Shift+A every listed alarm, S shelves.
    connect(key_action(view_, tr("Acknowledge selected"), Qt::Key_A, Qt::WidgetShortcut),
            &QAction::triggered, this, &AlarmList::acknowledge_selected);
    connect(key_action(view_, tr("Acknowledge listed"), QKeySequence(Qt::SHIFT | Qt::Key_A),
                       Qt::WidgetShortcut),
            &QAction::triggered, this, &AlarmList::acknowledge_listed);
    connect(key_action(view_, tr("Shelve selected"), Qt::Key_S, Qt::WidgetShortcut),
            &QAction::triggered, this, &AlarmList::begin_shelve);
    connect(view_->selectionModel(), &QItemSelectionModel::selectionChanged, this,
            &AlarmList::update_actions);
    // Rows come and go with the filter and with new states: keep buttons and counts true.
    for (auto signal : {&QAbstractItemModel::rowsInserted, &QAbstractItemModel::rowsRemoved})
        connect(&filter_, signal, this, [this] { update_actions(), update_status(); });
    connect(&filter_, &QAbstractItemModel::modelReset, this,
            [this] { update_actions(), update_status(); });

    message_ = new QLabel(this);
    message_->setWordWrap(true);
    message_->hide();
    rejection_ = new QLabel(this);
    rejection_->setWordWrap(true);
    rejection_->hide();
    status_ = new QLabel(this);
    status_->setStyleSheet(QStringLiteral("color: %1").arg(Colours::dim_text().name()));

    auto* layout = new QVBoxLayout(this);
    layout->setContentsMargins(2, 2, 2, 2);
    layout->setSpacing(3);
    layout->addWidget(build_filters());
    layout->addWidget(view_, 1);
    layout->addWidget(build_actions());
    layout->addWidget(build_form());
    layout->addWidget(message_);
    layout->addWidget(rejection_);
    layout->addWidget(status_);
    refresh();
}

QWidget* AlarmList::build_filters() {
    auto* row = new QWidget(this);
    auto* h = new QHBoxLayout(row);
    h->setContentsMargins(0, 0, 0, 0);
    search_ = new QLineEdit(row);
    search_->setPlaceholderText(tr("Search alarms, messages, notes, signals"));
    search_->setClearButtonEnabled(true);
    connect(search_, &QLineEdit::textChanged, &filter_, &AlarmFilter::set_text);
    h->addWidget(search_, 1);
    static constexpr models::AlarmPriority kPriorities[] = {
        models::AlarmPriority::Critical, models::AlarmPriority::High, models::AlarmPriority::Medium,
        models::AlarmPriority::Low};
    for (auto p : kPriorities) {
        auto* b = new QToolButton(row);
        QIcon icon;
        icon.addPixmap(priority_pixmap(p, true), QIcon::Normal, QIcon::On);
        icon.addPixmap(priority_pixmap(p, false), QIcon::Normal, QIcon::Off);
        b->setIcon(icon);
        b->setText(priority_text(p));
        b->setToolButtonStyle(Qt::ToolButtonTextBesideIcon);
        b->setCheckable(true);
        b->setChecked(true);
        b->setToolTip(tr("List %1 alarms").arg(priority_text(p)));
        const int rank = priority_rank(p);
        connect(b, &QToolButton::toggled, this,
                [this, rank](bool on) { filter_.set_priority_shown(rank, on); });
        h->addWidget(b);
        priority_buttons_.push_back(b);
    }
    state_box_ = new QComboBox(row);
    for (int g = 0; g < AlarmFilter::kStateGroups; ++g)
        state_box_->addItem(AlarmFilter::group_name(static_cast<AlarmFilter::StateGroup>(g)));
    connect(state_box_, &QComboBox::currentIndexChanged, this,
            [this](int g) { filter_.set_state_group(static_cast<AlarmFilter::StateGroup>(g)); });
    h->addWidget(state_box_);
    return row;
}

QWidget* AlarmList::build_actions() {
    auto* row = new QWidget(this);
    auto* h = new QHBoxLayout(row);
    h->setContentsMargins(0, 0, 0, 0);
    ack_ = button(tr("Ack (A)"), tr("Acknowledge the selected alarms"), row);
    ack_listed_ =
        button(tr("Ack all listed (Shift+A)"), tr("Acknowledge every alarm the list shows"), row);
    shelve_ = button(tr("Shelve... (S)"),
                     tr("Shelve the selected alarms, with a reason, for a time or one-shot"), row);
    unshelve_ =
        button(tr("Unshelve"), tr("Return the selected shelved alarms to the operator"), row);
    remove_ = button(tr("Out of service..."),
                     tr("Remove the selected alarms from service, with a reason"), row);
    return_ = button(tr("Return to service"), tr("Return the selected alarms to service"), row);
    connect(ack_, &QPushButton::clicked, this, &AlarmList::acknowledge_selected);
    connect(ack_listed_, &QPushButton::clicked, this, &AlarmList::acknowledge_listed);
    connect(shelve_, &QPushButton::clicked, this, &AlarmList::begin_shelve);
    connect(unshelve_, &QPushButton::clicked, this, &AlarmList::unshelve_selected);
    connect(remove_, &QPushButton::clicked, this, &AlarmList::begin_remove_from_service);
    connect(return_, &QPushButton::clicked, this, &AlarmList::return_selected_to_service);
    for (auto* b : {ack_, ack_listed_, shelve_, unshelve_, remove_, return_}) h->addWidget(b);
    h->addStretch(1);
    return row;
}

QWidget* AlarmList::build_form() {
    form_ = new QWidget(this);
    form_->setObjectName(QStringLiteral("AlarmListForm"));
    auto* h = new QHBoxLayout(form_);
    h->setContentsMargins(0, 0, 0, 0);
    form_title_ = new QLabel(form_);
    reason_ = new QLineEdit(form_);
    reason_->setPlaceholderText(tr("Reason (required)"));
    duration_label_ = new QLabel(tr("for"), form_);
    duration_ = new QComboBox(form_);
    duration_->setEditable(true);  // any duration: "30min", "2h", "90s"
    duration_->addItems({kOneShot, QStringLiteral("15min"), QStringLiteral("1h"),
                         QStringLiteral("4h"), QStringLiteral("8h")});
    duration_->setCurrentIndex(2);
    duration_->setMinimumContentsLength(12);
    confirm_ = button(tr("Shelve"), {}, form_);
    cancel_ = button(tr("Cancel"), {}, form_);
    connect(confirm_, &QPushButton::clicked, this, &AlarmList::confirm_form);
    connect(cancel_, &QPushButton::clicked, this, &AlarmList::cancel_form);
    connect(reason_, &QLineEdit::returnPressed, this, &AlarmList::confirm_form);
    connect(key_action(form_, tr("Cancel"), Qt::Key_Escape, Qt::WidgetWithChildrenShortcut),
            &QAction::triggered, this, &AlarmList::cancel_form);
    h->addWidget(form_title_);
    h->addWidget(reason_, 1);
    h->addWidget(duration_label_);
    h->addWidget(duration_);
    h->addWidget(confirm_);
    h->addWidget(cancel_);
    form_->hide();
    return form_;
}

void AlarmList::refresh() {
    table_.refresh();
    update_actions();
    update_status();
}

std::vector<std::uint32_t> AlarmList::selected_rules() const {
    std::vector<std::uint32_t> rules;
    for (const QModelIndex& i : view_->selectionModel()->selectedRows())
        rules.push_back(filter_.rule_at(i.row()));
    std::sort(rules.begin(), rules.end(), [this](std::uint32_t a, std::uint32_t b) {
        return filter_.mapFromSource(table_.index(static_cast<int>(a), 0)).row() <
               filter_.mapFromSource(table_.index(static_cast<int>(b), 0)).row();
    });
    return rules;
}

std::vector<std::uint32_t> AlarmList::listed_rules() const {
    std::vector<std::uint32_t> rules;
    for (int row = 0; row < filter_.rowCount(); ++row) rules.push_back(filter_.rule_at(row));
    return rules;
}

void AlarmList::select_rule(std::uint32_t rule) {
    const QModelIndex i = filter_.mapFromSource(table_.index(static_cast<int>(rule), 0));
    if (!i.isValid()) return;
    view_->selectionModel()->select(
        i, QItemSelectionModel::ClearAndSelect | QItemSelectionModel::Rows);
    view_->selectionModel()->setCurrentIndex(i, QItemSelectionModel::NoUpdate);
}

void AlarmList::report(const QStringList& problems) {
    message_->setText(problems.isEmpty() ? QString()
                                         : QStringLiteral("\u2716 ") + problems.join("; "));
    message_->setVisible(!problems.isEmpty());
}

void AlarmList::acknowledge_selected() {
    QStringList problems;
    for (auto r : selected_rules())
        if (const QString why = feed_.acknowledge(r); !why.isEmpty()) problems << why;
    if (selected_rules().empty()) problems << tr("select the alarms to acknowledge");
    report(problems);
    refresh();
}

void AlarmList::acknowledge_listed() {
    // Only those that need it: "Ack all" on a list with acknowledged alarms is not an error.
    for (auto r : listed_rules())
        if (needs_acknowledgement(feed_.snapshot().alarms[r].state)) feed_.acknowledge(r);
    report({});
    refresh();
}

void AlarmList::unshelve_selected() {
    QStringList problems;
    for (auto r : selected_rules())
        if (const QString why = feed_.unshelve(r); !why.isEmpty()) problems << why;
    report(problems);
    refresh();
}

void AlarmList::return_selected_to_service() {
    QStringList problems;
    for (auto r : selected_rules())
        if (const QString why = feed_.return_to_service(r); !why.isEmpty()) problems << why;
    report(problems);
    refresh();
}

void AlarmList::begin_shelve() {
    open_form(FormMode::Shelve);
}
void AlarmList::begin_remove_from_service() {
    open_form(FormMode::RemoveFromService);
}

void AlarmList::open_form(FormMode mode) {
    form_rules_ = selected_rules();
    if (form_rules_.empty()) {
        report({mode == FormMode::Shelve ? tr("select the alarms to shelve")
                                         : tr("select the alarms to remove from service")});
        return;
    }
    form_mode_ = mode;
    QStringList names;
    for (auto r : form_rules_) names << QString::fromStdString(feed_.rules()[r].name);
    form_title_->setText(
        (mode == FormMode::Shelve ? tr("Shelve %1:") : tr("Remove %1 from service:"))
            .arg(names.join(", ")));
    duration_label_->setVisible(mode == FormMode::Shelve);
    duration_->setVisible(mode == FormMode::Shelve);
    confirm_->setText(mode == FormMode::Shelve ? tr("Shelve") : tr("Remove from service"));
    reason_->clear();
    report({});
    form_->show();
    reason_->setFocus();
}

void AlarmList::confirm_form() {
    if (!form_->isVisible()) return;
    QStringList problems;
    if (reason_->text().trimmed().isEmpty()) {
        report({form_mode_ == FormMode::Shelve
                    ? tr("give a reason: a shelved alarm is recorded with why")
                    : tr("give a reason: a removal from service is recorded with why")});
        reason_->setFocus();
        return;
    }
    std::optional<std::int64_t> duration;
    if (form_mode_ == FormMode::Shelve && duration_->currentText() != kOneShot) {
        duration = runtime::parse_duration(duration_->currentText().trimmed().toStdString());
        if (!duration || *duration <= 0) {
            report({tr("'%1' is not a duration (write 15min, 1h, 90s) or pick one-shot")
                        .arg(duration_->currentText())});
            return;
        }
    }
    for (auto r : form_rules_) {
        const QString why = form_mode_ == FormMode::Shelve
                                ? feed_.shelve(r, duration, reason_->text())
                                : feed_.remove_from_service(r, reason_->text());
        if (!why.isEmpty()) problems << why;
    }
    report(problems);
    form_->hide();
    view_->setFocus();
    refresh();
}

void AlarmList::cancel_form() {
    form_->hide();
    form_rules_.clear();
    report({});
    view_->setFocus();
}

void AlarmList::update_actions() {
    bool ack = false, shelve = false, unshelve = false, remove = false, give_back = false;
    const auto& views = feed_.snapshot().alarms;
    for (auto r : selected_rules()) {
        const auto& v = views[r];
        ack |= needs_acknowledgement(v.state) && feed_.pending(r).isEmpty();
        shelve |= !v.out_of_service;
        unshelve |= v.shelve != alarms::ShelveKind::None;
        remove |= !v.out_of_service;
        give_back |= v.out_of_service;
    }
    bool any_listed_unack = false;
    for (int row = 0; row < filter_.rowCount() && !any_listed_unack; ++row)
        any_listed_unack = needs_acknowledgement(views[filter_.rule_at(row)].state);
    ack_->setEnabled(ack);
    ack_listed_->setEnabled(any_listed_unack);
    shelve_->setEnabled(shelve);
    unshelve_->setEnabled(unshelve);
    remove_->setEnabled(remove);
    return_->setEnabled(give_back);
}

void AlarmList::update_status() {
    const auto& s = feed_.snapshot();
    std::uint32_t hidden = 0;
    for (const auto& v : s.alarms) hidden += hidden_state(v.state) ? 1 : 0;
    status_->setText(tr("%1 of %2 alarms listed, %3 shelved, suppressed or out of service")
                         .arg(filter_.rowCount())
                         .arg(feed_.rules().size())
                         .arg(hidden));
    QString rejected;
    if (s.commands_rejected > 0)
        rejected = tr("\u2716 The alarm engine refused %1 command(s); the last: %2")
                       .arg(s.commands_rejected)
                       .arg(QString::fromStdString(s.last_rejection));
    if (s.shelving_write_errors > 0)
        rejected += (rejected.isEmpty() ? "" : "\n") +
                    tr("\u26A0 Shelving not saved (%1 time(s)): %2")
                        .arg(s.shelving_write_errors)
                        .arg(QString::fromStdString(s.last_shelving_error));
    rejection_->setText(rejected);
    rejection_->setVisible(!rejected.isEmpty());
}

}  // namespace fovea::runtime::app::gui
