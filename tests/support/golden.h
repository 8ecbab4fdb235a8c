#pragma once
// Golden images of Qt pictures: a test's QImage compared with a reviewed PNG by the
// policy of tests/support/golden_policy.h (tolerances, FOVEA_UPDATE_GOLDEN). Every
// compared picture is also saved where a person can look at it: always, or only when it
// differs from the golden (then as the file the golden names, in `shown`'s folder).
// Pictures are compared in device pixels (a device pixel ratio is part of the name).

#include <gtest/gtest.h>

#include <QImage>
#include <QRect>
#include <filesystem>
#include <string>

#include "tests/support/golden_policy.h"

namespace fovea::testing {

// Both as straight RGBA8 (for opaque pictures the same as comparing RGB), within `rect`
// (default: all of it); the images must have one size.
inline ImageDiff diff_images(const QImage& a, const QImage& b, int channel_threshold,
                             QRect rect = {}) {
    const QImage x = a.convertToFormat(QImage::Format_RGBA8888),
                 y = b.convertToFormat(QImage::Format_RGBA8888);
    rect = rect.isNull() ? x.rect() : rect & x.rect();
    ImageDiffer differ(channel_threshold);
    for (int row = rect.top(); row <= rect.bottom(); ++row)
        differ.add_row(x.constScanLine(row) + 4 * rect.left(),
                       y.constScanLine(row) + 4 * rect.left(),
                       static_cast<std::size_t>(rect.width()));
    return differ.result();
}

// The fraction of pixels with a channel beyond `channel_threshold`; 1 when the sizes differ.
inline double differing_fraction(const QImage& a, const QImage& b,
                                 int channel_threshold = kGoldenTolerance.channel) {
    if (a.size() != b.size()) return 1.0;
    return diff_images(a, b, channel_threshold).differing_fraction();
}

// The largest difference of one channel between two images of one size, inside `rect`.
inline int max_channel_difference(const QImage& a, const QImage& b, QRect rect = {}) {
    return diff_images(a, b, 0, rect).max_channel;
}

enum class Shown { Always, WhenDifferent };

struct GoldenFile {
    std::filesystem::path golden;  // the reviewed PNG, in the source tree
    std::filesystem::path shown;   // this run's picture, in the build tree
    Shown when = Shown::Always;    // WhenDifferent: saved as <shown>.actual.png
};

struct GoldenResult {
    bool ok = false;
    std::string message;
};

inline GoldenResult compare_golden(const QImage& image, const GoldenFile& file,
                                   const Tolerance& tolerance = kGoldenTolerance) {
    namespace fs = std::filesystem;
    QImage stored = image;
    stored.setDevicePixelRatio(1.0);
    const auto save = [&](const fs::path& path) {
        fs::create_directories(path.parent_path());
        return stored.save(QString::fromStdString(path.string()));
    };
    if (file.when == Shown::Always) save(file.shown);
    if (updating_goldens()) {
        if (!save(file.golden)) return {false, "cannot write " + file.golden.string()};
        return {true, {}};
    }
    const QImage expected(QString::fromStdString(file.golden.string()));
    if (expected.isNull())
        return {false, "no golden image " + file.golden.string() +
                           " (run the test with FOVEA_UPDATE_GOLDEN=1, then look at it)"};
    const std::string name = file.golden.stem().string();
    if (expected.size() != stored.size()) {
        if (file.when == Shown::WhenDifferent)
            save(fs::path(file.shown).replace_extension(".actual.png"));
        return {false, name + ": the picture is " + std::to_string(stored.width()) + "x" +
                           std::to_string(stored.height()) + ", the golden " +
                           std::to_string(expected.width()) + "x" +
                           std::to_string(expected.height())};
    }
    const ImageDiff diff = diff_images(stored, expected, tolerance.channel);
    if (diff.within(tolerance)) return {true, {}};
    fs::path shown = file.shown;
    if (file.when == Shown::WhenDifferent) save(shown.replace_extension(".actual.png"));
    return {false, name + ": " + diff.str() + "; compare " + shown.string() + " with " +
                       file.golden.string()};
}

}  // namespace fovea::testing

#define EXPECT_GOLDEN_IMAGE(image, ...)                                                   \
    do {                                                                                  \
        const auto golden_result_ = ::fovea::testing::compare_golden(image, __VA_ARGS__); \
        EXPECT_TRUE(golden_result_.ok) << golden_result_.message;                         \
    } while (0)
