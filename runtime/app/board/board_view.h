#pragma once
// The board: the 3D model with its instruments placed by the focus+context layout.
// Each display tick gathers the newest values from the session's view, takes the
// degree of interest from ScreenDoi (the DOI stage's, raised at once by the pointer's
// magic lens and the pins, so hovering works even while a replay is paused), posts the
// screen state (pointer, rectangles, pins) back to the DOI stage as a command, lets
// BoardLayout choose levels and positions, starts level transitions (300 ms), and
// schedules a repaint. With the context blurred, tick() also paints the instrument
// layers and hands them to the blur worker (blur_worker.h); paintEvent only draws the
// last frame the worker finished (or, without blur, the board itself), never a blur.
// Interaction: drag to orbit, wheel or +/- to zoom, arrow keys to orbit, P to switch
// perspective/orthographic, Home to reset the view, click an instrument to pin it. A 2D
// board (runtime::planar_board: a backdrop, or anchors written [x, y]) is seen straight
// on (models::scene::plan_camera), framed on its anchors and its backdrop: drag and the
// arrow keys pan it instead of orbiting, and P does nothing. In edit mode
// (set_edit_mode) every anchor in use shows a handle; dragging one moves the anchor onto
// the model's surface under the pointer (drop_point.h), off the model in the plane
// through it facing the camera (on a 2D board: in the board's plane), and
// reports the move as anchor_dragged() for the window's undo stack; clicking an
// instrument selects its group (outlined) for the inspector instead of pinning it, and
// Delete asks to delete the selected group (delete_requested()); an instrument dragged
// (not its anchor's ring) onto another asks to merge the two (merge_requested()), and
// signals dragged from the signal browser and dropped on the model or backdrop ask for a
// new group there (signals_dropped()).
// Thread contract: GUI thread only.

#include <QElapsedTimer>
#include <QImage>
#include <QString>
#include <QStringList>
#include <QVector3D>
#include <QWidget>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <set>
#include <vector>

#include "instruments/sdof/blur_function.h"
#include "instruments/sdof/settings.h"
#include "layouts/board_layout.h"
#include "layouts/focus.h"
#include "models/scene/camera.h"
#include "runtime/app/board/board_content.h"
#include "runtime/app/board/board_inputs.h"
#include "runtime/app/board/board_painter.h"
#include "runtime/doi/screen_doi.h"
#include "runtime/doi/snapshot.h"
#include "runtime/session_view.h"

namespace fovea::runtime::app::board {

class BlurWorker;

class BoardView final : public QWidget {
    Q_OBJECT
  public:
    static constexpr int kTransitionMs = 300;

    // `content` is built from the session's project and registry.
    BoardView(runtime::SessionView& session, BoardContent content, QWidget* parent = nullptr);
    ~BoardView() override;

    // Reads and commands `session` from the next tick on: another session of the same
    // project (a replay's seek back), so content, camera, layout and pins stay.
    void set_session(runtime::SessionView& session);

    // The display tick: inputs at data time `now_ns`, interest, layout, transitions.
    void tick(std::int64_t now_ns);
    // Lays out from scratch at `size` until the solver is stable (or `max_frames`
    // frames), then paints into an image: the headless render, same code as the window.
    QImage render_still(QSize size, qreal device_pixel_ratio, std::int64_t now_ns,
                        int max_frames = 60);

    void set_pinned_signals(const std::set<models::SignalId>& pinned);
    // The explore brush's signals, pinned with `weight` (the brush's DOI at the replay
    // cursor; 0 or none: no interest) beside the operator's pins, without a pin mark.
    void set_brushed_signals(std::vector<models::SignalId> signals, float weight);
    models::scene::OrbitCamera& camera() { return camera_; }
    void reset_camera();
    const layouts::BoardFrame& frame() const { return layout_.frame(); }
    const BoardContent& content() const { return content_; }
    // The groups as the layout saw them in the last tick (names, DOI, sizes, anchors).
    std::span<const layouts::BoardGroup> layout_groups() const { return groups_; }
    float group_doi(std::size_t group) const { return screen_doi_.group(group); }
    bool group_pinned(std::size_t group) const {
        return group < pinned_groups_.size() && pinned_groups_[group];
    }
    // Frame time and latency, as the debug overlay (F12) shows them: moving averages
    // of tick() and paint in ms, frames per second, and the latency from a sample's
    // data time to its paint (set by the window, which knows the sources' clocks).
    struct Timing {
        double tick_ms = 0.0;
        double paint_ms = 0.0;
        double composite_ms = 0.0;  // the blur worker's, per frame (context blur on)
        double fps = 0.0;
        double latency_ms = -1.0;  // < 0: unknown (full-speed replay)
    };
    const Timing& timing() const { return timing_; }
    void set_latency_ms(double ms) { timing_.latency_ms = ms; }
    void set_debug_overlay(bool on) { debug_overlay_ = on; }
    bool debug_overlay() const { return debug_overlay_; }

    // Semantic depth of field on the board: context instruments blurred by their DOI
    // (the project's [sdof] board key sets the default).
    void set_context_blur(bool on);
    bool context_blur() const { return blur_settings_.board; }
    // The display's blur calibration (the user's settings, as the signal overview's):
    // the blur steps it asks for (instruments/sdof/blur_function.h, thesis 6.5.1).
    void set_blur_calibration(const instruments::sdof::Calibration& calibration);
    // The last frame the blur worker finished (null while none, or with the blur off),
    // and the worker's count of composited frames (0 before the blur was first on).
    const QImage& blurred_frame() const { return blurred_frame_; }
    std::uint64_t frames_composited() const;
    // Tests: runs on the blur worker just before each composite (starts the worker).
    void set_before_composite(std::function<void()> hook);

    // The group whose instrument is under `pos` (topmost), if any.
    std::optional<std::size_t> group_at(QPointF pos) const;

    // Edit mode: anchor handles, and a drag on one moves its anchor instead of the view.
    void set_edit_mode(bool on);
    bool edit_mode() const { return edit_mode_; }
    // Places every group at anchor `name` at `position` (model coordinates; an edit or
    // its undo).
    void move_anchor(const std::string& name, glm::vec3 position);
    // The board's group named `group.name` replaced (an edit of its keys, its undo or
    // redo) and laid out again at once; a group this board does not show: nothing. It
    // keeps its DOI stage index.
    void replace_group(GroupContent group);
    // Groups added and removed while the session runs on (edit mode): the board's
    // per-group state follows its groups, keyed by name, and is laid out again at once.
    // An added group is shown at position `at` of content().groups (clamped); it reads
    // the session's signals as they are, and its DOI is the stage's at
    // `group.project_group` (its index in the edited project, which the session's DOI
    // stage follows: SessionView::set_groups). A group of a name already shown: nothing.
    void add_group(GroupContent group, std::size_t at);
    // After an edit changed the project's groups: each group of the board takes its
    // index in `groups` (the edited project's, as posted to the DOI stage) as its DOI
    // stage index.
    void follow_stage_groups(const std::vector<models::display::GroupConfig>& groups);
    // The group named `name` taken off the board; none of that name: nothing.
    void remove_group(const std::string& name);
    // The group selected in edit mode (an index into content().groups), if any.
    std::optional<std::size_t> selected_group() const { return selected_; }

  Q_SIGNALS:
    // The operator clicked an instrument: pin (or unpin) the group's signals.
    void pin_requested(std::size_t group, bool pin);
    // The blur worker's frame reached the board (it repaints with it).
    void blurred_frame_shown();
    // Edit mode: the operator dragged anchor `name` from `from` to `to` (already shown).
    void anchor_dragged(const QString& name, const QVector3D& from, const QVector3D& to);
    // Edit mode: the operator clicked the instrument of the group named `group`.
    void group_selected(const QString& group);
    // Edit mode: a context menu asked for on the instrument of the group named `group`,
    // at `global` (screen coordinates).
    void group_menu_requested(const QString& group, const QPoint& global);
    // Edit mode: Delete pressed with the group named `group` selected.
    void delete_requested(const QString& group);
    // Edit mode: the instrument of group `dragged` dragged onto the instrument of group
    // `target` (merge them).
    void merge_requested(const QString& dragged, const QString& target);
    // Edit mode: signals dragged from the signal browser dropped at `at` (model or
    // backdrop coordinates, drop_point.h), or dropped where there is nothing of the model
    // or backdrop (`message` says so; nothing is to change).
    void signals_dropped(const QStringList& signal_names, const QVector3D& at);
    void drop_refused(const QString& message);

  protected:
    void paintEvent(QPaintEvent* event) override;
    void mousePressEvent(QMouseEvent* event) override;
    void mouseMoveEvent(QMouseEvent* event) override;
    void mouseReleaseEvent(QMouseEvent* event) override;
    void wheelEvent(QWheelEvent* event) override;
    void keyPressEvent(QKeyEvent* event) override;
    void leaveEvent(QEvent* event) override;
    void contextMenuEvent(QContextMenuEvent* event) override;
    void dragEnterEvent(QDragEnterEvent* event) override;
    void dragMoveEvent(QDragMoveEvent* event) override;
    void dropEvent(QDropEvent* event) override;

  private:
    // The screen DOI of `content`'s groups, each with its DOI stage index.
    static doi::ScreenDoi screen_doi_for(const runtime::SessionView& session,
                                         const BoardContent& content);
    // After groups were added or removed: the DOI, the layout's view of the groups, pins,
    // levels and transitions sized to content_.groups again, then one frame laid out.
    void groups_changed();
    // One frame's inputs, interest, layout and transitions (tick() without the blur).
    void advance(std::int64_t now_ns);
    // Pointer, pins and where each group is now: what the DOI takes from the screen.
    doi::FocusInput focus_input(glm::vec2 screen) const;
    void update_transitions();
    // Arrow keys on a 2D board move it (false: not an arrow key).
    bool pan_key(int key);
    std::optional<layouts::FocusArea> lens() const;  // the pointer's, when it is over the board
    BoardPaintInput paint_input(instruments::sdof::BoardBlur* blur = nullptr);
    BlurWorker& blur_worker();
    void submit_blurred_frame();
    void show_blurred_frame(const QImage& frame, quint64 epoch, double composite_ms);
    void paint_debug_overlay(QPainter& painter) const;
    void paint_selection(QPainter& painter) const;  // edit mode: the selected group outlined
    // The operator touched the board: auto focus (all sharp when idle) waits again.
    void note_activity() { activity_ns_ = clock_.nsecsElapsed(); }

    runtime::SessionView* session_;
    BoardContent content_;
    BoardInputs inputs_;
    doi::ScreenDoi screen_doi_;
    models::scene::OrbitCamera camera_;
    layouts::BoardLayout layout_;
    std::vector<layouts::BoardGroup> groups_;
    std::vector<char> pinned_groups_;
    std::vector<models::SignalId> pinned_signals_;  // sorted
    std::vector<models::SignalId> brushed_signals_;
    float brush_weight_ = 0.0f;
    std::vector<int> shown_level_;
    std::vector<LevelTransition> transitions_;
    std::vector<qint64> transition_start_ms_;
    std::vector<std::int64_t> history_windows_;  // per group: what this frame's levels draw
    QElapsedTimer clock_;  // presentation time for animations only, never data time

    // Semantic depth of field: the settings as the operator set them; a BoardBlur for
    // still renders (made by the first blurred render_still()) and the worker for the
    // window's frames (started on the first blurred tick). Frames carry an epoch, so one
    // begun before the blur was switched is never shown after.
    models::display::SdofSettings blur_settings_;
    bool blur_settings_sent_ = false;  // the worker has blur_settings_
    instruments::sdof::Calibration blur_calibration_;
    bool blur_calibration_sent_ = true;  // the worker has blur_calibration_
    std::int64_t activity_ns_ = -1;      // the operator's last input on clock_; -1: none yet
    std::unique_ptr<instruments::sdof::BoardBlur> still_blur_;
    std::unique_ptr<BlurWorker> blur_worker_;
    std::uint64_t blur_epoch_ = 0;
    QImage blurred_frame_;

    Timing timing_;
    bool debug_overlay_ = false;
    qint64 last_tick_ms_ = -1;
    std::optional<QPointF> pointer_;
    std::optional<QPointF> drag_from_;
    bool dragged_ = false;
    bool planar_ = false;  // a 2D board: pan, not orbit
    bool edit_mode_ = false;
    struct AnchorDrag {
        std::string name;
        glm::vec3 from{0.0f};
        glm::vec3 at{0.0f};
    };
    std::optional<AnchorDrag> anchor_drag_;
    std::optional<std::string> group_drag_;  // edit mode: the group whose instrument is dragged
    std::optional<std::size_t> selected_;    // edit mode: the group the inspector shows
};

}  // namespace fovea::runtime::app::board
