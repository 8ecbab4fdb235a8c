#pragma once
// Golden images of the SDOF panel: tests/sdof/golden/<name>.png, compared with a
// tolerance (a pixel differs when a channel differs by more than 32 of 255; at most
// 0.3 % may differ). FOVEA_UPDATE_GOLDEN=1 rewrites them instead; every render is
// also written to <build>/tests/sdof_out/<name>.png for a person to look at.

#include <string>

#include <QImage>

namespace fovea::instruments::sdof::test {

struct GoldenResult {
    bool ok = false;
    std::string message;
};
GoldenResult compare_golden(const std::string& name, const QImage& image);

// Fraction of pixels of a and b (same size) whose channels differ by more than `by`.
double differing_fraction(const QImage& a, const QImage& b, int by = 32);

}  // namespace fovea::instruments::sdof::test

#define EXPECT_SDOF_GOLDEN(name, image)                                                            \
    do {                                                                                           \
        const auto golden_result_ = ::fovea::instruments::sdof::test::compare_golden(name, image); \
        EXPECT_TRUE(golden_result_.ok) << golden_result_.message;                                  \
    } while (0)
