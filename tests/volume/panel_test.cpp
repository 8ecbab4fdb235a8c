// The Qt panel, offscreen: preview frames while dragging, full frames when released,
// the style editor, and signal DOIs reaching linked objects.
#include "instruments/volume/panel/volume_panel.h"

#include <QApplication>
#include <QCheckBox>
#include <QComboBox>
#include <QListWidget>
#include <QSignalSpy>
#include <QTest>

#include <gtest/gtest.h>

#include "models/volume/phantom.h"

using namespace fovea;
using namespace fovea::instruments::volume;

namespace {

QApplication& app() {
    static int argc = 1;
    static char name[] = "volume_tests";
    static char* argv[] = {name, nullptr};
    // Never destroyed: tearing down Qt in static destructors at exit crashes.
    static QApplication* a = new QApplication(argc, argv);
    return *a;
}

std::unique_ptr<VolumePanel> make_panel() {
    app();
    const models::volume::Phantom ph = models::volume::make_engine_phantom(48);
    auto rv = *RenderVolume::build(ph.intensity, &ph.labels, ph.table, {});
    std::vector<ObjectStyle> base;
    for (std::size_t o = 0; o < rv->objects().size(); ++o)
        base.push_back(default_style(*rv, static_cast<int>(o), LocalMode::Dvr));
    auto fc = std::make_unique<FocusContext>(base);
    fc->link(models::volume::kCoolantChannels,
             default_style(*rv, models::volume::kCoolantChannels, LocalMode::Surface),
             default_style(*rv, models::volume::kCoolantChannels, LocalMode::Contour),
             {"coolant_temp"});
    auto panel = std::make_unique<VolumePanel>(rv, std::move(fc));
    panel->resize(640, 400);
    panel->show();
    return panel;
}

// Waits for a frame of the given kind; returns its size.
std::optional<QSize> wait_frame(VolumePanel& panel, bool preview) {
    QSignalSpy spy(&panel, &VolumePanel::frame_ready);
    for (int i = 0; i < 50; ++i) {
        if (spy.isEmpty()) spy.wait(200);
        while (!spy.isEmpty()) {
            const QList<QVariant> args = spy.takeFirst();
            if (args[1].toBool() == preview) return args[0].toSize();
        }
    }
    return std::nullopt;
}

}  // namespace

TEST(VolumePanel, PreviewWhileDraggingAndFullResolutionWhenReleased) {
    auto panel = make_panel();
    QWidget* view = panel->findChild<QWidget*>("volume_view");
    ASSERT_NE(view, nullptr);
    const auto first = wait_frame(*panel, false);
    ASSERT_TRUE(first.has_value());
    const float yaw = panel->camera().yaw_deg;
    QTest::mousePress(view, Qt::LeftButton, {}, QPoint(100, 100));
    QTest::mouseMove(view, QPoint(140, 110));
    const auto preview = wait_frame(*panel, true);
    ASSERT_TRUE(preview.has_value());
    EXPECT_LT(preview->width(), view->width());
    EXPECT_NEAR(preview->width(), view->width() / 3, 1);
    EXPECT_NE(panel->camera().yaw_deg, yaw) << "dragging orbits";
    QTest::mouseRelease(view, Qt::LeftButton, {}, QPoint(140, 110));
    const auto full = wait_frame(*panel, false);
    ASSERT_TRUE(full.has_value());
    EXPECT_EQ(full->width(), static_cast<int>(view->width() * view->devicePixelRatioF()));
    EXPECT_FALSE(panel->frame_is_preview());
    // The frame shows the phantom, not only the background.
    const QImage img = panel->frame();
    int lit = 0;
    for (int y = 0; y < img.height(); y += 4)
        for (int x = 0; x < img.width(); x += 4) lit += qGray(img.pixel(x, y)) > 60;
    EXPECT_GT(lit, 50);
}

TEST(VolumePanel, StyleEditorChangesTheSelectedObject) {
    auto panel = make_panel();
    auto* list = panel->findChild<QListWidget*>("volume_objects");
    auto* mode = panel->findChild<QComboBox*>("volume_mode");
    auto* visible = panel->findChild<QCheckBox*>("volume_visible");
    ASSERT_TRUE(list && mode && visible);
    list->setCurrentRow(models::volume::kExhaustManifold);
    mode->setCurrentIndex(static_cast<int>(LocalMode::Surface));
    EXPECT_EQ(panel->styles().base_style(models::volume::kExhaustManifold).mode,
              LocalMode::Surface);
    visible->setChecked(false);
    EXPECT_FALSE(panel->styles().base_style(models::volume::kExhaustManifold).visible);
    EXPECT_TRUE(panel->styles().animating()) << "selecting the object highlights it";
}

// The DOI of one signal, as the window's DOI snapshot gives them.
auto only(std::string signal, float doi) {
    return [signal = std::move(signal), doi](std::string_view name) -> std::optional<float> {
        if (name == signal) return doi;
        return std::nullopt;
    };
}

TEST(VolumePanel, SignalDoiReachesTheLinkedObject) {
    auto panel = make_panel();
    panel->set_signal_doi(only("coolant_temp", 0.9f));
    EXPECT_FLOAT_EQ(panel->styles().doi(models::volume::kCoolantChannels), 0.9f);
    EXPECT_FLOAT_EQ(panel->styles().doi(models::volume::kBlock), 0.0f);
    EXPECT_TRUE(panel->styles().animating()) << "the transition to focus runs";
    panel->set_signal_doi(only("oil_temp", 1.0f));  // linked to nothing: no change
    EXPECT_FLOAT_EQ(panel->styles().doi(models::volume::kBlock), 0.0f);
    EXPECT_FLOAT_EQ(panel->styles().doi(models::volume::kCoolantChannels), 0.9f);
}
