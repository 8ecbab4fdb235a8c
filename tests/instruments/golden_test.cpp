// Golden images: each kind, each history shape, each quality overlay, each alarm
// priority, the valid-range warning, scale / actual-value / background options, and
// device pixel ratio 2. Besides matching the stored images, each test checks a
// property a person would see (colour only when abnormal, shapes that differ).

#include <gtest/gtest.h>

#include <filesystem>

#include <QFontInfo>

#include "instruments/style.h"
#include "tests/instruments/fixtures.h"

namespace fovea::instruments::test {
namespace {

using models::Quality;
using models::QualityReason;

TEST(InstrumentFont, TheFontIsDejaVuSansAndNotAFallback) {
    const QFontInfo info(style::font(11));
    EXPECT_EQ(info.family().toStdString(), "DejaVu Sans");
    EXPECT_EQ(info.pixelSize(), 11);
}

// ---- kinds ------------------------------------------------------------------------------

TEST(InstrumentKinds, BarGaugeLedNumericTraceIconTextMatchTheirGoldens) {
    {
        Instrument bar(
            spec(Kind::Bar, "Coolant", {source("coolant", "°C", 40, 130)}, no_history()));
        Inputs in;
        in.add(92.0);
        const QImage img = draw(bar, in);
        EXPECT_GOLDEN("kind_bar", img);
        EXPECT_LT(saturated_fraction(img), 0.001)
            << "a normal value must not be coloured (ISA-101)";
    }
    {
        Instrument gauge(
            spec(Kind::Gauge, "Engine", {source("rpm", "rpm", 0, 6000)}, no_history()));
        Inputs in;
        in.add(3200);
        const QImage img = draw(gauge, in);
        EXPECT_GOLDEN("kind_gauge", img);
        EXPECT_LT(saturated_fraction(img), 0.001);
    }
    for (const auto& [name, base, value] :
         {std::tuple{"kind_numeric_dec", NumberBase::Decimal, 87.25},
          std::tuple{"kind_numeric_hex", NumberBase::Hexadecimal, 3054.0},
          std::tuple{"kind_numeric_bin", NumberBase::Binary, 165.0}}) {
        Options o;
        o.base = base;
        o.decimals = 2;
        o.digits = base == NumberBase::Binary ? 8 : 4;
        Instrument numeric(spec(Kind::Numeric, "Status word", {source("w", "kPa", 0, 4096)}, o));
        Inputs in;
        in.add(value);
        EXPECT_GOLDEN(name, draw(numeric, in));
    }
    {
        Options o;
        o.intervals = {{60, "cold", Icon::TrafficGreen},
                       {100, "warm", Icon::TrafficAmber},
                       {INFINITY, "hot", Icon::TrafficRed}};
        Instrument icon(spec(Kind::Icon, "Oil", {source("oil")}, o));
        Instrument text(spec(Kind::Text, "Oil state", {source("oil")}, o));
        Inputs warm;
        warm.add(80);
        EXPECT_GOLDEN("kind_icon_traffic_amber", draw(icon, warm));
        EXPECT_GOLDEN("kind_text_warm", draw(text, warm));
        Inputs cold;
        cold.add(20);
        const QImage green = draw(icon, cold);
        EXPECT_GOLDEN("kind_icon_traffic_green", green);
        EXPECT_GT(differing_fraction(green, draw(icon, warm)), 0.02) << "the lit lamp must move";
    }
    {
        Options o;
        o.intervals = {{0.5, "", Icon::Cross}, {INFINITY, "", Icon::Check}};
        Instrument icon(spec(Kind::Icon, "Pump", {source("pump", "", 0, 1)}, o));
        Inputs on;
        on.add(1);
        EXPECT_GOLDEN("kind_icon_check", draw(icon, on));
    }
}

TEST(InstrumentKinds, LedHasTwoStatesThatDifferInShapeAndText) {
    Instrument ok_led(spec(Kind::Led, "Wheel speeds", {source("a"), source("b")}));
    Inputs ok;
    ok.add(50).add(51);
    Inputs fault;
    fault.add(50).add(51, {}, models::AlarmPriority::High);
    const QImage ok_img = draw(ok_led, ok);
    const QImage fault_img = draw(ok_led, fault);
    EXPECT_GOLDEN("kind_led_ok", ok_img);
    EXPECT_GOLDEN("kind_led_fault_high", fault_img);
    EXPECT_LT(saturated_fraction(ok_img), 0.001);
    EXPECT_GT(saturated_fraction(fault_img), 0.03);

    Options value_mode;
    value_mode.led = LedMode::Value;
    Instrument lamp(spec(Kind::Led, "Brake light", {source("brake", "", 0, 1)}, value_mode));
    Inputs on;
    on.add(1.0);
    Inputs off;
    off.add(0.0);
    const QImage on_img = draw(lamp, on), off_img = draw(lamp, off);
    EXPECT_GOLDEN("kind_led_on", on_img);
    EXPECT_GOLDEN("kind_led_off", off_img);
    EXPECT_GT(differing_fraction(on_img, off_img), 0.05);
}

TEST(InstrumentKinds, TraceHasAScalePerSourceAndMatchesItsGolden) {
    Options o;
    o.history_ns = 10 * kSecond;
    Instrument trace(spec(Kind::Trace, "Drive",
                          {source("speed", "km/h", 0, 200), source("rpm", "rpm", 0, 6000),
                           source("coolant", "°C", 40, 120)},
                          o));
    Inputs in;
    in.add(120).with_history(history_of([](double ago) { return 120 - 8 * ago; }));
    in.add(2500).with_history(history_of([](double ago) { return 2500 + 1200 * std::sin(ago); }));
    in.add(90).with_history(
        history_of([](double ago) { return ago > 4 && ago < 6 ? NAN : 90 - ago; }));
    // A gap: bad samples between 4 s and 6 s ago must break the line, not bridge it.
    for (auto& s : in.histories[2])
        if (std::isnan(s.value)) s.quality = Quality::bad(QualityReason::NoCommunication);
    EXPECT_GOLDEN("kind_trace_three_scales", draw(trace, in));
}

// ---- history encoding -----------------------------------------------------------------------

struct Shape {
    const char* name;
    std::function<double(double)> f;
};
const std::vector<Shape>& shapes() {
    static const std::vector<Shape> s{
        {"increasing", [](double ago) { return 80 - 5 * ago; }},
        {"decreasing", [](double ago) { return 30 + 5 * ago; }},
        {"two_state", [](double ago) { return static_cast<int>(ago) % 2 == 0 ? 75.0 : 30.0; }},
        {"constant", [](double) { return 55.0; }},
    };
    return s;
}

TEST(HistoryEncoding, IncreasingDecreasingTwoStateAndConstantBarsLookDifferent) {
    std::vector<QImage> images;
    for (const Shape& shape : shapes()) {
        Instrument bar(spec(Kind::Bar, "Level", {source("level", "%", 0, 100)}));
        Inputs in;
        in.add(shape.f(0)).with_history(history_of(shape.f));
        images.push_back(draw(bar, in));
        EXPECT_GOLDEN(std::string("history_bar_") + shape.name, images.back());
    }
    for (std::size_t a = 0; a < images.size(); ++a)
        for (std::size_t b = a + 1; b < images.size(); ++b)
            EXPECT_GT(differing_fraction(images[a], images[b]), 0.01)
                << shapes()[a].name << " vs " << shapes()[b].name;
}

TEST(HistoryEncoding, IncreasingDecreasingTwoStateAndConstantGaugesLookDifferent) {
    std::vector<QImage> images;
    for (const Shape& shape : shapes()) {
        Instrument gauge(spec(Kind::Gauge, "Pressure", {source("p", "bar", 0, 100)}));
        Inputs in;
        in.add(shape.f(0)).with_history(history_of(shape.f));
        images.push_back(draw(gauge, in));
        EXPECT_GOLDEN(std::string("history_gauge_") + shape.name, images.back());
    }
    for (std::size_t a = 0; a < images.size(); ++a)
        for (std::size_t b = a + 1; b < images.size(); ++b)
            EXPECT_GT(differing_fraction(images[a], images[b]), 0.005)
                << shapes()[a].name << " vs " << shapes()[b].name;
}

// ---- multi-instruments ----------------------------------------------------------------------

TEST(MultiInstruments, MultiBarAndMultiGaugeShowADeviatingSensor) {
    const std::vector<SourceSpec> wheels{source("FL", "km/h", 0, 160), source("FR", "km/h", 0, 160),
                                         source("RL", "km/h", 0, 160),
                                         source("RR", "km/h", 0, 160)};
    Inputs in;
    in.add(82).add(83).add(58, {}, models::AlarmPriority::Medium).add(82.5);
    Instrument multibar(spec(Kind::MultiBar, "Wheel speeds", wheels));
    Instrument multigauge(spec(Kind::MultiGauge, "Wheel speeds", wheels));
    EXPECT_GOLDEN("multi_bar", draw(multibar, in));
    EXPECT_GOLDEN("multi_gauge", draw(multigauge, in));
    ASSERT_EQ(multibar.value_display_rects().size(), 4u);
    ASSERT_EQ(multigauge.value_display_rects().size(), 4u);
}

// ---- quality, alarms, valid range ---------------------------------------------------------

TEST(QualityOverlay, StaleUncertainAndBadEachHaveTheirSymbol) {
    const auto cases = {std::pair{"stale", Quality::uncertain(QualityReason::Stale)},
                        std::pair{"uncertain", Quality::uncertain(QualityReason::LastUsable)},
                        std::pair{"bad", Quality::bad(QualityReason::NoCommunication)}};
    Inputs good_in;
    good_in.add(64);
    Instrument good_numeric(spec(Kind::Numeric, "Oil pressure", {source("oil", "kPa", 0, 600)}));
    const QImage good = draw(good_numeric, good_in);
    Instrument good_led_instrument(spec(Kind::Led, "Oil pressure", {source("oil", "kPa", 0, 600)}));
    const QImage good_led = draw(good_led_instrument, good_in);
    for (const auto& [name, q] : cases) {
        Instrument numeric(spec(Kind::Numeric, "Oil pressure", {source("oil", "kPa", 0, 600)}));
        Instrument bar(
            spec(Kind::Bar, "Oil pressure", {source("oil", "kPa", 0, 600)}, no_history()));
        Instrument gauge(
            spec(Kind::Gauge, "Oil pressure", {source("oil", "kPa", 0, 600)}, no_history()));
        Instrument led(spec(Kind::Led, "Oil pressure", {source("oil", "kPa", 0, 600)}));
        Inputs in;
        in.add(q.is_bad() ? NAN : 64, q);
        const QImage n = draw(numeric, in);
        EXPECT_GOLDEN(std::string("quality_numeric_") + name, n);
        EXPECT_GOLDEN(std::string("quality_bar_") + name, draw(bar, in));
        EXPECT_GOLDEN(std::string("quality_gauge_") + name, draw(gauge, in));
        const QImage led_image = draw(led, in);
        EXPECT_GOLDEN(std::string("quality_led_") + name, led_image);
        // A stale or uncertain reading keeps the LED's state (OK here): a data problem is
        // not a process fault. With no usable value the state is unknown instead.
        const QRect state(led_image.width() - 44, 0, 44, led_image.height());
        if (q.is_bad())
            EXPECT_GT(differing_fraction(led_image.copy(state), good_led.copy(state)), 0.01)
                << name;
        else
            EXPECT_EQ(differing_fraction(led_image.copy(state), good_led.copy(state)), 0.0) << name;
        // The symbol sits in the top-left corner; no colour is used for it.
        const QRect corner(4, 4, 14, 14);
        EXPECT_GT(differing_fraction(n.copy(corner), good.copy(corner)), 0.1) << name;
        EXPECT_LT(saturated_fraction(n), 0.001)
            << name << ": quality is shown by a symbol, not by colour";
    }
}

TEST(QualityOverlay, OneBadSourceOfAMultiBarIsHatchedAlone) {
    Instrument multibar(spec(
        Kind::MultiBar, "Tyres",
        {source("FL", "kPa", 0, 300), source("FR", "kPa", 0, 300), source("RL", "kPa", 0, 300)}));
    Inputs in;
    in.add(230)
        .add(228, Quality::bad(QualityReason::SensorFailure))
        .add(231, Quality::uncertain(QualityReason::Stale));
    EXPECT_GOLDEN("quality_multibar_bad_and_stale", draw(multibar, in));
}

TEST(AlarmCue, EachPriorityHasItsColourAndShapeAndFlashesUntilAcknowledged) {
    for (const auto& [name, priority] : {std::pair{"critical", models::AlarmPriority::Critical},
                                         std::pair{"high", models::AlarmPriority::High},
                                         std::pair{"medium", models::AlarmPriority::Medium},
                                         std::pair{"low", models::AlarmPriority::Low}}) {
        Instrument numeric(spec(Kind::Numeric, "Coolant", {source("c", "°C", 40, 130)}));
        Inputs in;
        in.add(118, {}, priority);
        const QImage img = draw(numeric, in);
        EXPECT_GOLDEN(std::string("alarm_numeric_") + name, img);
        EXPECT_GT(saturated_fraction(img), 0.02) << name;
    }
    Instrument bar(spec(Kind::Bar, "Coolant", {source("c", "°C", 40, 130)}, no_history()));
    Inputs lit;
    lit.add(118, {}, models::AlarmPriority::Critical, true);
    Inputs dark = lit;
    dark.now = kNow + 500'000'000;  // the other half of the 1 Hz flash
    const QImage a = draw(bar, lit), b = draw(bar, dark);
    EXPECT_GOLDEN("alarm_bar_critical_unacknowledged_lit", a);
    EXPECT_GOLDEN("alarm_bar_critical_unacknowledged_dark", b);
    EXPECT_GT(differing_fraction(a, b), 0.001) << "an unacknowledged alarm must flash";
}

TEST(ValidRange, LeavingItShowsAWarningSignAndAMessageWithTheTime) {
    InstrumentSpec s = spec(Kind::Bar, "Coolant", {source("c", "°C", 40, 130)}, no_history());
    s.valid = {50, 110, ""};
    Instrument bar(s);
    Inputs inside;
    inside.add(100);
    (void)draw(bar, inside);
    EXPECT_FALSE(bar.range_warning());
    Inputs outside;
    outside.add(121);
    outside.now = kNow + kSecond;
    (void)draw(bar, outside);
    outside.now = kNow + 4 * kSecond + kSecond / 2;
    const QImage img = draw(bar, outside);
    EXPECT_GOLDEN("valid_range_bar_above", img);
    ASSERT_TRUE(bar.range_warning());
    EXPECT_EQ(bar.range_warning()->since_ns, kNow + kSecond);
    EXPECT_EQ(bar.range_warning()->message, "above valid range (max 110.0)");

    InstrumentSpec n = spec(Kind::Numeric, "Coolant", {source("c", "°C", 40, 130)});
    n.valid = {50, 110, "Sensor reads below its range"};
    Instrument numeric(n);
    Inputs low;
    low.add(20);
    EXPECT_GOLDEN("valid_range_numeric_below", draw(numeric, low));
    EXPECT_EQ(numeric.range_warning()->message, "Sensor reads below its range");
}

// ---- options ----------------------------------------------------------------------------------

TEST(InstrumentOptions, ScaleAndActualValueCanBeSwitchedOff) {
    Options o = no_history();
    o.scale = false;
    o.actual_value = false;
    Instrument bar(spec(Kind::Bar, "Coolant", {source("c", "°C", 40, 130)}, o));
    Instrument gauge(spec(Kind::Gauge, "Engine", {source("rpm", "rpm", 0, 6000)}, o));
    Inputs t;
    t.add(92);
    Inputs r;
    r.add(3200);
    const QImage bare = draw(bar, t);
    EXPECT_GOLDEN("option_bar_no_scale_no_value", bare);
    EXPECT_GOLDEN("option_gauge_no_scale_no_value", draw(gauge, r));
    Instrument full(spec(Kind::Bar, "Coolant", {source("c", "°C", 40, 130)}, no_history()));
    EXPECT_GT(differing_fraction(bare, draw(full, t)), 0.03);
}

TEST(InstrumentOptions, BackgroundImageIsDrawnBehindTheInstrument) {
    // A thermometer silhouette, made here, as the thesis' figure 7.10 suggests.
    QImage thermometer(60, 180, QImage::Format_ARGB32_Premultiplied);
    thermometer.fill(Qt::transparent);
    {
        QPainter p(&thermometer);
        p.setRenderHint(QPainter::Antialiasing);
        p.setPen(Qt::NoPen);
        p.setBrush(QColor(0x50, 0x54, 0x5a));
        p.drawRoundedRect(QRectF(22, 10, 16, 140), 8, 8);
        p.drawEllipse(QPointF(30, 155), 18, 18);
    }
    const auto path = std::filesystem::temp_directory_path() / "fovea_instruments_thermometer.png";
    ASSERT_TRUE(thermometer.save(QString::fromStdString(path.string())));
    Options o = no_history();
    o.scale = false;
    o.background = path.string();
    Instrument bar(spec(Kind::Bar, "Coolant", {source("c", "°C", 40, 130)}, o));
    Inputs in;
    in.add(92);
    EXPECT_GOLDEN("option_bar_background", draw(bar, in));
    EXPECT_TRUE(bar.background_error().empty());
    std::filesystem::remove(path);

    o.background = "/nonexistent/thermometer.png";
    Instrument missing(spec(Kind::Bar, "Coolant", {source("c", "°C", 40, 130)}, o));
    (void)draw(missing, in);
    EXPECT_EQ(missing.background_error(),
              "cannot read background image '/nonexistent/thermometer.png'");
}

TEST(HighDpi, InstrumentsRenderCrispAtDevicePixelRatioTwo) {
    Instrument gauge(spec(Kind::Gauge, "Engine", {source("rpm", "rpm", 0, 6000)}));
    Instrument bar(spec(Kind::Bar, "Coolant", {source("c", "°C", 40, 130)}));
    Instrument numeric(spec(Kind::Numeric, "Coolant", {source("c", "°C", 40, 130)}));
    Inputs rpm;
    rpm.add(3200).with_history(history_of([](double ago) { return 3200 - 150 * ago; }));
    Inputs c;
    c.add(92).with_history(history_of([](double ago) { return 92 - 3 * ago; }));
    const QImage g2 = draw(gauge, rpm, 2.0);
    EXPECT_EQ(g2.width(), 2 * (150 + 8));
    EXPECT_GOLDEN("dpr2_gauge", g2);
    EXPECT_GOLDEN("dpr2_bar", draw(bar, c, 2.0));
    EXPECT_GOLDEN("dpr2_numeric", draw(numeric, c, 2.0));
}

}  // namespace
}  // namespace fovea::instruments::test
