#pragma once
// Golden-image support for the instrument tests: a QGuiApplication for fonts (offscreen
// platform, set by fovea_add_test), rendering into a QImage at a device pixel ratio,
// and comparison against tests/instruments/golden/<name>.png with a tolerance.
// FOVEA_UPDATE_GOLDEN=1 rewrites the goldens instead of comparing. Every render also
// goes into a contact sheet in the build tree (instruments_out/sheet-*.png) for review.

#include <functional>
#include <string>

#include <QImage>
#include <QPainter>

namespace fovea::instruments::test {

// Renders `draw` into a w x h (logical) image at `dpr`, on the board's background.
QImage render(int w, int h, double dpr, const std::function<void(QPainter&)>& draw);

struct GoldenResult {
    bool ok = false;
    std::string message;
};
// Compares with the golden `name` (a pixel differs when a channel differs by more than
// 40 of 255; at most 0.5% of the pixels may differ) or updates it.
GoldenResult compare_golden(const std::string& name, const QImage& image);

// Fraction of pixels whose channels differ by more than 40 (same size required).
double differing_fraction(const QImage& a, const QImage& b);
// Fraction of pixels with a saturated colour (max - min channel above 80).
double saturated_fraction(const QImage& image);

}  // namespace fovea::instruments::test

#define EXPECT_GOLDEN(name, image)                                                           \
    do {                                                                                     \
        const auto golden_result_ = ::fovea::instruments::test::compare_golden(name, image); \
        EXPECT_TRUE(golden_result_.ok) << golden_result_.message;                            \
    } while (0)
