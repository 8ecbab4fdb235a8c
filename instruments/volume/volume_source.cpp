#include "instruments/volume/volume_source.h"

#include <charconv>

#include "models/volume/phantom.h"
#include "models/volume/volume_io.h"

namespace fovea::instruments::volume {

models::Expected<std::shared_ptr<const RenderVolume>, models::Diagnostic> open_volume(
    const VolumeSource& source) {
    using models::unexpected;
    models::volume::Volume intensity, labels;
    models::volume::LabelTable table;
    bool have_labels = false;
    if (source.volume == "phantom" || source.volume.starts_with("phantom:")) {
        int size = 128;
        if (source.volume.size() > 8) {
            const char* b = source.volume.data() + 8;
            const auto r = std::from_chars(b, source.volume.data() + source.volume.size(), size);
            if (r.ec != std::errc() || r.ptr != source.volume.data() + source.volume.size() ||
                size < 16 || size > 1024)
                return unexpected(models::Diagnostic{
                    .file = source.volume,
                    .message = "phantom size must be a number from 16 to 1024, as in phantom:128"});
        }
        models::volume::Phantom ph =
            models::volume::make_engine_phantom(size, source.build.threads);
        intensity = std::move(ph.intensity);
        labels = std::move(ph.labels);
        table = std::move(ph.table);
        have_labels = true;
    } else {
        auto loaded = models::volume::load_volume(source.volume);
        if (!loaded) return unexpected(loaded.error());
        intensity = std::move(loaded->volume);
        table = std::move(loaded->labels);
    }
    if (!source.labels.empty()) {
        auto map = models::volume::load_volume(source.labels);
        if (!map) return unexpected(map.error());
        labels = std::move(map->volume);
        have_labels = true;
        if (!map->labels.empty())
            table = std::move(map->labels);
        else if (auto beside = models::volume::label_table_beside(source.labels);
                 beside && source.label_table.empty()) {
            auto t = models::volume::load_label_table(*beside);
            if (!t) return unexpected(t.error());
            table = std::move(*t);
        }
    } else if (!source.thresholds.empty()) {
        labels = models::volume::threshold_segmentation(intensity, source.thresholds);
        have_labels = true;
    }
    if (!source.label_table.empty()) {
        auto t = models::volume::load_label_table(source.label_table);
        if (!t) return unexpected(t.error());
        table = std::move(*t);
    }
    auto built =
        RenderVolume::build(intensity, have_labels ? &labels : nullptr, table, source.build);
    if (!built)
        return unexpected(models::Diagnostic{.file = intensity.source, .message = built.error()});
    return std::move(*built);
}

}  // namespace fovea::instruments::volume
