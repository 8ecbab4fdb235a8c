#include "runtime/app/volume_project.h"

#include <fmt/format.h>

#include "instruments/volume/renderer.h"
#include "instruments/volume/volume_source.h"

namespace fovea::runtime::app {

instruments::volume::ObjectStyle to_style(const instruments::volume::RenderVolume& rv, int object,
                                          const models::volume::VolumeStyleConfig& c) {
    const auto mode = instruments::volume::parse_local_mode(c.mode);
    instruments::volume::ObjectStyle s = instruments::volume::default_style(
        rv, object, mode.value_or(instruments::volume::LocalMode::Dvr));
    s.visible = mode.has_value();  // "hide"
    if (c.colour) s.colour = glm::vec3((*c.colour)[0], (*c.colour)[1], (*c.colour)[2]);
    if (c.opacity) s.opacity = static_cast<float>(*c.opacity);
    if (c.window)
        s.window_low = static_cast<float>((*c.window)[0]),
        s.window_high = static_cast<float>((*c.window)[1]);
    if (c.alpha) s.dvr_alpha = static_cast<float>(*c.alpha);
    if (c.iso) s.iso = static_cast<float>(*c.iso);
    if (c.contour)
        s.contour = instruments::volume::parse_contour_variant(*c.contour)
                        .value_or(instruments::volume::ContourVariant::Mip);
    if (c.gradient_window)
        s.gradient_low = static_cast<float>((*c.gradient_window)[0]),
        s.gradient_high = static_cast<float>((*c.gradient_window)[1]);
    if (c.exponent) s.contour_exponent = *c.exponent;
    if (c.level_lines) s.level_lines = *c.level_lines;
    if (c.shaded) s.shaded = *c.shaded;
    return s;
}

models::Expected<VolumeSetup, models::Diagnostic> setup_volume(
    const models::volume::VolumeConfig& config, int threads) {
    instruments::volume::VolumeSource source;
    source.volume = config.file ? config.file->string() : fmt::format("phantom:{}", config.phantom);
    if (config.labels) source.labels = config.labels->string();
    if (config.label_table) source.label_table = config.label_table->string();
    for (double t : config.thresholds) source.thresholds.push_back(static_cast<float>(t));
    source.build.gradients = config.gradients == "central"
                                 ? instruments::volume::GradientEstimator::CentralDifferences
                                 : instruments::volume::GradientEstimator::Regression;
    source.build.threads = threads;
    auto rv = instruments::volume::open_volume(source);
    if (!rv) return models::unexpected(rv.error());
    VolumeSetup setup;
    setup.volume = std::move(*rv);
    setup.global = config.global == "mip" ? instruments::volume::GlobalMode::MipOfMip
                                          : instruments::volume::GlobalMode::Dvr;
    const instruments::volume::RenderVolume& vol = *setup.volume;
    std::vector<instruments::volume::ObjectStyle> base;
    for (std::size_t o = 0; o < vol.objects().size(); ++o)
        base.push_back(instruments::volume::default_style(vol, static_cast<int>(o),
                                                          instruments::volume::LocalMode::Dvr));
    setup.focus_context = std::make_unique<instruments::volume::FocusContext>(std::move(base));
    for (const models::volume::VolumeObjectConfig& o : config.objects) {
        const int index = vol.find_object(o.object);
        if (index < 0)
            return models::unexpected(models::Diagnostic{
                .file = o.where.file,
                .line = o.where.line,
                .column = o.where.column,
                .message = fmt::format(
                    "[[volume.object]] '{}': the volume has no such label value or name",
                    o.object)});
        if (o.style) setup.focus_context->set_style(index, to_style(vol, index, *o.style));
        if (o.focus && o.context)
            setup.focus_context->link(index, to_style(vol, index, *o.focus),
                                      to_style(vol, index, *o.context), o.signals);
    }
    return setup;
}

}  // namespace fovea::runtime::app
