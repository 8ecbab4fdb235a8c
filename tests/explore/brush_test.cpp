#include "instruments/explore/brush.h"

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "instruments/explore/brush_eval.h"
#include "tests/explore/test_table.h"

namespace fovea::instruments::explore {
namespace {

using testing::make_table;

std::vector<float> doi_of(const std::string& expr, const ItemTable& table) {
    auto brush = parse_brush(expr);
    EXPECT_TRUE(brush.has_value()) << expr << ": " << (brush ? "" : brush.error().str());
    if (!brush) return {};
    auto bound = BoundBrush::bind(*brush, table);
    EXPECT_TRUE(bound.has_value()) << expr;
    if (!bound) return {};
    auto doi = bound->evaluate(table);
    // One item at a time agrees with the block evaluation.
    for (std::size_t i = 0; i < table.size(); ++i)
        EXPECT_EQ(bound->evaluate_item(table, i), doi[i]) << expr << " item " << i;
    return doi;
}

void expect_doi(const std::vector<float>& got, const std::vector<float>& want) {
    ASSERT_EQ(got.size(), want.size());
    for (std::size_t i = 0; i < want.size(); ++i)
        EXPECT_NEAR(got[i], want[i], 1e-6) << "item " << i;
}

ItemTable ramp() {
    return make_table({{"S", {0, 1, 2, 3, 4, 5, 6, 7}}});
}

TEST(Brush, SharpRangeIncludesBothEnds) {
    expect_doi(doi_of("range(S, 2, 4)", ramp()), {0, 0, 1, 1, 1, 0, 0, 0});
    expect_doi(doi_of("range(S, 3, 3)", ramp()), {0, 0, 0, 1, 0, 0, 0, 0});
}

TEST(Brush, SmoothRangeFallsLinearlyToZeroAtTheFalloff) {
    // F = 2: 1 - distance / 2 outside [2, 4]; 0 at LO - F and HI + F exactly.
    expect_doi(doi_of("range(S, 2, 4, 2)", ramp()), {0, 0.5f, 1, 1, 1, 0.5f, 0, 0});
    expect_doi(doi_of("range(S, 2, 4, 4)", ramp()), {0.5f, 0.75f, 1, 1, 1, 0.75f, 0.5f, 0.25f});
}

TEST(Brush, LukasiewiczAndIsBoundedDifference) {
    // x = smooth [2,4] F 2, y = [3,7]: max(0, x + y - 1).
    expect_doi(doi_of("and(range(S, 2, 4, 2), range(S, 3, 7))", ramp()),
               {0, 0, 0, 1, 1, 0.5f, 0, 0});
}

TEST(Brush, LukasiewiczOrIsBoundedSum) {
    // x + y above 1 is cut at 1 (items 1, 5: 0.5 + 1); disjoint parts add up.
    expect_doi(doi_of("or(range(S, 2, 4, 2), range(S, 1, 5))", ramp()), {0, 1, 1, 1, 1, 1, 0, 0});
    expect_doi(doi_of("or(range(S, 0, 0), range(S, 7, 7))", ramp()), {1, 0, 0, 0, 0, 0, 0, 1});
    expect_doi(doi_of("or(range(S, 0, 2, 2), range(S, 3, 3, 2))", ramp()),
               {1, 1, 1, 1, 0.5f, 0, 0, 0});
}

TEST(Brush, NotIsOneMinus) {
    expect_doi(doi_of("not(range(S, 2, 4, 2))", ramp()), {1, 0.5f, 0, 0, 0, 0.5f, 1, 1});
    expect_doi(doi_of("not(not(range(S, 2, 4)))", ramp()), {0, 0, 1, 1, 1, 0, 0, 0});
}

TEST(Brush, MissingValuesAreOutsideEveryRange) {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    const ItemTable t = make_table({{"S", {1, nan, 3}}});
    expect_doi(doi_of("range(S, 0, 10, 5)", t), {1, 0, 1});
    expect_doi(doi_of("not(range(S, 0, 10))", t), {0, 1, 0});
}

// A: 0..10 and B: 100..300 normalised to [0, 1]: a = 0, 1, .5, 1, 0 and b = 0, 1, 1, 0, 1,
// so b - a = 0, 0, .5, -1, 1 and the angles are 0, 0, 26.57, -45, 45 degrees. Without the
// normalisation every slope would be near 90 degrees.
ItemTable angled() {
    return make_table({{"A", {0, 10, 5, 10, 0}}, {"B", {100, 300, 300, 100, 300}}});
}

TEST(Brush, AngleNormalisesEachAxisByItsRange) {
    expect_doi(doi_of("angle(A, B, 0, 30)", angled()), {1, 1, 1, 0, 0});
    expect_doi(doi_of("angle(A, B, 26, 27)", angled()), {0, 0, 1, 0, 0});
    expect_doi(doi_of("angle(A, B, 27, 45)", angled()), {0, 0, 0, 0, 1});
}

TEST(Brush, AngleBoundsAreInclusiveAtPlusMinus45) {
    expect_doi(doi_of("angle(A, B, -45, -45)", angled()), {0, 0, 0, 1, 0});
    expect_doi(doi_of("angle(A, B, 45, 45)", angled()), {0, 0, 0, 0, 1});
    expect_doi(doi_of("angle(A, B, -45, 45)", angled()), {1, 1, 1, 1, 1});
    expect_doi(doi_of("angle(A, B, 0, 0)", angled()), {1, 1, 0, 0, 0});
}

TEST(Brush, AngleFromBToAIsTheOppositeAngle) {
    expect_doi(doi_of("angle(B, A, -45, -27)", angled()), {0, 0, 0, 0, 1});
}

TEST(Brush, ManyItemsAcrossBlocksAndThreadsMatchOneByOne) {
    std::vector<double> s(20'000);
    for (std::size_t i = 0; i < s.size(); ++i) s[i] = std::sin(0.001 * i) * 100;
    const ItemTable t = make_table({{"S", s}});
    const auto doi = doi_of("or(range(S, -10, 10, 5), not(range(S, -90, 90, 3)))", t);
    ASSERT_EQ(doi.size(), s.size());
    EXPECT_GT(doi[0], 0.99f);  // sin(0) = 0 is inside
}

struct BadExpression {
    const char* text;
    const char* message;  // the whole "expr:col: error: ..." line
};

class BrushErrors : public ::testing::TestWithParam<BadExpression> {};

TEST_P(BrushErrors, AreLocatedByColumn) {
    const auto parsed = parse_brush(GetParam().text);
    ASSERT_FALSE(parsed.has_value()) << GetParam().text;
    EXPECT_EQ(parsed.error().str(), GetParam().message);
}

INSTANTIATE_TEST_SUITE_P(
    Syntax, BrushErrors,
    ::testing::Values(
        BadExpression{"", "expr:1: error: the expression is empty"},
        BadExpression{"rnage(S, 1, 2)",
                      "expr:1: error: unknown brush 'rnage' (expected range, angle, and, or, "
                      "not)"},
        BadExpression{"range(S, 2)",
                      "expr:11: error: range() takes 3 or 4 arguments (signal, low, high[, "
                      "falloff]): too few arguments"},
        BadExpression{"range(S, 5, 1)", "expr:10: error: range() low (5) is above high (1)"},
        BadExpression{"range(S, 1, x)", "expr:13: error: expected a number (high), found 'x'"},
        BadExpression{"range(S, 1, 2, -1)",
                      "expr:16: error: the falloff of range() must not be negative (-1)"},
        BadExpression{"range(S, 1, 2, 3, 4)",
                      "expr:17: error: range() takes 3 or 4 arguments (signal, low, high[, "
                      "falloff]): too many arguments"},
        BadExpression{"range(S, 1, 2) extra",
                      "expr:16: error: unexpected 'extra' after the expression"},
        BadExpression{"and(range(S, 1, 2))",
                      "expr:19: error: and() takes two brushes: too few arguments"},
        BadExpression{"not(range(S, 1, 2), range(S, 1, 2))",
                      "expr:19: error: not() takes one brush: too many arguments"},
        BadExpression{"range(\"S, 1, 2)",
                      "expr:7: error: the quoted name is not closed (a '\"' is missing)"},
        BadExpression{"range(S, 1e999, 2)", "expr:10: error: '1e999' is not a number"},
        BadExpression{"range(S; 1, 2)", "expr:8: error: unexpected character ';'"},
        BadExpression{"angle(A, B, 10, -10)",
                      "expr:13: error: angle() low (10 deg) is above high (-10 deg)"},
        BadExpression{"range(range(S, 1, 2), 1, 2)",
                      "expr:7: error: expected a signal name, found a call of 'range'"},
        BadExpression{"and(S, range(S, 1, 2))",
                      "expr:5: error: unknown brush 'S' (expected range, angle, and, or, not)"},
        BadExpression{"and(range(S, 1, 2), \"S\")",
                      "expr:21: error: expected a brush (range, angle, and, or, not), found "
                      "\"S\""}));

TEST(Brush, UnknownSignalIsAnErrorAtItsName) {
    const ItemTable t = ramp();
    const auto brush = parse_brush("and(range(S, 1, 2), range(T, 1, 2))");
    ASSERT_TRUE(brush.has_value());
    const auto bound = BoundBrush::bind(*brush, t);
    ASSERT_FALSE(bound.has_value());
    EXPECT_EQ(bound.error().str(), "expr:27: error: 'T' is not one of the explored signals (S)");
}

TEST(Brush, QuotedNamesHoldAnyText) {
    const ItemTable t = make_table({{"engine speed (rpm)", {1, 5}}});
    expect_doi(doi_of("range(\"engine speed (rpm)\", 0, 2)", t), {1, 0});
}

TEST(Brush, FormatReadsBackToTheSameBrush) {
    for (const char* text : {"range(S, 2, 4)", "range(S,2.5,4e3,0.125)", "angle(A,B,-45,12.5)",
                             "and(or(range(S,1,2),not(range(\"a b\",0,1))),angle(A,B,0,1))",
                             "range(\"range\", -1, 1)"}) {
        const auto first = parse_brush(text);
        ASSERT_TRUE(first.has_value()) << text;
        const std::string formatted = format_brush(*first);
        const auto again = parse_brush(formatted);
        ASSERT_TRUE(again.has_value()) << formatted;
        EXPECT_EQ(format_brush(*again), formatted);
        EXPECT_EQ(again->signal_names, first->signal_names);
        EXPECT_EQ(again->lo, first->lo);
        EXPECT_EQ(again->hi, first->hi);
        EXPECT_EQ(again->falloff, first->falloff);
    }
    EXPECT_EQ(format_brush(*parse_brush("range( S ,2 , 4,0)")), "range(S, 2, 4)");
}

TEST(Brush, SignalsAreListedOnceInOrder) {
    const auto b = parse_brush("and(range(B, 1, 2), or(angle(A, B, 0, 1), range(C, 0, 1)))");
    ASSERT_TRUE(b.has_value());
    EXPECT_EQ(brush_signals(*b), (std::vector<std::string>{"B", "A", "C"}));
}

TEST(Brush, CompositeNamesComeFromTheirParts) {
    using Kind = BrushNode::Kind;
    EXPECT_EQ(composite_name(Kind::Not, {"hot"}), "not hot");
    EXPECT_EQ(composite_name(Kind::And, {"hot", "slow"}), "hot and slow");
    EXPECT_EQ(composite_name(Kind::And, {"hot or cold", "slow"}), "(hot or cold) and slow");
}

}  // namespace
}  // namespace fovea::instruments::explore
