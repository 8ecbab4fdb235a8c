#include "runtime/authoring/dbc_project.h"

#include <algorithm>
#include <cctype>
#include <set>

#include <fmt/format.h>

#include "adapters/can/decoder.h"
#include "models/scene/obj_loader.h"
#include "runtime/authoring/board_placement.h"
#include "runtime/authoring/detail/dbc_notes.h"
#include "runtime/authoring/detail/message_groups.h"
#include "runtime/authoring/log_survey.h"
#include "runtime/session.h"

namespace fovea::runtime::authoring {

namespace can = adapters::can;
namespace fs = std::filesystem;
using models::Diagnostics;

namespace {

using detail::MessagePlan;
using detail::Observation;

models::Expected<std::vector<can::Database>, Diagnostics> load_databases(
    const std::vector<fs::path>& paths, Diagnostics& warnings) {
    Diagnostics errors;
    std::vector<can::Database> out;
    if (paths.empty()) errors.error("", 0, 0, "no DBC given (--dbc FILE)");
    for (const auto& path : paths) {
        Diagnostics found;
        auto db = can::load_dbc(path, found);
        if (!db || found.has_errors()) {
            errors.append(found);
            if (db)
                errors.error(path.string(), 0, 0,
                             fmt::format("is not a DBC Fovea can use: {} errors (above)",
                                         found.error_count()));
            continue;
        }
        if (db->messages.empty()) {
            errors.error(path.string(), 0, 0, "defines no message (BO_): is it a DBC file?");
            continue;
        }
        warnings.append(found);
        out.push_back(std::move(*db));
    }
    if (errors.has_errors()) return models::unexpected(std::move(errors));
    return out;
}

bool valid_name(const std::string& name) {
    return !name.empty() && std::all_of(name.begin(), name.end(), [](unsigned char c) {
        return std::isalnum(c) || c == '_' || c == '.' || c == '-';
    });
}

// The interface asked for; else the one the logs name for most matching frames (so the
// project replays them); else can0.
std::string choose_interface(const DbcProjectRequest& request, const LogSurvey* survey,
                             bool& from_logs) {
    from_logs = false;
    if (!request.interface.empty()) return request.interface;
    if (survey) {
        const auto best =
            std::max_element(survey->matched_on.begin(), survey->matched_on.end(),
                             [](const auto& a, const auto& b) { return a.second < b.second; });
        if (best != survey->matched_on.end() && valid_name(best->first)) {
            from_logs = true;
            return best->first;
        }
    }
    return "can0";
}

Project skeleton(const DbcProjectRequest& request, const std::vector<can::Database>& databases,
                 const std::string& interface) {
    Project p;
    p.file = request.file;
    p.dir = request.file.has_parent_path() ? request.file.parent_path() : fs::path(".");
    p.name = request.file.stem().string();
    adapters::can::BusConfig bus;
    bus.kind = adapters::can::BusConfig::Kind::SocketCan;
    bus.name = interface;
    bus.interface = interface;
    for (const auto& path : request.dbc) bus.dbc.push_back(fs::absolute(path).lexically_normal());
    bus.fd = request.fd;
    for (const auto& db : databases)
        for (const auto& m : db.messages) bus.fd = bus.fd || m.fd;
    bus.j1939 = request.j1939;
    p.buses.push_back(std::move(bus));
    return p;
}

// 5 ms and more to the millisecond, shorter ones to 100 us: what a person would write.
std::int64_t round_period(std::int64_t ns) {
    const std::int64_t unit = ns >= 5'000'000 ? 1'000'000 : 100'000;
    return std::max(unit, (ns + unit / 2) / unit * unit);
}

// [[signal]] tables for what the logs know and the DBC does not; [[alarm]] stale for
// each group whose period is known.
void refine_from_logs(GeneratedProject& out, const std::vector<MessagePlan>& plans,
                      const can::Decoder& decoder, const std::vector<std::string>& names,
                      const LogSurvey& survey, const std::string& logs) {
    Project& p = out.project;
    for (std::size_t g = 0; g < plans.size(); ++g) {
        const MessagePlan& plan = plans[g];
        const auto& m = decoder.message(plan.message);
        const std::int64_t observed = survey.messages[plan.message].period_ns;
        const std::int64_t period =
            observed > 0 && m.cycle_time_ns <= 0 ? round_period(observed) : 0;
        for (std::uint32_t s : plan.shown) {
            const auto& def = *decoder.signal(s).def;
            models::SignalConfig config;
            config.name = names[s];
            Observation seen{survey.signals[s].min, survey.signals[s].max, 0};
            if (!(def.max > def.min)) {
                const auto [lo, hi] = detail::observed_range(seen.min, seen.max);
                config.min = lo, config.max = hi;
            }
            if (period > 0) config.period_ns = seen.period_ns = period;
            if (!config.min && !config.period_ns) continue;
            out.comments.set("signal", p.signals.size(),
                             detail::signal_note(def, seen, config.min.has_value(), logs));
            p.signals.push_back(std::move(config));
        }
        const std::int64_t known = m.cycle_time_ns > 0 ? m.cycle_time_ns : period;
        if (known <= 0) continue;
        const auto& group = p.groups[g];
        alarms::AlarmConfig stale;
        stale.name = group.name + "_stale";
        stale.kind = alarms::AlarmKind::Stale;
        stale.signals = {group.signals.front()};
        stale.priority = models::AlarmPriority::Low;
        stale.message = detail::stale_message(m.name, known, p.stale_factor);
        if (p.alarms.empty()) out.comments.set("alarm", 0, detail::alarms_note(p.stale_factor));
        p.alarms.push_back(std::move(stale));
    }
}

Canvas canvas_of(const DbcProjectRequest& request, Project& p, Diagnostics& errors) {
    Canvas canvas;
    if (request.model) {
        p.model = fs::absolute(*request.model).lexically_normal();
        auto obj = models::scene::load_obj(*request.model);
        if (!obj) {
            errors.append(obj.error());
            return canvas;
        }
        canvas.kind = Canvas::Kind::Model;
        canvas.model_bounds = obj->mesh.bounds();
    } else if (request.backdrop) {
        p.backdrop = fs::absolute(*request.backdrop).lexically_normal();
        canvas.kind = Canvas::Kind::Backdrop;
        canvas.backdrop_size = request.backdrop_size;
    }
    return canvas;
}

}  // namespace

models::Expected<GeneratedProject, Diagnostics> project_from_dbc(const DbcProjectRequest& request) {
    GeneratedProject out;
    auto databases = load_databases(request.dbc, out.warnings);
    if (!databases) return models::unexpected(std::move(databases).error());
    for (const auto& db : *databases) out.messages += db.messages.size();
    can::Decoder decoder(*databases, can::DecoderOptions{.j1939 = request.j1939});
    std::optional<LogSurvey> survey;
    if (!request.logs.empty()) {
        auto read = survey_logs(decoder, request.logs, out.warnings);
        if (!read) return models::unexpected(std::move(read).error());
        survey = std::move(*read);
        out.log_frames = survey->frames;
        out.log_matched = survey->matched;
        if (survey->matched == 0) {
            // What the readers located (malformed records, damaged blocks) says why, when
            // damage cost every frame: printed before the summary, not dropped with it.
            Diagnostics why = std::move(out.warnings);
            why.append(detail::no_match(request, *survey, *databases));
            return models::unexpected(std::move(why));
        }
    }
    bool interface_from_logs = false;
    const std::string interface =
        choose_interface(request, survey ? &*survey : nullptr, interface_from_logs);
    out.project = skeleton(request, *databases, interface);
    auto bus_session = Session::create(out.project, SessionOptions{.sources_from_logs = true});
    if (!bus_session) return models::unexpected(std::move(bus_session).error());
    const auto names = detail::registry_names(decoder, interface, (*bus_session)->registry());

    const auto plans = detail::plan_messages(decoder, survey ? &*survey : nullptr, out.bookkeeping);
    if (plans.empty()) return models::unexpected(detail::nothing_to_show(request, out));
    std::set<std::string> taken;
    for (const MessagePlan& plan : plans) {
        out.project.groups.push_back(detail::make_group(plan, decoder, names, taken));
        out.shown += plan.shown.size();
    }
    Diagnostics errors;
    const Canvas canvas = canvas_of(request, out.project, errors);
    if (errors.has_errors()) return models::unexpected(std::move(errors));
    anchor_groups(out.project, detail::block_sizes(plans), canvas);
    if (survey)
        refine_from_logs(out, plans, decoder, names, *survey, detail::log_names(request.logs));
    detail::annotate(out, plans, decoder, survey ? &*survey : nullptr, canvas.kind,
                     interface_from_logs, request);
    // What the window or `fovea check` would refuse is refused here, before anything is
    // written.
    auto whole = Session::create(out.project, SessionOptions{.sources_from_logs = true});
    if (!whole) return models::unexpected(std::move(whole).error());
    return out;
}

std::string describe(const GeneratedProject& generated) {
    const Project& p = generated.project;
    std::string text = fmt::format(
        "{} groups ({} signals on instruments, {} counters and checksums left off) from {} "
        "messages",
        p.groups.size(), generated.shown, generated.bookkeeping, generated.messages);
    if (generated.log_frames > 0)
        text += fmt::format(
            "; the logs: {} frames, {} of these messages; {} stale alarms, {} "
            "signals refined",
            generated.log_frames, generated.log_matched, p.alarms.size(), p.signals.size());
    return text;
}

}  // namespace fovea::runtime::authoring
