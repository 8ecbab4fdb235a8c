// [[anchor]]: named 3D points of the model that instruments attach to.

#include <fmt/format.h>

#include "runtime/detail/project_sections.h"

namespace fovea::runtime::detail {

void read_scene(TomlReader& top, Project& p, const LoadContext& ctx) {
    UniqueNames names("anchor", ctx);
    for (const toml::table* t : top.tables("anchor")) {
        TomlReader r(*t, "[[anchor]]", ctx.file, ctx.diagnostics);
        AnchorConfig a;
        a.where = r.where();
        a.name = read_name(r, "anchor");
        if (auto xyz = r.numbers("position", 3))
            a.position = {(*xyz)[0], (*xyz)[1], (*xyz)[2]};
        else if (!t->get("position"))
            r.error_here(fmt::format("{} needs 'position' = [x, y, z]", r.what()));
        if (!a.name.empty()) names.add(a.name, a.where);
        r.finish();
        p.anchors.push_back(std::move(a));
    }
}

}  // namespace fovea::runtime::detail
