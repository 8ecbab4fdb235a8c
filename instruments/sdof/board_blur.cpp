#include "instruments/sdof/board_blur.h"

#include <vector>

#include "instruments/sdof/detail/qimage_view.h"

namespace fovea::instruments::sdof {

namespace {
constexpr auto kFormat = QImage::Format_RGBA8888_Premultiplied;

std::vector<float> relevance_of(std::span<const InstrumentLayer> layers) {
    std::vector<float> r(layers.size());
    for (std::size_t i = 0; i < layers.size(); ++i) r[i] = layers[i].doi;
    return r;
}
}  // namespace

CompositeStats draw_instruments(QImage& board, std::span<const InstrumentLayer> layers,
                                std::span<const float> blur, Compositor& compositor) {
    const QImage::Format original = board.format();
    if (original != kFormat) board = board.convertToFormat(kFormat);
    std::vector<QImage> converted;  // layers in another format, kept alive for the call
    converted.reserve(layers.size());
    std::vector<Layer> core;
    core.reserve(layers.size());
    for (std::size_t i = 0; i < layers.size(); ++i) {
        const QImage* image = layers[i].image;
        if (!image || image->isNull()) {
            core.push_back({ConstRgbaView{}, layers[i].position.x(), layers[i].position.y(), 0.0f});
            continue;
        }
        if (image->format() != kFormat)
            image = &converted.emplace_back(image->convertToFormat(kFormat));
        core.push_back({detail::const_view(*image), layers[i].position.x(), layers[i].position.y(),
                        i < blur.size() ? blur[i] : 0.0f});
    }
    const CompositeStats stats = compositor.composite(core, detail::view(board));
    if (original != kFormat) board = board.convertToFormat(original);
    return stats;
}

CompositeStats draw_instruments(QImage& board, std::span<const InstrumentLayer> layers,
                                DepthOfField& dof, std::int64_t now_ns, Compositor& compositor) {
    const std::vector<float> r = relevance_of(layers);
    const auto blur = dof.update(r, now_ns);
    return draw_instruments(board, layers, blur, compositor);
}

CompositeStats draw_instruments(QImage& board, std::span<const InstrumentLayer> layers,
                                const BlurFunction& blur, const Calibration& calibration,
                                Compositor& compositor) {
    const std::vector<float> r = relevance_of(layers);
    const Adapted adapted = adapt(blur, calibration, r);
    std::vector<float> b(r.size());
    for (std::size_t i = 0; i < r.size(); ++i) b[i] = adapted.blur(r[i]);
    return draw_instruments(board, layers, b, compositor);
}

BoardBlur::BoardBlur(const models::display::SdofSettings& settings, const Calibration& calibration)
    : settings_(settings),
      calibration_(calibration),
      dof_(depth_of_field_config(settings, calibration)),
      compositor_(std::make_unique<Compositor>(compositor_config(settings))) {}

void BoardBlur::set_settings(const models::display::SdofSettings& settings) {
    const CompositorConfig old = compositor_config(settings_), now = compositor_config(settings);
    if (old.threads != now.threads || old.passes != now.passes ||
        old.reduce_above != now.reduce_above)
        compositor_ = std::make_unique<Compositor>(now);
    settings_ = settings;
    dof_.set_config(depth_of_field_config(settings_, calibration_));
}

void BoardBlur::set_calibration(const Calibration& calibration) {
    calibration_ = calibration;
    dof_.set_config(depth_of_field_config(settings_, calibration_));
}

CompositeStats BoardBlur::draw(QImage& board, std::span<const InstrumentLayer> layers,
                               std::int64_t display_now_ns) {
    if (!settings_.board)
        return draw_instruments(board, layers, std::span<const float>{}, *compositor_);
    return draw_instruments(board, layers, dof_, display_now_ns, *compositor_);
}

CompositeStats BoardBlur::draw_still(QImage& board, std::span<const InstrumentLayer> layers) {
    if (!settings_.board)
        return draw_instruments(board, layers, std::span<const float>{}, *compositor_);
    return draw_instruments(board, layers, blur_function(settings_), calibration_, *compositor_);
}

}  // namespace fovea::instruments::sdof
