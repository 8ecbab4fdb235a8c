// [[view]]: the window's tabs, each a board of some groups over its own 3D model or
// 2D backdrop. read_views() reads the tables right after [project] (so the anchors know
// that one board need not be all 3D or all 2D); check_views() runs once the groups are
// read and checks what ties views to groups and anchors. Decisions (docs/project-file.md):
// with views, every group must be in at least one view, because a group in none would
// raise alarms that no board shows; a group may be in several views; an anchor's
// [x, y] or [x, y, z] must fit each view that shows a group anchored to it.

#include <map>
#include <set>

#include <fmt/format.h>

#include "models/scene/obj_loader.h"
#include "runtime/detail/project_sections.h"

namespace fovea::runtime::detail {

namespace {

void read_view_picture(TomlReader& r, const toml::table& t, models::scene::View& v,
                       const LoadContext& ctx) {
    if (auto m = r.string("model")) {
        v.model = ctx.resolve(*t.get("model"), "model", *m);
        if (const std::string why = v.model ? file_problem(*v.model) : ""; !why.empty())
            r.error(*t.get("model"),
                    fmt::format("the 3D model '{}' of {} {}", v.model->string(), r.what(), why));
        else if (v.model) {
            if (auto obj = models::scene::load_obj(*v.model); !obj)
                ctx.diagnostics.append(obj.error());
        }
    }
    if (auto b = r.string("backdrop")) {
        const toml::node& node = *t.get("backdrop");
        if (v.model) {  // the view stays the model's, so later messages say one thing
            r.error(node, fmt::format("'model' and 'backdrop' in {} exclude each other: a view "
                                      "shows either a 3D model or a 2D backdrop",
                                      r.what()));
            return;
        }
        v.backdrop = ctx.resolve(node, "backdrop", *b);
        v.backdrop_where = location_of(node.source(), ctx.file);
        if (const std::string why = v.backdrop ? file_problem(*v.backdrop) : ""; !why.empty())
            r.error(node,
                    fmt::format("the backdrop '{}' of {} {}", v.backdrop->string(), r.what(), why));
    }
}

void read_view_camera(TomlReader& r, const toml::table& t, models::scene::View& v,
                      const LoadContext& ctx) {
    const toml::node* node = r.node("camera");
    if (!node) return;
    const toml::table* camera = node->as_table();
    if (!camera) {
        r.error(*node, fmt::format("'camera' in {} must be an inline table such as "
                                   "{{ azimuth = 30, elevation = 20 }}",
                                   r.what()));
        return;
    }
    if (v.backdrop) {
        r.error(*node, fmt::format("'camera' in {} turns a 3D model; a view of a backdrop opens "
                                   "framed and has no camera",
                                   r.what()));
        return;
    }
    TomlReader c(*camera, fmt::format("'camera' of {}", r.what()), ctx.file, ctx.diagnostics);
    models::scene::CameraSettings settings;
    settings.where = location_of(t.get("camera")->source(), ctx.file);
    read_camera_keys(c, *camera, settings);
    c.finish();
    v.camera = settings;
}

}  // namespace

void read_views(TomlReader& top, Project& p, const LoadContext& ctx) {
    UniqueNames names("view", ctx);
    for (const toml::table* t : top.tables("view")) {
        TomlReader r(*t, "[[view]]", ctx.file, ctx.diagnostics);
        models::scene::View v;
        v.where = r.where();
        v.name = read_name(r, "view");
        if (!v.name.empty()) names.add(v.name, v.where);
        read_view_picture(r, *t, v, ctx);
        read_view_camera(r, *t, v, ctx);
        v.groups = r.strings("groups").value_or(std::vector<std::string>{});
        r.finish();
        p.views.push_back(std::move(v));
    }
}

namespace {

// Whether a view is a 2D board: its own picture, else the project's, else its anchors.
std::optional<bool> view_planar(const Project& p, const models::scene::View& v) {
    if (v.backdrop) return true;
    if (v.model) return false;
    if (p.backdrop) return true;
    if (p.model) return false;
    return std::nullopt;
}

void check_view_anchors(const Project& p, const models::scene::View& v,
                        const std::map<std::string, const GroupConfig*, std::less<>>& groups,
                        const LoadContext& ctx) {
    std::optional<bool> planar = view_planar(p, v);
    const models::scene::Anchor* first = nullptr;
    for (const auto& name : v.groups) {
        const auto g = groups.find(name);
        if (g == groups.end() || g->second->anchor.empty()) continue;
        const models::scene::Anchor* a = nullptr;
        for (const auto& anchor : p.anchors)
            if (anchor.name == g->second->anchor) a = &anchor;
        if (!a) continue;  // [[group]] reported it
        if (!planar) {
            planar = a->planar;
            first = a;
            continue;
        }
        if (a->planar == *planar) continue;
        const std::string board =
            first ? fmt::format("the anchor '{}' at line {} is {}", first->name, first->where.line,
                                first->planar ? "[x, y]" : "[x, y, z]")
            : *planar ? "it shows a 2D backdrop"
                      : "it shows a 3D model";
        ctx.error(v.where, fmt::format("[[view]] '{}' shows group '{}', anchored to '{}' "
                                       "(line {}) written {}, but {}: one view is either 3D "
                                       "or 2D",
                                       v.name, name, a->name, a->where.line,
                                       a->planar ? "[x, y]" : "[x, y, z]", board));
    }
}

}  // namespace

void check_views(const Project& p, const LoadContext& ctx) {
    if (p.views.empty()) return;
    std::map<std::string, const GroupConfig*, std::less<>> groups;
    for (const auto& g : p.groups) groups.emplace(g.name, &g);
    std::set<std::string, std::less<>> shown;
    for (const auto& v : p.views) {
        std::set<std::string, std::less<>> mine;
        for (const auto& name : v.groups) {
            if (!groups.contains(name))
                ctx.error(v.where, fmt::format("[[view]] '{}' shows group '{}', which no "
                                               "[[group]] defines",
                                               v.name, name));
            else if (!mine.insert(name).second)
                ctx.error(v.where,
                          fmt::format("[[view]] '{}' lists group '{}' twice", v.name, name));
            shown.insert(name);
        }
        check_view_anchors(p, v, groups, ctx);
    }
    for (const auto& g : p.groups)
        if (!shown.contains(g.name))
            ctx.error(g.where, fmt::format("[[group]] '{}' is in no [[view]]: with views, every "
                                           "group must be in one (its alarms would show on no "
                                           "board); add it to a view's 'groups'",
                                           g.name));
}

}  // namespace fovea::runtime::detail
