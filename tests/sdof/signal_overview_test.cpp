// The overview bound to a process model (what the app's dock and `fovea render --panel
// sdof` call), the dock widget, the board's BoardBlur, and the [sdof] settings as the
// project loader produces them.
#include "instruments/sdof/signal_overview.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <memory>
#include <vector>

#include <QPainter>
#include <QSignalSpy>
#include <QTest>

#include "adapters/sim/demo_vehicle.h"
#include "instruments/sdof/board_blur.h"
#include "instruments/sdof/overview_dock.h"
#include "instruments/sdof/overview_panel.h"
#include "runtime/project.h"
#include "tests/sdof/golden.h"

namespace fovea::instruments::sdof {
namespace {

using models::display::SdofSettings;

constexpr std::int64_t kS = 1'000'000'000;
constexpr std::int64_t kMs = 1'000'000;

// The demo vehicle's signals in a registry and a process model, fed directly (the
// engine is the model's writer in the application; here the test is).
class Plant {
  public:
    Plant() {
        for (const auto& s : adapters::sim::demo_signals())
            ids_.push_back(*registry_.add({.name = std::string(s.name),
                                           .unit = std::string(s.unit),
                                           .min = s.min,
                                           .max = s.max,
                                           .expected_period_ns = 0}));
        model_ = std::make_unique<models::ProcessModel>(registry_, models::HistoryPolicy{});
        vehicle_ = std::make_unique<adapters::sim::DemoVehicle>(ids_, 11, 0);
    }
    // Data up to (not including) t.
    void run_until(std::int64_t t) {
        batch_.clear();
        vehicle_->generate(t, batch_);
        for (const auto& s : batch_) model_->append(s);
    }
    const models::ProcessModel& model() const { return *model_; }
    models::ProcessModel& mutable_model() { return *model_; }
    std::size_t size() const { return ids_.size(); }

  private:
    models::SignalRegistry registry_;
    std::vector<models::SignalId> ids_;
    std::unique_ptr<models::ProcessModel> model_;
    std::unique_ptr<adapters::sim::DemoVehicle> vehicle_;
    std::vector<models::Sample> batch_;
};

SdofSettings settings() {
    SdofSettings s;
    s.blur = {.threshold = 0.5f, .step = 2.5f, .max_blur = 6.0f};
    s.transition_ns = 400 * kMs;
    s.auto_focus_after_ns = 5 * kS;
    return s;
}

// Signal 2 and 5 in focus, the rest context at two levels.
std::vector<float> doi(std::size_t n) {
    std::vector<float> d(n, 0.05f);
    for (std::size_t i = 0; i < n; i += 3) d[i] = 0.3f;
    d[2] = d[5] = 0.9f;
    return d;
}

const QSize kSize(800, 450);

TEST(SdofSettings, TheModuleRunsOnTheProjectsSdofSection) {
    // The blur function's defaults are the [sdof] ones, so a project without [sdof]
    // looks the same as one that writes the defaults.
    const BlurFunction defaults = blur_function(SdofSettings{});
    const BlurFunction mine;
    EXPECT_EQ(defaults.threshold, mine.threshold);
    EXPECT_EQ(defaults.step, mine.step);
    EXPECT_EQ(defaults.max_blur, mine.max_blur);
    EXPECT_EQ(defaults.slope, mine.slope);
    EXPECT_EQ(runtime::Project{}.sdof, SdofSettings{});

    const auto file = std::filesystem::temp_directory_path() / "fovea_sdof_settings_test.toml";
    std::ofstream(file)
        << "[sdof]\nenabled = false\nboard = true\nthreshold = 0.6\nstep = 3\n"
           "max_blur = 14.5\ntransition = \"250ms\"\nauto_focus = false\n"
           "auto_focus_after = \"30s\"\nwindow = \"2min\"\npasses = 2\nreduce_above = 0\n";
    const auto p = runtime::load_project(file);
    ASSERT_TRUE(p) << p.error().str();
    const SdofSettings& s = p->sdof;
    EXPECT_FALSE(s.enabled);
    EXPECT_TRUE(s.board);
    const BlurFunction blur = blur_function(s);
    EXPECT_FLOAT_EQ(blur.threshold, 0.6f);
    EXPECT_FLOAT_EQ(blur.step, 3.0f);
    EXPECT_FLOAT_EQ(blur.max_blur, 14.5f);
    EXPECT_EQ(blur.slope, 0.0f);  // derived
    EXPECT_EQ(s.transition_ns, 250 * kMs);
    EXPECT_FALSE(s.auto_focus);
    EXPECT_EQ(s.auto_focus_after_ns, 30 * kS);
    EXPECT_EQ(s.window_ns, 120 * kS);
    EXPECT_EQ(s.passes, 2);
    EXPECT_EQ(s.reduce_above, 0.0f);
    const CompositorConfig c = compositor_config(s);
    EXPECT_EQ(c.passes, 2);
    EXPECT_EQ(c.reduce_above, 0.0f);
    const DepthOfFieldConfig d = depth_of_field_config(s, {.min_visible_blur = 1.5f});
    EXPECT_EQ(d.calibration.min_visible_blur, 1.5f);
    EXPECT_FALSE(d.auto_focus);
    EXPECT_EQ(d.transition_ns, 250 * kMs);
}

TEST(SignalOverview, OneTilePerSignalInIdOrderFocusSharpContextBlurred) {
    Plant plant;
    plant.run_until(95 * kS);
    const auto d = doi(plant.size());
    SignalOverview overview(plant.model(), settings());
    const QImage img = overview.render_still(d, 95 * kS, kSize);
    ASSERT_EQ(overview.tile_rects().size(), plant.size());
    EXPECT_EQ(overview.last_stats().sharp, 2u);
    EXPECT_EQ(overview.last_stats().blurred, plant.size() - 2);
    EXPECT_EQ(overview.signal_at(overview.tile_rects()[5].center()), models::SignalId{5});
    EXPECT_EQ(overview.signal_at(QPoint(-1, -1)), std::nullopt);

    // The same picture as the renderer given the tiles by hand (the path the demo
    // goldens guard), so binding to the model adds nothing and loses nothing.
    std::vector<std::vector<models::Sample>> windows(plant.size());
    std::vector<SignalTile> tiles;
    for (models::SignalId id = 0; id < plant.size(); ++id) {
        const auto& info = plant.model().registry().info(id);
        plant.model().history(id).read_window(35 * kS, 95 * kS, windows[id]);
        tiles.push_back({.name = info.name,
                         .unit = info.unit,
                         .min = info.min,
                         .max = info.max,
                         .history = windows[id],
                         .quality = plant.model().current_quality(id),
                         .relevance = d[id]});
    }
    OverviewRenderer renderer;
    const QImage by_hand = renderer.render(tiles, blur_function(settings()), {},
                                           {.width = 800, .height = 450, .now_ns = 95 * kS});
    EXPECT_EQ(img, by_hand);
    EXPECT_SDOF_GOLDEN("model_overview", img);
}

TEST(SignalOverview, AShortOrBrokenDoiVectorNeverHidesASignal) {
    Plant plant;
    plant.run_until(40 * kS);
    SignalOverview overview(plant.model(), settings());
    overview.render_still({}, 40 * kS, kSize);
    EXPECT_EQ(overview.last_stats().sharp, plant.size());
    std::vector<float> d(plant.size(), 0.0f);
    d[1] = std::nanf("");
    d.resize(4);
    overview.render_still(d, 40 * kS, kSize);
    EXPECT_EQ(overview.last_stats().sharp, plant.size() - 3);  // 0, 2 and 3 are blurred
}

TEST(SignalOverview, IncrementalReadsGiveWhatAFreshReadGives) {
    Plant plant;
    const auto d = doi(plant.size());
    SignalOverview live(plant.model(), settings());
    // Display ticks every 250 ms of data time, data arriving in between and some of it
    // later than the tick (samples newer than the tick wait for the next one).
    for (std::int64_t t = 30 * kS; t <= 75 * kS; t += 250 * kMs) {
        plant.run_until(t + 120 * kMs);
        live.render_still(d, t, kSize);
    }
    const QImage incremental = live.render_still(d, 75 * kS, kSize);
    SignalOverview fresh(plant.model(), settings());
    EXPECT_EQ(incremental, fresh.render_still(d, 75 * kS, kSize));

    // A replay seek back rereads.
    const QImage back = live.render_still(d, 50 * kS, kSize);
    SignalOverview fresh_back(plant.model(), settings());
    EXPECT_EQ(back, fresh_back.render_still(d, 50 * kS, kSize));
}

TEST(SignalOverview, SamplesSharingATimeStampAreNeitherLostNorDoubled) {
    models::SignalRegistry registry;
    const auto id = *registry.add({.name = "level", .unit = "%", .min = 0, .max = 100});
    models::ProcessModel model(registry, {});
    model.append({1 * kS, 10.0, id, {}});
    model.append({2 * kS, 20.0, id, {}});
    SignalOverview live(model, settings());
    live.render_still({}, 2 * kS, kSize);
    model.append({2 * kS, 80.0, id, {}});  // same time stamp, after the render
    model.append({3 * kS, 30.0, id, {}});
    const QImage img = live.render_still({}, 3 * kS, kSize);
    SignalOverview fresh(model, settings());
    EXPECT_EQ(img, fresh.render_still({}, 3 * kS, kSize));
}

TEST(SignalOverview, SwitchedOffEverythingIsSharp) {
    Plant plant;
    plant.run_until(60 * kS);
    SdofSettings off = settings();
    off.enabled = false;
    SignalOverview overview(plant.model(), off);
    overview.render_still(doi(plant.size()), 60 * kS, kSize);
    EXPECT_EQ(overview.last_stats().blurred, 0u);
    overview.update(doi(plant.size()), 60 * kS, 0, kSize);
    EXPECT_EQ(overview.last_stats().blurred, 0u);
    EXPECT_FALSE(overview.animating());
}

TEST(SignalOverview, TicksAnimateBlurAndAutoFocusSharpensAfterIdleTime) {
    Plant plant;
    plant.run_until(60 * kS);
    auto d = doi(plant.size());
    SignalOverview overview(plant.model(), settings());
    overview.update(d, 60 * kS, 0, kSize);
    EXPECT_FALSE(overview.animating());  // first tick: at the targets
    EXPECT_FLOAT_EQ(overview.blur()[0], blur_function(settings())(0.3f));
    d[0] = 1.0f;  // signal 0 comes into focus
    overview.update(d, 60 * kS, 100 * kMs, kSize);
    EXPECT_TRUE(overview.animating());
    overview.update(d, 60 * kS, 300 * kMs, kSize);
    EXPECT_GT(overview.blur()[0], 0.0f);
    EXPECT_LT(overview.blur()[0], blur_function(settings())(0.3f));
    overview.update(d, 60 * kS, 500 * kMs, kSize);
    EXPECT_EQ(overview.blur()[0], 0.0f);
    EXPECT_FALSE(overview.animating());
    // Idle for auto_focus_after (5 s, from the last change of focus): all sharp.
    overview.update(d, 60 * kS, 5'100 * kMs, kSize);
    EXPECT_TRUE(overview.auto_focused());
    overview.update(d, 60 * kS, 5'600 * kMs, kSize);
    EXPECT_EQ(overview.last_stats().blurred, 0u);
    overview.note_activity(6 * kS);
    overview.update(d, 60 * kS, 6 * kS, kSize);
    EXPECT_FALSE(overview.auto_focused());
}

TEST(SignalOverview, ALiveTickPaintsAtMostItsBudgetFocusFirstAndCatchesUp) {
    Plant plant;
    plant.run_until(60 * kS);
    auto d = doi(plant.size());
    d.back() = 0.95f;  // in focus and last in id order: painted first all the same
    SignalOverview overview(plant.model(), settings());
    overview.set_repaint_per_tick(6);
    overview.update(d, 60 * kS, 0, kSize);
    EXPECT_EQ(overview.tiles_painted(), plant.size());  // tiles without a picture: all
    // Every tile changes (a second of new data); focus is painted first.
    plant.run_until(61 * kS);
    const QImage first = overview.update(d, 61 * kS, 16 * kMs, kSize).copy();
    EXPECT_EQ(overview.tiles_painted(), 6u);
    EXPECT_EQ(overview.tiles_deferred(), plant.size() - 6);
    const QRect focus = overview.tile_rects().back();
    // Nothing new: the deferred context catches up, six a tick, then the frame is reused.
    QImage last;
    std::size_t ticks = 0;
    for (; ticks < 20 && !overview.reused_frame(); ++ticks)
        last = overview.update(d, 61 * kS, (2 + ticks) * 16 * kMs, kSize);
    EXPECT_EQ(ticks, 1 + (plant.size() - 6 + 5) / 6);
    SignalOverview fresh(plant.model(), settings());
    fresh.set_repaint_per_tick(6);
    const QImage all = fresh.update(d, 61 * kS, 0, kSize);
    EXPECT_EQ(last, all);
    EXPECT_EQ(first.copy(focus), all.copy(focus));  // focus was up to date at once
    EXPECT_NE(first, all);
    EXPECT_EQ(overview.update(d, 61 * kS, 40 * 16 * kMs, kSize).cacheKey(), last.cacheKey());
}

TEST(OverviewDock, ShowsTheModelAtThePanelsSizeAndReportsSignals) {
    Plant plant;
    plant.run_until(70 * kS);
    OverviewDock dock(plant.model(), settings());
    dock.resize(640, 360);
    dock.show();
    ASSERT_TRUE(QTest::qWaitForWindowExposed(&dock));
    const auto d = doi(plant.size());
    dock.tick(d, 70 * kS, 0);
    const QImage& shown = dock.panel()->image();
    ASSERT_EQ(shown.size(), dock.panel()->size());
    EXPECT_EQ(dock.overview().tile_rects().size(), plant.size());

    QSignalSpy hovered(&dock, &OverviewDock::signalHovered);
    QSignalSpy clicked(&dock, &OverviewDock::signalClicked);
    const QPoint at = dock.overview().tile_rects()[4].center();
    QTest::mouseMove(dock.panel(), at);
    QTest::mouseClick(dock.panel(), Qt::LeftButton, {}, at);
    ASSERT_GE(hovered.count(), 1);
    EXPECT_EQ(hovered.last().at(0).toInt(), 4);
    ASSERT_EQ(clicked.count(), 1);
    EXPECT_EQ(clicked.last().at(0).toInt(), 4);

    // The pointer's activity, noted at the next tick, holds auto-focus off.
    dock.tick(d, 70 * kS, 4'900 * kMs);
    QTest::mouseMove(dock.panel(), at + QPoint(3, 0));
    dock.tick(d, 70 * kS, 5'000 * kMs);
    dock.tick(d, 70 * kS, 9'000 * kMs);
    EXPECT_FALSE(dock.overview().auto_focused());
    dock.tick(d, 70 * kS, 10'100 * kMs);
    EXPECT_TRUE(dock.overview().auto_focused());

    // Hidden: nothing is drawn, the last picture stays.
    dock.hide();
    const qint64 key = dock.panel()->image().cacheKey();
    dock.tick(d, 71 * kS, 11 * kS);
    EXPECT_EQ(dock.panel()->image().cacheKey(), key);
}

// An instrument-like layer: a grey face with a needle.
QImage instrument(QColor ink) {
    QImage img(100, 100, QImage::Format_RGBA8888_Premultiplied);
    img.fill(Qt::transparent);
    QPainter p(&img);
    p.setRenderHint(QPainter::Antialiasing);
    p.setBrush(QColor(0x2a, 0x2c, 0x2f));
    p.setPen(QPen(QColor(0x8c, 0x90, 0x96), 2));
    p.drawEllipse(QRectF(4, 4, 92, 92));
    p.setPen(QPen(ink, 3));
    p.drawLine(QPointF(50, 50), QPointF(80, 28));
    return img;
}

TEST(BoardBlur, SwitchedByTheBoardSettingAndAnimatedLikeTheOverview) {
    const QImage a = instrument(QColor(0xe6, 0xe8, 0xea)), b = instrument(QColor(0xf0, 0x30, 0x30));
    const std::vector<InstrumentLayer> layers{{&a, QPoint(10, 10), 0.1f},
                                              {&b, QPoint(130, 10), 1.0f}};
    QImage background(240, 120, QImage::Format_RGBA8888_Premultiplied);
    background.fill(QColor(0x1e, 0x20, 0x22));

    SdofSettings s = settings();
    BoardBlur off(s);  // board = false by default: the board as without SDOF
    QImage sharp = background;
    EXPECT_EQ(off.draw(sharp, layers, 0).blurred, 0u);
    EXPECT_FALSE(off.animating());

    s.board = true;
    BoardBlur on(s);
    QImage still = background, animated = background;
    const auto stats = on.draw_still(still, layers);
    EXPECT_EQ(stats.blurred, 1u);
    EXPECT_EQ(stats.sharp, 1u);
    EXPECT_NE(still, sharp);
    on.draw(animated, layers, 0);
    EXPECT_EQ(animated, still);  // the first tick starts at the targets

    // Turned on later through set_settings: the same.
    off.set_settings(s);
    QImage later = background;
    off.draw(later, layers, 0);
    EXPECT_EQ(later, still);
}

}  // namespace
}  // namespace fovea::instruments::sdof
