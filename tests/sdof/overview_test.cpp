#include "instruments/sdof/overview.h"

#include <gtest/gtest.h>

#include <cstring>
#include <memory>
#include <string>
#include <vector>

#include <QPainter>

#include "adapters/sim/demo_vehicle.h"
#include "instruments/sdof/board_blur.h"
#include "runtime/clock.h"
#include "runtime/engine.h"
#include "tests/sdof/golden.h"

namespace fovea::instruments::sdof {
namespace {

constexpr std::int64_t kS = 1'000'000'000;
constexpr std::int64_t kWindow = 60 * kS;  // what a sparkline shows (OverviewOptions default)

// A fleet of demo vehicles run through the real engine up to a data time, and the
// overview inputs read back from its rings, as the application will do.
class Fleet {
  public:
    Fleet(int cars, std::int64_t until_ns) {
        const auto catalog = adapters::sim::demo_signals();
        std::vector<std::vector<models::SignalId>> ids(cars);
        for (int car = 0; car < cars; ++car)
            for (const auto& s : catalog) {
                const std::string name =
                    cars == 1 ? std::string(s.name)
                              : "car" + std::to_string(car + 1) + "." + std::string(s.name);
                ids[car].push_back(*registry_.add({.name = name,
                                                   .unit = std::string(s.unit),
                                                   .min = s.min,
                                                   .max = s.max,
                                                   .expected_period_ns = s.period_ns}));
            }
        engine_ = std::make_unique<runtime::Engine>(registry_, runtime::EngineConfig{});
        std::vector<adapters::sim::DemoVehicle> vehicles;
        // Every value is a pure function of time, so the cars start where the window does.
        const std::int64_t start = until_ns - kWindow;
        for (int car = 0; car < cars; ++car) vehicles.emplace_back(ids[car], 11 + car, start);
        std::vector<models::Sample> batch;
        for (std::int64_t t = start + kS; t <= until_ns; t += kS) {  // a second of data at a time
            for (auto& v : vehicles) {
                batch.clear();
                v.generate(t, batch);
                engine_->sink().push(batch);
            }
            engine_->step(runtime::kDataDriven);
        }
        now_ = until_ns;
        histories_.resize(registry_.size());
        for (models::SignalId id = 0; id < registry_.size(); ++id)
            engine_->model().history(id).read_window(now_ - kWindow, now_, histories_[id]);
    }

    // What an alarm engine's DOI would say at this moment of the demo scenario:
    // the abnormal signals in focus, their subsystem half relevant, the rest context.
    std::vector<SignalTile> tiles() const {
        std::vector<SignalTile> out;
        for (models::SignalId id = 0; id < registry_.size(); ++id) {
            const auto& info = registry_.info(id);
            const auto& h = histories_[id];
            const double v = h.empty() ? 0.0 : h.back().value;
            const std::string_view n = info.name;
            float r = 0.05f;
            if (n.find("coolant") != n.npos || n.find("tyre") != n.npos ||
                n.find("wheel") != n.npos)
                r = 0.35f;
            if ((n.ends_with("coolant_temp") && v > 105.0) ||
                (n.ends_with("tyre_pressure_rl") && v < 200.0) || n.ends_with("wheel_speed_rr"))
                r = 0.9f;
            out.push_back({.name = info.name,
                           .unit = info.unit,
                           .min = info.min,
                           .max = info.max,
                           .history = h,
                           .quality = engine_->model().current_quality(id),
                           .relevance = r});
        }
        return out;
    }
    std::int64_t now() const { return now_; }

  private:
    models::SignalRegistry registry_;
    std::unique_ptr<runtime::Engine> engine_;
    std::vector<std::vector<models::Sample>> histories_;
    std::int64_t now_ = 0;
};

const BlurFunction kBlur{.threshold = 0.5f, .step = 2.5f, .max_blur = 6.0f};

// Where `layer` (placed at `at`) is opaque, a and b agree.
bool identical_under(const QImage& a, const QImage& b, const QImage& layer, QPoint at) {
    for (int y = 0; y < layer.height(); ++y)
        for (int x = 0; x < layer.width(); ++x)
            if (qAlpha(layer.pixel(x, y)) == 255 &&
                a.pixel(at + QPoint(x, y)) != b.pixel(at + QPoint(x, y)))
                return false;
    return true;
}

bool rect_identical(const QImage& a, const QImage& b, const QRect& r) {
    for (int y = r.top(); y <= r.bottom(); ++y)
        if (std::memcmp(a.constScanLine(y) + 4 * r.left(), b.constScanLine(y) + 4 * r.left(),
                        4 * r.width()) != 0)
            return false;
    return true;
}

TEST(Overview, DemoVehicleRelevantTilesSharpTheRestBlurred) {
    const Fleet fleet(1, 95 * kS);  // coolant overheating, tyre low, wheel sensor drifting
    const auto tiles = fleet.tiles();
    ASSERT_EQ(tiles.size(), adapters::sim::demo_signals().size());
    const OverviewOptions options{.width = 1024, .height = 576, .now_ns = fleet.now()};
    OverviewRenderer renderer;
    const QImage sdof = renderer.render(tiles, kBlur, {}, options);
    const auto rects = renderer.tile_rects();
    const auto stats = renderer.last_stats();
    const QImage sharp = renderer.render(tiles, std::vector<float>{}, options);

    int relevant = 0;
    for (std::size_t i = 0; i < tiles.size(); ++i) {
        ASSERT_TRUE(QRect(0, 0, 1024, 576).contains(rects[i])) << i;
        if (tiles[i].relevance >= kBlur.threshold) {
            ++relevant;
            EXPECT_TRUE(rect_identical(sdof, sharp, rects[i])) << tiles[i].name;
        } else {
            EXPECT_FALSE(rect_identical(sdof, sharp, rects[i])) << tiles[i].name;
        }
    }
    EXPECT_EQ(relevant, 3);
    EXPECT_EQ(stats.sharp, 3u);
    EXPECT_EQ(stats.blurred, tiles.size() - 3);
    EXPECT_SDOF_GOLDEN("demo_overview", sdof);
    EXPECT_SDOF_GOLDEN("demo_overview_sharp", sharp);
}

TEST(Overview, HundredsOfSignalsAtOnce) {
    const Fleet fleet(7, 95 * kS);
    const auto tiles = fleet.tiles();
    ASSERT_EQ(tiles.size(), 7 * adapters::sim::demo_signals().size());
    OverviewRenderer renderer({.threads = 2});
    const QImage img =
        renderer.render(tiles, kBlur, {}, {.width = 1920, .height = 1080, .now_ns = fleet.now()});
    EXPECT_EQ(renderer.tile_rects().size(), tiles.size());
    EXPECT_EQ(renderer.last_stats().sharp, 21u);
    // Context tiles of equal relevance (most of them) lie next to each other: they
    // share image planes, filtered once.
    EXPECT_LT(renderer.last_stats().buffers * 4, renderer.last_stats().blurred)
        << renderer.last_stats().buffers;
    // Tiles do not overlap and are about 1.5 times wider than high.
    const auto& rects = renderer.tile_rects();
    for (std::size_t i = 1; i < rects.size(); ++i)
        EXPECT_FALSE(rects[i].intersects(rects[i - 1])) << i;
    const double aspect = static_cast<double>(rects[0].width()) / rects[0].height();
    EXPECT_GT(aspect, 1.1);
    EXPECT_LT(aspect, 2.2);
    EXPECT_EQ(renderer.tile_at(rects[100].center()), 100);
    EXPECT_EQ(renderer.tile_at(QPoint(-5, 10)), -1);
    EXPECT_SDOF_GOLDEN("fleet_overview", img);
}

// The fleet in a dock: too many for a legible grid, so the lens layout lists them by car,
// the focus tiles three rows high and sharp, the context one legible row each.
TEST(Overview, HundredsOfSignalsInADockStayLegible) {
    const Fleet fleet(7, 95 * kS);
    const auto tiles = fleet.tiles();
    OverviewRenderer renderer({.threads = 2});
    const OverviewOptions options{.width = 600, .height = 900, .now_ns = fleet.now()};
    const QImage sharp = renderer.render(tiles, std::vector<float>{}, options);
    const QImage img = renderer.render(tiles, kBlur, {}, options);
    const auto& rects = renderer.tile_rects();
    ASSERT_EQ(rects.size(), tiles.size());
    int focus = 0, context_height = 0;
    for (std::size_t i = 0; i < tiles.size(); ++i) {
        if (rects[i].isEmpty()) {
            EXPECT_LT(tiles[i].relevance, kBlur.threshold) << tiles[i].name;  // focus is shown
            continue;
        }
        EXPECT_GE(rects[i].width(), detail::kLensMinColumn) << tiles[i].name;
        EXPECT_GE(rects[i].height(), detail::kLensMinRow) << tiles[i].name;
        if (tiles[i].relevance >= kBlur.threshold) {
            ++focus;
            EXPECT_TRUE(rect_identical(img, sharp, rects[i])) << tiles[i].name;
        } else {
            context_height = rects[i].height();
            EXPECT_FALSE(rect_identical(img, sharp, rects[i])) << tiles[i].name;
        }
    }
    EXPECT_EQ(focus, 21);  // the rest of each car folds into a row under its focus
    for (std::size_t i = 0; i < tiles.size(); ++i)
        if (tiles[i].relevance >= kBlur.threshold) {
            EXPECT_GE(rects[i].height(), 3 * context_height) << tiles[i].name;
        }
    EXPECT_SDOF_GOLDEN("fleet_overview_dock", img);
}

TEST(Overview, UnchangedTilesAreNotPaintedAgain) {
    const Fleet fleet(1, 70 * kS);
    auto tiles = fleet.tiles();
    const OverviewOptions options{.width = 800, .height = 450, .now_ns = fleet.now()};
    OverviewRenderer renderer;
    const QImage first = renderer.render(tiles, kBlur, {}, options);
    EXPECT_EQ(renderer.tiles_painted(), tiles.size());
    const QImage second = renderer.render(tiles, kBlur, {}, options);
    EXPECT_EQ(renderer.tiles_painted(), 0u);
    EXPECT_EQ(first, second);
    // One signal gets a new sample, another turns relevant: just those two are painted.
    std::vector<models::Sample> longer(tiles[3].history.begin(), tiles[3].history.end());
    longer.push_back({fleet.now(), longer.back().value + 1.0, longer.back().signal, {}});
    tiles[3].history = longer;
    tiles[7].relevance = 1.0f;
    const QImage third = renderer.render(tiles, kBlur, {}, options);
    EXPECT_EQ(renderer.tiles_painted(), 2u);
    OverviewRenderer fresh;
    EXPECT_EQ(third, fresh.render(tiles, kBlur, {}, options));  // the same as painting everything
}

// An instrument-like layer: a gauge face on transparency.
QImage gauge(int size, QColor ink) {
    QImage img(size, size, QImage::Format_RGBA8888_Premultiplied);
    img.fill(Qt::transparent);
    QPainter p(&img);
    p.setRenderHint(QPainter::Antialiasing);
    p.setBrush(QColor(0x2a, 0x2c, 0x2f));
    p.setPen(QPen(QColor(0x8c, 0x90, 0x96), 2));
    p.drawEllipse(QRectF(3, 3, size - 6, size - 6));
    p.setPen(QPen(ink, 3));
    p.drawLine(QPointF(size / 2.0, size / 2.0), QPointF(size * 0.8, size * 0.3));
    for (int i = 0; i < 9; ++i) {
        p.save();
        p.translate(size / 2.0, size / 2.0);
        p.rotate(-135 + i * 33.75);
        p.drawLine(QPointF(0, -size * 0.42), QPointF(0, -size * 0.34));
        p.restore();
    }
    return img;
}

TEST(BoardBlur, ContextInstrumentsBlurredByTheirDoiFocusSharpOnTop) {
    const QImage a = gauge(120, QColor(0xe6, 0xe8, 0xea)), b = gauge(120, QColor(0xf0, 0x30, 0x30)),
                 c = gauge(90, QColor(0xe6, 0xe8, 0xea)), d = gauge(90, QColor(0xe6, 0xe8, 0xea));
    // b is in focus (an alarm) and overlaps a, which is context.
    const std::vector<InstrumentLayer> layers{{&a, QPoint(20, 30), 0.2f},
                                              {&b, QPoint(110, 40), 1.0f},
                                              {&c, QPoint(260, 20), 0.0f},
                                              {&d, QPoint(260, 120), 0.45f}};
    QImage board(400, 240, QImage::Format_RGB32);  // another format: converted and back
    board.fill(QColor(0x1e, 0x20, 0x22));
    QImage sharp_board = board;
    Compositor compositor;
    const auto stats = draw_instruments(board, layers, kBlur, {}, compositor);
    draw_instruments(sharp_board, layers, std::vector<float>{}, compositor);
    EXPECT_EQ(board.format(), QImage::Format_RGB32);
    EXPECT_EQ(stats.sharp, 1u);
    EXPECT_EQ(stats.blurred, 3u);
    const QImage x = board.convertToFormat(QImage::Format_RGBA8888),
                 y = sharp_board.convertToFormat(QImage::Format_RGBA8888);
    EXPECT_TRUE(identical_under(board, sharp_board, b,
                                QPoint(110, 40)));  // in focus: drawn last, untouched
    EXPECT_FALSE(
        rect_identical(x, y, QRect(110, 40, 120, 120)));  // but a's blur shows in its corners
    EXPECT_FALSE(rect_identical(x, y, QRect(20, 30, 80, 120)));
    EXPECT_FALSE(rect_identical(x, y, QRect(260, 20, 90, 90)));
    EXPECT_SDOF_GOLDEN("board_deemphasis", board);

    // Animated: the same layers through a DepthOfField settle at the same picture.
    DepthOfField dof({.blur = kBlur, .transition_ns = 100'000'000, .auto_focus = false});
    QImage animated(400, 240, QImage::Format_RGB32);
    animated.fill(QColor(0x1e, 0x20, 0x22));
    draw_instruments(animated, layers, dof, 0, compositor);
    EXPECT_FALSE(dof.animating());  // first frame: items start at their targets
    EXPECT_EQ(animated, board);
}

}  // namespace
}  // namespace fovea::instruments::sdof
