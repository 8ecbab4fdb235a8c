#include "tests/instruments/golden.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <vector>

#include <QDir>
#include <QGuiApplication>

#include "instruments/style.h"

namespace fovea::instruments::test {

namespace {

namespace fs = std::filesystem;

struct Rendered {
    std::string name;
    QImage image;
};
std::vector<Rendered>& rendered() {
    static std::vector<Rendered> r;
    return r;
}

// Lays every render of this run out on sheets a person can look at in one go.
void write_sheets() {
    const auto& all = rendered();
    if (all.empty()) return;
    fs::create_directories(FOVEA_GOLDEN_OUT);
    constexpr int kWidth = 1200;
    std::size_t i = 0;
    for (int sheet = 0; i < all.size(); ++sheet) {
        // Pack rows left to right until the sheet is about 900 px tall.
        struct Place {
            std::size_t index;
            int x, y;
        };
        std::vector<Place> places;
        int x = 8, y = 8, row_h = 0;
        for (; i < all.size(); ++i) {
            const QSize s = all[i].image.size() / all[i].image.devicePixelRatio();
            if (x + s.width() + 8 > kWidth) {
                x = 8;
                y += row_h + 24;
                row_h = 0;
            }
            if (y + s.height() + 24 > 900 && !places.empty()) break;
            places.push_back({i, x, y});
            x += std::max(s.width(), 90) + 12;
            row_h = std::max(row_h, s.height());
        }
        QImage out(kWidth, y + row_h + 32, QImage::Format_RGB32);
        out.fill(QColor(0x60, 0x62, 0x66));
        QPainter p(&out);
        p.setFont(style::font(10));
        for (const Place& pl : places) {
            const QImage& img = all[pl.index].image;
            const QSize s = img.size() / img.devicePixelRatio();
            p.drawImage(QRect(pl.x, pl.y, s.width(), s.height()), img);
            p.setPen(Qt::white);
            p.drawText(QRect(pl.x, pl.y + s.height() + 2, std::max(s.width(), 90) + 10, 16),
                       Qt::AlignLeft, QString::fromStdString(all[pl.index].name));
        }
        p.end();
        out.save(QString::fromStdString(
            (fs::path(FOVEA_GOLDEN_OUT) / ("sheet-" + std::to_string(sheet) + ".png")).string()));
    }
}

class QtEnvironment : public ::testing::Environment {
  public:
    void SetUp() override {
        static int argc = 1;
        static char name[] = "instruments_tests";
        static char* argv[] = {name, nullptr};
        app_ = std::make_unique<QGuiApplication>(argc, argv);
    }
    void TearDown() override {
        write_sheets();
        app_.reset();
    }

  private:
    std::unique_ptr<QGuiApplication> app_;
};

[[maybe_unused]] ::testing::Environment* const kQt =
    ::testing::AddGlobalTestEnvironment(new QtEnvironment);

}  // namespace

QImage render(int w, int h, double dpr, const std::function<void(QPainter&)>& draw) {
    QImage img(static_cast<int>(w * dpr), static_cast<int>(h * dpr), QImage::Format_RGB32);
    img.setDevicePixelRatio(dpr);
    img.fill(QColor(0x1e, 0x1f, 0x21));
    QPainter p(&img);
    draw(p);
    p.end();
    return img;
}

double saturated_fraction(const QImage& image) {
    const QImage x = image.convertToFormat(QImage::Format_RGB32);
    std::size_t saturated = 0;
    for (int row = 0; row < x.height(); ++row) {
        const auto* p = reinterpret_cast<const QRgb*>(x.constScanLine(row));
        for (int col = 0; col < x.width(); ++col) {
            const int hi = std::max({qRed(p[col]), qGreen(p[col]), qBlue(p[col])});
            const int lo = std::min({qRed(p[col]), qGreen(p[col]), qBlue(p[col])});
            if (hi - lo > 80) ++saturated;
        }
    }
    return static_cast<double>(saturated) / (static_cast<double>(x.width()) * x.height());
}

::fovea::testing::GoldenResult compare_golden(const std::string& name, const QImage& image) {
    rendered().push_back({name, image});
    return ::fovea::testing::compare_golden(image,
                                            {.golden = fs::path(FOVEA_GOLDEN_DIR) / (name + ".png"),
                                             .shown = fs::path(FOVEA_GOLDEN_OUT) / (name + ".png"),
                                             .when = ::fovea::testing::Shown::WhenDifferent});
}

}  // namespace fovea::instruments::test
