// [[signal]]: declarations and overrides of signal metadata.

#include <fmt/format.h>

#include "runtime/detail/project_sections.h"

namespace fovea::runtime::detail {

void read_signals(TomlReader& top, Project& p, const LoadContext& ctx) {
    UniqueNames names("signal", ctx);
    for (const toml::table* t : top.tables("signal")) {
        TomlReader r(*t, "[[signal]]", ctx.file, ctx.diagnostics);
        SignalConfig s;
        s.where = r.where();
        s.name = read_name(r, "signal");
        s.unit = r.string("unit");
        s.min = r.number("min");
        s.max = r.number("max");
        s.period_ns = r.duration("period");
        s.description = r.string("description");
        if (s.min && s.max && *s.min > *s.max)
            r.error_here(
                fmt::format("{}: 'min' ({}) is above 'max' ({})", r.what(), *s.min, *s.max));
        if (!s.name.empty()) names.add(s.name, s.where);
        r.finish();
        p.signals.push_back(std::move(s));
    }
}

}  // namespace fovea::runtime::detail
