#include "tests/sdof/golden.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <memory>

#include <QApplication>

namespace fovea::instruments::sdof::test {

namespace {
namespace fs = std::filesystem;

bool updating() {
    const char* v = std::getenv("FOVEA_UPDATE_GOLDEN");
    return v && std::string(v) == "1";
}

// Widgets and fonts need an application object; the offscreen platform comes from
// the test's environment (fovea_add_test).
class QtEnvironment : public ::testing::Environment {
  public:
    void SetUp() override {
        static int argc = 1;
        static char name[] = "sdof_tests";
        static char* argv[] = {name, nullptr};
        app_ = std::make_unique<QApplication>(argc, argv);
    }
    void TearDown() override { app_.reset(); }

  private:
    std::unique_ptr<QApplication> app_;
};
const auto* const kEnvironment = ::testing::AddGlobalTestEnvironment(new QtEnvironment);
}  // namespace

double differing_fraction(const QImage& a, const QImage& b, int by) {
    if (a.size() != b.size()) return 1.0;
    const QImage x = a.convertToFormat(QImage::Format_RGBA8888),
                 y = b.convertToFormat(QImage::Format_RGBA8888);
    std::size_t differ = 0;
    for (int row = 0; row < x.height(); ++row) {
        const uchar* p = x.constScanLine(row);
        const uchar* q = y.constScanLine(row);
        for (int i = 0; i < x.width(); ++i) {
            int d = 0;
            for (int c = 0; c < 4; ++c) d = std::max(d, std::abs(p[4 * i + c] - q[4 * i + c]));
            differ += d > by;
        }
    }
    return static_cast<double>(differ) / (static_cast<double>(x.width()) * x.height());
}

GoldenResult compare_golden(const std::string& name, const QImage& image) {
    fs::create_directories(FOVEA_SDOF_OUT);
    image.save(QString::fromStdString((fs::path(FOVEA_SDOF_OUT) / (name + ".png")).string()));
    const fs::path golden = fs::path(FOVEA_SDOF_GOLDEN) / (name + ".png");
    if (updating()) {
        if (!image.save(QString::fromStdString(golden.string())))
            return {false, "cannot write " + golden.string()};
        return {true, {}};
    }
    const QImage expected(QString::fromStdString(golden.string()));
    if (expected.isNull())
        return {false, "no golden image " + golden.string() +
                           " (run with FOVEA_UPDATE_GOLDEN=1, then look at it)"};
    const double diff = differing_fraction(image, expected);
    if (image.size() == expected.size() && diff <= 0.003) return {true, {}};
    return {false, name + ": " + std::to_string(diff * 100) + "% of the pixels differ from " +
                       golden.string() + " (see " + FOVEA_SDOF_OUT + "/" + name + ".png)"};
}

}  // namespace fovea::instruments::sdof::test
