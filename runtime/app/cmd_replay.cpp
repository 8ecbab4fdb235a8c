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

#include "runtime/app/alarm_cli.h"
#include "runtime/app/cli.h"
#include "runtime/app/gui/replay_window.h"
#include "runtime/app/gui/window_app.h"
#include "runtime/app/replay_setup.h"
#include "runtime/project.h"
#include "runtime/sample_log_observer.h"
#include "runtime/session.h"

namespace fovea::runtime::app {

namespace {

const CommandSpec kReplay{
    "replay",
    "fovea replay PROJECT --log LOG... [--headless] [--speed X|max] [--alarms out.csv]\n"
    "             [--expect-alarms expected.csv] [--samples out.csv]\n"
    "  Replays logs through the project's engine and alarms. LOG is a CAN log (candump or\n"
    "  Vector ASC, e.g. from `fovea sim` or `candump -l`), decoded with each bus's DBC, or a\n"
    "  sample log that `fovea run --samples` wrote (.csv); give --log several times for more.\n"
    "  --speed: data seconds per wall second (default 1; max: as fast as possible);\n"
    "  --alarms writes the alarm journal "
    "(time,signal,rule,from,to,value,quality,priority,event,note);\n"
    "  --expect-alarms compares the journal with one that --alarms wrote before (a regression\n"
    "  check): it prints the lines that differ and exits with 3 when any do;\n"
    "  --samples writes every replayed sample as CSV. Without --headless (and without\n"
    "  --alarms, --expect-alarms or --samples) the replay opens in the window, with a timeline\n"
    "  to play, pause, seek, change speed and jump from alarm to alarm.",
    {"log", "speed", "alarms", "expect-alarms", "samples"},
    {"headless"}};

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

int cmd_replay(std::span<char* const> args, char** argv) {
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
    const auto sorted = sort_logs(logs);
    if (!sorted) {
        print_usage_error(kReplay, sorted.error());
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
    const bool headless = cl->has("headless") || cl->value("alarms") ||
                          cl->value("expect-alarms") || cl->value("samples");
    if (!headless && !gui::display_available()) {
        fmt::print(stderr, "fovea replay: no display (set DISPLAY or use --headless)\n");
        return kUsageError;
    }

    auto project = runtime::load_project(cl->positional[0]);
    if (!project) {
        fmt::print(stderr, "{}", project.error().str());
        return kInputError;
    }
    std::string error;
    std::optional<ExpectedJournal> expected;
    if (auto path = cl->value("expect-alarms")) {
        expected = ExpectedJournal::read(*path, error);
        if (!expected) {
            fmt::print(stderr, "fovea replay: {}\n", error);
            return kInputError;
        }
    }
    if (!headless) {
        int qt_argc = 1;
        return gui::open_replay_window(std::move(*project), *sorted, speed, qt_argc, argv);
    }
    auto made =
        make_replay(*project, *sorted,
                    speed > 0 ? std::make_shared<adapters::replay::ReplayPacer>(speed) : nullptr);
    if (!made) {
        fmt::print(stderr, "{}", made.error().str());
        return kInputError;
    }
    Replay& replay = *made;
    fmt::print(stderr, "{}", replay.warnings.str());
    runtime::Session& session = *replay.session;

    std::unique_ptr<JournalFile> journal, checked;
    if (auto path = cl->value("alarms")) {
        journal = JournalFile::open(session, *path, error);
        if (!journal) {
            fmt::print(stderr, "fovea replay: {}\n", error);
            return kInputError;
        }
    }
    if (expected && !(checked = JournalFile::in_memory(session))) {
        fmt::print(stderr, "fovea replay: no memory for the journal to check\n");
        return kInputError;
    }
    std::unique_ptr<std::FILE, Closer> samples_file;
    std::unique_ptr<runtime::SampleLogObserver> samples;
    if (auto path = cl->value("samples")) {
        samples_file.reset(*path == "-" ? stdout : std::fopen(path->c_str(), "wb"));
        if (!samples_file) {
            fmt::print(stderr, "fovea replay: cannot write '{}': {}\n", *path,
                       std::strerror(errno));
            return kInputError;
        }
        samples =
            std::make_unique<runtime::SampleLogObserver>(session.registry(), samples_file.get());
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

    bool ok = true;
    fmt::print(stderr, "{}", replay_summary(replay, ok));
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
    if (!ok) return kInputError;
    return checked ? check_journal("fovea replay", *expected, *checked) : kOk;
}

}  // namespace fovea::runtime::app
