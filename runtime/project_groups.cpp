// [[group]]: instrument groups with their level-of-detail trees. Read after
// [[anchor]], so anchor names can be checked here.

#include <set>

#include <fmt/format.h>

#include "runtime/detail/project_sections.h"

namespace fovea::runtime::detail {

void read_groups(TomlReader& top, Project& p, const LoadContext& ctx) {
    std::set<std::string, std::less<>> anchors;
    for (const auto& a : p.anchors) anchors.insert(a.name);
    UniqueNames names("group", ctx);
    for (const toml::table* t : top.tables("group")) {
        TomlReader r(*t, "[[group]]", ctx.file, ctx.diagnostics);
        GroupConfig g;
        g.where = r.where();
        g.name = read_name(r, "group");
        g.caption = r.string("caption").value_or(g.name);
        g.signals = r.one_or_more_strings("signals", true).value_or(std::vector<std::string>{});
        if (t->get("signals") && g.signals.empty()) r.error(*t->get("signals"), "'signals' must not be empty");
        g.anchor = r.string("anchor").value_or("");
        if (!g.anchor.empty() && !anchors.contains(g.anchor))
            r.error(*t->get("anchor"),
                    fmt::format("{} is anchored to '{}', which no [[anchor]] defines", r.what(), g.anchor));
        g.levels = r.strings("levels").value_or(std::vector<std::string>{});
        if (!g.name.empty()) names.add(g.name, g.where);
        r.finish();
        p.groups.push_back(std::move(g));
    }
}

}  // namespace fovea::runtime::detail
