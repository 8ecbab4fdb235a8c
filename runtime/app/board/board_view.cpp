#include "runtime/app/board/board_view.h"

#include <algorithm>
#include <cmath>

#include <QContextMenuEvent>
#include <QDragEnterEvent>
#include <QDropEvent>
#include <QKeyEvent>
#include <QMimeData>
#include <QMouseEvent>
#include <QPainter>
#include <QWheelEvent>

#include "instruments/sdof/board_blur.h"
#include "runtime/app/board/anchor_handles.h"
#include "runtime/app/board/blur_worker.h"
#include "runtime/app/board/drop_point.h"
#include "runtime/app/board/signal_drag.h"
#include "runtime/project.h"

namespace fovea::runtime::app::board {

namespace {

glm::vec2 to_vec(QSizeF s) {
    return {static_cast<float>(s.width()), static_cast<float>(s.height())};
}

constexpr float kOrbitDegPerPixel = 0.3f;
constexpr float kOrbitStepDeg = 5.0f;
constexpr float kZoomStep = 0.9f;
constexpr float kPanStepPx = 40.0f;  // arrow keys on a 2D board

}  // namespace

BoardView::BoardView(runtime::SessionView& session, BoardContent content, QWidget* parent)
    : QWidget(parent),
      session_(&session),
      content_(std::move(content)),
      inputs_(content_),
      screen_doi_(screen_doi_for(session, content_)),
      layout_(session.project().layout),
      blur_settings_(session.project().sdof),
      planar_(content_.planar) {
    setMouseTracking(true);
    setFocusPolicy(Qt::StrongFocus);
    setAttribute(Qt::WA_OpaquePaintEvent);
    setAcceptDrops(true);  // signals from the signal browser, in edit mode
    setMinimumSize(320, 240);
    const std::size_t n = content_.groups.size();
    for (const auto& g : content_.groups)
        groups_.push_back({g.name, 0.0f, g.level_sizes, g.anchor});
    pinned_groups_.assign(n, 0);
    shown_level_.assign(n, -1);
    transitions_.assign(n, {});
    transition_start_ms_.assign(n, 0);
    clock_.start();
    reset_camera();
}

BoardView::~BoardView() = default;  // the blur worker finishes a frame in flight, then stops

void BoardView::set_blur_calibration(const instruments::sdof::Calibration& calibration) {
    blur_calibration_ = calibration;
    blur_calibration_sent_ = false;
    if (still_blur_) still_blur_->set_calibration(calibration);
}

void BoardView::set_context_blur(bool on) {
    blur_settings_.board = on;
    blur_settings_sent_ = false;
    if (still_blur_) still_blur_->set_settings(blur_settings_);
    ++blur_epoch_;  // a frame composited before this is not shown
    blurred_frame_ = QImage();
    update();
}

void BoardView::reset_camera() {
    models::scene::Bounds bounds = content_.mesh.bounds();
    for (const auto& g : content_.groups)
        if (g.anchor) bounds.add(*g.anchor);
    if (const auto& backdrop = content_.backdrop) {  // framed on the whole picture
        bounds.add({0.0f, 0.0f, 0.0f});
        bounds.add({static_cast<float>(backdrop->size.width()),
                    static_cast<float>(backdrop->size.height()), 0.0f});
    }
    const float aspect =
        height() > 0 ? static_cast<float>(width()) / static_cast<float>(height()) : 16.0f / 9.0f;
    camera_ = planar_ ? models::scene::plan_camera(bounds, aspect)
                      : models::scene::opening_camera(content_.camera, bounds, aspect);
}

void BoardView::set_pinned_signals(const std::set<models::SignalId>& pinned) {
    pinned_signals_.assign(pinned.begin(), pinned.end());
    for (std::size_t g = 0; g < content_.groups.size(); ++g)
        pinned_groups_[g] = runtime::doi::shows_pinned(content_.groups[g].signals, pinned_signals_);
}

void BoardView::set_brushed_signals(std::vector<models::SignalId> signals, float weight) {
    weight = std::clamp(weight, 0.0f, 1.0f);
    if (signals == brushed_signals_ && weight == brush_weight_) return;
    brushed_signals_ = std::move(signals);
    brush_weight_ = weight;
    // Posted at once rather than at the next tick: a seek's rush, which may start in the
    // same event, then steps the DOI stage with the brush as it is at the seek's target
    // (a paused replay's stage takes no other step).
    session_->set_focus(
        std::make_shared<const runtime::doi::FocusInput>(focus_input(to_vec(size()))));
}

std::optional<layouts::FocusArea> BoardView::lens() const {
    if (!pointer_) return std::nullopt;
    return runtime::doi::magic_lens(
        {static_cast<float>(pointer_->x()), static_cast<float>(pointer_->y())},
        session_->project().doi);
}

runtime::doi::FocusInput BoardView::focus_input(glm::vec2 screen) const {
    runtime::doi::FocusInput focus;
    focus.viewport_width = screen.x;
    focus.viewport_height = screen.y;
    focus.pointer_inside = pointer_.has_value();
    if (pointer_) {
        focus.pointer_x = static_cast<float>(pointer_->x());
        focus.pointer_y = static_cast<float>(pointer_->y());
    }
    // By the stage's group index: a view shows some of the project's groups, the others
    // are on no screen.
    std::size_t stage_count = std::max(content_.project_groups, content_.groups.size());
    for (const auto& g : content_.groups) stage_count = std::max(stage_count, g.project_group + 1);
    focus.groups.resize(stage_count);
    const auto& placed = layout_.frame().instruments;
    for (std::size_t g = 0; g < placed.size() && g < content_.groups.size(); ++g) {
        const auto& r = placed[g].rect;
        focus.groups[content_.groups[g].project_group] = {r.x, r.y, r.w, r.h, true};
    }
    focus.pinned = pinned_signals_;
    if (brush_weight_ > 0.0f && !brushed_signals_.empty()) {
        // The operator's pins weigh 1, the brushed signals what the brush says now.
        focus.pin_weights.assign(focus.pinned.size(), 1.0f);
        focus.pinned.insert(focus.pinned.end(), brushed_signals_.begin(), brushed_signals_.end());
        focus.pin_weights.resize(focus.pinned.size(), brush_weight_);
    }
    return focus;
}

void BoardView::update_transitions() {
    const qint64 now = clock_.elapsed();
    const auto& placed = layout_.frame().instruments;
    for (std::size_t g = 0; g < placed.size() && g < shown_level_.size(); ++g) {
        if (placed[g].level != shown_level_[g]) {
            transitions_[g] = {shown_level_[g], 0.0};
            transition_start_ms_[g] = now;
            shown_level_[g] = placed[g].level;
        }
        if (transitions_[g].from >= 0)
            transitions_[g].t =
                std::min(1.0, static_cast<double>(now - transition_start_ms_[g]) / kTransitionMs);
    }
}

namespace {
// Exponential moving average, about 30 frames long.
void average(double& into, double sample) {
    into = into == 0.0 ? sample : into + (sample - into) / 30.0;
}
}  // namespace

void BoardView::set_session(runtime::SessionView& session) {
    session_ = &session;
    // The new session's DOI stage starts from the screen as it is (pins, pointer,
    // rectangles), not from nothing until the next tick.
    session_->set_focus(
        std::make_shared<const runtime::doi::FocusInput>(focus_input(to_vec(size()))));
}

void BoardView::advance(std::int64_t now_ns) {
    const glm::vec2 screen = to_vec(size());
    const auto alarms = session_->alarm_snapshot();
    // History for the levels shown last frame (and those transitions leave); a level the
    // layout picks now that draws more is read again below, before anything paints.
    const auto window = [this](std::size_t g) {
        return history_drawn(
            content_.groups[g], g < shown_level_.size() ? shown_level_[g] : -1,
            g < transitions_.size() && transitions_[g].t < 1.0 ? transitions_[g].from : -1);
    };
    history_windows_.resize(content_.groups.size());
    for (std::size_t g = 0; g < content_.groups.size(); ++g) history_windows_[g] = window(g);
    inputs_.gather(session_->model(), alarms.get(), session_->alarm_rules(), now_ns,
                   history_windows_);
    // The lens is measured against last frame's rectangles, so hovering raises interest
    // at once even when the data (and so the DOI stage) stands still.
    const auto stage = session_->doi_snapshot();
    screen_doi_.update(stage.get(), focus_input(screen));
    for (std::size_t g = 0; g < groups_.size(); ++g) {
        groups_[g].doi = screen_doi_.group(g);
        groups_[g].alarm_doi = screen_doi_.alarm(g);
    }
    layout_.update(groups_, camera_, screen);
    update_transitions();
    for (std::size_t g = 0; g < content_.groups.size(); ++g)
        inputs_.widen_history(session_->model(), g, window(g));
    session_->set_focus(std::make_shared<const runtime::doi::FocusInput>(focus_input(screen)));
}

void BoardView::tick(std::int64_t now_ns) {
    QElapsedTimer timer;
    timer.start();
    const qint64 now_ms = clock_.elapsed();
    if (last_tick_ms_ >= 0 && now_ms > last_tick_ms_)
        average(timing_.fps, 1000.0 / static_cast<double>(now_ms - last_tick_ms_));
    last_tick_ms_ = now_ms;
    advance(now_ns);
    if (blur_settings_.board) submit_blurred_frame();
    average(timing_.tick_ms, static_cast<double>(timer.nsecsElapsed()) * 1e-6);
    update();
}

BoardPaintInput BoardView::paint_input(instruments::sdof::BoardBlur* blur) {
    return {content_,     inputs_,        layout_.frame(), camera_,
            transitions_, pinned_groups_, lens(),          blur};
}

BlurWorker& BoardView::blur_worker() {
    if (!blur_worker_) {
        blur_worker_ = std::make_unique<BlurWorker>(blur_settings_, blur_calibration_);
        blur_settings_sent_ = true;
        blur_calibration_sent_ = true;
        connect(blur_worker_.get(), &BlurWorker::frame_ready, this, &BoardView::show_blurred_frame);
    }
    return *blur_worker_;
}

void BoardView::submit_blurred_frame() {
    BlurWorker& worker = blur_worker();
    // One frame waits already: painting another now would only replace it.
    if (worker.waiting()) return;
    BlurWorker::Job job;
    job.frame =
        prepare_blurred_frame(QSizeF(size()), devicePixelRatioF(), paint_input(), blur_settings_);
    if (!blur_settings_sent_) job.settings = blur_settings_;
    blur_settings_sent_ = true;
    if (!blur_calibration_sent_) job.calibration = blur_calibration_;
    blur_calibration_sent_ = true;
    job.activity_ns = activity_ns_;
    job.display_now_ns = clock_.nsecsElapsed();
    job.epoch = blur_epoch_;
    worker.submit(std::move(job));
}

void BoardView::show_blurred_frame(const QImage& frame, quint64 epoch, double composite_ms) {
    if (epoch != blur_epoch_ || !blur_settings_.board) return;
    blurred_frame_ = frame;
    average(timing_.composite_ms, composite_ms);
    update();
    Q_EMIT blurred_frame_shown();
}

std::uint64_t BoardView::frames_composited() const {
    return blur_worker_ ? blur_worker_->composited() : 0;
}

void BoardView::set_before_composite(std::function<void()> hook) {
    blur_worker().set_before_composite(std::move(hook));
}

void BoardView::paint_debug_overlay(QPainter& p) const {
    const QString latency = timing_.latency_ms < 0
                                ? QStringLiteral("n/a")
                                : QStringLiteral("%1 ms").arg(timing_.latency_ms, 0, 'f', 1);
    QString text = QStringLiteral("frame %1 ms (tick %2 + paint %3)  %4 fps  latency %5")
                       .arg(timing_.tick_ms + timing_.paint_ms, 0, 'f', 2)
                       .arg(timing_.tick_ms, 0, 'f', 2)
                       .arg(timing_.paint_ms, 0, 'f', 2)
                       .arg(timing_.fps, 0, 'f', 0)
                       .arg(latency);
    if (blur_settings_.board)  // on the worker, beside the frame
        text += QStringLiteral("  blur %1 ms").arg(timing_.composite_ms, 0, 'f', 2);
    const QRectF box(8, 8, p.fontMetrics().horizontalAdvance(text) + 16,
                     p.fontMetrics().height() + 8);
    p.setPen(Qt::NoPen);
    p.setBrush(QColor(0, 0, 0, 160));
    p.drawRect(box);
    p.setPen(QColor(0xd6, 0xd8, 0xdb));
    p.drawText(box, Qt::AlignCenter, text);
}

QImage BoardView::render_still(QSize size, qreal device_pixel_ratio, std::int64_t now_ns,
                               int max_frames) {
    resize(size);
    reset_camera();
    layout_.reset();
    for (int i = 0; i < max_frames; ++i) {
        advance(now_ns);
        if (layout_.frame().solve.stable) break;
    }
    for (auto& t : transitions_) t = {};  // a still shows every level settled
    if (blur_settings_.board && !still_blur_)
        still_blur_ =
            std::make_unique<instruments::sdof::BoardBlur>(blur_settings_, blur_calibration_);
    QImage image(size * device_pixel_ratio, QImage::Format_ARGB32_Premultiplied);
    image.setDevicePixelRatio(device_pixel_ratio);
    BoardPaintInput in = paint_input(still_blur_.get());
    in.lens.reset();  // a still shows no pointer
    paint_board(image, QSizeF(size), in);
    return image;
}

std::optional<std::size_t> BoardView::group_at(QPointF pos) const {
    const auto& placed = layout_.frame().instruments;
    std::optional<std::size_t> best;
    for (std::size_t g = 0; g < placed.size(); ++g) {
        const auto& r = placed[g].rect;
        if (!r.contains({static_cast<float>(pos.x()), static_cast<float>(pos.y())})) continue;
        if (!best || placed[g].doi >= placed[*best].doi) best = g;  // the one drawn on top
    }
    return best;
}

void BoardView::paintEvent(QPaintEvent*) {
    QElapsedTimer timer;
    timer.start();
    QPainter painter(this);
    // Blurred: the worker's last frame (tick() repaints every frame). Until the first
    // one arrives, and without blur, the board is drawn sharp.
    if (blur_settings_.board && !blurred_frame_.isNull())
        painter.drawImage(QPointF(0, 0), blurred_frame_);
    else
        paint_board(painter, QSizeF(size()), paint_input());
    if (edit_mode_) {
        paint_anchor_handles(painter, content_, camera_, to_vec(size()),
                             anchor_drag_ ? anchor_drag_->name : std::string());
        paint_selection(painter);
    }
    average(timing_.paint_ms, static_cast<double>(timer.nsecsElapsed()) * 1e-6);
    if (debug_overlay_) paint_debug_overlay(painter);
}

void BoardView::paint_selection(QPainter& painter) const {
    const auto& placed = layout_.frame().instruments;
    if (!selected_ || *selected_ >= placed.size()) return;
    const auto& r = placed[*selected_].rect;
    painter.save();
    painter.setPen(QPen(QColor(0x2f, 0x7f, 0xd8), 2.0, Qt::DashLine));
    painter.setBrush(Qt::NoBrush);
    painter.drawRect(QRectF(r.x - 3.0, r.y - 3.0, r.w + 6.0, r.h + 6.0));
    painter.restore();
}

void BoardView::set_edit_mode(bool on) {
    edit_mode_ = on;
    anchor_drag_.reset();
    group_drag_.reset();
    if (!on) selected_.reset();
    update();
}

void BoardView::mousePressEvent(QMouseEvent* event) {
    note_activity();
    if (event->button() != Qt::LeftButton) return;
    drag_from_ = event->position();
    dragged_ = false;
    if (!edit_mode_) return;
    if (auto name = anchor_at(content_, camera_, to_vec(size()), event->position())) {
        for (const auto& g : content_.groups)
            if (g.anchor_name == *name && g.anchor)
                anchor_drag_ = AnchorDrag{*name, *g.anchor, *g.anchor};
    }
    if (auto g = group_at(event->position()); g && !anchor_drag_)
        group_drag_ = content_.groups[*g].name;
}

void BoardView::mouseMoveEvent(QMouseEvent* event) {
    note_activity();
    pointer_ = event->position();
    if (anchor_drag_ && (event->buttons() & Qt::LeftButton)) {
        const glm::vec2 at(static_cast<float>(event->position().x()),
                           static_cast<float>(event->position().y()));
        // Re-picked on the model's surface under the pointer (drop_point.h); off the
        // model, in the plane through the anchor facing the camera.
        glm::vec3 moved =
            models::scene::Projector(camera_, to_vec(size())).at_pixel(at, anchor_drag_->from);
        if (planar_)
            moved.z = 0.0f;  // a 2D board's anchors stay in its plane
        else if (const auto on_model = drop_point(content_, camera_, to_vec(size()), at))
            moved = *on_model;
        anchor_drag_->at = moved;
        dragged_ = true;
        move_anchor(anchor_drag_->name, moved);
        return;
    }
    if (group_drag_ && drag_from_ && (event->buttons() & Qt::LeftButton)) {
        const QPointF d = event->position() - *drag_from_;
        if (dragged_ || std::hypot(d.x(), d.y()) > 3.0) {
            dragged_ = true;  // the instrument is carried, the view stays
            setCursor(Qt::DragMoveCursor);
        }
        return;
    }
    if (drag_from_ && (event->buttons() & Qt::LeftButton)) {
        const QPointF d = event->position() - *drag_from_;
        if (dragged_ || std::hypot(d.x(), d.y()) > 3.0) {
            dragged_ = true;
            if (planar_)
                camera_.pan({static_cast<float>(d.x()), static_cast<float>(d.y())}, to_vec(size()));
            else
                camera_.orbit(static_cast<float>(-d.x()) * kOrbitDegPerPixel,
                              static_cast<float>(d.y()) * kOrbitDegPerPixel);
            drag_from_ = event->position();
        }
    }
}

void BoardView::mouseReleaseEvent(QMouseEvent* event) {
    if (event->button() != Qt::LeftButton) return;
    if (anchor_drag_) {
        const AnchorDrag drag = *anchor_drag_;
        anchor_drag_.reset();
        drag_from_.reset();
        dragged_ = false;
        if (drag.at != drag.from) {
            Q_EMIT anchor_dragged(QString::fromStdString(drag.name),
                                  QVector3D(drag.from.x, drag.from.y, drag.from.z),
                                  QVector3D(drag.at.x, drag.at.y, drag.at.z));
            update();
            return;
        }
        // A ring clicked and not moved is a click on what is there (an instrument drawn
        // over its own anchor).
    }
    if (group_drag_) {
        const std::string dragged = *group_drag_;
        group_drag_.reset();
        unsetCursor();
        const auto target = group_at(event->position());
        if (dragged_ && target && content_.groups[*target].name != dragged) {
            drag_from_.reset();
            dragged_ = false;
            Q_EMIT merge_requested(QString::fromStdString(dragged),
                                   QString::fromStdString(content_.groups[*target].name));
            return;
        }
    }
    if (!dragged_) {
        if (auto g = group_at(event->position())) {
            if (edit_mode_) {
                selected_ = *g;
                update();
                Q_EMIT group_selected(QString::fromStdString(content_.groups[*g].name));
            } else {
                Q_EMIT pin_requested(*g, !pinned_groups_[*g]);
            }
        }
    }
    drag_from_.reset();
    dragged_ = false;
}

void BoardView::contextMenuEvent(QContextMenuEvent* event) {
    if (!edit_mode_) return;
    if (auto g = group_at(event->pos()))
        Q_EMIT group_menu_requested(QString::fromStdString(content_.groups[*g].name),
                                    event->globalPos());
}

void BoardView::dragEnterEvent(QDragEnterEvent* event) {
    if (edit_mode_ && event->mimeData()->hasFormat(kSignalsMimeType)) event->acceptProposedAction();
}

void BoardView::dragMoveEvent(QDragMoveEvent* event) {
    if (edit_mode_ && event->mimeData()->hasFormat(kSignalsMimeType)) event->acceptProposedAction();
}

void BoardView::dropEvent(QDropEvent* event) {
    const QStringList names = dragged_signals(*event->mimeData());
    if (!edit_mode_ || names.isEmpty()) return;
    const glm::vec2 at(static_cast<float>(event->position().x()),
                       static_cast<float>(event->position().y()));
    const auto point = drop_point(content_, camera_, to_vec(size()), at);
    event->acceptProposedAction();
    if (!point) {
        Q_EMIT drop_refused(planar_ ? tr("Drop the signals on the backdrop: nothing was added")
                                    : tr("Drop the signals on the model (nothing of it is under "
                                         "the pointer): nothing was added"));
        return;
    }
    Q_EMIT signals_dropped(names, QVector3D(point->x, point->y, point->z));
}

bool BoardView::pan_key(int key) {
    glm::vec2 step(0.0f);
    if (key == Qt::Key_Left) step.x = kPanStepPx;
    if (key == Qt::Key_Right) step.x = -kPanStepPx;
    if (key == Qt::Key_Up) step.y = kPanStepPx;
    if (key == Qt::Key_Down) step.y = -kPanStepPx;
    if (step == glm::vec2(0.0f)) return false;
    camera_.pan(step, to_vec(size()));
    return true;
}

void BoardView::wheelEvent(QWheelEvent* event) {
    note_activity();
    const double steps = event->angleDelta().y() / 120.0;
    camera_.zoom(static_cast<float>(std::pow(kZoomStep, steps)));
}

void BoardView::keyPressEvent(QKeyEvent* event) {
    note_activity();
    if (planar_ && pan_key(event->key())) return;
    if (edit_mode_ && selected_ && event->key() == Qt::Key_Delete) {
        Q_EMIT delete_requested(QString::fromStdString(content_.groups[*selected_].name));
        return;
    }
    switch (event->key()) {
        case Qt::Key_Left:
            camera_.orbit(kOrbitStepDeg, 0);
            break;
        case Qt::Key_Right:
            camera_.orbit(-kOrbitStepDeg, 0);
            break;
        case Qt::Key_Up:
            camera_.orbit(0, kOrbitStepDeg);
            break;
        case Qt::Key_Down:
            camera_.orbit(0, -kOrbitStepDeg);
            break;
        case Qt::Key_Plus:
        case Qt::Key_Equal:
            camera_.zoom(kZoomStep);
            break;
        case Qt::Key_Minus:
            camera_.zoom(1.0f / kZoomStep);
            break;
        case Qt::Key_Home:
            reset_camera();
            break;
        case Qt::Key_P:
            if (planar_) break;  // a 2D board is seen straight on
            camera_.projection = camera_.projection == models::scene::Projection::Perspective
                                     ? models::scene::Projection::Orthographic
                                     : models::scene::Projection::Perspective;
            break;
        default:
            QWidget::keyPressEvent(event);
            return;
    }
}

void BoardView::leaveEvent(QEvent*) {
    pointer_.reset();
}

}  // namespace fovea::runtime::app::board
