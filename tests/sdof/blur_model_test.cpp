#include "instruments/sdof/blur_function.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "instruments/sdof/camera.h"
#include "instruments/sdof/depth_of_field.h"

namespace fovea::instruments::sdof {
namespace {

constexpr std::int64_t kMs = 1'000'000;

TEST(BlurFunction, IsSharpFromTheThresholdUpStepsBelowItAndReachesTheMaximumAtZero) {
    const BlurFunction f{.threshold = 0.6f, .step = 3.0f, .max_blur = 15.0f};
    EXPECT_FLOAT_EQ(f.gradient(), 20.0f);  // (15 - 3) / 0.6
    EXPECT_EQ(f(1.0f), 0.0f);
    EXPECT_EQ(f(0.6f), 0.0f);
    EXPECT_NEAR(f(0.5999f), 3.0f, 0.01f);  // the step h just below t
    EXPECT_FLOAT_EQ(f(0.3f), 9.0f);        // linear: halfway down, halfway up
    EXPECT_FLOAT_EQ(f(0.0f), 15.0f);
    EXPECT_FLOAT_EQ(f(-2.0f), 15.0f);  // clamped
    EXPECT_EQ(f(7.0f), 0.0f);
    EXPECT_EQ(f(std::nanf("")), 0.0f);  // a bug upstream never hides an item
    const BlurFunction everything_sharp{.threshold = 0.0f};
    EXPECT_EQ(everything_sharp(0.0f), 0.0f);
}

TEST(BlurFunction, ValidatesWhatAUserWrote) {
    EXPECT_EQ(validate(BlurFunction{}), nullptr);
    EXPECT_NE(validate(BlurFunction{.threshold = 1.5f}), nullptr);
    EXPECT_NE(validate(BlurFunction{.step = -1.0f}), nullptr);
    EXPECT_NE(validate(BlurFunction{.step = 5.0f, .max_blur = 4.0f}), nullptr);
    EXPECT_NE(validate(BlurFunction{.slope = std::nanf("")}), nullptr);
}

TEST(BlurFunction, CalibrationRaisesTheStepToTheLeastVisibleBlur) {
    const BlurFunction f{.threshold = 0.5f, .step = 1.0f, .max_blur = 3.0f};
    const std::vector<float> r{0.1f, 0.9f};
    const Adapted a = adapt(f, Calibration{.min_visible_blur = 4.0f}, r);
    EXPECT_FLOAT_EQ(a.blur.step, 4.0f);
    EXPECT_FLOAT_EQ(a.blur.max_blur, 4.0f);  // never below the step
    EXPECT_GE(a.blur(0.49f), 4.0f);
    EXPECT_EQ(a.blur(0.9f), 0.0f);
}

TEST(BlurFunction, CalibrationSteepensTheGradientSoPresentLevelsStayApart) {
    const BlurFunction f{.threshold = 0.5f, .step = 2.0f, .max_blur = 12.0f};  // g = 20
    // Levels 0.40 and 0.38 would be 0.4 px apart; 1 px is needed.
    const std::vector<float> r{0.40f, 0.38f, 0.30f, 0.9f, std::nanf("")};
    const Adapted a = adapt(f, Calibration{.min_blur_difference = 1.0f}, r);
    EXPECT_TRUE(a.differences_visible);
    EXPECT_NEAR(a.blur(0.38f) - a.blur(0.40f), 1.0f, 1e-3f);
    EXPECT_LE(a.blur(0.30f), 12.0f);
    // Without a calibration nothing changes.
    EXPECT_FLOAT_EQ(adapt(f, {}, r).blur.gradient(), 20.0f);
    // Too many levels for b_max: as steep as b_max allows, and said so.
    const std::vector<float> crowded{0.0f, 0.01f, 0.02f, 0.49f};
    const Adapted tight = adapt(f, Calibration{.min_blur_difference = 1.0f}, crowded);
    EXPECT_FALSE(tight.differences_visible);
    EXPECT_FLOAT_EQ(tight.blur(0.0f), 12.0f);
    // A gentle enough default gradient is kept.
    const std::vector<float> spread{0.1f, 0.3f};
    EXPECT_FLOAT_EQ(adapt(f, Calibration{.min_blur_difference = 1.0f}, spread).blur.gradient(),
                    20.0f);
}

TEST(Camera, PhotoRealisticCameraPlacesItemsAtTheDepthOfTheirBlur) {
    const ThinLens lens{.diameter = 2.0, .focal_length = 1.0};
    const double focus = 10.0;
    EXPECT_DOUBLE_EQ(blur_at_depth(lens, focus, focus), 0.0);
    for (double b : {0.1, 0.5, 1.5}) {
        const double z = depth_for_blur(lens, b, focus);  // eq. 6.2
        EXPECT_GT(z, lens.focal_length);
        EXPECT_LT(z, focus);
        EXPECT_NEAR(blur_at_depth(lens, z, focus), b, 1e-12);  // eq. 6.1
    }
}

TEST(Camera, AdaptiveCameraRefocusesPerItem) {
    const ThinLens lens{.diameter = 2.0, .focal_length = 1.0};
    for (double z : {3.0, 8.0}) {
        for (double b : {0.0, 0.1, 0.25}) {  // at most D f / (z - f): 1 at z = 3, 0.29 at z = 8
            const double focus = focus_for_blur(lens, b, z);  // eq. 6.4
            EXPECT_GE(focus, z);
            EXPECT_NEAR(blur_at_depth(lens, z, focus), b, 1e-12);  // eq. 6.3
        }
    }
    // More blur than focusing at infinity gives (D f / (z - f) = 1 at z = 3).
    EXPECT_TRUE(std::isinf(focus_for_blur(lens, 1.5, 3.0)));
}

DepthOfFieldConfig config(bool auto_focus = false) {
    DepthOfFieldConfig c;
    c.blur = {.threshold = 0.5f, .step = 4.0f, .max_blur = 12.0f};
    c.transition_ns = 400 * kMs;
    c.auto_focus = auto_focus;
    c.auto_focus_after_ns = 5'000 * kMs;
    return c;
}

TEST(DepthOfField, AnimatesBlurNotRelevance) {
    DepthOfField dof(config());
    const std::vector<float> relevant{0.9f}, irrelevant{0.0f};
    EXPECT_EQ(dof.update(relevant, 0)[0], 0.0f);
    EXPECT_FALSE(dof.animating());
    dof.update(irrelevant, 1000 * kMs);
    // A quarter of the way in, interpolated relevance (0.675) would still be sharp;
    // interpolated blur is already on its way to 12 (smoothstep(0.25) = 0.15625).
    const float quarter = dof.update(irrelevant, 1100 * kMs)[0];
    EXPECT_NEAR(quarter, 12.0f * 0.15625f, 1e-4f);
    EXPECT_TRUE(dof.animating());
    EXPECT_NEAR(dof.update(irrelevant, 1200 * kMs)[0], 6.0f, 1e-4f);
    EXPECT_EQ(dof.update(irrelevant, 1400 * kMs)[0], 12.0f);
    EXPECT_FALSE(dof.animating());
}

TEST(DepthOfField, ARetargetStartsFromWhereTheItemIs) {
    DepthOfField dof(config());
    dof.update(std::vector<float>{0.9f}, 0);
    dof.update(std::vector<float>{0.0f}, 1000 * kMs);
    const float mid = dof.update(std::vector<float>{0.0f}, 1200 * kMs)[0];
    const float after = dof.update(std::vector<float>{0.9f}, 1200 * kMs)[0];  // back to sharp
    EXPECT_EQ(after, mid);                                                    // no jump
    EXPECT_LT(dof.update(std::vector<float>{0.9f}, 1300 * kMs)[0], mid);
    EXPECT_EQ(dof.update(std::vector<float>{0.9f}, 1600 * kMs)[0], 0.0f);
}

TEST(DepthOfField, FollowsADriftingRelevanceWithoutLagging) {
    // The DOI engine eases relevance in over time: the target blur moves a little each
    // frame. The blur keeps up (small changes are taken over at once).
    DepthOfField dof(config());
    dof.update(std::vector<float>{0.45f}, 0);
    float r = 0.45f;
    for (int frame = 1; frame <= 60; ++frame) {  // 16 ms frames, relevance falling
        r -= 0.005f;
        const float b = dof.update(std::vector<float>{r}, frame * 16 * kMs)[0];
        EXPECT_NEAR(b, config().blur(r), 0.25f) << "frame " << frame;
    }
}

TEST(DepthOfField, NewItemsStartAtTheirTarget) {
    DepthOfField dof(config());
    dof.update(std::vector<float>{0.9f}, 0);
    const auto b = dof.update(std::vector<float>{0.9f, 0.0f, 0.25f}, 10 * kMs);
    ASSERT_EQ(b.size(), 3u);
    EXPECT_EQ(b[1], 12.0f);
    EXPECT_EQ(b[2], 8.0f);
    EXPECT_FALSE(dof.animating());
}

TEST(DepthOfField, AutoFocusTurnsEverythingSharpAfterIdleTimeUntilActivity) {
    DepthOfField dof(config(true));
    const std::vector<float> r{0.9f, 0.0f};
    dof.update(r, 0);
    EXPECT_EQ(dof.update(r, 4'900 * kMs)[1], 12.0f);
    EXPECT_FALSE(dof.auto_focused());
    dof.update(r, 5'000 * kMs);
    EXPECT_TRUE(dof.auto_focused());
    EXPECT_EQ(dof.update(r, 5'400 * kMs)[1], 0.0f);  // after the transition: all sharp
    dof.note_activity(6'000 * kMs);
    dof.update(r, 6'000 * kMs);
    EXPECT_FALSE(dof.auto_focused());
    EXPECT_EQ(dof.update(r, 6'400 * kMs)[1], 12.0f);  // blurred again, animated back
    // Switched off: stays blurred however long nobody touches anything.
    DepthOfField off(config(false));
    off.update(r, 0);
    EXPECT_EQ(off.update(r, 60'000 * kMs)[1], 12.0f);
    EXPECT_FALSE(off.auto_focused());
}

TEST(DepthOfField, AChangeOfWhatIsRelevantEndsAutoFocus) {
    DepthOfField dof(config(true));
    dof.update(std::vector<float>{0.9f, 0.0f}, 0);
    dof.update(std::vector<float>{0.9f, 0.0f}, 6'000 * kMs);
    EXPECT_TRUE(dof.auto_focused());
    // The second item becomes relevant (an alarm raised its DOI), the first not.
    dof.update(std::vector<float>{0.2f, 0.8f}, 7'000 * kMs);
    EXPECT_FALSE(dof.auto_focused());
    const auto b = dof.update(std::vector<float>{0.2f, 0.8f}, 7'400 * kMs);
    EXPECT_GT(b[0], 4.0f);
    EXPECT_EQ(b[1], 0.0f);
}

TEST(DepthOfField, CalibrationIsApplied) {
    auto c = config();
    c.calibration = {.min_visible_blur = 6.0f, .min_blur_difference = 0.0f};
    DepthOfField dof(c);
    EXPECT_GE(dof.update(std::vector<float>{0.45f}, 0)[0], 6.0f);
}

TEST(DepthOfField, AClockGoingBackwardsEndsAnimations) {
    DepthOfField dof(config());
    dof.update(std::vector<float>{0.9f}, 1000 * kMs);
    dof.update(std::vector<float>{0.0f}, 2000 * kMs);
    EXPECT_EQ(dof.update(std::vector<float>{0.0f}, 10 * kMs)[0], 12.0f);
}

}  // namespace
}  // namespace fovea::instruments::sdof
