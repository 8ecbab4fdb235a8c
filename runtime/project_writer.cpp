// write_project(): every section in the loader's order, each key only when it differs
// from what the loader assumes without it (runtime/project_*.cpp is the schema).

#include "runtime/project_writer.h"

#include "runtime/atomic_file.h"
#include "runtime/detail/project_writer_sections.h"

namespace fovea::runtime {

namespace detail {

namespace {

void write_project_table(TomlWriter& w, const Project& p) {
    const Project defaults;
    w.table("project");
    if (!p.name.empty()) w.set("name", toml_string(p.name));
    if (!p.description.empty()) w.set("description", toml_string(p.description));
    w.set_duration("history", p.history_ns, defaults.history_ns);
    w.set_number("stale_factor", p.stale_factor, defaults.stale_factor);
    if (p.model) w.set("model", w.path(*p.model));
    if (p.backdrop) w.set("backdrop", w.path(*p.backdrop));
    w.set_bool("editable", p.editable, defaults.editable);
    w.set_bool("allow_outside", p.allow_outside, defaults.allow_outside);
}

void write_buses(TomlWriter& w, const Project& p) {
    using Kind = adapters::can::BusConfig::Kind;
    const adapters::can::BusConfig defaults;
    for (const auto& bus : p.buses) {
        w.array_table("bus");
        w.set("name", toml_string(bus.name));
        std::vector<TomlValue> dbc;
        for (const auto& path : bus.dbc) dbc.push_back(w.path(path));
        if (bus.kind == Kind::Sim) {
            w.set("kind", toml_string("sim"));
            if (bus.seed != defaults.seed)
                w.set("seed", toml_integer(static_cast<std::int64_t>(bus.seed)));
            if (!dbc.empty()) w.set("dbc", dbc.front());
            w.set_number("speed", bus.speed, defaults.speed);
            continue;
        }
        w.set("kind", toml_string("socketcan"));
        w.set("interface", toml_string(bus.interface));
        if (!dbc.empty()) w.set("dbc", dbc.size() == 1 ? dbc.front() : toml_array(dbc));
        if (bus.fd) w.set("fd", toml_bool(true));
        if (bus.transmit) w.set("transmit", toml_bool(true));
        if (bus.j1939) w.set("j1939", toml_bool(true));
        if (!bus.record) w.set("record", toml_bool(false));
    }
}

void write_sparkplug_buses(TomlWriter& w, const Project& p) {
    const adapters::sparkplug::SparkplugBusConfig defaults;
    for (const auto& bus : p.sparkplug_buses) {
        w.array_table("bus");
        w.set("name", toml_string(bus.name));
        w.set("kind", toml_string("sparkplug"));
        w.set("broker", toml_string(bus.connection.broker));
        w.set("group", toml_string(bus.group));
        if (!bus.nodes.empty()) w.set("nodes", toml_strings(bus.nodes));
        if (!bus.connection.username.empty())
            w.set("username", toml_string(bus.connection.username));
        if (!bus.connection.password_file.empty())
            w.set("password_file", w.path(bus.connection.password_file));
        if (!bus.connection.ca_file.empty()) w.set("ca_file", w.path(bus.connection.ca_file));
        if (!bus.host_id.empty()) w.set("host_id", toml_string(bus.host_id));
        if (bus.time == adapters::sparkplug::SparkplugBusConfig::TimeBase::Data)
            w.set("time", toml_string("data"));
        w.set_duration("keepalive", bus.connection.keepalive_ns, defaults.connection.keepalive_ns);
        w.set_duration("discovery", bus.discovery_ns, defaults.discovery_ns);
    }
}

void write_record(TomlWriter& w, const Project& p) {
    const adapters::can::RecordSettings& r = p.record;
    const adapters::can::RecorderConfig defaults;
    if (r == adapters::can::RecordSettings{}) return;
    w.table("record");
    if (r.dir) w.set("dir", w.path(*r.dir));
    w.set_duration("flush", r.recorder.flush_ns, defaults.flush_ns);
    if (r.recorder.rotate_bytes != defaults.rotate_bytes)
        w.set("rotate_size", toml_integer(static_cast<std::int64_t>(r.recorder.rotate_bytes)));
    w.set_duration("rotate_every", r.recorder.rotate_ns, defaults.rotate_ns);
    if (r.recorder.sync) w.set("sync", toml_bool(true));
}

void write_signals(TomlWriter& w, const Project& p) {
    for (const auto& s : p.signals) {
        w.array_table("signal");
        w.set("name", toml_string(s.name));
        if (s.unit) w.set("unit", toml_string(*s.unit));
        if (s.min) w.set("min", toml_number(*s.min));
        if (s.max) w.set("max", toml_number(*s.max));
        if (s.period_ns) w.set("period", toml_duration(*s.period_ns));
        if (s.description) w.set("description", toml_string(*s.description));
    }
}

void write_doi(TomlWriter& w, const Project& p) {
    const doi::DoiSettings& d = p.doi;
    const doi::DoiSettings defaults;
    if (d == defaults) return;
    w.table("doi");
    w.set_number("unacknowledged", d.unacknowledged, defaults.unacknowledged);
    w.set_number("returned_unacknowledged", d.returned_unacknowledged,
                 defaults.returned_unacknowledged);
    w.set_number("acknowledged", d.acknowledged, defaults.acknowledged);
    w.set_duration("fade", d.fade_ns, defaults.fade_ns);
    w.set_number("lens_radius", d.lens_radius_px, defaults.lens_radius_px);
    w.set_number("lens_inner", d.lens_inner_px, defaults.lens_inner_px);
    if (d.region != defaults.region)
        w.set("focus_region", toml_string(d.region == doi::DoiSettings::Region::Centre   ? "centre"
                                          : d.region == doi::DoiSettings::Region::Golden ? "golden"
                                                                                         : "none"));
    w.set_number("region_radius", d.region_radius_px, defaults.region_radius_px);
    w.set_number("region_weight", d.region_weight, defaults.region_weight);
    w.set_number("out_of_valid_range", d.out_of_valid_range, defaults.out_of_valid_range);
    w.set_number("flood_attenuation", d.flood_attenuation, defaults.flood_attenuation);
    w.set_duration("rise", d.rise_ns, defaults.rise_ns);
    w.set_duration("fall", d.fall_ns, defaults.fall_ns);
    w.set_number("max_rate", d.max_rate, defaults.max_rate);
}

}  // namespace

}  // namespace detail

std::string write_project(const Project& project, const std::filesystem::path& dir,
                          const ProjectComments* comments) {
    detail::TomlWriter w(dir, comments);
    w.allow_outside(project.allow_outside);
    detail::write_project_table(w, project);
    detail::write_buses(w, project);
    detail::write_sparkplug_buses(w, project);
    detail::write_record(w, project);
    detail::write_devices(w, project);
    detail::write_signals(w, project);
    detail::write_alarms(w, project);
    detail::write_doi(w, project);
    detail::write_scene(w, project);
    detail::write_groups(w, project);
    detail::write_views(w, project);
    detail::write_volume(w, project);
    detail::write_sdof(w, project);
    detail::write_brushes(w, project);
    return w.text();
}

std::string write_board(const Project& project, const ProjectComments* comments) {
    // Only the board's tables: the scene's [camera] and [layout] stay as the file has them.
    Project board;
    board.anchors = project.anchors;
    board.groups = project.groups;
    detail::TomlWriter w(".", comments);  // anchors and groups name no file
    detail::write_scene(w, board);
    detail::write_groups(w, board);
    return w.text();
}

models::Expected<std::monostate, models::Diagnostic> save_project(const Project& project,
                                                                  const std::filesystem::path& file,
                                                                  const ProjectComments* comments) {
    const std::filesystem::path dir =
        file.has_parent_path() ? file.parent_path() : std::filesystem::path(".");
    auto written = write_file_atomically(file, write_project(project, dir, comments));
    if (!written) {
        models::Diagnostic error = std::move(written).error();
        error.message = "cannot save the project: " + error.message;
        return models::unexpected(std::move(error));
    }
    return std::monostate{};
}

}  // namespace fovea::runtime
