#include "instruments/volume/panel/volume_panel.h"

#include <QCheckBox>
#include <QColorDialog>
#include <QComboBox>
#include <QFormLayout>
#include <QHBoxLayout>
#include <QListWidget>
#include <QMouseEvent>
#include <QPainter>
#include <QPushButton>
#include <QSlider>
#include <QTimer>
#include <QVBoxLayout>
#include <QWheelEvent>

#include <algorithm>
#include <cmath>

namespace fovea::instruments::volume {

// The image area: blits the last frame, turns drags into orbit and wheel into zoom.
class VolumeView : public QWidget {
  public:
    explicit VolumeView(VolumePanel* panel) : QWidget(panel), panel_(panel) {
        setMinimumSize(160, 160);
        setSizePolicy(QSizePolicy::Expanding, QSizePolicy::Expanding);
        setFocusPolicy(Qt::StrongFocus);
        setObjectName("volume_view");
    }

  protected:
    void paintEvent(QPaintEvent*) override {
        QPainter p(this);
        p.fillRect(rect(), QColor(13, 13, 18));
        if (panel_->frame_.isNull()) return;
        p.setRenderHint(QPainter::SmoothPixmapTransform, panel_->frame_preview_);
        p.drawImage(rect(), panel_->frame_);
    }
    void resizeEvent(QResizeEvent*) override { panel_->request_frame(false); }
    void mousePressEvent(QMouseEvent* e) override {
        last_ = e->position();
        panel_->dragging_ = true;
    }
    void mouseMoveEvent(QMouseEvent* e) override {
        if (!panel_->dragging_) return;
        const QPointF d = e->position() - last_;
        last_ = e->position();
        Camera& c = panel_->scene_.camera;
        c.yaw_deg -= static_cast<float>(d.x()) * 0.5f;
        c.pitch_deg = std::clamp(c.pitch_deg + static_cast<float>(d.y()) * 0.5f, -89.0f, 89.0f);
        panel_->request_frame(true);
    }
    void mouseReleaseEvent(QMouseEvent*) override {
        panel_->dragging_ = false;
        panel_->request_frame(false);
    }
    void wheelEvent(QWheelEvent* e) override {
        Camera& c = panel_->scene_.camera;
        c.zoom = std::clamp(c.zoom * std::pow(1.0015f, static_cast<float>(e->angleDelta().y())),
                            0.2f, 20.0f);
        panel_->request_frame(false);
    }

  private:
    VolumePanel* panel_;
    QPointF last_;
};

VolumePanel::VolumePanel(std::shared_ptr<const RenderVolume> volume,
                         std::unique_ptr<FocusContext> styles, GlobalMode global,
                         PanelSettings settings, QWidget* parent)
    : QWidget(parent), volume_(std::move(volume)), styles_(std::move(styles)), settings_(settings) {
    scene_.global = global;
    scene_.background = glm::vec4(0.05f, 0.05f, 0.07f, 1.0f);
    clock_.start();
    styles_->step(clock_.nsecsElapsed());
    scene_.looks = styles_->looks();
    view_ = new VolumeView(this);
    animation_ = new QTimer(this);
    animation_->setInterval(33);
    connect(animation_, &QTimer::timeout, this, &VolumePanel::tick);
    build_editor();
    worker_ = std::thread([this] { worker_loop(); });
    request_frame(false);
}

VolumePanel::~VolumePanel() {
    {
        std::lock_guard lock(mutex_);
        quit_ = true;
    }
    wake_.notify_all();
    worker_.join();
}

void VolumePanel::build_editor() {
    objects_ = new QListWidget(this);
    objects_->setObjectName("volume_objects");
    for (std::size_t o = 0; o < volume_->objects().size(); ++o) {
        const VolumeObject& obj = volume_->objects()[o];
        auto* item =
            new QListWidgetItem(QString("%1  %2%3")
                                    .arg(obj.label)
                                    .arg(QString::fromStdString(obj.name),
                                         styles_->linked(static_cast<int>(o)) ? "  (linked)" : ""),
                                objects_);
        item->setData(Qt::UserRole, static_cast<int>(o));
    }
    which_ = new QComboBox(this);
    which_->addItems({"style", "focus style", "context style"});
    mode_ = new QComboBox(this);
    mode_->setObjectName("volume_mode");
    for (LocalMode m : {LocalMode::Dvr, LocalMode::Mip, LocalMode::LocalMip, LocalMode::Surface,
                        LocalMode::Xray, LocalMode::Contour})
        mode_->addItem(
            QString::fromLatin1(to_string(m).data(), static_cast<int>(to_string(m).size())));
    opacity_ = new QSlider(Qt::Horizontal, this);
    opacity_->setRange(0, 100);
    colour_ = new QPushButton(tr("Colour..."), this);
    visible_ = new QCheckBox(tr("visible"), this);
    visible_->setObjectName("volume_visible");
    auto* form = new QFormLayout;
    form->addRow(tr("edit"), which_);
    form->addRow(tr("mode"), mode_);
    form->addRow(tr("opacity"), opacity_);
    form->addRow(visible_, colour_);
    auto* side = new QVBoxLayout;
    side->addWidget(objects_, 1);
    side->addLayout(form);
    auto* layout = new QHBoxLayout(this);
    layout->addWidget(view_, 3);
    layout->addLayout(side, 1);

    connect(objects_, &QListWidget::currentRowChanged, this, [this](int row) {
        if (row < 0) return;
        show_object(objects_->item(row)->data(Qt::UserRole).toInt());
        select_object(current_);
    });
    connect(which_, &QComboBox::currentIndexChanged, this, [this] { show_object(current_); });
    connect(mode_, &QComboBox::currentIndexChanged, this, &VolumePanel::edit_changed);
    connect(opacity_, &QSlider::valueChanged, this, &VolumePanel::edit_changed);
    connect(visible_, &QCheckBox::toggled, this, &VolumePanel::edit_changed);
    connect(colour_, &QPushButton::clicked, this, [this] {
        if (current_ < 0) return;
        const glm::vec3 c = edited_style().colour;
        const QColor chosen = QColorDialog::getColor(QColor::fromRgbF(c.r, c.g, c.b), this);
        if (!chosen.isValid()) return;
        edited_style().colour = glm::vec3(chosen.redF(), chosen.greenF(), chosen.blueF());
        edit_changed();
    });
    if (volume_->objects().size() > 1) objects_->setCurrentRow(1);
}

// The style the editor works on: the base style, or a linked object's focus or context
// style (FocusContext keeps them; edits are written back in edit_changed()).
ObjectStyle& VolumePanel::edited_style() {
    const int which = which_->currentIndex();
    const std::vector<ObjectLook> looks = styles_->looks();
    if (!styles_->linked(current_) || which == 0)
        scratch_ = styles_->base_style(current_);
    else
        scratch_ = which == 1 ? looks[static_cast<std::size_t>(current_)].b
                              : looks[static_cast<std::size_t>(current_)].a;
    return scratch_;
}

void VolumePanel::show_object(int object) {
    current_ = object;
    if (object < 0) return;
    updating_editor_ = true;
    which_->setEnabled(styles_->linked(object));
    const ObjectStyle& s = edited_style();
    mode_->setCurrentIndex(static_cast<int>(s.mode));
    opacity_->setValue(static_cast<int>(std::lround(s.opacity * 100.0f)));
    visible_->setChecked(s.visible);
    updating_editor_ = false;
}

void VolumePanel::edit_changed() {
    if (updating_editor_ || current_ < 0) return;
    ObjectStyle s = scratch_;
    s.mode = static_cast<LocalMode>(mode_->currentIndex());
    s.opacity = static_cast<float>(opacity_->value()) / 100.0f;
    s.visible = visible_->isChecked();
    const int which = which_->currentIndex();
    if (!styles_->linked(current_) || which == 0) {
        styles_->set_style(current_, s);
    } else {
        const std::vector<ObjectLook> looks = styles_->looks();
        const ObjectLook& l = looks[static_cast<std::size_t>(current_)];
        ObjectStyle focus = which == 1 ? s : l.b, context = which == 2 ? s : l.a;
        styles_->link(current_, focus, context, styles_->signals(current_));
    }
    scratch_ = s;
    tick();
}

void VolumePanel::set_object_doi(int object, float doi) {
    styles_->set_doi(object, doi);
    tick();
}

void VolumePanel::set_signal_doi(
    const std::function<std::optional<float>(std::string_view)>& doi_of) {
    styles_->set_signal_doi(doi_of);
    tick();
}

void VolumePanel::select_object(int object) {
    styles_->select(object, clock_.nsecsElapsed());
    tick();
}

void VolumePanel::tick() {
    styles_->step(clock_.nsecsElapsed());
    scene_.looks = styles_->looks();
    request_frame(dragging_);
    // Keep rendering while a transition or a highlight runs.
    if (styles_->animating() && !animation_->isActive())
        animation_->start();
    else if (!styles_->animating())
        animation_->stop();
}

void VolumePanel::request_frame(bool preview) {
    const qreal dpr = devicePixelRatioF();
    int w = std::max(1, static_cast<int>(view_->width() * dpr)),
        h = std::max(1, static_cast<int>(view_->height() * dpr));
    Scene scene = scene_;
    if (preview) {
        w = std::max(1, w / settings_.preview_divisor);
        h = std::max(1, h / settings_.preview_divisor);
        scene.step = std::max(scene.step, settings_.preview_step);
    }
    {
        std::lock_guard lock(mutex_);
        pending_ = Request{std::move(scene), w, h, preview, ++generation_};
    }
    wake_.notify_one();
}

void VolumePanel::worker_loop() {
    for (;;) {
        Request r;
        {
            std::unique_lock lock(mutex_);
            wake_.wait(lock, [this] { return quit_ || pending_.has_value(); });
            if (quit_) return;
            r = std::move(*pending_);
            pending_.reset();
        }
        Image img;
        volume::render(*volume_, r.scene, r.width, r.height, img, {.threads = settings_.threads});
        QImage q(img.width, img.height, QImage::Format_RGBA8888_Premultiplied);
        for (int y = 0; y < img.height; ++y)
            std::copy_n(&img.rgba[static_cast<std::size_t>(y) * img.width * 4], img.width * 4,
                        q.scanLine(y));
        QMetaObject::invokeMethod(
            this,
            [this, q = std::move(q), p = r.preview, g = r.generation]() mutable {
                deliver(std::move(q), p, g);
            },
            Qt::QueuedConnection);
    }
}

void VolumePanel::deliver(QImage image, bool preview, unsigned generation) {
    (void)generation;  // older frames still show: better than a blank view while dragging
    frame_ = std::move(image);
    frame_preview_ = preview;
    view_->update();
    Q_EMIT frame_ready(frame_.size(), preview);
}

VolumeDock::VolumeDock(VolumePanel* panel, QWidget* parent)
    : QDockWidget(tr("Volume"), parent), panel_(panel) {
    setObjectName("volume_dock");
    setWidget(panel);
    setFeatures(QDockWidget::DockWidgetMovable | QDockWidget::DockWidgetFloatable |
                QDockWidget::DockWidgetClosable);
}

}  // namespace fovea::instruments::volume
