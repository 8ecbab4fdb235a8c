#include "instruments/scale.h"

#include <gtest/gtest.h>

#include <cmath>

#include "instruments/label_layout.h"

namespace fovea::instruments {
namespace {

TEST(NiceTicks, StepsAreOneTwoOrFiveTimesAPowerOfTen) {
    EXPECT_EQ(nice_ticks(0, 100, 6), (std::vector<double>{0, 20, 40, 60, 80, 100}));
    EXPECT_EQ(nice_ticks(40, 130, 6), (std::vector<double>{40, 60, 80, 100, 120}));
    EXPECT_EQ(nice_ticks(0, 6000, 7), (std::vector<double>{0, 1000, 2000, 3000, 4000, 5000, 6000}));
    EXPECT_EQ(nice_ticks(-1, 1, 5), (std::vector<double>{-1, -0.5, 0, 0.5, 1}));
}

TEST(NiceTicks, AnEmptyOrInvertedRangeHasNoTicks) {
    EXPECT_TRUE(nice_ticks(5, 5, 6).empty());
    EXPECT_TRUE(nice_ticks(10, 0, 6).empty());
    EXPECT_TRUE(nice_ticks(0, 10, 1).empty());
}

TEST(ValueToAngle, GaugeSweepsClockwiseFromLowerLeftToLowerRight) {
    EXPECT_DOUBLE_EQ(value_to_angle_deg(0, 0, 100), 225.0);
    EXPECT_DOUBLE_EQ(value_to_angle_deg(100, 0, 100), -45.0);
    EXPECT_DOUBLE_EQ(value_to_angle_deg(50, 0, 100), 90.0);  // straight up
    EXPECT_DOUBLE_EQ(value_to_angle_deg(25, 0, 100), 157.5);
    EXPECT_DOUBLE_EQ(value_to_angle_deg(3000, 0, 6000), 90.0);
}

TEST(ValueToAngle, ValuesOutsideTheScaleStopAtItsEnds) {
    EXPECT_DOUBLE_EQ(value_to_angle_deg(-20, 0, 100), 225.0);
    EXPECT_DOUBLE_EQ(value_to_angle_deg(250, 0, 100), -45.0);
    EXPECT_DOUBLE_EQ(value_to_angle_deg(NAN, 0, 100), 225.0);
}

TEST(FormatValue, DecimalHexadecimalAndBinary) {
    EXPECT_EQ(format_value(87.25, NumberBase::Decimal, 1), "87.2");  // round half to even in printf
    EXPECT_EQ(format_value(87.26, NumberBase::Decimal, 1), "87.3");
    EXPECT_EQ(format_value(-0.01, NumberBase::Decimal, 1), "0.0");  // no "-0.0"
    EXPECT_EQ(format_value(3054, NumberBase::Hexadecimal, 0), "0xBEE");
    EXPECT_EQ(format_value(3054, NumberBase::Hexadecimal, 0, 4), "0x0BEE");
    EXPECT_EQ(format_value(-31, NumberBase::Hexadecimal, 0), "-0x1F");
    EXPECT_EQ(format_value(165, NumberBase::Binary, 0), "0b1010 0101");
    EXPECT_EQ(format_value(5, NumberBase::Binary, 0, 6), "0b00 0101");
    EXPECT_EQ(format_value(0, NumberBase::Binary, 0), "0b0");
    EXPECT_EQ(format_value(NAN, NumberBase::Decimal, 1), "--");
}

TEST(FormatTick, UsesAsFewDecimalsAsTheStepNeeds) {
    EXPECT_EQ(format_tick(20, 20), "20");
    EXPECT_EQ(format_tick(0.5, 0.5), "0.5");
    EXPECT_EQ(format_tick(0.25, 0.05), "0.25");
}

// ---- label placement ------------------------------------------------------------------

void expect_no_overlap(const std::vector<double>& desired, const std::vector<double>& placed,
                       double extent) {
    std::vector<std::size_t> order(desired.size());
    for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
    std::stable_sort(order.begin(), order.end(),
                     [&](auto a, auto b) { return desired[a] < desired[b]; });
    for (std::size_t i = 1; i < order.size(); ++i)
        EXPECT_GE(placed[order[i]] - placed[order[i - 1]], extent - 1e-9)
            << "labels " << order[i - 1] << " and " << order[i];
}

TEST(PlaceLabels, LabelsFarApartStayWhereTheyWant) {
    const std::vector<double> want{10, 50, 90};
    EXPECT_EQ(place_labels(want, 12, 0, 100), want);
}

TEST(PlaceLabels, EqualValuesArePackedAroundTheirCommonPosition) {
    const std::vector<double> want{50, 50, 50, 50};
    const auto got = place_labels(want, 10, 0, 100);
    expect_no_overlap(want, got, 10);
    EXPECT_DOUBLE_EQ((got[0] + got[1] + got[2] + got[3]) / 4,
                     50.0);          // centred on the wish (least squares)
    EXPECT_DOUBLE_EQ(got[0], 35.0);  // stable order among equals
    EXPECT_DOUBLE_EQ(got[3], 65.0);
}

TEST(PlaceLabels, OrderFollowsTheValuesAndClustersMergeInChains) {
    const std::vector<double> want{30, 22, 26, 70, 64};
    const auto got = place_labels(want, 10, 0, 100);
    expect_no_overlap(want, got, 10);
    EXPECT_LT(got[1], got[2]);
    EXPECT_LT(got[2], got[0]);
    EXPECT_LT(got[4], got[3]);
    EXPECT_NEAR(got[1] + got[2] + got[0], 22 + 26 + 30, 1e-9);  // the cluster's mean is kept
}

TEST(PlaceLabels, LabelsStayInsideTheBoundsWhenTheyFit) {
    const std::vector<double> want{1, 2, 99};
    const auto got = place_labels(want, 10, 0, 100);
    expect_no_overlap(want, got, 10);
    EXPECT_DOUBLE_EQ(got[0], 5.0);
    EXPECT_DOUBLE_EQ(got[1], 15.0);
    EXPECT_DOUBLE_EQ(got[2], 95.0);
}

TEST(PlaceLabels, ManyLabelsNeverOverlapEvenWhenCrowded) {
    std::vector<double> want;
    for (int i = 0; i < 40; ++i) want.push_back((i * 37) % 23);  // a crowd of repeated wishes
    const auto got = place_labels(want, 3, 0, 200);
    expect_no_overlap(want, got, 3);
    for (double g : got) {
        EXPECT_GE(g, 1.5 - 1e-9);
        EXPECT_LE(g, 198.5 + 1e-9);
    }
}

}  // namespace
}  // namespace fovea::instruments
