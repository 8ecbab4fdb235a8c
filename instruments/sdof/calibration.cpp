#include "instruments/sdof/calibration.h"

#include <cmath>
#include <vector>

#include <QDialogButtonBox>
#include <QGridLayout>
#include <QLabel>
#include <QSlider>

#include "instruments/sdof/compositor.h"
#include "instruments/sdof/detail/qimage_view.h"
#include "instruments/sdof/detail/tile_painter.h"

namespace fovea::instruments::sdof {

namespace {
constexpr const char* kVisibleKey = "sdof/min_visible_blur";
constexpr const char* kDifferenceKey = "sdof/min_blur_difference";
constexpr float kMaxCalibration = 64.0f;
constexpr int kQuarters = 4;  // slider steps per pixel
constexpr int kMargin = 24;   // room for the blur around a sample

float read(QSettings& settings, const char* key, QString* problem) {
    if (!settings.contains(key)) return 0.0f;
    bool ok = false;
    const float v = settings.value(key).toFloat(&ok);
    if (ok && std::isfinite(v) && v >= 0.0f && v <= kMaxCalibration) return v;
    if (problem)
        *problem +=
            QStringLiteral(
                "%1: %2 = '%3' is not a blur of 0 to 64 pixels; using 0 (not calibrated)\n")
                .arg(settings.fileName(), QString::fromLatin1(key), settings.value(key).toString());
    return 0.0f;
}
}  // namespace

Calibration load_calibration(QSettings& settings, QString* problem) {
    return {read(settings, kVisibleKey, problem), read(settings, kDifferenceKey, problem)};
}

void save_calibration(QSettings& settings, const Calibration& c) {
    settings.setValue(kVisibleKey, static_cast<double>(c.min_visible_blur));
    settings.setValue(kDifferenceKey, static_cast<double>(c.min_blur_difference));
}

CalibrationDialog::CalibrationDialog(const Calibration& start, QWidget* parent) : QDialog(parent) {
    setWindowTitle(tr("Calibrate depth of field"));
    // A made-up signal tile, the kind of thing the overview blurs.
    std::vector<models::Sample> wave;
    for (int i = 0; i <= 120; ++i)
        wave.push_back({static_cast<std::int64_t>(i) * 500'000'000,
                        60.0 + 25.0 * std::sin(i * 0.21) + 8.0 * std::sin(i * 1.3)});
    const SignalTile tile{
        .name = "coolant_temp", .unit = "degC", .min = 0.0, .max = 130.0, .history = wave};
    QImage img(180, 110, QImage::Format_RGBA8888_Premultiplied);
    detail::paint_tile(
        img, tile, OverviewOptions{.now_ns = wave.back().t_ns, .window_ns = wave.back().t_ns}, {});
    sharp_sample_ = img;

    auto* grid = new QGridLayout(this);
    const auto slider = [this](const char* name, float value) {
        auto* s = new QSlider(Qt::Horizontal, this);
        s->setObjectName(QString::fromLatin1(name));
        s->setRange(0, 12 * kQuarters);
        s->setValue(static_cast<int>(std::lround(value * kQuarters)));
        connect(s, &QSlider::valueChanged, this, &CalibrationDialog::refresh);
        return s;
    };
    grid->addWidget(
        new QLabel(tr("Move the slider to the least blur you can clearly tell from sharp:"), this),
        0, 0, 1, 2);
    for (auto*& p : previews_) p = new QLabel(this);
    grid->addWidget(previews_[0], 1, 0);
    grid->addWidget(previews_[1], 1, 1);
    visible_ = slider("min_visible_blur", start.min_visible_blur);
    visible_text_ = new QLabel(this);
    grid->addWidget(visible_, 2, 0);
    grid->addWidget(visible_text_, 2, 1);
    grid->addWidget(
        new QLabel(tr("Move the slider to the least difference in blur you can see:"), this), 3, 0,
        1, 2);
    grid->addWidget(previews_[2], 4, 0);
    grid->addWidget(previews_[3], 4, 1);
    difference_ = slider("min_blur_difference", start.min_blur_difference);
    difference_text_ = new QLabel(this);
    grid->addWidget(difference_, 5, 0);
    grid->addWidget(difference_text_, 5, 1);
    auto* buttons = new QDialogButtonBox(QDialogButtonBox::Ok | QDialogButtonBox::Cancel, this);
    connect(buttons, &QDialogButtonBox::accepted, this, &QDialog::accept);
    connect(buttons, &QDialogButtonBox::rejected, this, &QDialog::reject);
    grid->addWidget(buttons, 6, 0, 1, 2);
    refresh();
}

Calibration CalibrationDialog::calibration() const {
    return {static_cast<float>(visible_->value()) / kQuarters,
            static_cast<float>(difference_->value()) / kQuarters};
}

QImage CalibrationDialog::sample(float blur) const {
    QImage out(sharp_sample_.width() + 2 * kMargin, sharp_sample_.height() + 2 * kMargin,
               QImage::Format_RGBA8888_Premultiplied);
    out.fill(QColor(0x1e, 0x20, 0x22));
    const Layer layer{detail::const_view(sharp_sample_), kMargin, kMargin, blur};
    Compositor({.threads = 1}).composite(std::span(&layer, 1), detail::view(out));
    return out;
}

// Part a compares sharp with the chosen blur; part b compares a clearly blurred
// reference with the reference plus the chosen difference.
void CalibrationDialog::refresh() {
    const Calibration c = calibration();
    const float reference = std::max(c.min_visible_blur, 2.0f) + 4.0f;
    previews_[0]->setPixmap(QPixmap::fromImage(sample(0.0f)));
    previews_[1]->setPixmap(QPixmap::fromImage(sample(c.min_visible_blur)));
    previews_[2]->setPixmap(QPixmap::fromImage(sample(reference)));
    previews_[3]->setPixmap(QPixmap::fromImage(sample(reference + c.min_blur_difference)));
    visible_text_->setText(tr("%1 px").arg(static_cast<double>(c.min_visible_blur), 0, 'f', 2));
    difference_text_->setText(
        tr("%1 px").arg(static_cast<double>(c.min_blur_difference), 0, 'f', 2));
}

}  // namespace fovea::instruments::sdof
