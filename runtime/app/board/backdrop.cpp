#include "runtime/app/board/backdrop.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <memory>

#include <QGuiApplication>
#include <QImageReader>
#include <QPainter>
#include <QSvgRenderer>

#include <fmt/format.h>

#include "runtime/app/gui/palette.h"

namespace fovea::runtime::app::board {

namespace {

// An SVG is rasterised once, finer than its own pixels so zooming in stays sharp, but
// never past this many pixels on its longer side (memory: 4096 x 4096 x 4 = 64 MB).
constexpr double kSvgOversample = 2.0;
constexpr int kMaxRasterSide = 4096;

models::Diagnostic backdrop_error(const std::filesystem::path& file, const models::Location& where,
                                  const std::string& why) {
    return {.file = where.file,
            .line = where.line,
            .column = where.column,
            .message = fmt::format("the backdrop '{}' does not load: {}", file.string(), why)};
}

models::Expected<QImage, std::string> rasterise_svg(const std::filesystem::path& file,
                                                    QSizeF& size) {
    QSvgRenderer svg(QString::fromStdString(file.string()));
    if (!svg.isValid()) return models::unexpected(std::string("not an SVG Qt SVG can read"));
    size = svg.viewBoxF().isEmpty() ? QSizeF(svg.defaultSize()) : svg.viewBoxF().size();
    if (size.isEmpty()) return models::unexpected(std::string("the SVG has no size"));
    const double side = std::max(size.width(), size.height());
    const double scale = std::min(kSvgOversample, kMaxRasterSide / side);
    QImage image(std::max(1, static_cast<int>(std::lround(size.width() * scale))),
                 std::max(1, static_cast<int>(std::lround(size.height() * scale))),
                 QImage::Format_ARGB32_Premultiplied);
    image.fill(Qt::transparent);
    QPainter painter(&image);
    painter.setRenderHint(QPainter::Antialiasing, true);
    svg.render(&painter, QRectF(QPointF(0, 0), QSizeF(image.size())));
    return image;
}

models::Expected<QImage, std::string> read_raster(const std::filesystem::path& file, QSizeF& size) {
    QImageReader reader(QString::fromStdString(file.string()));
    QImage image = reader.read();
    if (image.isNull()) return models::unexpected(reader.errorString().toStdString());
    size = QSizeF(image.size());
    return image;
}

}  // namespace

QImage muted_backdrop(const QImage& picture) {
    QImage in = picture.convertToFormat(QImage::Format_ARGB32);
    QImage out(in.size(), QImage::Format_ARGB32);
    const QColor grey = gui::Colours::context();
    for (int y = 0; y < in.height(); ++y) {
        const auto* src = reinterpret_cast<const QRgb*>(in.constScanLine(y));
        auto* dst = reinterpret_cast<QRgb*>(out.scanLine(y));
        for (int x = 0; x < in.width(); ++x) {
            const QRgb c = src[x];
            const double luminance =  // ITU-R BT.601 luma, 0..1
                (0.299 * qRed(c) + 0.587 * qGreen(c) + 0.114 * qBlue(c)) / 255.0;
            const double ink = (1.0 - luminance) * qAlpha(c) / 255.0;
            dst[x] = qRgba(grey.red(), grey.green(), grey.blue(),
                           static_cast<int>(std::lround(255.0 * kInkOpacity * ink)));
        }
    }
    return out;
}

models::Expected<Backdrop, models::Diagnostic> load_backdrop(const std::filesystem::path& file,
                                                             const models::Location& where) {
    if (!std::filesystem::is_regular_file(file))
        return models::unexpected(backdrop_error(file, where, "no such file"));
    std::string extension = file.extension().string();
    std::transform(extension.begin(), extension.end(), extension.begin(),
                   [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    Backdrop backdrop;
    auto picture =
        extension == ".svg" ? rasterise_svg(file, backdrop.size) : read_raster(file, backdrop.size);
    if (!picture) return models::unexpected(backdrop_error(file, where, picture.error()));
    backdrop.muted = muted_backdrop(*picture);
    return backdrop;
}

models::Expected<Backdrop, models::Diagnostic> load_backdrop_headless(
    const std::filesystem::path& file, const models::Location& where) {
    if (QCoreApplication::instance()) return load_backdrop(file, where);
    setenv("QT_QPA_PLATFORM", "offscreen", 0);  // never shown: no display needed
    static int argc = 1;
    static char name[] = "fovea";
    static char* argv[] = {name, nullptr};
    const QGuiApplication app(argc, argv);
    return load_backdrop(file, where);
}

}  // namespace fovea::runtime::app::board
