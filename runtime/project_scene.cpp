// The scene part of a project: [[anchor]] (named 3D points of the model that
// instruments attach to), [camera] (the opening view), [layout] (LOD budget and
// spring solver tuning), and the check that [project] model is a readable OBJ.

#include <fmt/format.h>

#include "models/scene/obj_loader.h"
#include "runtime/detail/project_sections.h"

namespace fovea::runtime::detail {

namespace {

// 'position' = [x, y, z] (a point of the 3D model) or [x, y] (a point of a 2D board, in
// its pixels, y down). One board is one or the other: the [project] model decides,
// else the first anchor does.
void read_position(TomlReader& r, const Project& p, const models::scene::Anchor*& first,
                   models::scene::Anchor& a) {
    const toml::node* node = r.node("position");
    if (!node) {
        r.error_here(
            fmt::format("{} needs 'position' = [x, y, z], or [x, y] on a 2D board", r.what()));
        return;
    }
    const auto* array = node->as_array();
    const std::size_t n = array ? array->size() : 0;
    if (n != 2 && n != 3) {
        r.error(*node, fmt::format("'position' in {} must be an array of 3 numbers (a point of "
                                   "the 3D model) or 2 (pixels of a 2D board)",
                                   r.what()));
        return;
    }
    auto xyz = r.numbers("position", n);
    if (!xyz) return;
    a.planar = n == 2;
    a.position = glm::vec3((*xyz)[0], (*xyz)[1], n == 3 ? (*xyz)[2] : 0.0);
    // With [[view]] tables each view is one board, checked against its groups' anchors
    // (project_views.cpp).
    if (!p.views.empty()) return;
    if (a.planar && p.model)
        r.error(*node, fmt::format("'position' in {} is [x, y], a point of a 2D board, but the "
                                   "board shows the 3D model of [project]: write [x, y, z]",
                                   r.what()));
    else if (!a.planar && p.backdrop)
        r.error(*node, fmt::format("'position' in {} is [x, y, z], a point of a 3D model, but the "
                                   "board shows the 2D backdrop of [project]: write [x, y] in its "
                                   "pixels",
                                   r.what()));
    else if (first && first->planar != a.planar)
        r.error(*node,
                fmt::format("'position' in {} has {} numbers, but the anchor at line {} has {}: "
                            "one board is either 3D ([x, y, z]) or 2D ([x, y])",
                            r.what(), n, first->where.line, first->planar ? 2 : 3));
}

void read_anchors(TomlReader& top, Project& p, const LoadContext& ctx) {
    UniqueNames names("anchor", ctx);
    const auto tables = top.tables("anchor");
    p.anchors.reserve(tables.size());  // `first` points into it
    const models::scene::Anchor* first = nullptr;
    for (const toml::table* t : tables) {
        TomlReader r(*t, "[[anchor]]", ctx.file, ctx.diagnostics);
        models::scene::Anchor a;
        a.where = r.where();
        a.name = read_name(r, "anchor");
        read_position(r, p, first, a);
        if (!a.name.empty()) names.add(a.name, a.where);
        r.finish();
        p.anchors.push_back(std::move(a));
        if (!first && t->get("position")) first = &p.anchors.back();
    }
}

// A number that must lie in [lo, hi]; reports and keeps the default otherwise.
void read_bounded(TomlReader& r, const toml::table& t, std::string_view key, double lo, double hi,
                  float& out) {
    const auto v = r.number(key);
    if (!v) return;
    if (*v < lo || *v > hi)
        r.error(*t.get(key), fmt::format("'{}' in {} must be between {} and {}, not {}", key,
                                         r.what(), lo, hi, *v));
    else
        out = static_cast<float>(*v);
}

void read_camera(TomlReader& top, Project& p, const LoadContext& ctx) {
    const toml::table* t = top.table("camera");
    if (!t) return;
    TomlReader r(*t, "[camera]", ctx.file, ctx.diagnostics);
    if (p.views.empty() && planar_board(p)) {
        // A 2D board opens framed on its anchors and is panned and zoomed, never turned.
        r.error_here(
            "[camera] turns the 3D model; a 2D board (anchors written [x, y]) opens "
            "framed and has no camera keys");
        return;
    }
    p.camera.where = r.where();
    read_camera_keys(r, *t, p.camera);
    r.finish();
}

void read_layout(TomlReader& top, Project& p, const LoadContext& ctx) {
    const toml::table* t = top.table("layout");
    if (!t) return;
    TomlReader r(*t, "[layout]", ctx.file, ctx.diagnostics);
    layouts::BoardConfig& l = p.layout;
    read_bounded(r, *t, "fill", 0.01, 1.0, l.lod.fill);
    read_bounded(r, *t, "min_distance", 0.0, 200.0, l.spring.min_distance);
    read_bounded(r, *t, "hysteresis", 0.0, 1.0, l.lod.hysteresis);
    if (auto b = r.boolean("doi_caps_level")) l.lod.cap_by_doi = *b;
    if (auto b = r.boolean("doi_orders_levels")) l.lod.keep_doi_order = *b;
    r.finish();
}

// A broken model is reported by `fovea check` with the OBJ's own line and column.
void check_model(const Project& p, const LoadContext& ctx) {
    if (!p.model || !is_file(*p.model)) return;  // [project] reported it
    auto obj = models::scene::load_obj(*p.model);
    if (!obj) ctx.diagnostics.append(obj.error());
}

}  // namespace

void read_camera_keys(TomlReader& r, const toml::table& t, models::scene::CameraSettings& c) {
    if (auto a = r.number("azimuth")) c.azimuth_deg = static_cast<float>(*a);
    read_bounded(r, t, "elevation", -89.0, 89.0, c.elevation_deg);
    read_bounded(r, t, "fov", 1.0, 170.0, c.fov_y_deg);
    if (auto kind = r.choice("projection", {"perspective", "orthographic"}))
        c.projection = *kind == "orthographic" ? models::scene::Projection::Orthographic
                                               : models::scene::Projection::Perspective;
    if (auto d = r.number("distance")) {
        if (*d <= 0.0)
            r.error(*t.get("distance"),
                    fmt::format("'distance' in {} must be greater than zero", r.what()));
        else
            c.distance = static_cast<float>(*d);
    }
    if (auto xyz = r.numbers("target", 3)) c.target = glm::vec3((*xyz)[0], (*xyz)[1], (*xyz)[2]);
}

void read_scene(TomlReader& top, Project& p, const LoadContext& ctx) {
    read_anchors(top, p, ctx);
    read_camera(top, p, ctx);
    read_layout(top, p, ctx);
    check_model(p, ctx);
}

}  // namespace fovea::runtime::detail
