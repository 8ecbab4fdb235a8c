// fovea run --headless PROJECT ...: the whole pipeline without a window; and the
// console form of the demo that `fovea` opens until the window exists.

#include <algorithm>
#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <thread>

#include <fmt/format.h>

#include "adapters/can/socketcan_source.h"
#include "runtime/app/alarm_cli.h"
#include "runtime/app/cli.h"
#include "runtime/duration.h"
#include "runtime/project.h"
#include "runtime/sample_log_observer.h"
#include "runtime/session.h"

namespace fovea::runtime::app {

namespace {

const CommandSpec kRun{
    "run",
    "fovea run --headless PROJECT [--for 10s] [--speed X|max] [--samples out.csv]\n"
    "          [--alarms out.csv] [--expect-alarms expected.csv] [--record DIR]\n"
    "  Runs the pipeline without a window. --for stops after that much data time;\n"
    "  --speed scales simulated buses (max: as fast as possible);\n"
    "  --samples writes every ingested sample as CSV (time,signal,value,unit,quality);\n"
    "  --alarms writes the alarm journal "
    "(time,signal,rule,from,to,value,quality,priority,event,note);\n"
    "  --expect-alarms compares it with one --alarms wrote before (a regression check of a\n"
    "  simulated run): it prints the lines that differ and exits with 3 when any do;\n"
    "  --record DIR appends every frame of the live CAN buses to candump logs in DIR.",
    {"for", "speed", "samples", "alarms", "expect-alarms", "record"},
    {"headless"}};

std::atomic<bool> g_interrupted{false};
extern "C" void on_interrupt(int) {
    g_interrupted.store(true);
}

struct FileCloser {
    void operator()(std::FILE* f) const {
        if (f && f != stdout) std::fclose(f);
    }
};
using File = std::unique_ptr<std::FILE, FileCloser>;

void print_summary(runtime::Session& session) {
    const auto stats = session.engine().stats();
    fmt::print(stderr,
               "fovea: {} samples in {} signals; queue dropped {}, out of order {}, unknown {}\n",
               stats.appended, session.registry().size(), stats.ingest.dropped, stats.out_of_order,
               stats.unknown_signal);
    for (const auto& source : session.sources()) {
        const auto s = source->status();
        fmt::print(stderr, "fovea: source '{}': {}, {} samples, {} dropped, {} errors{}{}\n",
                   source->name(), adapters::to_string(s.state), s.samples, s.dropped, s.errors,
                   s.last_error.empty() ? "" : ", last error: ", s.last_error);
    }
}

// Runs until the sources finish, `limit_ns` of wall time passes, or Ctrl-C.
void run_until_done(runtime::Session& session, std::int64_t limit_ns,
                    const std::function<void()>& every_second = {}) {
    using namespace std::chrono;
    g_interrupted.store(false);
    auto previous = std::signal(SIGINT, on_interrupt);
    auto previous_term = std::signal(SIGTERM, on_interrupt);
    const auto start = steady_clock::now();
    auto next_report = start + seconds(1);
    session.start();
    while (!g_interrupted.load() && !session.finished()) {
        std::this_thread::sleep_for(milliseconds(20));
        const auto now = steady_clock::now();
        if (limit_ns > 0 && duration_cast<nanoseconds>(now - start).count() >= limit_ns) break;
        if (every_second && now >= next_report) {
            every_second();
            next_report += seconds(1);
        }
    }
    session.stop();
    std::signal(SIGINT, previous);
    std::signal(SIGTERM, previous_term);
}

// What each live CAN bus saw and recorded.
void print_can_summary(const runtime::Session& session) {
    for (const auto& source : session.sources()) {
        const auto* can = dynamic_cast<const adapters::can::SocketCanSource*>(source.get());
        if (!can) continue;
        const auto h = can->health();
        const auto st = can->stats();
        fmt::print(stderr,
                   "fovea: bus '{}': {} frames, {} error frames, bus state {}, kernel dropped {}, "
                   "link lost {} times, {} frames out of time order\n",
                   can->name(), can->status().frames, st.error_frames,
                   adapters::can::to_string(h.state), st.kernel_drops, st.link_losses,
                   st.frames_reordered);
        if (const auto rec = can->recorder_stats()) {
            fmt::print(stderr, "fovea: bus '{}': recorded {} frames in {} file(s){}{}\n",
                       can->name(), rec->frames, rec->files,
                       rec->lost_lines ? fmt::format(", {} lines LOST", rec->lost_lines) : "",
                       rec->last_error.empty() ? "" : ", " + rec->last_error);
            for (const auto& file : can->recorder_files())
                fmt::print(stderr, "fovea:   {}\n", file);
        }
    }
}

}  // namespace

int cmd_run(std::span<char* const> args) {
    const auto cl = parse_command_line(args, kRun);
    if (!cl) return kUsageError;
    if (cl->has("help")) {
        fmt::print("usage: {}\n", kRun.usage);
        return kOk;
    }
    if (cl->positional.size() != 1) {
        print_usage_error(kRun,
                          cl->positional.empty() ? "no project given" : "give exactly one project");
        return kUsageError;
    }
    if (!cl->has("headless"))
        fmt::print(stderr, "fovea run: this build has no window yet; running headless\n");

    runtime::SessionOptions options;
    std::int64_t limit_ns = 0;
    if (auto d = cl->value("for")) {
        const auto ns = runtime::parse_duration(*d);
        if (!ns || *ns == 0) {
            print_usage_error(
                kRun, fmt::format("--for \"{}\" is not a duration (try 10s, 500ms, 2min)", *d));
            return kUsageError;
        }
        limit_ns = *ns;
        options.sim_duration_ns = *ns;
    }
    if (auto s = cl->value("speed")) {
        char* end = nullptr;
        const double speed = *s == "max" ? 0.0 : std::strtod(s->c_str(), &end);
        if (*s != "max" && (end == s->c_str() || *end != '\0' || speed <= 0 || speed > 1000)) {
            print_usage_error(
                kRun, fmt::format("--speed \"{}\" must be a factor in (0, 1000] or max", *s));
            return kUsageError;
        }
        options.sim_speed = speed;
    }

    if (auto dir = cl->value("record")) {
        std::error_code ec;
        std::filesystem::create_directories(*dir, ec);
        if (ec || !std::filesystem::is_directory(*dir)) {
            fmt::print(stderr, "fovea run: --record: cannot create the folder '{}': {}\n", *dir,
                       ec ? ec.message() : "a file of that name exists");
            return kInputError;
        }
        options.record_dir = *dir;
    }

    std::optional<ExpectedJournal> expected;
    if (auto path = cl->value("expect-alarms")) {
        std::string error;
        if (!(expected = ExpectedJournal::read(*path, error))) {
            fmt::print(stderr, "fovea run: {}\n", error);
            return kInputError;
        }
    }

    auto project = runtime::load_project(cl->positional[0]);
    if (!project) {
        fmt::print(stderr, "{}", project.error().str());
        return kInputError;
    }
    if (options.record_dir &&
        std::none_of(project->buses.begin(), project->buses.end(), [](const auto& b) {
            return b.kind == adapters::can::BusConfig::Kind::SocketCan && b.record;
        }))
        fmt::print(stderr, "fovea run: --record: '{}' has no live CAN bus to record\n",
                   cl->positional[0]);
    auto created = runtime::Session::create(*project, options);
    if (!created) {
        fmt::print(stderr, "{}", created.error().str());
        return kInputError;
    }
    runtime::Session& session = **created;

    File samples_file;
    std::unique_ptr<runtime::SampleLogObserver> samples;
    if (auto path = cl->value("samples")) {
        samples_file.reset(*path == "-" ? stdout : std::fopen(path->c_str(), "wb"));
        if (!samples_file) {
            fmt::print(stderr, "fovea run: cannot write '{}': {}\n", *path, std::strerror(errno));
            return kInputError;
        }
        samples =
            std::make_unique<runtime::SampleLogObserver>(session.registry(), samples_file.get());
        session.engine().add_observer(*samples);
    }
    std::unique_ptr<JournalFile> journal;
    if (auto path = cl->value("alarms")) {
        std::string error;
        if (!(journal = JournalFile::open(session, *path, error))) {
            fmt::print(stderr, "fovea run: {}\n", error);
            return kInputError;
        }
    }
    std::unique_ptr<JournalFile> checked;
    if (expected && !(checked = JournalFile::in_memory(session))) {
        fmt::print(stderr, "fovea run: no memory for the journal to check\n");
        return kInputError;
    }

    // A simulator at full speed ends by itself; wall time limits only paced sources.
    const bool paced = !(options.sim_speed && *options.sim_speed == 0.0);
    run_until_done(session, paced ? limit_ns : 0);
    print_summary(session);
    print_can_summary(session);
    print_alarm_summary(session);
    if (journal && !journal->finish()) {
        fmt::print(stderr, "fovea run: writing the alarm journal failed: {}\n",
                   std::strerror(errno));
        return kInputError;
    }
    if (samples && !samples->flush()) {
        fmt::print(stderr, "fovea run: writing the samples failed: {}\n", std::strerror(errno));
        return kInputError;
    }
    return checked ? check_journal("fovea run", *expected, *checked) : kOk;
}

int cmd_demo(const char* argv0) {
    const std::string path = demo_project_path(argv0);
    auto project = runtime::load_project(path);
    if (!project) {
        fmt::print(stderr, "{}", project.error().str());
        return kInputError;
    }
    auto created = runtime::Session::create(*project, {});
    if (!created) {
        fmt::print(stderr, "{}", created.error().str());
        return kInputError;
    }
    runtime::Session& session = **created;
    const auto& model = session.engine().model();
    const auto& registry = session.registry();
    fmt::print(
        "Fovea demo: {} ({} signals). This build has no window yet, so the board is printed here.\n"
        "Press Ctrl-C to stop.\n\n",
        project->name, registry.size());
    auto value = [&](std::string_view name) {
        const auto id = registry.find(name);
        const auto s = id ? model.latest(*id) : std::nullopt;
        return s ? s->value : 0.0;
    };
    run_until_done(session, 0, [&] {
        std::string not_good;
        for (models::SignalId id = 0; id < registry.size(); ++id) {
            const auto q = model.current_quality(id);
            if (!q.is_good() && model.latest(id))
                not_good +=
                    fmt::format(" {}={}", registry.info(id).name, models::format_quality(q));
        }
        const double t = static_cast<double>(session.engine().stats().data_time_ns) * 1e-9;
        fmt::print(
            "t={:6.1f}s  speed {:5.1f} km/h  engine {:4.0f} rpm  coolant {:5.1f} degC  "
            "wheels {:5.1f} {:5.1f} {:5.1f} {:5.1f}  tyre RL {:3.0f} kPa{}{}\n",
            t, value("vehicle_speed"), value("engine_speed"), value("coolant_temp"),
            value("wheel_speed_fl"), value("wheel_speed_fr"), value("wheel_speed_rl"),
            value("wheel_speed_rr"), value("tyre_pressure_rl"), not_good.empty() ? "" : "  |",
            not_good);
        std::fflush(stdout);
    });
    print_summary(session);
    return kOk;
}

}  // namespace fovea::runtime::app
