// [doi]: how the degree of interest is made from alarms, pointer, focus region and
// pins (runtime/doi/). Every key is optional; the defaults are in DoiSettings.

#include <fmt/format.h>

#include "runtime/detail/project_sections.h"

namespace fovea::runtime::detail {

void read_doi(TomlReader& top, Project& p, const LoadContext& ctx) {
    const toml::table* t = top.table("doi");
    if (!t) return;
    TomlReader r(*t, "[doi]", ctx.file, ctx.diagnostics);
    DoiSettings& d = p.doi;
    auto fraction = [&](std::string_view key, double& out) {
        if (auto v = r.number(key)) {
            if (*v < 0 || *v > 1)
                r.error(*t->get(key), fmt::format("'{}' in [doi] must be 0 to 1, got {}", key, *v));
            else
                out = *v;
        }
    };
    auto pixels = [&](std::string_view key, double& out) {
        if (auto v = r.number(key)) {
            if (*v < 0 || *v > 100000)
                r.error(*t->get(key),
                        fmt::format("'{}' in [doi] must be 0 to 100000 pixels, got {}", key, *v));
            else
                out = *v;
        }
    };
    auto duration = [&](std::string_view key, std::int64_t& out) {
        if (auto v = r.duration(key)) out = *v;
    };
    fraction("unacknowledged", d.unacknowledged);
    fraction("returned_unacknowledged", d.returned_unacknowledged);
    fraction("acknowledged", d.acknowledged);
    duration("fade", d.fade_ns);
    pixels("lens_radius", d.lens_radius_px);
    pixels("lens_inner", d.lens_inner_px);
    if (d.lens_inner_px > d.lens_radius_px && t->get("lens_inner"))
        r.error(*t->get("lens_inner"),
                fmt::format("'lens_inner' ({}) must not exceed 'lens_radius' ({})", d.lens_inner_px,
                            d.lens_radius_px));
    if (auto region = r.choice("focus_region", {"none", "centre", "golden"}))
        d.region = *region == "centre"   ? DoiSettings::Region::Centre
                   : *region == "golden" ? DoiSettings::Region::Golden
                                         : DoiSettings::Region::None;
    pixels("region_radius", d.region_radius_px);
    fraction("region_weight", d.region_weight);
    fraction("out_of_valid_range", d.out_of_valid_range);
    fraction("flood_attenuation", d.flood_attenuation);
    duration("rise", d.rise_ns);
    duration("fall", d.fall_ns);
    if (auto v = r.number("max_rate")) {
        if (*v <= 0)
            r.error(*t->get("max_rate"),
                    fmt::format("'max_rate' in [doi] must be above zero, got {}", *v));
        else
            d.max_rate = *v;
    }
    r.finish();
}

}  // namespace fovea::runtime::detail
