// The test support itself: the tolerance policy's boundaries, golden files compared,
// missing, differing and rewritten, and the temporary folders.
#include "tests/support/golden.h"

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <optional>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "tests/support/files.h"

namespace fovea::testing {
namespace {

namespace fs = std::filesystem;

TEST(GoldenPolicy, APixelDiffersBeyondTheChannelThresholdAndFewerThanTheFractionMay) {
    std::vector<std::uint8_t> a(1000 * 4, 100), b = a;
    // 4 pixels differ by 41 in one channel, one by exactly 40 (not a difference).
    for (int i = 0; i < 4; ++i) b[static_cast<std::size_t>(i) * 40 + 1] = 141;
    b[2000] = 140;
    const ImageDiff d = diff_rgba8(a, b, kGoldenTolerance.channel);
    EXPECT_EQ(d.pixels, 1000u);
    EXPECT_EQ(d.differing, 4u);
    EXPECT_EQ(d.max_channel, 41);
    EXPECT_TRUE(d.within(kGoldenTolerance)) << "0.4 % is fewer than 0.5 %";
    b[3000] = 200;  // a fifth: 0.5 % is not fewer than 0.5 %
    EXPECT_FALSE(diff_rgba8(a, b, kGoldenTolerance.channel).within(kGoldenTolerance));
    EXPECT_FALSE(diff_rgba8(a, b, kSdofTolerance.channel).within(kSdofTolerance));
}

TEST(GoldenPolicy, TheVolumeToleranceBoundsTheMeanToo) {
    std::vector<std::uint8_t> a(100 * 4, 0), b(100 * 4, 2);  // every channel 2 levels off
    const ImageDiff d = diff_rgba8(a, b, kVolumeTolerance.channel);
    EXPECT_EQ(d.differing, 0u);
    EXPECT_DOUBLE_EQ(d.mean_channel, 2.0);
    EXPECT_FALSE(d.within(kVolumeTolerance));
    EXPECT_TRUE(d.within(kGoldenTolerance));
}

QImage filled(QColor c, int w = 40, int h = 30) {
    QImage img(w, h, QImage::Format_RGB32);
    img.fill(c);
    return img;
}

TEST(Golden, MatchesMissesAndSavesWhatAPersonLooksAt) {
    const TempDir dir("golden_test");
    const GoldenFile file{.golden = dir / "golden/grey.png", .shown = dir / "out/grey.png"};
    const QImage grey = filled(QColor(90, 90, 90));

    const GoldenResult missing = compare_golden(grey, file);
    EXPECT_FALSE(missing.ok);
    EXPECT_NE(missing.message.find("FOVEA_UPDATE_GOLDEN=1"), std::string::npos) << missing.message;
    EXPECT_TRUE(fs::exists(file.shown)) << "Shown::Always saves before comparing";

    fs::create_directories(file.golden.parent_path());
    ASSERT_TRUE(grey.save(QString::fromStdString(file.golden.string())));
    EXPECT_TRUE(compare_golden(filled(QColor(120, 90, 90)), file).ok) << "30 levels: the same";
    const GoldenResult red = compare_golden(filled(QColor(200, 90, 90)), file);
    EXPECT_FALSE(red.ok);
    EXPECT_NE(red.message.find("1200 of 1200 pixels"), std::string::npos) << red.message;
    EXPECT_FALSE(compare_golden(filled(QColor(90, 90, 90), 41, 30), file).ok) << "size";

    const GoldenFile quiet{
        .golden = file.golden, .shown = dir / "quiet/grey.png", .when = Shown::WhenDifferent};
    EXPECT_TRUE(compare_golden(grey, quiet).ok);
    EXPECT_FALSE(fs::exists(dir / "quiet"));
    EXPECT_FALSE(compare_golden(filled(QColor(200, 90, 90)), quiet).ok);
    EXPECT_TRUE(fs::exists(dir / "quiet/grey.actual.png"));
}

// FOVEA_UPDATE_GOLDEN set to `value` while it lives, as it was before afterwards.
class ScopedUpdate {
  public:
    explicit ScopedUpdate(const char* value) {
        if (const char* v = std::getenv("FOVEA_UPDATE_GOLDEN")) before_ = v;
        if (value)
            ::setenv("FOVEA_UPDATE_GOLDEN", value, 1);
        else
            ::unsetenv("FOVEA_UPDATE_GOLDEN");
    }
    ~ScopedUpdate() {
        if (before_)
            ::setenv("FOVEA_UPDATE_GOLDEN", before_->c_str(), 1);
        else
            ::unsetenv("FOVEA_UPDATE_GOLDEN");
    }

  private:
    std::optional<std::string> before_;
};

TEST(Golden, UpdatingRewritesTheGolden) {
    const TempDir dir("golden_update");
    const GoldenFile file{.golden = dir / "golden/blue.png", .shown = dir / "out/blue.png"};
    {
        const ScopedUpdate on("1");
        const GoldenResult written = compare_golden(filled(QColor(20, 40, 200)), file);
        EXPECT_TRUE(written.ok) << written.message;
    }
    const QImage back(QString::fromStdString(file.golden.string()));
    ASSERT_FALSE(back.isNull());
    EXPECT_EQ(back.pixelColor(3, 3), QColor(20, 40, 200));
    {
        const ScopedUpdate off("0");
        EXPECT_FALSE(updating_goldens()) << "0 is off";
    }
    const ScopedUpdate unset(nullptr);
    EXPECT_FALSE(updating_goldens());
}

TEST(Golden, MaxChannelDifferenceLooksOnlyInsideTheRectangle) {
    QImage a = filled(QColor(10, 10, 10)), b = a;
    b.setPixelColor(35, 25, QColor(10, 60, 10));
    EXPECT_EQ(max_channel_difference(a, b), 50);
    EXPECT_EQ(max_channel_difference(a, b, QRect(0, 0, 20, 20)), 0);
    EXPECT_EQ(differing_fraction(a, filled(QColor(10, 10, 10), 10, 10)), 1.0) << "sizes differ";
}

TEST(TempDir, IsFreshPerInstanceAndRemovedWithItsFiles) {
    fs::path kept;
    {
        const TempDir a("support"), b("support");
        EXPECT_NE(a.path(), b.path());
        EXPECT_TRUE(fs::is_directory(a.path()));
        EXPECT_TRUE(fs::is_empty(a.path()));
        std::ofstream(a / "x.txt") << "text\r\nwith bytes";
        EXPECT_EQ(read_file(a / "x.txt"), "text\r\nwith bytes");
        kept = a.path();
    }
    EXPECT_FALSE(fs::exists(kept));
}

}  // namespace
}  // namespace fovea::testing
