#include "runtime/app/replay_setup.h"

#include <algorithm>
#include <optional>

#include <fmt/format.h>

#include "adapters/can/log_source.h"
#include "adapters/replay/sample_log_source.h"
#include "adapters/sim/demo_can.h"

namespace fovea::runtime::app {

namespace {

// The project's buses as the log reader sees them: a simulated bus decodes every
// interface of the log with its DBC (the bundled demo DBC by default); a SocketCAN bus
// decodes the frames of its interface with its DBCs. Signals are the ones the session
// registered for the bus, found by name.
std::optional<adapters::can::LogSourceConfig> can_replay(const runtime::Project& project,
                                                         const models::SignalRegistry& registry,
                                                         const ReplayLogs& logs,
                                                         models::Diagnostics& diagnostics) {
    namespace can = adapters::can;
    can::LogSourceConfig config;
    config.logs = logs.can_logs;
    for (const auto& m : logs.bus_map)
        if (std::none_of(project.buses.begin(), project.buses.end(),
                         [&](const auto& bus) { return bus.name == m.project_bus; })) {
            std::string names;
            for (const auto& bus : project.buses) names += (names.empty() ? "" : ", ") + bus.name;
            diagnostics.error("", 0, 0,
                              "--bus " + m.log_bus + "=" + m.project_bus +
                                  ": the project has no bus '" + m.project_bus +
                                  "' (its buses: " + (names.empty() ? "none" : names) + ")");
            return std::nullopt;
        }
    for (const auto& bus : project.buses) {
        can::LogBus log_bus;
        log_bus.options.j1939 = bus.j1939;
        if (bus.kind == adapters::can::BusConfig::Kind::Sim) {
            log_bus.interface = "*";
            auto db = adapters::sim::load_sim_dbc(
                bus.dbc.empty() ? std::filesystem::path{} : bus.dbc.front(), diagnostics);
            if (!db) return std::nullopt;
            log_bus.databases.push_back(std::move(*db));
        } else {
            log_bus.interface = bus.interface;
            for (const auto& path : bus.dbc) {
                auto db = can::load_dbc(path, diagnostics);
                if (!db) return std::nullopt;
                log_bus.databases.push_back(std::move(*db));
            }
        }
        const can::Decoder decoder(log_bus.databases, log_bus.options);
        for (std::uint32_t i = 0; i < decoder.signal_count(); ++i) {
            const auto& sig = *decoder.signal(i).def;
            const auto& msg = *decoder.signal(i).message;
            // The names register_bus_signals() gives, most specific first.
            std::optional<models::SignalId> id;
            for (const std::string& name :
                 {bus.name + "." + msg.name + "." + sig.name, msg.name + "." + sig.name, sig.name})
                if (!id)
                    if (auto found = registry.find(name);
                        found && registry.info(*found).source == bus.name)
                        id = found;
            log_bus.ids.push_back(id.value_or(models::kInvalidSignal));
        }
        // Mapped from the logs' buses: those instead of the bus's own interface(s).
        std::vector<std::string> mapped;
        for (const auto& m : logs.bus_map)
            if (m.project_bus == bus.name) mapped.push_back(m.log_bus);
        for (const std::string& log_name : mapped) {
            config.buses.push_back(log_bus);
            config.buses.back().interface = log_name;
        }
        if (mapped.empty()) config.buses.push_back(std::move(log_bus));
    }
    return config;
}

}  // namespace

models::Expected<ReplayLogs, models::Diagnostic> sort_logs(
    const std::vector<std::filesystem::path>& logs, const std::vector<std::string>& buses) {
    ReplayLogs sorted;
    for (const std::string& spec : buses) {
        const auto equals = spec.find('=');
        if (equals == std::string::npos || equals == 0 || equals + 1 == spec.size())
            return models::unexpected(models::Diagnostic{
                .message = "--bus " + spec + ": give LOGBUS=PROJECTBUS (e.g. --bus 1=powertrain)"});
        sorted.bus_map.push_back({spec.substr(0, equals), spec.substr(equals + 1)});
    }
    for (const auto& l : logs)
        (l.extension() == ".csv" ? sorted.sample_logs : sorted.can_logs).push_back(l);
    if (!sorted.sample_logs.empty() && !sorted.can_logs.empty())
        return models::unexpected(models::Diagnostic{
            .message = "give either CAN logs or sample logs (.csv), not both: their times would "
                       "not agree"});
    return sorted;
}

models::Expected<Replay, models::Diagnostics> make_replay(
    const runtime::Project& project, const ReplayLogs& logs,
    std::shared_ptr<adapters::replay::ReplayPacer> pacer) {
    runtime::SessionOptions options;
    options.sources_from_logs = true;
    auto created = runtime::Session::create(project, options);
    if (!created) return models::unexpected(std::move(created.error()));
    return make_replay(std::move(*created), logs, std::move(pacer));
}

models::Expected<Replay, models::Diagnostics> make_replay(
    std::unique_ptr<runtime::Session> session_from_logs, const ReplayLogs& logs,
    std::shared_ptr<adapters::replay::ReplayPacer> pacer) {
    Replay replay;
    replay.session = std::move(session_from_logs);
    runtime::Session& session = *replay.session;
    const runtime::Project& project = session.project();
    if (!logs.sample_logs.empty()) {
        if (logs.resume) {
            models::Diagnostics problems;
            problems.error("", 0, 0, "a replay of sample logs cannot resume at a checkpoint");
            return models::unexpected(std::move(problems));
        }
        auto source = std::make_unique<adapters::replay::SampleLogSource>(
            adapters::replay::SampleLogConfig{"replay", logs.sample_logs, 0.0, pacer},
            session.registry());
        replay.samples = source.get();
        replay.warnings = source->diagnostics();
        session.add_source(std::move(source));
        return replay;
    }
    models::Diagnostics problems;
    auto config = can_replay(project, session.registry(), logs, problems);
    if (!config || problems.has_errors()) return models::unexpected(std::move(problems));
    config->pacer = std::move(pacer);
    config->resume = logs.resume;
    auto source = std::make_unique<adapters::can::LogSource>(std::move(*config));
    replay.can = source.get();
    replay.warnings = std::move(problems);
    session.add_source(std::move(source));
    return replay;
}

report::SourceCounts replay_counts(const Replay& replay, const ReplayLogs& logs) {
    report::SourceCounts c;
    for (const auto* list : {&logs.can_logs, &logs.sample_logs})
        for (const auto& l : *list) c.logs.push_back(l.string());
    c.out_of_order = replay.session->engine().stats().out_of_order;
    if (replay.samples) {
        const auto st = replay.samples->status();
        c.frames = st.frames, c.samples = st.samples, c.malformed = st.errors;
    } else {
        const auto status = replay.can->status();
        const auto st = replay.can->stats();
        c.frames = status.frames, c.samples = status.samples, c.malformed = status.errors;
        c.unknown_frames = st.unknown_frames, c.unmapped_frames = st.unmapped_frames;
    }
    return c;
}

std::string replay_summary(const Replay& replay, bool& clean) {
    const auto stats = replay.session->engine().stats();
    if (replay.samples) {
        const auto st = replay.samples->status();
        clean = st.errors == 0;
        return fmt::format(
            "fovea: replayed {} of {} rows ({} errors) in {} signals; engine appended {}, out of "
            "order {}\n",
            st.samples, st.frames, st.errors, replay.session->registry().size(), stats.appended,
            stats.out_of_order);
    }
    const auto status = replay.can->status();  // errors: malformed lines
    const auto st = replay.can->stats();
    const models::Diagnostics problems = replay.can->diagnostics();  // unreadable logs too
    clean = status.errors == 0 && !problems.has_errors();
    std::string text = problems.str();
    text += fmt::format(
        "fovea: replayed {} frames into {} samples ({} unknown frames, {} on unmapped buses, {} "
        "malformed "
        "lines); engine appended {}, out of order {}\n",
        status.frames, status.samples, st.unknown_frames, st.unmapped_frames, status.errors,
        stats.appended, stats.out_of_order);
    return text;
}

}  // namespace fovea::runtime::app
