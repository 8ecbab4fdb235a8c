#pragma once
// Golden images of the instrument tests: a QGuiApplication for fonts (offscreen
// platform, set by fovea_add_test), rendering into a QImage at a device pixel ratio,
// and comparison against tests/instruments/golden/<name>.png (tests/support/golden.h;
// a picture that differs is kept as instruments_out/<name>.actual.png).
// FOVEA_UPDATE_GOLDEN=1 rewrites the goldens instead of comparing. Every render also
// goes into a contact sheet in the build tree (instruments_out/sheet-*.png) for review.

#include <functional>
#include <string>

#include <QImage>
#include <QPainter>

#include "tests/support/golden.h"

namespace fovea::instruments::test {

// Renders `draw` into a w x h (logical) image at `dpr`, on the board's background.
QImage render(int w, int h, double dpr, const std::function<void(QPainter&)>& draw);

// Compares with the golden `name` by the policy of tests/support/golden_policy.h
// (kGoldenTolerance) or updates it, and keeps the picture for the contact sheets.
::fovea::testing::GoldenResult compare_golden(const std::string& name, const QImage& image);

// Fraction of pixels whose channels differ by more than 40 (tests/support/golden.h).
using ::fovea::testing::differing_fraction;

// Fraction of pixels with a saturated colour (max - min channel above 80).
double saturated_fraction(const QImage& image);

}  // namespace fovea::instruments::test

#define EXPECT_GOLDEN(name, image)                                                           \
    do {                                                                                     \
        const auto golden_result_ = ::fovea::instruments::test::compare_golden(name, image); \
        EXPECT_TRUE(golden_result_.ok) << golden_result_.message;                            \
    } while (0)
