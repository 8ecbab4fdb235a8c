// Behaviour of Instrument besides its pictures: the static-layer cache, dirty
// tracking, history sampling, the collective value, the actual-value displays.

#include "instruments/instrument.h"

#include <gtest/gtest.h>

#include "instruments/detail/painters.h"
#include "tests/instruments/fixtures.h"

namespace fovea::instruments::test {
namespace {

using models::Quality;
using models::QualityReason;

TEST(StaticCache, TheStaticLayerIsRenderedOncePerSizeAndPixelRatio) {
    Instrument gauge(spec(Kind::Gauge, "Engine", {source("rpm", "rpm", 0, 6000)}));
    Inputs in;
    in.add(1000);
    for (int i = 0; i < 5; ++i) {
        in.sources[0].value = 1000 + 500 * i;
        (void)draw(gauge, in);
    }
    EXPECT_EQ(gauge.static_renders(), 1u);
    (void)draw(gauge, in, 1.0, QSizeF(120, 120));
    EXPECT_EQ(gauge.static_renders(), 2u);
    (void)draw(gauge, in, 2.0, QSizeF(120, 120));
    EXPECT_EQ(gauge.static_renders(), 3u);
    (void)draw(gauge, in, 2.0, QSizeF(120, 120));
    EXPECT_EQ(gauge.static_renders(), 3u);
}

TEST(StaticCache, CachedAndUncachedPaintingLookTheSame) {
    Instrument cached(spec(Kind::Bar, "Coolant", {source("c", "°C", 40, 130)}));
    Instrument naive(spec(Kind::Bar, "Coolant", {source("c", "°C", 40, 130)}));
    naive.set_static_cache(false);
    Inputs in;
    in.add(92).with_history(history_of([](double ago) { return 92 - 2 * ago; }));
    const QImage a = draw(cached, in), b = draw(naive, in);
    EXPECT_LT(differing_fraction(a, b), 0.001);
    (void)draw(naive, in);
    EXPECT_EQ(naive.static_renders(), 2u);  // the baseline redraws its static layer every time
}

TEST(DirtyTracking, OnlyAChangedInputNeedsARepaint) {
    Instrument numeric(spec(Kind::Numeric, "Coolant", {source("c", "°C", 40, 130)}));
    Inputs in;
    in.add(92);
    EXPECT_TRUE(numeric.needs_repaint(in.frame()));
    (void)draw(numeric, in);
    EXPECT_FALSE(numeric.needs_repaint(in.frame()));
    in.now += kSecond;  // time alone changes nothing on a numeric
    EXPECT_FALSE(numeric.needs_repaint(in.frame()));
    in.sources[0].value = 93;
    EXPECT_TRUE(numeric.needs_repaint(in.frame()));
    in.sources[0].value = 92;
    in.sources[0].quality = Quality::uncertain(QualityReason::Stale);
    EXPECT_TRUE(numeric.needs_repaint(in.frame()));
    in.sources[0].quality = {};
    in.sources[0].alarm = models::AlarmPriority::Low;
    EXPECT_TRUE(numeric.needs_repaint(in.frame()));
}

TEST(DirtyTracking, AnUnacknowledgedAlarmRepaintsAtEachFlashPhase) {
    Instrument numeric(spec(Kind::Numeric, "Coolant", {source("c", "°C", 40, 130)}));
    Inputs in;
    in.add(118, {}, models::AlarmPriority::High, true);
    (void)draw(numeric, in);
    in.now += 100'000'000;
    EXPECT_FALSE(numeric.needs_repaint(in.frame()));
    in.now = kNow + 500'000'000;
    EXPECT_TRUE(numeric.needs_repaint(in.frame()));
}

TEST(DirtyTracking, HistoryMarksMoveOnlyAtTheirStepBoundaries) {
    Instrument bar(
        spec(Kind::Bar, "Level", {source("l", "%", 0, 100)}));  // 10 s, 10 marks: 1 s steps
    Inputs in;
    in.add(50).with_history(history_of([](double) { return 50.0; }));
    in.now = kNow + 100'000'000;
    (void)draw(bar, in);
    in.now = kNow + 900'000'000;
    EXPECT_FALSE(bar.needs_repaint(in.frame()));
    in.now = kNow + kSecond;
    EXPECT_TRUE(bar.needs_repaint(in.frame()));
}

TEST(DirtyTracking, MultiBarDisplaysGlideToTheirValueThenRest) {
    Instrument multibar(spec(Kind::MultiBar, "W", {source("a"), source("b")}));
    Inputs in;
    in.add(20).add(30);
    (void)draw(multibar, in);
    in.sources[0].value = 80;
    in.now += 20'000'000;
    (void)draw(multibar, in);
    // Still gliding: the display sits between the old and the new value.
    EXPECT_TRUE(multibar.needs_repaint(in.frame()));
    for (int i = 0; i < 200; ++i) {
        in.now += 20'000'000;
        (void)draw(multibar, in);
    }
    EXPECT_FALSE(multibar.needs_repaint(in.frame()));
}

TEST(HistorySampling, MarksAreTheLastSampleAtOrBeforeEachGridTime) {
    const auto h =
        history_of([](double ago) { return 100 - 10 * ago; });  // 100 now, 90 a second ago ...
    const auto v = detail::history_values(h, 100.0, kNow, 10 * kSecond, 10);
    ASSERT_EQ(v.size(), 10u);
    EXPECT_DOUBLE_EQ(v[0], 100.0);  // the current value
    for (std::size_t k = 1; k < v.size(); ++k)
        EXPECT_NEAR(v[k], 100 - 10 * static_cast<double>(k - 1), 1e-9) << k;
    // A history shorter than the window leaves the older marks empty.
    const std::vector<models::Sample> shortened(h.end() - 25, h.end());  // the last 2.4 s
    const auto s = detail::history_values(shortened, 100.0, kNow, 10 * kSecond, 10);
    EXPECT_FALSE(std::isnan(s[3]));
    EXPECT_TRUE(std::isnan(s[4]));
}

TEST(HistorySampling, BadSamplesLeaveAHole) {
    auto h = history_of([](double) { return 40.0; });
    for (auto& s : h) s.quality = Quality::bad(QualityReason::NoCommunication);
    const auto v = detail::history_values(h, 40.0, kNow, 10 * kSecond, 10);
    for (std::size_t k = 1; k < v.size(); ++k) EXPECT_TRUE(std::isnan(v[k]));
}

TEST(Collective, MeanOfUsableSourcesWorstQualityHighestAlarm) {
    Inputs in;
    in.add(10)
        .add(20, Quality::uncertain(QualityReason::Stale), models::AlarmPriority::Low)
        .add(999, Quality::bad(QualityReason::SensorFailure))
        .add(30, {}, models::AlarmPriority::High, true);
    const auto c = detail::collect(in.frame().sources, ValidRange{0, 25, ""});
    EXPECT_DOUBLE_EQ(c.value, 20.0);  // the bad 999 is left out
    EXPECT_TRUE(c.quality.is_bad());
    EXPECT_EQ(c.alarm, models::AlarmPriority::High);
    EXPECT_TRUE(c.unacknowledged);
    EXPECT_FALSE(c.in_valid_range);  // 30 is above 25
    EXPECT_FALSE(c.ok());
}

TEST(ValueDisplays, MultiGaugeDisplaysNeverOverlapEvenForEqualValues) {
    Instrument multigauge(
        spec(Kind::MultiGauge, "W", {source("a"), source("b"), source("c"), source("d")}));
    Inputs in;
    in.add(50).add(50).add(51).add(50);
    (void)draw(multigauge, in);
    const auto& r = multigauge.value_display_rects();
    ASSERT_EQ(r.size(), 4u);
    for (std::size_t i = 0; i < r.size(); ++i)
        for (std::size_t j = i + 1; j < r.size(); ++j)
            EXPECT_FALSE(r[i].intersects(r[j])) << i << " and " << j;
}

TEST(ValueDisplays, MultiBarDisplaysNeverOverlapAndFollowTheirValue) {
    Instrument multibar(
        spec(Kind::MultiBar, "W", {source("a"), source("b"), source("c"), source("d")}));
    Inputs in;
    in.add(50).add(50).add(50.5).add(90);
    (void)draw(multibar, in);
    const auto& r = multibar.value_display_rects();
    ASSERT_EQ(r.size(), 4u);
    for (std::size_t i = 0; i < r.size(); ++i)
        for (std::size_t j = i + 1; j < r.size(); ++j)
            EXPECT_FALSE(r[i].intersects(r[j])) << i << " and " << j;
    EXPECT_LT(r[3].center().y(), r[0].center().y());  // 90 is drawn above 50
}

TEST(Gauge, TheNeedlePointsAtTheValue) {
    Instrument gauge(spec(Kind::Gauge, "G", {source("g", "", 0, 100)}, no_history()));
    Inputs in;
    in.add(50);  // straight up
    const QImage up = draw(gauge, in);
    in.sources[0].value = 100;  // lower right
    const QImage right = draw(gauge, in);
    // The dial's centre is at (4 + 75, 4 + 78); probe 45 px out along each direction.
    const QPoint c(79, 82);
    auto bright = [](const QImage& img, QPoint p) { return qGray(img.pixel(p)) > 180; };
    EXPECT_TRUE(bright(up, c + QPoint(0, -45)));
    EXPECT_FALSE(bright(right, c + QPoint(0, -45)));
    EXPECT_TRUE(bright(right, c + QPoint(32, 32)));
}

TEST(Bar, TheFillReachesTheValue) {
    Instrument bar(spec(Kind::Bar, "B", {source("b", "", 0, 100)}, no_history()));
    Inputs in;
    in.add(25);
    const QImage quarter = draw(bar, in);
    in.sources[0].value = 75;
    const QImage three_quarters = draw(bar, in);
    // Probe inside the track, half way up: filled only at 75.
    const QPoint mid(20, 4 + 95);
    EXPECT_LT(qGray(quarter.pixel(mid)), 80);
    EXPECT_GT(qGray(three_quarters.pixel(mid)), 120);
}

}  // namespace
}  // namespace fovea::instruments::test

namespace fovea::instruments::test {
namespace {

// Every kind, at sizes from tiny to large and device pixel ratios 1 and 2, with inputs
// a live board produces (no value yet, NaN, infinities, values far outside the scale,
// bad and stale sources, empty histories): each paints without crashing and leaves
// nothing but the panel's own pixels outside its rectangle.
TEST(Robustness, EveryKindPaintsAnyInputAtAnySize) {
    const Kind kinds[] = {Kind::Led,  Kind::Numeric, Kind::Bar,      Kind::Gauge,     Kind::Icon,
                          Kind::Text, Kind::Trace,   Kind::MultiBar, Kind::MultiGauge};
    const double values[] = {NAN, -1e300, 1e300, INFINITY, -INFINITY, 0.0, 50.0, -7.5};
    const QSizeF sizes[] = {{8, 8}, {30, 20}, {300, 240}};
    std::size_t painted = 0;
    for (Kind kind : kinds) {
        Options o;
        o.intervals = {{10, "low", Icon::TrafficGreen}, {INFINITY, "high", Icon::TrafficRed}};
        InstrumentSpec s = spec(kind, "A caption far too long for any of these rectangles",
                                {source("a", "unit", -10, 10), source("b", "unit", 0, 1000)}, o);
        s.valid = {-5, 5, ""};
        Instrument inst(s);
        for (double v : values)
            for (const QSizeF& size : sizes)
                for (double dpr : {1.0, 2.0}) {
                    Inputs in;
                    in.add(v, Quality::bad(QualityReason::DeviceFailure),
                           models::AlarmPriority::Critical, true)
                        .add(v, Quality::uncertain(QualityReason::Stale))
                        .with_history(history_of([v](double ago) { return v * ago; }));
                    const QImage img = draw(inst, in, dpr, size);
                    // The 4 px margin around the instrument stays the board's colour.
                    EXPECT_EQ(img.pixel(QPoint(1, 1)), QColor(0x1e, 0x1f, 0x21).rgb());
                    EXPECT_EQ(img.pixel(QPoint(img.width() - 2, img.height() - 2)),
                              QColor(0x1e, 0x1f, 0x21).rgb());
                    ++painted;
                }
        // No sources at all: a configuration error is shown, not a crash.
        Instrument empty(spec(kind, "empty", {}));
        Inputs none;
        (void)draw(empty, none);
    }
    EXPECT_EQ(painted, 9u * 8u * 3u * 2u);
}

TEST(Robustness, AnEmptyGroupGetsAnLedThatSaysFault) {
    Instrument led(spec(Kind::Led, "nothing", {}));
    Inputs none;
    const QImage img = draw(led, none);
    EXPECT_GT(differing_fraction(img, draw(led, none.add(1))), 0.01);
}

}  // namespace
}  // namespace fovea::instruments::test
