// The scene part of a project: [[anchor]] (named 3D points of the model that
// instruments attach to), [camera] (the opening view), [layout] (LOD budget and
// spring solver tuning), and the check that [project] model is a readable OBJ.

#include <fmt/format.h>

#include "models/scene/obj_loader.h"
#include "runtime/detail/project_sections.h"

namespace fovea::runtime::detail {

namespace {

void read_anchors(TomlReader& top, Project& p, const LoadContext& ctx) {
    UniqueNames names("anchor", ctx);
    for (const toml::table* t : top.tables("anchor")) {
        TomlReader r(*t, "[[anchor]]", ctx.file, ctx.diagnostics);
        models::scene::Anchor a;
        a.where = r.where();
        a.name = read_name(r, "anchor");
        if (auto xyz = r.numbers("position", 3))
            a.position = glm::vec3((*xyz)[0], (*xyz)[1], (*xyz)[2]);
        else if (!t->get("position"))
            r.error_here(fmt::format("{} needs 'position' = [x, y, z]", r.what()));
        if (!a.name.empty()) names.add(a.name, a.where);
        r.finish();
        p.anchors.push_back(std::move(a));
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
    models::scene::CameraSettings& c = p.camera;
    c.where = r.where();
    if (auto a = r.number("azimuth")) c.azimuth_deg = static_cast<float>(*a);
    read_bounded(r, *t, "elevation", -89.0, 89.0, c.elevation_deg);
    read_bounded(r, *t, "fov", 1.0, 170.0, c.fov_y_deg);
    if (auto kind = r.choice("projection", {"perspective", "orthographic"}))
        c.projection = *kind == "orthographic" ? models::scene::Projection::Orthographic
                                               : models::scene::Projection::Perspective;
    if (auto d = r.number("distance")) {
        if (*d <= 0.0)
            r.error(*t->get("distance"), "'distance' in [camera] must be greater than zero");
        else
            c.distance = static_cast<float>(*d);
    }
    if (auto xyz = r.numbers("target", 3)) c.target = glm::vec3((*xyz)[0], (*xyz)[1], (*xyz)[2]);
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
    r.finish();
}

// A broken model is reported by `fovea check` with the OBJ's own line and column.
void check_model(const Project& p, const LoadContext& ctx) {
    if (!p.model || !std::filesystem::exists(*p.model)) return;  // [project] reported it
    auto obj = models::scene::load_obj(*p.model);
    if (!obj) ctx.diagnostics.append(obj.error());
}

}  // namespace

void read_scene(TomlReader& top, Project& p, const LoadContext& ctx) {
    read_anchors(top, p, ctx);
    read_camera(top, p, ctx);
    read_layout(top, p, ctx);
    check_model(p, ctx);
}

}  // namespace fovea::runtime::detail
