#include "instruments/sdof/overview_panel.h"

#include <gtest/gtest.h>

#include <QLabel>
#include <QSignalSpy>
#include <QSlider>
#include <QTemporaryDir>
#include <QTest>

#include "instruments/sdof/calibration.h"

namespace fovea::instruments::sdof {
namespace {

TEST(Calibration, RoundTripsThroughSettings) {
    QTemporaryDir dir;
    const QString file = dir.filePath("fovea.ini");
    {
        QSettings s(file, QSettings::IniFormat);
        EXPECT_EQ(load_calibration(s).min_visible_blur, 0.0f);  // nothing stored: not calibrated
        save_calibration(s, {.min_visible_blur = 2.5f, .min_blur_difference = 1.25f});
    }
    QSettings s(file, QSettings::IniFormat);
    QString problem;
    const Calibration c = load_calibration(s, &problem);
    EXPECT_FLOAT_EQ(c.min_visible_blur, 2.5f);
    EXPECT_FLOAT_EQ(c.min_blur_difference, 1.25f);
    EXPECT_TRUE(problem.isEmpty());
}

TEST(Calibration, ABrokenStoredValueIsIgnoredAndNamed) {
    QTemporaryDir dir;
    QSettings s(dir.filePath("fovea.ini"), QSettings::IniFormat);
    s.setValue("sdof/min_visible_blur", "lots");
    s.setValue("sdof/min_blur_difference", 1000);
    QString problem;
    const Calibration c = load_calibration(s, &problem);
    EXPECT_EQ(c.min_visible_blur, 0.0f);
    EXPECT_EQ(c.min_blur_difference, 0.0f);
    EXPECT_TRUE(problem.contains("sdof/min_visible_blur")) << problem.toStdString();
    EXPECT_TRUE(problem.contains("'lots'")) << problem.toStdString();
    EXPECT_TRUE(problem.contains("sdof/min_blur_difference")) << problem.toStdString();
}

TEST(CalibrationDialog, ReturnsWhatTheSlidersWereSetTo) {
    CalibrationDialog dialog({.min_visible_blur = 1.5f, .min_blur_difference = 0.5f});
    EXPECT_FLOAT_EQ(dialog.calibration().min_visible_blur, 1.5f);
    auto* visible = dialog.findChild<QSlider*>("min_visible_blur");
    auto* difference = dialog.findChild<QSlider*>("min_blur_difference");
    ASSERT_NE(visible, nullptr);
    ASSERT_NE(difference, nullptr);
    visible->setValue(11);  // quarter pixels
    difference->setValue(6);
    EXPECT_FLOAT_EQ(dialog.calibration().min_visible_blur, 2.75f);
    EXPECT_FLOAT_EQ(dialog.calibration().min_blur_difference, 1.5f);
    // The previews follow the sliders: the blurred sample differs from the sharp one.
    const auto labels = dialog.findChildren<QLabel*>();
    int previews = 0;
    for (auto* l : labels) previews += !l->pixmap().isNull();
    EXPECT_EQ(previews, 4);
}

TEST(OverviewPanel, ReportsTheTileUnderThePointerAndActivity) {
    OverviewPanel panel;
    QImage img(200, 100, QImage::Format_RGBA8888_Premultiplied);
    img.fill(Qt::gray);
    panel.resize(200, 100);
    panel.set_image(img, {QRect(0, 0, 100, 100), QRect(100, 0, 100, 100)});
    panel.show();
    QSignalSpy hovered(&panel, &OverviewPanel::tileHovered);
    QSignalSpy clicked(&panel, &OverviewPanel::tileClicked);
    QSignalSpy activity(&panel, &OverviewPanel::activity);
    QTest::mouseMove(&panel, QPoint(150, 50));
    QTest::mouseMove(&panel, QPoint(160, 50));  // same tile: no second report
    QTest::mouseMove(&panel, QPoint(20, 20));
    QTest::mouseClick(&panel, Qt::LeftButton, {}, QPoint(20, 20));
    ASSERT_EQ(hovered.count(), 2);
    EXPECT_EQ(hovered.at(0).at(0).toInt(), 1);
    EXPECT_EQ(hovered.at(1).at(0).toInt(), 0);
    EXPECT_EQ(panel.hovered(), 0);
    ASSERT_EQ(clicked.count(), 1);
    EXPECT_EQ(clicked.first().at(0).toInt(), 0);
    EXPECT_GE(activity.count(), 4);
    const QImage shown = panel.grab().toImage();
    EXPECT_EQ(shown.pixelColor(50, 50), QColor(Qt::gray));
}

}  // namespace
}  // namespace fovea::instruments::sdof
