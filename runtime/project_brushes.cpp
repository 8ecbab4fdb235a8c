// [[brush]]: the explore panel's named brushes (issue #22 item 3). Each has a name
// (unique, any text) and an expression whose syntax is checked here, so `fovea check`
// reports a bad one at its place in the file with the expression's own column.

#include <fmt/format.h>

#include "instruments/explore/brush.h"
#include "runtime/detail/project_sections.h"

namespace fovea::runtime::detail {

void read_brushes(TomlReader& top, Project& p, const LoadContext& ctx) {
    UniqueNames names("brush", ctx);
    for (const toml::table* t : top.tables("brush")) {
        TomlReader r(*t, "[[brush]]", ctx.file, ctx.diagnostics);
        models::display::BrushConfig b;
        b.where = r.where();
        b.name = r.string("name", true).value_or("");
        if (!b.name.empty()) {
            r.rename(fmt::format("[[brush]] '{}'", b.name));
            names.add(b.name, b.where);
        } else if (t->get("name")) {
            r.error(*t->get("name"), "the name of a [[brush]] must not be empty");
        }
        b.expr = r.string("expr", true).value_or("");
        if (const toml::node* expr = t->get("expr"); expr && expr->is_string()) {
            if (auto parsed = instruments::explore::parse_brush(b.expr); !parsed)
                r.error(*expr, fmt::format("{}: {}", r.what(), parsed.error().str()));
        }
        r.finish();
        p.brushes.push_back(std::move(b));
    }
}

}  // namespace fovea::runtime::detail
