#pragma once
// The two-level volume rendering panel: a view that orbits (drag) and zooms (wheel),
// rendering at a preview resolution while the mouse is held and at full resolution
// when it is released, beside a per-object style editor (visibility, mode, opacity,
// colour; for linked objects the focus and the context style). Objects' DOIs come
// from outside (set_object_doi / set_signal_doi); clicking an object in the list
// highlights it for about a second (FocusContext).
// Thread contract: GUI thread only. Frames are rendered on one worker thread from an
// immutable RenderVolume and a copied Scene; results come back queued (as in Qt's
// mandelbrot example), and paintEvent only blits.

#include <QDockWidget>
#include <QElapsedTimer>
#include <QImage>
#include <QWidget>

#include <condition_variable>
#include <memory>
#include <mutex>
#include <optional>
#include <thread>

#include "instruments/volume/focus_context.h"
#include "instruments/volume/render_volume.h"
#include "instruments/volume/renderer.h"

class QCheckBox;
class QComboBox;
class QListWidget;
class QPushButton;
class QSlider;
class QTimer;

namespace fovea::instruments::volume {

class VolumeView;

struct PanelSettings {
    int preview_divisor = 3;    // preview frames at 1/3 of the widget size
    float preview_step = 2.0f;  // and with samples two voxels apart
    int threads = 2;
};

class VolumePanel : public QWidget {
    Q_OBJECT
  public:
    VolumePanel(std::shared_ptr<const RenderVolume> volume, std::unique_ptr<FocusContext> styles,
                GlobalMode global = GlobalMode::Dvr, PanelSettings settings = {},
                QWidget* parent = nullptr);
    ~VolumePanel() override;

    void set_object_doi(int object, float doi);
    // Every linked object takes the highest DOI of its signals (FocusContext::set_signal_doi).
    void set_signal_doi(const std::function<std::optional<float>(std::string_view)>& doi_of);
    void select_object(int object);

    Camera& camera() { return scene_.camera; }
    const Scene& scene() const { return scene_; }
    FocusContext& styles() { return *styles_; }
    const QImage& frame() const { return frame_; }
    bool frame_is_preview() const { return frame_preview_; }
    void request_frame(bool preview);  // renders the current state (coalesced)

  Q_SIGNALS:
    void frame_ready(QSize size, bool preview);

  private:
    friend class VolumeView;
    void build_editor();
    void show_object(int object);
    void edit_changed();
    void tick();
    void deliver(QImage image, bool preview, unsigned generation);
    void worker_loop();
    ObjectStyle& edited_style();

    std::shared_ptr<const RenderVolume> volume_;
    std::unique_ptr<FocusContext> styles_;
    PanelSettings settings_;
    Scene scene_;
    QElapsedTimer clock_;
    QImage frame_;
    bool frame_preview_ = false;
    bool dragging_ = false;

    VolumeView* view_ = nullptr;
    QListWidget* objects_ = nullptr;
    QComboBox* which_ = nullptr;  // base / focus / context
    QComboBox* mode_ = nullptr;
    QSlider* opacity_ = nullptr;
    QPushButton* colour_ = nullptr;
    QCheckBox* visible_ = nullptr;
    QTimer* animation_ = nullptr;
    int current_ = -1;
    bool updating_editor_ = false;
    ObjectStyle scratch_;

    // The worker: the newest request wins.
    struct Request {
        Scene scene;
        int width, height;
        bool preview;
        unsigned generation;
    };
    std::mutex mutex_;
    std::condition_variable wake_;
    std::optional<Request> pending_;
    bool quit_ = false;
    unsigned generation_ = 0;
    std::thread worker_;
};

// The panel in a dock widget, for the main window.
class VolumeDock : public QDockWidget {
    Q_OBJECT
  public:
    VolumeDock(VolumePanel* panel, QWidget* parent = nullptr);
    VolumePanel* panel() const { return panel_; }

  private:
    VolumePanel* panel_;
};

}  // namespace fovea::instruments::volume
