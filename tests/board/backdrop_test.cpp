// Boards on a 2D backdrop (runtime/app/board/backdrop.h): the golden board of a plant
// picture with its anchors on the picture's pixels, panning and zooming with the anchors,
// ISA-101 muting, and pictures that do not load.

#include <gtest/gtest.h>

#include <QKeyEvent>
#include <QMouseEvent>
#include <QTest>
#include <filesystem>
#include <fstream>

#include "models/scene/camera.h"
#include "runtime/app/board/backdrop.h"
#include "runtime/app/gui/palette.h"
#include "tests/board/board_fixture.h"
#include "tests/support/files.h"

namespace fovea::runtime::app::board {
namespace {

namespace fs = std::filesystem;
using namespace board_fixture;

runtime::Project backdrop_project() {
    auto p = runtime::load_project(fs::path(FOVEA_SOURCE_DIR) / "tests/data/backdrop/plant.toml");
    if (!p) throw std::runtime_error(p.error().str());
    return std::move(*p);
}

// The screen rectangle the backdrop's pixels span under the board's camera.
QRectF backdrop_on_screen(BoardView& view) {
    const auto& size = view.content().backdrop->size;
    const models::scene::Projector projector(
        view.camera(), {static_cast<float>(view.width()), static_cast<float>(view.height())});
    const auto a = projector.project({0.0f, 0.0f, 0.0f}).pixel;
    const auto b =
        projector
            .project({static_cast<float>(size.width()), static_cast<float>(size.height()), 0.0f})
            .pixel;
    return {QPointF(a.x, a.y), QPointF(b.x, b.y)};
}

// A 2D board on a plant backdrop at 100 s: the tank's alarm (TankHot, high) raised its
// group; the backdrop muted in greys under the instruments, framed on the screen.
TEST(Board, ABackdropBoardMatchesItsGoldenWithAnchorsOnThePicturesPixels) {
    const runtime::Project project = backdrop_project();
    auto session = simulated_until(project, 100 * kS);
    auto view = board_for(*session);
    ASSERT_TRUE(view->content().backdrop.has_value());
    EXPECT_EQ(view->content().backdrop->size, QSizeF(640, 400));
    const QImage image = view->render_still(kSize, 1.0, session->engine().data_time());
    expect_sane_layout(*view);
    expect_matches_golden(image, "board_backdrop");

    const QRectF picture = backdrop_on_screen(*view);
    EXPECT_TRUE(QRectF(QPointF(0, 0), QSizeF(kSize)).contains(picture)) << "framed on screen";
    EXPECT_NEAR(picture.width() / picture.height(), 640.0 / 400.0, 1e-3) << "not distorted";
    const std::size_t tank = group_index(*view, "tank");
    const auto& dot = view->frame().instruments[tank].anchor.pixel;
    EXPECT_NEAR(dot.x, picture.left() + picture.width() * 130.0 / 640.0, 0.5);
    EXPECT_NEAR(dot.y, picture.top() + picture.height() * 200.0 / 400.0, 0.5);
    EXPECT_GE(view->frame().instruments[tank].level, 2) << "the alarm raised the tank";
}

TEST(Board, ABackdropIsPannedAndZoomedWithItsAnchors) {
    auto session = simulated_until(backdrop_project(), 5 * kS);
    auto view = board_for(*session);
    view->render_still(kSize, 1.0, session->engine().data_time());
    const QRectF before = backdrop_on_screen(*view);
    // Dragging pans: the picture follows the pointer, pixel for pixel.
    const QPointF from(600, 300), to(680, 340);
    QTest::mousePress(view.get(), Qt::LeftButton, Qt::NoModifier, from.toPoint());
    QMouseEvent move(QEvent::MouseMove, to, view->mapToGlobal(to), Qt::NoButton, Qt::LeftButton,
                     Qt::NoModifier);
    QApplication::sendEvent(view.get(), &move);
    QTest::mouseRelease(view.get(), Qt::LeftButton, Qt::NoModifier, to.toPoint());
    const QRectF panned = backdrop_on_screen(*view);
    EXPECT_NEAR(panned.left() - before.left(), 80.0, 1.0);
    EXPECT_NEAR(panned.top() - before.top(), 40.0, 1.0);
    EXPECT_NEAR(panned.width(), before.width(), 0.5) << "panning does not zoom";
    // + zooms in: the picture grows and the anchors stay on it.
    QTest::keyClick(view.get(), Qt::Key_Plus);
    const QRectF zoomed = backdrop_on_screen(*view);
    EXPECT_GT(zoomed.width(), panned.width() * 1.05);
    view->tick(session->engine().data_time());
    const std::size_t pump = group_index(*view, "pump");
    const auto& dot = view->frame().instruments[pump].anchor.pixel;
    EXPECT_NEAR(dot.x, zoomed.left() + zoomed.width() * 500.0 / 640.0, 0.5);
    EXPECT_NEAR(dot.y, zoomed.top() + zoomed.height() * 300.0 / 400.0, 0.5);
}

// ISA-101 muting: ink (darkness times opacity) becomes the opacity of the context grey,
// at most kInkOpacity; colour is dropped.
TEST(Backdrop, IsMutedToTheContextGreyByItsInk) {
    QImage picture(4, 1, QImage::Format_ARGB32);
    picture.setPixel(0, 0, qRgba(0, 0, 0, 255));        // a black line
    picture.setPixel(1, 0, qRgba(255, 255, 255, 255));  // white paper
    picture.setPixel(2, 0, qRgba(255, 0, 0, 255));      // a red pump
    picture.setPixel(3, 0, qRgba(0, 0, 0, 0));          // transparent
    const QImage muted = muted_backdrop(picture);
    const QColor grey = gui::Colours::context();
    for (int x = 0; x < 4; ++x) {
        const QRgb c = muted.pixel(x, 0);
        EXPECT_EQ(QColor(qRed(c), qGreen(c), qBlue(c)), grey) << x;
    }
    EXPECT_EQ(qAlpha(muted.pixel(0, 0)), 115);  // 255 * 0.45
    EXPECT_EQ(qAlpha(muted.pixel(1, 0)), 0);
    EXPECT_EQ(qAlpha(muted.pixel(2, 0)), 80);  // 255 * 0.45 * (1 - 0.299)
    EXPECT_EQ(qAlpha(muted.pixel(3, 0)), 0);
}

TEST(Backdrop, APictureThatDoesNotLoadSaysWhichAndWhere) {
    fovea::testing::TempDir dir("backdrop_test");
    std::ofstream(dir.path() / "broken.svg") << "<svg xmlns=\"http://www.w3.org/2000/svg\"><rect";
    std::ofstream(dir.path() / "broken.png") << "not a png";
    const models::Location where{"plant.toml", 7, 12};
    for (const char* name : {"broken.svg", "broken.png", "missing.svg"}) {
        const auto b = load_backdrop(dir.path() / name, where);
        ASSERT_FALSE(b) << name;
        EXPECT_EQ(b.error().str().rfind("plant.toml:7:12: error: the backdrop '", 0), 0u)
            << b.error().str();
        EXPECT_NE(b.error().message.find(name), std::string::npos) << b.error().str();
    }
    QImage png(30, 20, QImage::Format_RGB32);
    png.fill(Qt::white);
    ASSERT_TRUE(png.save(QString::fromStdString((dir.path() / "plant.png").string())));
    const auto loaded = load_backdrop(dir.path() / "plant.png", where);
    ASSERT_TRUE(loaded) << loaded.error().str();
    EXPECT_EQ(loaded->size, QSizeF(30, 20));
}

}  // namespace
}  // namespace fovea::runtime::app::board
