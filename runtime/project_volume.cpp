// [volume] and [[volume.object]]: the segmented volume of the two-level volume
// rendering panel, its objects' styles, and the signals that put an object in focus.

#include <algorithm>

#include <fmt/format.h>

#include "runtime/detail/project_sections.h"

namespace fovea::runtime::detail {

namespace {

std::optional<std::array<double, 3>> parse_colour(const std::string& s) {
    if (s.size() != 7 || s[0] != '#') return std::nullopt;
    std::array<double, 3> c{};
    for (int i = 0; i < 3; ++i) {
        int v = 0;
        for (int k = 0; k < 2; ++k) {
            const char ch = static_cast<char>(std::tolower(
                static_cast<unsigned char>(s[static_cast<std::size_t>(1 + 2 * i + k)])));
            const int d = ch >= '0' && ch <= '9'   ? ch - '0'
                          : ch >= 'a' && ch <= 'f' ? ch - 'a' + 10
                                                   : -1;
            if (d < 0) return std::nullopt;
            v = v * 16 + d;
        }
        c[static_cast<std::size_t>(i)] = v / 255.0;
    }
    return c;
}

std::optional<std::array<double, 2>> read_range(TomlReader& r, const toml::table& t,
                                                const char* key) {
    auto v = r.numbers(key, 2);
    if (!v) return std::nullopt;
    if ((*v)[0] < 0 || (*v)[1] > 1 || (*v)[0] >= (*v)[1]) {
        r.error(*t.get(key), fmt::format("'{}' in {} must be [low, high] with 0 <= low < high <= 1",
                                         key, r.what()));
        return std::nullopt;
    }
    return std::array<double, 2>{(*v)[0], (*v)[1]};
}

std::optional<VolumeStyleConfig> read_style(TomlReader& parent, const char* key,
                                            const LoadContext& ctx) {
    const toml::table* t = parent.table(key);
    if (!t) return std::nullopt;
    TomlReader r(*t, fmt::format("'{}' of {}", key, parent.what()), ctx.file, ctx.diagnostics);
    VolumeStyleConfig s;
    s.where = r.where();
    s.mode = r.choice("mode", {"dvr", "mip", "lmip", "surface", "xray", "contour", "hide"}, true)
                 .value_or("dvr");
    if (auto c = r.string("colour")) {
        s.colour = parse_colour(*c);
        if (!s.colour)
            r.error(*t->get("colour"),
                    fmt::format("'colour' in {} must be written \"#rrggbb\"", r.what()));
    }
    auto fraction = [&](const char* k) -> std::optional<double> {
        auto v = r.number(k);
        if (v && (*v < 0 || *v > 1)) {
            r.error(*t->get(k), fmt::format("'{}' in {} must be from 0 to 1", k, r.what()));
            return std::nullopt;
        }
        return v;
    };
    s.opacity = fraction("opacity");
    s.alpha = fraction("alpha");
    s.iso = fraction("iso");
    s.window = read_range(r, *t, "window");
    s.gradient_window = read_range(r, *t, "gradient_window");
    s.contour = r.choice("contour", {"mip", "lmip", "depth", "blend"});
    if (auto e = r.integer("exponent")) {
        if (*e < 1 || *e > 64)
            r.error(*t->get("exponent"), fmt::format("'exponent' in {} must be 1 to 64", r.what()));
        else
            s.exponent = static_cast<int>(*e);
    }
    if (auto l = r.integer("level_lines")) {
        if (*l < 0 || *l > 1000)
            r.error(*t->get("level_lines"),
                    fmt::format("'level_lines' in {} must be 0 to 1000", r.what()));
        else
            s.level_lines = static_cast<int>(*l);
    }
    s.shaded = r.boolean("shaded");
    r.finish();
    return s;
}

void read_object(const toml::table& t, VolumeConfig& v, const LoadContext& ctx) {
    TomlReader r(t, "[[volume.object]]", ctx.file, ctx.diagnostics);
    VolumeObjectConfig o;
    o.where = r.where();
    const toml::node* id = t.get("object");
    if (!id) {
        r.error_here("[[volume.object]] needs 'object' (a label value or a label name)");
    } else if (const auto* i = id->as_integer()) {
        o.object = std::to_string(i->get());
        (void)r.integer("object");
    } else {
        o.object = r.string("object").value_or("");
    }
    r.rename(fmt::format("[[volume.object]] '{}'", o.object));
    o.signals = r.one_or_more_strings("signals").value_or(std::vector<std::string>{});
    o.style = read_style(r, "style", ctx);
    o.focus = read_style(r, "focus", ctx);
    o.context = read_style(r, "context", ctx);
    if (!o.signals.empty() && (!o.focus || !o.context))
        r.error_here(fmt::format(
            "{} is linked to signals, so it needs both 'focus' and 'context' styles", r.what()));
    if (o.signals.empty() && (o.focus || o.context))
        r.error_here(fmt::format(
            "{} has focus/context styles but no 'signals' whose DOI would choose between them",
            r.what()));
    if (o.style && o.focus)
        r.error_here(
            fmt::format("{}: give either 'style' or 'focus' and 'context', not both", r.what()));
    r.finish();
    v.objects.push_back(std::move(o));
}

}  // namespace

void read_volume(TomlReader& top, Project& p, const LoadContext& ctx) {
    const toml::table* t = top.table("volume");
    if (!t) return;
    TomlReader r(*t, "[volume]", ctx.file, ctx.diagnostics);
    VolumeConfig v;
    v.where = r.where();
    auto existing = [&](const char* key) -> std::optional<std::filesystem::path> {
        auto s = r.string(key);
        if (!s) return std::nullopt;
        auto path = ctx.resolve(*t->get(key), key, *s);
        if (const std::string why = path ? file_problem(*path) : ""; !why.empty())
            r.error(*t->get(key),
                    fmt::format("'{}' in [volume]: '{}' {}", key, path->string(), why));
        return path;
    };
    v.file = existing("file");
    if (auto n = r.integer("phantom")) {
        if (*n < 16 || *n > 512)
            r.error(*t->get("phantom"), "'phantom' in [volume] must be a size from 16 to 512");
        else
            v.phantom = static_cast<int>(*n);
    }
    if (v.file.has_value() == (v.phantom > 0))
        r.error_here(
            "[volume] needs either 'file' (a volume) or 'phantom' (the engine phantom's size), not "
            "both");
    v.labels = existing("labels");
    v.label_table = existing("label_table");
    if (const toml::node* th = t->get("thresholds")) {
        const auto* array = th->as_array();
        if (auto xs = r.numbers("thresholds", array ? array->size() : 1)) {
            if (!std::is_sorted(xs->begin(), xs->end(), std::less_equal<>{}) && xs->size() > 1)
                r.error(*th, "'thresholds' in [volume] must be ascending");
            else
                v.thresholds = *xs;
        }
    }
    v.global = r.choice("global", {"dvr", "mip"}).value_or("dvr");
    v.gradients = r.choice("gradients", {"regression", "central"}).value_or("regression");
    for (const toml::table* o : r.tables("object")) read_object(*o, v, ctx);
    r.finish();
    p.volume = std::move(v);
}

}  // namespace fovea::runtime::detail
