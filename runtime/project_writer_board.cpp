// The writer's board sections: [[anchor]], [camera], [layout], [[group]], [[view]],
// [volume], [sdof] and [[brush]]; the keys and defaults are those of project_scene.cpp,
// project_groups.cpp, project_views.cpp, project_volume.cpp, project_sdof.cpp and
// project_brushes.cpp.

#include <cmath>
#include <functional>

#include <fmt/format.h>

#include "runtime/detail/project_writer_sections.h"

namespace fovea::runtime::detail {

namespace {

namespace display = models::display;

using SetKey = std::function<void(std::string_view, TomlValue)>;

TomlValue xyz(const glm::vec3& v) {
    return toml_array({toml_number(v.x), toml_number(v.y), toml_number(v.z)});
}

TomlValue intervals_value(const std::vector<display::Interval>& intervals) {
    std::vector<TomlValue> items;
    for (const auto& i : intervals) {
        TomlInline t;
        if (std::isfinite(i.below)) t.set("below", toml_number(i.below));
        if (!i.text.empty()) t.set("text", toml_string(i.text));
        for (const auto& name : display::kIconNames)
            if (name.icon == i.icon && i.icon != display::Icon::None)
                t.set("icon", toml_string(name.name));
        items.push_back(t.value());
    }
    return toml_array(items);
}

// The instrument keys of `o` that differ from `base` (the loader's defaults for a group,
// the group's own keys for a level).
void write_options(const TomlWriter& w, const display::Options& o, const display::Options& base,
                   const SetKey& set) {
    if (o.scale != base.scale) set("scale", toml_bool(o.scale));
    if (o.actual_value != base.actual_value) set("actual_value", toml_bool(o.actual_value));
    if (o.background != base.background && !o.background.empty())
        set("background", w.path(o.background));
    if (o.base != base.base)
        set("base", toml_string(o.base == display::NumberBase::Hexadecimal ? "hex"
                                : o.base == display::NumberBase::Binary    ? "bin"
                                                                           : "dec"));
    if (o.decimals != base.decimals) set("decimals", toml_integer(o.decimals));
    if (o.digits != base.digits) set("digits", toml_integer(o.digits));
    if (o.history_ns != base.history_ns) set("history", toml_duration(o.history_ns));
    if (o.history_marks != base.history_marks) set("history_marks", toml_integer(o.history_marks));
    if (o.intervals != base.intervals && !o.intervals.empty())
        set("intervals", intervals_value(o.intervals));
    if (o.led != base.led)
        set("led", toml_string(o.led == display::LedMode::Value ? "value" : "ok"));
    if (o.led_threshold != base.led_threshold) set("led_threshold", toml_number(o.led_threshold));
}

// A level by its name when it keeps the group's keys, else as an inline table of the
// keys it changes.
TomlValue level_value(const TomlWriter& w, const display::Level& level,
                      const display::Options& group) {
    const TomlValue name = toml_string(display::level_name(level));
    if (level.options == group) return name;
    TomlInline t;
    t.set("kind", name);
    write_options(w, level.options, group,
                  [&](std::string_view key, TomlValue value) { t.set(key, std::move(value)); });
    return t.value();
}

void write_group(TomlWriter& w, const display::GroupConfig& g) {
    w.array_table("group");
    w.set("name", toml_string(g.name));
    if (g.caption != g.name) w.set("caption", toml_string(g.caption));
    w.set("signals", toml_strings(g.signals));
    if (!g.anchor.empty()) w.set("anchor", toml_string(g.anchor));
    if (!g.labels.empty()) w.set("labels", toml_strings(g.labels));
    if (g.unit) w.set("unit", toml_string(*g.unit));
    if (g.min) w.set("min", toml_number(*g.min));
    if (g.max) w.set("max", toml_number(*g.max));
    const display::ValidRange all;
    w.set_number("valid_min", g.valid.min, all.min);
    w.set_number("valid_max", g.valid.max, all.max);
    if (!g.valid.message.empty()) w.set("valid_message", toml_string(g.valid.message));
    write_options(w, g.options, display::Options{},
                  [&](std::string_view key, TomlValue value) { w.set(key, std::move(value)); });
    std::vector<display::Level> levels;
    for (const auto& l : g.lod) levels.push_back(l.level);
    if (levels == display::default_levels(g.signals.size(), g.options)) return;
    std::vector<TomlValue> items;
    for (const auto& l : levels) items.push_back(level_value(w, l, g.options));
    w.set("levels", toml_array(items));
}

std::string colour_text(const std::array<double, 3>& c) {
    auto byte = [](double v) { return static_cast<int>(std::lround(v * 255.0)); };
    return fmt::format("#{:02x}{:02x}{:02x}", byte(c[0]), byte(c[1]), byte(c[2]));
}

void write_style(TomlWriter& w, std::string_view table,
                 const models::volume::VolumeStyleConfig& s) {
    w.table(table);
    w.set("mode", toml_string(s.mode));
    auto range = [](const std::array<double, 2>& r) {
        return toml_array({toml_number(r[0]), toml_number(r[1])});
    };
    if (s.colour) w.set("colour", toml_string(colour_text(*s.colour)));
    if (s.opacity) w.set("opacity", toml_number(*s.opacity));
    if (s.window) w.set("window", range(*s.window));
    if (s.alpha) w.set("alpha", toml_number(*s.alpha));
    if (s.iso) w.set("iso", toml_number(*s.iso));
    if (s.contour) w.set("contour", toml_string(*s.contour));
    if (s.gradient_window) w.set("gradient_window", range(*s.gradient_window));
    if (s.exponent) w.set("exponent", toml_integer(*s.exponent));
    if (s.level_lines) w.set("level_lines", toml_integer(*s.level_lines));
    if (s.shaded) w.set("shaded", toml_bool(*s.shaded));
}

void write_object(TomlWriter& w, const models::volume::VolumeObjectConfig& o) {
    w.array_table("volume.object");
    // A label value is written as the integer it was; a name as a string.
    const bool numeric = !o.object.empty() && o.object.size() < 19 &&
                         o.object.find_first_not_of("0123456789") == std::string::npos &&
                         (o.object == "0" || o.object.front() != '0');
    w.set("object", numeric ? toml_integer(std::stoll(o.object)) : toml_string(o.object));
    if (!o.signals.empty()) w.set("signals", toml_strings(o.signals));
    if (o.style) write_style(w, "volume.object.style", *o.style);
    if (o.focus) write_style(w, "volume.object.focus", *o.focus);
    if (o.context) write_style(w, "volume.object.context", *o.context);
}

}  // namespace

void write_scene(TomlWriter& w, const Project& p) {
    for (const auto& a : p.anchors) {
        w.array_table("anchor");
        w.set("name", toml_string(a.name));
        w.set("position", a.planar
                              ? toml_array({toml_number(a.position.x), toml_number(a.position.y)})
                              : xyz(a.position));
    }
    const models::scene::CameraSettings camera;
    if (p.camera != camera) {
        const auto& c = p.camera;
        w.table("camera");
        w.set_number("azimuth", c.azimuth_deg, camera.azimuth_deg);
        w.set_number("elevation", c.elevation_deg, camera.elevation_deg);
        w.set_number("fov", c.fov_y_deg, camera.fov_y_deg);
        if (c.projection != camera.projection)
            w.set("projection", toml_string(c.projection == models::scene::Projection::Orthographic
                                                ? "orthographic"
                                                : "perspective"));
        if (c.distance) w.set("distance", toml_number(*c.distance));
        if (c.target) w.set("target", xyz(*c.target));
    }
    const layouts::BoardConfig layout;
    if (p.layout != layout) {
        const auto& l = p.layout;
        w.table("layout");
        w.set_number("fill", l.lod.fill, layout.lod.fill);
        w.set_number("min_distance", l.spring.min_distance, layout.spring.min_distance);
        w.set_number("hysteresis", l.lod.hysteresis, layout.lod.hysteresis);
        w.set_bool("doi_caps_level", l.lod.cap_by_doi, layout.lod.cap_by_doi);
        w.set_bool("doi_orders_levels", l.lod.keep_doi_order, layout.lod.keep_doi_order);
    }
}

void write_groups(TomlWriter& w, const Project& p) {
    for (const auto& g : p.groups) write_group(w, g);
}

void write_views(TomlWriter& w, const Project& p) {
    const models::scene::CameraSettings camera;
    for (const auto& v : p.views) {
        w.array_table("view");
        w.set("name", toml_string(v.name));
        if (v.model) w.set("model", w.path(*v.model));
        if (v.backdrop) w.set("backdrop", w.path(*v.backdrop));
        if (v.camera) {
            const auto& c = *v.camera;
            TomlInline keys;
            if (c.azimuth_deg != camera.azimuth_deg)
                keys.set("azimuth", toml_number(c.azimuth_deg));
            if (c.elevation_deg != camera.elevation_deg)
                keys.set("elevation", toml_number(c.elevation_deg));
            if (c.fov_y_deg != camera.fov_y_deg) keys.set("fov", toml_number(c.fov_y_deg));
            if (c.projection != camera.projection)
                keys.set("projection", toml_string("orthographic"));
            if (c.distance) keys.set("distance", toml_number(*c.distance));
            if (c.target) keys.set("target", xyz(*c.target));
            w.set("camera", keys.value());
        }
        if (!v.groups.empty()) w.set("groups", toml_strings(v.groups));
    }
}

void write_volume(TomlWriter& w, const Project& p) {
    if (!p.volume) return;
    const models::volume::VolumeConfig& v = *p.volume;
    const models::volume::VolumeConfig defaults;
    w.table("volume");
    if (v.file) w.set("file", w.path(*v.file));
    w.set_integer("phantom", v.phantom, defaults.phantom);
    if (v.labels) w.set("labels", w.path(*v.labels));
    if (v.label_table) w.set("label_table", w.path(*v.label_table));
    if (!v.thresholds.empty()) {
        std::vector<TomlValue> thresholds;
        for (double t : v.thresholds) thresholds.push_back(toml_number(t));
        w.set("thresholds", toml_array(thresholds));
    }
    if (v.global != defaults.global) w.set("global", toml_string(v.global));
    if (v.gradients != defaults.gradients) w.set("gradients", toml_string(v.gradients));
    for (const auto& o : v.objects) write_object(w, o);
}

void write_sdof(TomlWriter& w, const Project& p) {
    const display::SdofSettings& s = p.sdof;
    const display::SdofSettings defaults;
    if (!s.present && s == defaults) return;
    w.table("sdof");
    w.set_bool("enabled", s.enabled, defaults.enabled);
    w.set_bool("board", s.board, defaults.board);
    w.set_number("threshold", s.blur.threshold, defaults.blur.threshold);
    w.set_number("step", s.blur.step, defaults.blur.step);
    w.set_number("max_blur", s.blur.max_blur, defaults.blur.max_blur);
    w.set_duration("transition", s.transition_ns, defaults.transition_ns);
    w.set_bool("auto_focus", s.auto_focus, defaults.auto_focus);
    w.set_duration("auto_focus_after", s.auto_focus_after_ns, defaults.auto_focus_after_ns);
    w.set_duration("window", s.window_ns, defaults.window_ns);
    w.set_integer("passes", s.passes, defaults.passes);
    w.set_number("reduce_above", s.reduce_above, defaults.reduce_above);
}

void write_brushes(TomlWriter& w, const Project& p) {
    for (const auto& b : p.brushes) {
        w.array_table("brush");
        w.set("name", toml_string(b.name));
        w.set("expr", toml_string(b.expr));
    }
}

}  // namespace fovea::runtime::detail
