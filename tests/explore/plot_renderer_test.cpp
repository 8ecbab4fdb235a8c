#include "instruments/explore/plot_renderer.h"

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <QImage>

#include "instruments/explore/brush_eval.h"
#include "tests/explore/test_table.h"
#include "tests/support/golden.h"

namespace fovea::instruments::explore {
namespace {

QImage to_qimage(const Image& image) {
    return QImage(image.rgba.data(), image.width, image.height, image.width * 4,
                  QImage::Format_RGBA8888)
        .copy();
}

#define EXPECT_EXPLORE_GOLDEN(name, image)                                                     \
    EXPECT_GOLDEN_IMAGE(                                                                       \
        to_qimage(image),                                                                      \
        {.golden = std::filesystem::path(FOVEA_EXPLORE_GOLDEN) / (std::string(name) + ".png"), \
         .shown = std::filesystem::path(FOVEA_EXPLORE_OUT) / (std::string(name) + ".png")},    \
        ::fovea::testing::kVolumeTolerance)

// 3000 items of four made-up signals with structure to brush: speed and rpm rise
// together in two gears, coolant lags load.
ItemTable small_data_set() {
    std::vector<double> speed, rpm, load, coolant;
    std::uint32_t seed = 12345;
    auto noise = [&seed] {
        seed = seed * 1664525u + 1013904223u;
        return static_cast<double>(seed >> 8) / static_cast<double>(1u << 24) - 0.5;
    };
    for (int i = 0; i < 3000; ++i) {
        const double s = 60 + 50 * std::sin(i * 0.004) + 4 * noise();
        const bool high_gear = s > 70;
        speed.push_back(s);
        rpm.push_back((high_gear ? 28 : 55) * s + 150 * noise());
        load.push_back(50 + 40 * std::sin(i * 0.013) + 10 * noise());
        coolant.push_back(85 + 0.1 * load.back() + 3 * noise());
    }
    return testing::make_table(
        {{"speed", speed}, {"rpm", rpm}, {"load", load}, {"coolant", coolant}});
}

std::vector<float> doi_of(const std::string& expr, const ItemTable& t) {
    const auto brush = parse_brush(expr);
    EXPECT_TRUE(brush.has_value()) << expr;
    const auto bound = BoundBrush::bind(*brush, t);
    EXPECT_TRUE(bound.has_value()) << expr;
    return bound->evaluate(t);
}

PlotRequest request(const ItemTable& t, std::span<const float> doi) {
    PlotRequest r;
    r.table = &t;
    r.doi = doi;
    r.axes = {{0}, {1}, {2}, {3}};
    r.width = 400;
    r.height = 220;
    return r;
}

Image render(const PlotRequest& r) {
    PlotRenderer renderer;
    Image out;
    renderer.render(r, out);
    return out;
}

TEST(PlotGolden, RangeBrush) {
    const ItemTable t = small_data_set();
    const auto doi = doi_of("range(speed, 90, 120)", t);
    EXPECT_EXPLORE_GOLDEN("range", render(request(t, doi)));
}

TEST(PlotGolden, SmoothRangeBrush) {
    const ItemTable t = small_data_set();
    const auto doi = doi_of("range(load, 70, 80, 15)", t);
    EXPECT_EXPLORE_GOLDEN("smooth_range", render(request(t, doi)));
}

TEST(PlotGolden, AngularBrush) {
    const ItemTable t = small_data_set();
    const auto doi = doi_of("angle(speed, rpm, 10, 45)", t);
    EXPECT_EXPLORE_GOLDEN("angle", render(request(t, doi)));
}

TEST(PlotGolden, CompositeBrush) {
    const ItemTable t = small_data_set();
    const auto doi = doi_of("and(range(load, 60, 100, 10), not(range(speed, 70, 200)))", t);
    EXPECT_EXPLORE_GOLDEN("composite", render(request(t, doi)));
}

TEST(PlotGolden, NoBrushFlippedAxisZeroAligned) {
    const ItemTable t = small_data_set();
    PlotRequest r = request(t, {});
    r.axes[2].flipped = true;
    r.mapping = Mapping::ZeroAligned;
    EXPECT_EXPLORE_GOLDEN("context_zero_aligned", render(r));
}

// Two items, one line each at the same heights in two strips: the middle of the
// first strip.
struct Probe {
    int x, y;
};
Probe middle_of_first_strip(const PlotRequest& r, double height) {
    const PlotGeometry g = plot_geometry(r.width, r.height, r.axes.size(), r.margins);
    return {static_cast<int>((g.axis_x[0] + g.axis_x[1]) / 2), static_cast<int>(g.y_of(height))};
}

TEST(PlotRenderer, FocusIsColouredAndContextGrey) {
    // Item 0 runs along the top (focus), item 1 along the bottom (context).
    const ItemTable t = testing::make_table({{"A", {1, 0}}, {"B", {1, 0}}});
    const std::vector<float> doi{1.0f, 0.0f};
    PlotRequest r = request(t, doi);
    r.axes = {{0}, {1}};
    r.histogram_bins = 0;
    const Image img = render(r);
    const Probe top = middle_of_first_strip(r, 0.999), bottom = middle_of_first_strip(r, 0.001);
    const std::uint8_t* f = img.at(top.x, top.y);
    const std::uint8_t* c = img.at(bottom.x, bottom.y);
    EXPECT_GT(f[2], f[0] + 60) << "focus is blue";
    EXPECT_LT(std::abs(c[0] - c[2]), 16) << "context is grey";
    EXPECT_GT(c[0], r.style.background.r + 12) << "context is visible";
    EXPECT_LT(c[0], 200) << "context is faint";
}

TEST(PlotRenderer, OverdrawReadsAsDensity) {
    // Thirty items on the top line, one on the bottom line: the top is brighter.
    std::vector<double> a(31, 1.0);
    a.back() = 0.0;
    const ItemTable t = testing::make_table({{"A", a}, {"B", a}});
    PlotRequest r = request(t, {});
    r.axes = {{0}, {1}};
    r.histogram_bins = 0;
    const Image img = render(r);
    const Probe top = middle_of_first_strip(r, 0.999), bottom = middle_of_first_strip(r, 0.001);
    EXPECT_GT(img.at(top.x, top.y)[0], img.at(bottom.x, bottom.y)[0] + 30);
}

TEST(PlotRenderer, OnlyTheStripsBesideAChangedAxisAreRedrawn) {
    const ItemTable t = small_data_set();
    const auto doi = doi_of("range(speed, 90, 120)", t);
    PlotRequest r = request(t, doi);
    r.axes.push_back({0});  // five axes, four strips
    PlotRenderer renderer;
    Image first, second;
    renderer.render(r, first);
    EXPECT_EQ(renderer.stats().strips_drawn, 4u);
    r.axes[2].flipped = true;
    renderer.render(r, second);
    EXPECT_EQ(renderer.stats().strips_drawn, 2u);
    EXPECT_EQ(renderer.stats().strips_reused, 2u);
    // The same picture as a renderer that draws everything.
    EXPECT_EQ(second.rgba, render(r).rgba);
    EXPECT_NE(second.rgba, first.rgba);
    // A new brush redraws everything.
    r.doi_version = 1;
    renderer.render(r, second);
    EXPECT_EQ(renderer.stats().strips_drawn, 4u);
}

double mean_level(const Image& img) {
    double sum = 0;
    for (std::size_t i = 0; i < img.rgba.size(); i += 4) sum += img.rgba[i];
    return sum / (img.rgba.size() / 4.0);
}

TEST(PlotRenderer, PreviewSubsamplesWithTheSameDensity) {
    std::vector<double> a, b;
    for (int i = 0; i < 200'000; ++i) {
        a.push_back(std::sin(i * 0.0007));
        b.push_back(std::cos(i * 0.0011));
    }
    const ItemTable t = testing::make_table({{"A", a}, {"B", b}});
    PlotRequest r = request(t, {});
    r.axes = {{0}, {1}, {0}};
    r.preview_items = 20'000;
    PlotRenderer renderer;
    Image full, preview;
    renderer.render(r, full);
    EXPECT_EQ(renderer.stats().items_drawn, 200'000u);
    r.quality = Quality::Preview;
    renderer.render(r, preview);
    EXPECT_EQ(renderer.stats().items_drawn, 20'000u);
    EXPECT_NEAR(mean_level(preview), mean_level(full), 2.0);
    EXPECT_NE(preview.rgba, full.rgba);
    // The preview bins by rows 8 pixels high: at most (rows / 8)^2 lines per strip and
    // buffer (context here), whatever the items.
    const PlotGeometry g = plot_geometry(r.width, r.height, r.axes.size(), r.margins);
    const std::size_t bins = static_cast<std::size_t>(g.rows / 8) * (g.rows / 8);
    EXPECT_LE(renderer.stats().lines, 2 * bins);
    std::filesystem::create_directories(FOVEA_EXPLORE_OUT);
    to_qimage(full).save(QString::fromStdString(std::string(FOVEA_EXPLORE_OUT) + "/full.png"));
    to_qimage(preview).save(
        QString::fromStdString(std::string(FOVEA_EXPLORE_OUT) + "/preview.png"));
}

TEST(PlotRenderer, HistogramsShowWhereItemsAre) {
    // Every item at the top of axis A: the histogram's top bar, none at the bottom.
    const ItemTable t = testing::make_table({{"A", {1, 1, 1, 0.9, 0}}, {"B", {0, 0, 0, 0, 0}}});
    PlotRequest r = request(t, {});
    r.axes = {{0}, {1}};
    PlotRequest bare = r;
    bare.histogram_bins = 0;
    const Image with = render(r), without = render(bare);
    const PlotGeometry g = plot_geometry(r.width, r.height, 2, r.margins);
    const int x = static_cast<int>(g.axis_x[0]) + 8;
    const int y_top = g.top + 2, y_middle = g.top + g.rows / 2;
    EXPECT_NE(std::vector<std::uint8_t>(with.at(x, y_top), with.at(x, y_top) + 3),
              std::vector<std::uint8_t>(without.at(x, y_top), without.at(x, y_top) + 3));
    EXPECT_EQ(std::vector<std::uint8_t>(with.at(x, y_middle), with.at(x, y_middle) + 3),
              std::vector<std::uint8_t>(without.at(x, y_middle), without.at(x, y_middle) + 3));
}

}  // namespace
}  // namespace fovea::instruments::explore
