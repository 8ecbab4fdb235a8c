#include "runtime/app/board/board_content.h"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "models/scene/obj_loader.h"

namespace fovea::runtime::app::board {

namespace {

// A usable scale range: the declared one when it is finite and not empty, else 0..100
// (a DBC often says 0..0 for "unspecified").
std::pair<double, double> scale_range(double min, double max) {
    if (std::isfinite(min) && std::isfinite(max) && max > min) return {min, max};
    return {0.0, 100.0};
}

}  // namespace

instruments::GroupSpec group_spec(const models::display::GroupConfig& group,
                                  const models::SignalRegistry& registry) {
    instruments::GroupSpec spec;
    spec.caption = group.caption.empty() ? group.name : group.caption;
    spec.valid = group.valid;
    for (std::size_t i = 0; i < group.signals.size(); ++i) {
        instruments::SourceSpec source;
        const auto id = registry.find(group.signals[i]);
        const models::SignalInfo* info = id ? &registry.info(*id) : nullptr;
        source.label = i < group.labels.size() ? group.labels[i] : group.signals[i];
        source.unit = group.unit.value_or(info ? info->unit : std::string());
        const auto [lo, hi] = scale_range(group.min.value_or(info ? info->min : 0.0),
                                          group.max.value_or(info ? info->max : 100.0));
        source.min = lo;
        source.max = hi;
        spec.sources.push_back(std::move(source));
    }
    for (const auto& level : group.lod) spec.levels.push_back(level.level);
    if (spec.levels.empty()) spec.levels = models::display::default_levels(spec.sources.size());
    return spec;
}

GroupContent group_content(const runtime::Project& project, std::size_t index,
                           const models::SignalRegistry& registry,
                           models::Diagnostics& diagnostics) {
    const models::display::GroupConfig& g = project.groups[index];
    GroupContent group;
    group.name = g.name;
    group.project_group = index;
    for (const auto& name : g.signals) {
        if (auto id = registry.find(name))
            group.signals.push_back(*id);
        else
            diagnostics.error(g.where.file, g.where.line, g.where.column,
                              fmt::format("[[group]] '{}' names signal '{}', which does not exist",
                                          g.name, name));
    }
    for (const auto& a : project.anchors)
        if (a.name == g.anchor) group.anchor = a.position;
    group.anchor_name = g.anchor;
    auto spec = group_spec(g, registry);
    for (const auto& level : spec.levels) {
        using models::display::Kind;
        const Kind k = level.kind;
        const bool draws_history = k == Kind::Bar || k == Kind::Gauge || k == Kind::MultiBar ||
                                   k == Kind::MultiGauge || k == Kind::Trace;
        group.level_history_ns.push_back(draws_history ? level.options.history_ns : 0);
        group.history_ns = std::max(group.history_ns, group.level_history_ns.back());
    }
    group.tree = std::make_unique<instruments::LodTree>(std::move(spec));
    for (const auto& size : group.tree->preferred_sizes())
        group.level_sizes.emplace_back(static_cast<float>(size.width()),
                                       static_cast<float>(size.height()));
    return group;
}

std::int64_t history_drawn(const GroupContent& g, int level, int from) {
    const auto at = [&](int l) {
        return l >= 0 && static_cast<std::size_t>(l) < g.level_history_ns.size()
                   ? g.level_history_ns[static_cast<std::size_t>(l)]
                   : std::int64_t{0};
    };
    if (level < 0) return g.history_ns;
    return std::max(at(level), at(from));
}

models::Expected<BoardContent, models::Diagnostics> build_board_content(
    const runtime::Project& project, const runtime::ViewBoard& view,
    const models::SignalRegistry& registry) {
    models::Diagnostics diagnostics;
    BoardContent content;
    content.view = view.name;
    content.camera = view.camera;
    content.planar = view.planar;
    content.project_groups = project.groups.size();
    if (view.model) {
        auto obj = models::scene::load_obj(*view.model);
        if (obj) {
            content.occlusion =
                AnchorOcclusion(models::scene::TriangleBvh(obj->mesh.vertices, obj->triangles));
            content.mesh = std::move(obj->mesh);
        } else
            diagnostics.append(obj.error());
    }
    if (view.backdrop) {
        auto backdrop = load_backdrop(*view.backdrop, view.backdrop_where);
        if (backdrop)
            content.backdrop = std::move(*backdrop);
        else
            diagnostics.add(backdrop.error());
    }
    for (std::size_t g : view.groups)
        content.groups.push_back(group_content(project, g, registry, diagnostics));
    if (diagnostics.has_errors()) return models::unexpected(std::move(diagnostics));
    return content;
}

models::Expected<BoardContent, models::Diagnostics> build_board_content(
    const runtime::Project& project, const models::SignalRegistry& registry) {
    return build_board_content(project, runtime::view_boards(project).front(), registry);
}

}  // namespace fovea::runtime::app::board
