// fovea replay PROJECT --log LOG...: a recorded session through the same engine and
// alarm engine as a live one. Data time comes from the log, so the journal is the same
// at any speed and on every replay.

#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdlib>
#include <cstring>
#include <optional>
#include <thread>

#include <fmt/format.h>

#include "adapters/can/log_source.h"
#include "adapters/sim/demo_can.h"
#include "runtime/app/alarm_cli.h"
#include "runtime/app/cli.h"
#include "runtime/app/sample_log_source.h"
#include "runtime/project.h"
#include "runtime/sample_csv.h"
#include "runtime/session.h"

namespace fovea::app {

namespace {

const CommandSpec kReplay{
    "replay",
    "fovea replay PROJECT --log LOG... [--headless] [--speed X|max] [--alarms out.csv] [--samples "
    "out.csv]\n"
    "  Replays logs through the project's engine and alarms. LOG is a CAN log (candump or\n"
    "  Vector ASC, e.g. from `fovea sim` or `candump -l`), decoded with each bus's DBC, or a\n"
    "  sample log that `fovea run --samples` wrote (.csv); give --log several times for more.\n"
    "  --speed: data seconds per wall second (default 1; max: as fast as possible);\n"
    "  --alarms writes the alarm journal "
    "(time,signal,rule,from,to,value,quality,priority,event,note);\n"
    "  --samples writes every replayed sample as CSV.",
    {"log", "speed", "alarms", "samples"},
    {"headless"}};

// The project's buses as the log reader sees them: a simulated bus decodes every
// interface of the log with its DBC (the bundled demo DBC by default); a SocketCAN bus
// decodes the frames of its interface with its DBCs. Signals are the ones the session
// registered for the bus, found by name.
std::optional<adapters::can::LogSourceConfig> can_replay(const runtime::Project& project,
                                                         const models::SignalRegistry& registry,
                                                         std::vector<std::filesystem::path> logs,
                                                         double speed,
                                                         models::Diagnostics& diagnostics) {
    namespace can = adapters::can;
    can::LogSourceConfig config;
    config.logs = std::move(logs);
    config.speed = speed;
    for (const auto& bus : project.buses) {
        can::LogBus log_bus;
        log_bus.options.j1939 = bus.j1939;
        if (bus.kind == runtime::BusConfig::Kind::Sim) {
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
        config.buses.push_back(std::move(log_bus));
    }
    return config;
}

std::atomic<bool> g_stop{false};
extern "C" void on_replay_interrupt(int) {
    g_stop.store(true);
}

struct Closer {
    void operator()(std::FILE* f) const {
        if (f && f != stdout) std::fclose(f);
    }
};

}  // namespace

int cmd_replay(std::span<char* const> args) {
    const auto cl = parse_command_line(args, kReplay);
    if (!cl) return kUsageError;
    if (cl->has("help")) {
        fmt::print("usage: {}\n", kReplay.usage);
        return kOk;
    }
    if (cl->positional.empty()) {
        print_usage_error(kReplay, "no project given");
        return kUsageError;
    }
    std::vector<std::filesystem::path> logs;
    for (const auto& l : cl->values("log")) logs.emplace_back(l);
    for (std::size_t i = 1; i < cl->positional.size(); ++i) logs.emplace_back(cl->positional[i]);
    if (logs.empty()) {
        print_usage_error(kReplay, "no log given (--log LOG)");
        return kUsageError;
    }
    std::vector<std::filesystem::path> sample_logs, can_logs;
    for (const auto& l : logs) (l.extension() == ".csv" ? sample_logs : can_logs).push_back(l);
    if (!sample_logs.empty() && !can_logs.empty()) {
        print_usage_error(
            kReplay,
            "give either CAN logs or sample logs (.csv), not both: their times would not agree");
        return kUsageError;
    }
    double speed = 1.0;
    if (auto s = cl->value("speed")) {
        char* end = nullptr;
        speed = *s == "max" ? 0.0 : std::strtod(s->c_str(), &end);
        if (*s != "max" && (end == s->c_str() || *end != '\0' || speed <= 0 || speed > 1000)) {
            print_usage_error(
                kReplay, fmt::format("--speed \"{}\" must be a factor in (0, 1000] or max", *s));
            return kUsageError;
        }
    }
    if (!cl->has("headless"))
        fmt::print(stderr, "fovea replay: this build replays without a window; running headless\n");

    auto project = runtime::load_project(cl->positional[0]);
    if (!project) {
        fmt::print(stderr, "{}", project.error().str());
        return kInputError;
    }
    runtime::SessionOptions options;
    options.sources_from_logs = true;
    auto created = runtime::Session::create(*project, options);
    if (!created) {
        fmt::print(stderr, "{}", created.error().str());
        return kInputError;
    }
    runtime::Session& session = **created;
    const SampleLogSource* sample_log = nullptr;
    const adapters::can::LogSource* can_log = nullptr;
    if (!sample_logs.empty()) {
        auto source = std::make_unique<SampleLogSource>(
            SampleLogConfig{"replay", sample_logs, speed}, session.registry());
        sample_log = source.get();
        if (const auto problems = source->diagnostics(); !problems.empty())
            fmt::print(stderr, "{}", problems.str());
        session.add_source(std::move(source));
    } else {
        models::Diagnostics problems;
        auto config = can_replay(*project, session.registry(), can_logs, speed, problems);
        fmt::print(stderr, "{}", problems.str());
        if (!config || problems.has_errors()) return kInputError;
        auto source = std::make_unique<adapters::can::LogSource>(std::move(*config));
        can_log = source.get();
        session.add_source(std::move(source));
    }

    std::string error;
    std::unique_ptr<JournalFile> journal;
    if (auto path = cl->value("alarms")) {
        journal = JournalFile::open(session, *path, error);
        if (!journal) {
            fmt::print(stderr, "fovea replay: {}\n", error);
            return kInputError;
        }
    }
    std::unique_ptr<std::FILE, Closer> samples_file;
    std::unique_ptr<runtime::SampleCsvWriter> samples;
    if (auto path = cl->value("samples")) {
        samples_file.reset(*path == "-" ? stdout : std::fopen(path->c_str(), "wb"));
        if (!samples_file) {
            fmt::print(stderr, "fovea replay: cannot write '{}': {}\n", *path,
                       std::strerror(errno));
            return kInputError;
        }
        samples =
            std::make_unique<runtime::SampleCsvWriter>(session.registry(), samples_file.get());
        session.engine().add_observer(*samples);
    }

    g_stop.store(false);
    auto previous_int = std::signal(SIGINT, on_replay_interrupt);
    auto previous_term = std::signal(SIGTERM, on_replay_interrupt);
    session.start();
    while (!g_stop.load() && !session.finished())
        std::this_thread::sleep_for(std::chrono::milliseconds(10));
    session.stop();
    std::signal(SIGINT, previous_int);
    std::signal(SIGTERM, previous_term);

    const auto stats = session.engine().stats();
    bool ok = true;
    if (sample_log) {
        const auto st = sample_log->status();
        fmt::print(stderr,
                   "fovea: replayed {} of {} rows ({} errors) in {} signals; engine appended {}, "
                   "out of order {}\n",
                   st.samples, st.frames, st.errors, session.registry().size(), stats.appended,
                   stats.out_of_order);
        ok = st.errors == 0;
    } else {
        const auto st = can_log->stats();
        if (const auto problems = can_log->diagnostics(); !problems.empty())
            fmt::print(stderr, "{}", problems.str());
        fmt::print(stderr,
                   "fovea: replayed {} frames into {} samples ({} unknown frames, {} on unmapped "
                   "buses, {} "
                   "malformed lines); engine appended {}, out of order {}\n",
                   st.frames, st.samples, st.unknown_frames, st.unmapped_frames, st.malformed_lines,
                   stats.appended, stats.out_of_order);
        ok = st.malformed_lines == 0;
    }
    print_alarm_summary(session);
    if (journal && !journal->finish()) {
        fmt::print(stderr, "fovea replay: writing the alarm journal failed: {}\n",
                   std::strerror(errno));
        ok = false;
    }
    if (samples && !samples->flush()) {
        fmt::print(stderr, "fovea replay: writing the samples failed: {}\n", std::strerror(errno));
        ok = false;
    }
    return ok ? kOk : kInputError;
}

}  // namespace fovea::app
