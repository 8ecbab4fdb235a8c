// [[group]]: instrument groups with their level-of-detail trees. Read after
// [[anchor]], so anchor names can be checked here. Reference: docs/project-file.md.
//
// Instrument options may be written on the group (defaults for every level) and on a
// level written as an inline table in `levels` (overrides for that level only):
//   levels = ["led", { kind = "numeric", base = "hex" }, "multibar", "bars"]

#include <cmath>
#include <set>

#include <fmt/format.h>

#include "runtime/detail/project_sections.h"

namespace fovea::runtime::detail {

namespace {

namespace in = models::display;

std::string level_names_list() {
    std::vector<std::string_view> names;
    for (const auto& l : in::kLevelNames) names.push_back(l.name);
    return fmt::format("{}", fmt::join(names, ", "));
}

std::string icon_names_list() {
    std::vector<std::string_view> names;
    for (const auto& i : in::kIconNames) names.push_back(i.name);
    return fmt::format("{}", fmt::join(names, ", "));
}

// intervals = [{ below = 60, text = "cold", icon = "traffic-green" }, ..., { text = "hot" }]
std::optional<std::vector<in::Interval>> read_intervals(TomlReader& r, const LoadContext& ctx) {
    const toml::node* node = r.node("intervals");
    if (!node) return std::nullopt;
    const auto* array = node->as_array();
    if (!array || array->empty()) {
        r.error(*node, fmt::format("'intervals' in {} must be a non-empty array of tables like "
                                   "{{ below = 10, text = \"low\", icon = \"traffic-green\" }}",
                                   r.what()));
        return std::nullopt;
    }
    std::vector<in::Interval> out;
    for (std::size_t i = 0; i < array->size(); ++i) {
        const toml::node& item = *array->get(i);
        const auto* table = item.as_table();
        if (!table) {
            r.error(item, fmt::format("'intervals' in {} must hold only tables", r.what()));
            return std::nullopt;
        }
        TomlReader ir(*table, fmt::format("interval {} of {}", i + 1, r.what()), ctx.file,
                      ctx.diagnostics);
        in::Interval interval;
        if (auto below = ir.number("below")) {
            interval.below = *below;
        } else if (i + 1 < array->size()) {
            ir.error_here(fmt::format("{} needs 'below' (only the last interval may leave it out)",
                                      ir.what()));
        }
        // (An earlier interval without 'below' has had its error already.)
        if (!out.empty() && std::isfinite(out.back().below) && !(interval.below > out.back().below))
            ir.error_here(
                fmt::format("{}: 'below' must be greater than the previous interval's ({})",
                            ir.what(), out.back().below));
        interval.text = ir.string("text").value_or("");
        if (auto icon = ir.string("icon")) {
            if (auto parsed = in::icon_from_name(*icon))
                interval.icon = *parsed;
            else
                ir.error(*table->get("icon"), fmt::format("{}: unknown icon \"{}\" (known: {})",
                                                          ir.what(), *icon, icon_names_list()));
        }
        ir.finish();
        out.push_back(std::move(interval));
    }
    return out;
}

// The option keys shared by [[group]] and its level tables; absent keys keep `o`.
void read_options(TomlReader& r, const toml::table& t, in::Options& o, const LoadContext& ctx) {
    if (auto v = r.boolean("scale")) o.scale = *v;
    if (auto v = r.boolean("actual_value")) o.actual_value = *v;
    if (auto v = r.string("background")) {
        if (const auto path = ctx.resolve(*t.get("background"), "background", *v)) {
            if (const std::string why = file_problem(*path); !why.empty())
                r.error(*t.get("background"),
                        fmt::format("{}: background image '{}' {}", r.what(), path->string(), why));
            o.background = path->string();
        }
    }
    if (auto v = r.choice("base", {"dec", "hex", "bin"}))
        o.base = *v == "hex"   ? in::NumberBase::Hexadecimal
                 : *v == "bin" ? in::NumberBase::Binary
                               : in::NumberBase::Decimal;
    if (auto v = r.integer("decimals")) {
        if (*v < 0 || *v > 9)
            r.error(*t.get("decimals"), fmt::format("'decimals' in {} must be 0 to 9", r.what()));
        else
            o.decimals = static_cast<int>(*v);
    }
    if (auto v = r.integer("digits")) {
        if (*v < 0 || *v > 64)
            r.error(*t.get("digits"), fmt::format("'digits' in {} must be 0 to 64", r.what()));
        else
            o.digits = static_cast<int>(*v);
    }
    if (auto v = r.duration("history")) o.history_ns = *v;
    if (auto v = r.integer("history_marks")) {
        if (*v < 2 || *v > 64)
            r.error(*t.get("history_marks"),
                    fmt::format("'history_marks' in {} must be 2 to 64", r.what()));
        else
            o.history_marks = static_cast<int>(*v);
    }
    if (auto v = read_intervals(r, ctx)) o.intervals = std::move(*v);
    if (auto v = r.choice("led", {"ok", "value"}))
        o.led = *v == "value" ? in::LedMode::Value : in::LedMode::Ok;
    if (auto v = r.number("led_threshold")) o.led_threshold = *v;
}

std::optional<in::Level> read_level(TomlReader& group, const toml::node& item, std::size_t index,
                                    const in::Options& defaults, const LoadContext& ctx) {
    auto named = [&](const std::string& name, const toml::node& at) -> std::optional<in::Level> {
        const auto l = in::level_from_name(name);
        if (!l) {
            group.error(at, fmt::format("level {} of {}: unknown kind \"{}\" (known: {})",
                                        index + 1, group.what(), name, level_names_list()));
            return std::nullopt;
        }
        return in::Level{l->kind, l->per_source, defaults};
    };
    if (const auto* s = item.as_string()) return named(s->get(), item);
    const auto* table = item.as_table();
    if (!table) {
        group.error(item, fmt::format("'levels' in {} must hold kind names or tables like "
                                      "{{ kind = \"numeric\", base = \"hex\" }}",
                                      group.what()));
        return std::nullopt;
    }
    TomlReader r(*table, fmt::format("level {} of {}", index + 1, group.what()), ctx.file,
                 ctx.diagnostics);
    std::optional<in::Level> level;
    if (auto kind = r.string("kind", true)) level = named(*kind, *table->get("kind"));
    in::Options options = defaults;
    read_options(r, *table, options, ctx);
    r.finish();
    if (level) level->options = std::move(options);
    return level;
}

void check_level(TomlReader& r, const toml::node& at, const in::Level& l, std::size_t index) {
    const bool intervals_needed = l.kind == in::Kind::Icon || l.kind == in::Kind::Text;
    if (intervals_needed && l.options.intervals.empty())
        r.error(at, fmt::format("level {} of {} ({}) needs 'intervals', on the level or the group",
                                index + 1, r.what(), in::level_name(l)));
    if (l.kind == in::Kind::Trace && l.options.history_ns <= 0)
        r.error(at, fmt::format("level {} of {} (trace) needs a 'history' longer than 0", index + 1,
                                r.what()));
}

}  // namespace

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
        if (t->get("signals") && g.signals.empty())
            r.error(*t->get("signals"), "'signals' must not be empty");
        g.anchor = r.string("anchor").value_or("");
        if (!g.anchor.empty() && !anchors.contains(g.anchor))
            r.error(*t->get("anchor"),
                    fmt::format("{} is anchored to '{}', which no [[anchor]] defines", r.what(),
                                g.anchor));
        g.labels = r.strings("labels").value_or(std::vector<std::string>{});
        if (t->get("labels") && g.labels.size() != g.signals.size())
            r.error(*t->get("labels"), fmt::format("{} has {} signals but {} labels", r.what(),
                                                   g.signals.size(), g.labels.size()));
        g.unit = r.string("unit");
        g.min = r.number("min");
        g.max = r.number("max");
        if (g.min && g.max && !(*g.min < *g.max))
            r.error(*t->get("max"), fmt::format("{}: 'max' ({}) must be greater than 'min' ({})",
                                                r.what(), *g.max, *g.min));
        if (auto v = r.number("valid_min")) g.valid.min = *v;
        if (auto v = r.number("valid_max")) g.valid.max = *v;
        if (g.valid.min > g.valid.max)
            r.error(*t->get("valid_max"),
                    fmt::format("{}: 'valid_max' must not be below 'valid_min'", r.what()));
        g.valid.message = r.string("valid_message").value_or("");
        in::Options& defaults = g.options;
        read_options(r, *t, defaults, ctx);
        // levels: names or inline tables, coarse to fine; absent: the default tree.
        const toml::node* levels = r.node("levels");
        if (!levels) {
            for (auto& l : in::default_levels(g.signals.size(), defaults))
                g.lod.push_back({g.where, std::move(l)});
        } else if (const auto* array = levels->as_array(); !array || array->empty()) {
            r.error(*levels, fmt::format("'levels' in {} must be a non-empty array", r.what()));
        } else {
            for (std::size_t i = 0; i < array->size(); ++i) {
                const toml::node& item = *array->get(i);
                if (auto l = read_level(r, item, i, defaults, ctx)) {
                    check_level(r, item, *l, i);
                    g.lod.push_back({location_of(item.source(), ctx.file), std::move(*l)});
                }
            }
        }
        for (const auto& l : g.lod) g.levels.emplace_back(in::level_name(l.level));
        if (!g.name.empty()) names.add(g.name, g.where);
        r.finish();
        p.groups.push_back(std::move(g));
    }
}

}  // namespace fovea::runtime::detail
