#include "runtime/session.h"

#include <algorithm>

#include <fmt/format.h>

#include "adapters/sim/sim_source.h"
#include "runtime/authoring/generated_board.h"
#include "runtime/detail/can_buses.h"
#include "runtime/detail/modbus_devices.h"
#include "runtime/detail/sparkplug_buses.h"
#include "runtime/late_data_journal.h"

namespace fovea::runtime {

using models::Diagnostics;

namespace {

std::unique_ptr<adapters::Source> make_sim(const adapters::can::BusConfig& bus,
                                           const SessionOptions& options,
                                           models::SignalRegistry& registry,
                                           Diagnostics& diagnostics) {
    adapters::sim::SimConfig config;
    config.name = bus.name;
    config.seed = bus.seed;
    config.speed = options.sim_speed.value_or(bus.speed);
    config.duration_ns = options.sim_duration_ns;
    // The vehicle's frames go through CAN: encoded with the bus's DBC (default: the
    // bundled demo DBC), decoded back by the decoder.
    Diagnostics dbc_diagnostics;
    auto dbc = adapters::sim::load_sim_dbc(
        bus.dbc.empty() ? std::filesystem::path{} : bus.dbc.front(), dbc_diagnostics);
    diagnostics.append(dbc_diagnostics);
    if (!dbc) return nullptr;  // unreadable: load_sim_dbc() said why
    auto link = adapters::sim::DemoCanLink::create(std::move(*dbc));
    if (!link) {
        diagnostics.add(link.error());
        return nullptr;
    }
    config.can = std::move(*link);
    for (const auto& s : adapters::sim::demo_signals()) {
        auto id = registry.add({std::string(s.name), std::string(s.unit), s.min, s.max, bus.name,
                                s.period_ns, std::string(s.description)});
        if (!id) {
            diagnostics.error(bus.where,
                              fmt::format("[[bus]] '{}': {}", bus.name, id.error().message));
            return nullptr;
        }
        config.ids.push_back(*id);
    }
    return std::make_unique<adapters::sim::SimSource>(std::move(config));
}

// [[signal]] tables declare signals no source defines, or override what a source says.
void apply_signal_tables(const Project& p, models::SignalRegistry& registry,
                         Diagnostics& diagnostics) {
    for (const auto& s : p.signals) {
        models::SignalInfo* info = nullptr;
        if (auto id = registry.find(s.name)) {
            info = &registry.mutable_info(*id);
        } else {
            auto added = registry.add({.name = s.name, .source = "project"});
            if (!added) {
                diagnostics.error(s.where, added.error().message);
                continue;
            }
            info = &registry.mutable_info(*added);
        }
        if (s.unit) info->unit = *s.unit;
        if (s.min) info->min = *s.min;
        if (s.max) info->max = *s.max;
        if (s.period_ns) info->expected_period_ns = *s.period_ns;
        if (s.description) info->description = *s.description;
    }
}

void check_references(const Project& p, const models::SignalRegistry& registry,
                      Diagnostics& diagnostics) {
    auto check = [&](const std::string& signal, const models::Location& where,
                     const std::string& owner) {
        if (!registry.find(signal))
            diagnostics.error(where, fmt::format("{} names signal '{}', which no bus, device or "
                                                 "[[signal]] defines",
                                                 owner, signal));
    };
    for (const auto& a : p.alarms)
        for (const auto& s : a.signals) check(s, a.where, fmt::format("[[alarm]] '{}'", a.name));
    for (const auto& g : p.groups)
        for (const auto& s : g.signals) check(s, g.where, fmt::format("[[group]] '{}'", g.name));
    if (p.volume)
        for (const auto& o : p.volume->objects)
            for (const auto& s : o.signals)
                check(s, o.where, fmt::format("[[volume.object]] '{}'", o.object));
}

}  // namespace

Session::Session(Project project) : project_(std::move(project)) {}

Session::~Session() {
    stop();
}

models::Expected<std::unique_ptr<Session>, Diagnostics> Session::create(
    const Project& project, const SessionOptions& options) {
    Diagnostics diagnostics;
    std::unique_ptr<Session> session(new Session(project));
    bool any_sim = false, any_live = !project.devices.empty();
    std::uint16_t can_bus_index = 0;  // CanFrame::bus of each live CAN bus
    for (const auto& bus : project.buses) {
        switch (bus.kind) {
            case adapters::can::BusConfig::Kind::Sim:
                any_sim = true;
                // A replay keeps the simulator's signal catalog but takes the samples from logs.
                if (auto source = make_sim(bus, options, session->registry_, diagnostics);
                    source && !options.sources_from_logs)
                    session->sources_.push_back(std::move(source));
                break;
            case adapters::can::BusConfig::Kind::SocketCan: {
                any_live = true;
                const auto record_dir =
                    options.record_dir ? options.record_dir : project.record.dir;
                if (auto source = detail::make_socketcan_source(
                        bus, can_bus_index++, project, record_dir, session->registry_, diagnostics);
                    source && !options.sources_from_logs)  // a replay: the bus's signals, no socket
                    session->sources_.push_back(std::move(source));
                break;
            }
        }
    }
    for (auto& source : detail::make_modbus_sources(project, session->registry_, diagnostics))
        if (!options.sources_from_logs) session->sources_.push_back(std::move(source));
    // A broker's signals are what its nodes' births say, so a replay (no broker) has
    // none of them: a recorded control-room session replays against [[signal]] tables
    // that declare them (NODE.metric).
    bool any_data_time = false;
    std::vector<adapters::sparkplug::NodeSignals> edge_nodes;
    if (!options.sources_from_logs)
        for (const auto& bus : project.sparkplug_buses) {
            const bool data = bus.time == adapters::sparkplug::SparkplugBusConfig::TimeBase::Data;
            (data ? any_data_time : any_live) = true;
            if (auto source = detail::make_sparkplug_source(bus, session->registry_, diagnostics)) {
                for (auto& node : source->node_signals()) edge_nodes.push_back(std::move(node));
                session->sources_.push_back(std::move(source));
            }
        }
    if (any_data_time && (any_sim || any_live))
        diagnostics.error({project.file.string()},
                          "a Sparkplug bus with time = \"data\" follows its edges' clocks: it "
                          "cannot be mixed with simulated or live buses or devices");
    if (any_sim && any_live)
        diagnostics.error(
            {project.file.string()},
            "a project cannot mix a simulated bus with live buses or devices: the simulator's data "
            "time starts at zero, live data time is wall-clock time");
    apply_signal_tables(project, session->registry_, diagnostics);
    check_references(project, session->registry_, diagnostics);
    auto alarm_engine = alarms::AlarmEngine::create(project.alarms, project.alarm_settings,
                                                    project.stale_factor, session->registry_);
    if (!alarm_engine)  // check_references() already named the unknown signals an alarm watches
        for (const auto& d : alarm_engine.error().items())
            if (std::none_of(diagnostics.items().begin(), diagnostics.items().end(),
                             [&](const models::Diagnostic& seen) { return seen.str() == d.str(); }))
                diagnostics.add(d);
    if (diagnostics.has_errors()) return models::unexpected(std::move(diagnostics));

    // A simulator is its own time base: data time advances with the data it produces.
    // A replay paces itself by the log's timestamps, so it too is data-driven.
    session->live_ = any_live && !options.sources_from_logs;
    if (session->live_)
        session->clock_ = std::make_unique<LiveClock>();
    else
        session->clock_ = std::make_unique<ReplayClock>(0, ReplayClock::kFullSpeed);

    EngineConfig engine_config;
    engine_config.stale_factor = project.stale_factor;
    engine_config.queue_capacity = options.queue_capacity;
    engine_config.history.duration_ns = project.history_ns;
    // A live session runs for hours: its memory is all in use from the start, and does
    // not grow (HistoryPolicy::resident). A replay or simulation of a short log keeps
    // the histories lazy, using only as much as its data fills.
    engine_config.history.resident = session->live_;
    session->engine_ = std::make_unique<Engine>(session->registry_, engine_config);
    session->engine_thread_ = std::make_unique<EngineThread>(*session->engine_, *session->clock_);
    // The alarm engine sees every sample first; DOI then steps on the alarms of that tick.
    session->alarms_ = std::move(*alarm_engine);
    session->doi_ = std::make_unique<doi::DoiStage>(project.doi, project.groups, session->registry_,
                                                    *session->alarms_);
    session->engine_->add_observer(*session->alarms_);
    session->engine_->add_observer(*session->doi_);
    // A replay of a recorded control-room session notes the gaps its late rows fill as the
    // session did live (its rows say which came late: sample_log_format.h).
    if (options.sources_from_logs)
        for (const auto& bus : project.sparkplug_buses)
            for (auto& node : detail::recorded_node_signals(bus, session->registry_))
                if (std::none_of(edge_nodes.begin(), edge_nodes.end(),
                                 [&](const auto& n) { return n.node == node.node; }))
                    edge_nodes.push_back(std::move(node));
    if (!project.sparkplug_buses.empty()) {
        session->late_data_ = std::make_unique<LateDataJournal>(
            std::move(edge_nodes), session->registry_.size(), *session->alarms_);
        session->engine_->add_observer(*session->late_data_);
    }
    return session;
}

models::Expected<std::unique_ptr<Session>, Diagnostics> Session::open(
    const std::filesystem::path& project_file, const SessionOptions& options) {
    auto project = load_project(project_file);
    if (!project) return models::unexpected(std::move(project).error());
    // A file without [[group]] opens on a generated board; one with groups as written.
    if (auto board = authoring::complete_board(*project); !board)
        return models::unexpected(std::move(board).error());
    return create(*project, options);
}

void Session::add_source(std::unique_ptr<adapters::Source> source) {
    if (!started_) sources_.push_back(std::move(source));
}

void Session::start() {
    if (started_) return;
    started_ = true;
    engine_thread_->start();
    for (auto& s : sources_) {
        s->on_finished([this] { wake(); });
        s->start(engine_->sink());
    }
}

void Session::stop() {
    if (!started_) return;
    started_ = false;
    for (auto& s : sources_) s->stop();
    engine_thread_->stop();
    if (late_data_) late_data_->finish();  // the engine thread is gone: this thread's turn
}

bool Session::finished() const {
    if (sources_.empty()) return true;
    for (const auto& s : sources_)
        if (!s->finished()) return false;
    return true;
}

bool Session::wait_finished(std::chrono::steady_clock::time_point deadline,
                            const std::function<bool()>& stop_waiting) {
    // A source announces its end after finished() turned true, and wake() takes the
    // mutex before it notifies: a check made under the mutex cannot miss either.
    std::unique_lock lock(wake_mutex_);
    const auto done = [&] { return finished() || (stop_waiting && stop_waiting()); };
    if (deadline == std::chrono::steady_clock::time_point::max()) {
        woken_.wait(lock, done);
        return true;
    }
    return woken_.wait_until(lock, deadline, done);
}

void Session::wake() {
    std::lock_guard lock(wake_mutex_);
    woken_.notify_all();
}

}  // namespace fovea::runtime
