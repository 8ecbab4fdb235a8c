// Engine checkpoints (runtime/checkpoint.h, issue #21 item 2): replay A plays the demo
// scenario's CAN log straight through, taking checkpoints; replay B, a fresh session of
// the same project, restores one of them and continues from the log's index. From the
// checkpoint on, B's journal rows, samples and staleness changes are A's, and at the
// end both have the same alarm and DOI snapshots and ring windows. The same for
// checkpoints written to a checkpoint file and read back (runtime/checkpoint_file.h).

#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "adapters/can/log_index.h"
#include "models/late_sample.h"
#include "runtime/alarms/journal.h"
#include "runtime/app/replay_setup.h"
#include "runtime/checkpoint.h"
#include "runtime/checkpoint_file.h"
#include "runtime/clock.h"
#include "tests/support/command.h"
#include "tests/support/files.h"

namespace {

namespace fs = std::filesystem;
using namespace fovea;

const fs::path kDemo = fs::path(FOVEA_SOURCE_DIR) / "models/demo/demo.toml";

// Everything a session puts out, as text lines in order: journal rows, samples and
// staleness changes.
class Output final : public runtime::EngineObserver, public runtime::alarms::JournalListener {
  public:
    explicit Output(runtime::Session& session) : session_(session) {}
    void on_samples(std::span<const models::Sample> samples) override {
        for (const auto& s : samples)
            lines.push_back(fmt::format("sample {} {} {} {}", s.t_ns, s.signal, s.value,
                                        models::format_quality(s.quality)));
    }
    void on_staleness(models::SignalId signal, std::int64_t t_ns, bool stale) override {
        lines.push_back(fmt::format("stale {} {} {}", t_ns, signal, stale));
    }
    void on_journal(const runtime::alarms::JournalEntry& entry) override {
        fmt::memory_buffer row;
        runtime::alarms::JournalCsvWriter::format_row(row, entry, session_.alarm_rules(),
                                                      session_.registry());
        lines.push_back("journal " + fmt::to_string(row));
        ++journal_rows;
    }
    std::vector<std::string> lines;
    std::size_t journal_rows = 0;

  private:
    runtime::Session& session_;
};

// Added after the checkpointer: how much output there was when each checkpoint was taken.
class Marks final : public runtime::EngineObserver {
  public:
    Marks(const runtime::Checkpointer& checkpointer, const Output& output)
        : checkpointer_(checkpointer), output_(output) {}
    void on_time(std::int64_t) override {
        while (at.size() < checkpointer_.size()) at.push_back(output_.lines.size());
    }
    std::vector<std::size_t> at;

  private:
    const runtime::Checkpointer& checkpointer_;
    const Output& output_;
};

runtime::app::Replay open_replay(const runtime::app::ReplayLogs& logs) {
    runtime::SessionOptions options;
    options.sources_from_logs = true;
    auto session = runtime::Session::open(kDemo, options);
    EXPECT_TRUE(session) << (session ? "" : session.error().str());
    auto replay = runtime::app::make_replay(std::move(*session), logs, nullptr);
    EXPECT_TRUE(replay) << (replay ? "" : replay.error().str());
    return std::move(*replay);
}

void play(runtime::Session& session) {
    session.start();
    session.wait_finished();
    session.stop();
}

// The demo scenario's CAN log, `fovea sim` with `args` ("--for 25s"), in `dir`.
runtime::app::ReplayLogs simulated_log(const fovea::testing::TempDir& dir,
                                       const std::string& args = "") {
    const fs::path log = dir.path() / "demo.log";
    const auto sim = fovea::testing::run_command(std::string(FOVEA_BIN) + " sim " + args +
                                                 " --out " + log.string());
    EXPECT_EQ(sim.exit_code, 0) << sim.output;
    runtime::app::ReplayLogs logs;
    logs.can_logs = {log};
    return logs;
}

// Replay A: played straight through, all it put out kept, checkpoints taken as
// `options(project)` says, and the length of the output at each checkpoint.
struct Straight {
    runtime::app::Replay replay;
    std::unique_ptr<Output> output;
    std::unique_ptr<runtime::Checkpointer> checkpointer;
    std::unique_ptr<Marks> marks;
};
template <class Options>
Straight play_straight(const runtime::app::ReplayLogs& logs, Options options) {
    Straight a{open_replay(logs)};
    runtime::Session& session = *a.replay.session;
    a.output = std::make_unique<Output>(session);
    a.checkpointer = std::make_unique<runtime::Checkpointer>(session, options(session.project()));
    a.marks = std::make_unique<Marks>(*a.checkpointer, *a.output);
    session.engine().add_observer(*a.output);
    session.engine().add_observer(*a.checkpointer);
    session.engine().add_observer(*a.marks);
    session.alarms().add_listener(*a.output);
    play(session);
    return a;
}

// Replay B: a fresh replay of `logs` that resumes them from `index` at `t_ns`; the caller
// restores the checkpoint into its session, then plays it with play_recorded().
runtime::app::Replay resumed_replay(const runtime::app::ReplayLogs& logs,
                                    const adapters::can::LogIndex& index, std::int64_t t_ns) {
    runtime::app::ReplayLogs resumed = logs;
    resumed.resume = adapters::can::LogResume{t_ns, {index}};
    return open_replay(resumed);
}
std::unique_ptr<Output> play_recorded(runtime::Session& session) {
    auto output = std::make_unique<Output>(session);
    session.engine().add_observer(*output);
    session.alarms().add_listener(*output);
    play(session);
    return output;
}

// Each signal's samples of the last minute, as text.
std::string rings(const runtime::Session& session) {
    std::string text;
    std::vector<models::Sample> window;
    const std::int64_t now = session.engine_stats().data_time_ns;
    for (models::SignalId id = 0; id < session.registry().size(); ++id) {
        session.model().history(id).read_window(now - 60'000'000'000, now, window);
        for (const auto& s : window)
            text += fmt::format("{} {} {} {}\n", id, s.t_ns, s.value,
                                s.quality.severity == models::Severity::Good);
        text += fmt::format("{} stale {}\n", id, session.model().is_stale(id));
    }
    return text;
}

std::string alarm_state(const runtime::Session& session) {
    const auto snapshot = session.alarm_snapshot();
    std::string text = fmt::format("t {} seq {} standing {} annunciated {} floods {}\n",
                                   snapshot->t_ns, snapshot->sequence, snapshot->standing,
                                   snapshot->kpis.annunciated, snapshot->kpis.floods);
    for (const auto& v : snapshot->alarms)
        text += fmt::format("{} {} {} {} {} {} {}\n", static_cast<int>(v.state), v.since_ns,
                            v.active, v.value, v.activations, v.annunciations, v.chattering);
    return text;
}

std::string doi_state(const runtime::Session& session) {
    const auto snapshot = session.doi_snapshot();
    std::string text = fmt::format("t {} seq {}\n", snapshot->t_ns, snapshot->sequence);
    for (float v : snapshot->signals) text += fmt::format("{} ", v);
    for (float v : snapshot->groups) text += fmt::format("{} ", v);
    return text;
}

// B, restored from A's checkpoint `k`, put out what A did from there on and ends in A's
// alarm and DOI state; true when B had journal rows.
bool expect_continues_as(const Straight& a, std::size_t k, runtime::Session& b,
                         const Output& out_b) {
    const runtime::Session& session_a = *a.replay.session;
    const std::size_t mark = a.marks->at[k];
    EXPECT_LE(mark, a.output->lines.size());
    const std::vector<std::string> expected(
        a.output->lines.begin() +
            static_cast<std::ptrdiff_t>(std::min(mark, a.output->lines.size())),
        a.output->lines.end());
    EXPECT_EQ(out_b.lines.size(), expected.size());
    EXPECT_EQ(out_b.lines, expected);
    EXPECT_EQ(alarm_state(b), alarm_state(session_a));
    EXPECT_EQ(doi_state(b), doi_state(session_a));
    EXPECT_EQ(b.engine_stats().appended, session_a.engine_stats().appended);
    return out_b.journal_rows > 0;
}

TEST(Checkpoint, RestoredReplayContinuesExactlyAsTheStraightOne) {
    fovea::testing::TempDir dir("checkpoint");
    const runtime::app::ReplayLogs logs = simulated_log(dir);
    const Straight a = play_straight(logs, [](const runtime::Project& project) {
        return runtime::Checkpointer::Options{.every_ns = 30'000'000'000,
                                              .history_ns = runtime::history_window(project)};
    });
    const runtime::Checkpointer& checkpointer = *a.checkpointer;
    ASSERT_GE(checkpointer.size(), 7u) << "a checkpoint every 30 s of the 4-minute log";
    ASSERT_EQ(a.marks->at.size(), checkpointer.size());

    auto index = adapters::can::build_log_index(logs.can_logs[0]);
    ASSERT_TRUE(index) << index.error().str();
    ASSERT_GT(index->entries.size(), 10u);
    std::size_t checked = 0;
    for (std::size_t k : {std::size_t{2}, std::size_t{4}, checkpointer.size() - 1}) {
        const std::int64_t from_s = 30 * static_cast<std::int64_t>(k);
        const auto checkpoint = checkpointer.at_or_before(from_s * 1'000'000'000 + 5'000'000);
        ASSERT_TRUE(checkpoint);
        SCOPED_TRACE("checkpoint at " + std::to_string(checkpoint->t_ns));
        auto restored = resumed_replay(logs, *index, checkpoint->t_ns);
        runtime::Session& b = *restored.session;
        runtime::restore_checkpoint(b, *checkpoint);
        const auto out_b = play_recorded(b);
        if (expect_continues_as(a, k, b, *out_b)) ++checked;
        EXPECT_EQ(rings(b), rings(*a.replay.session));
    }
    EXPECT_GE(checked, 2u) << "alarms fire after the checkpoints";
}

// The engine keeps its state in one struct (runtime/engine.h), which a checkpoint copies
// whole: a restored engine has every counter of the one it was saved from, the count of
// late samples among them (the member-by-member copy before had left that one out), and
// the staleness and data time it goes on from.
TEST(Checkpoint, ARestoredEngineHasEveryCounterAndFlagOfTheSavedOne) {
    constexpr std::int64_t kMs = 1'000'000;
    models::SignalRegistry registry;
    (void)registry.add({.name = "a", .expected_period_ns = 100 * kMs});
    (void)registry.add({.name = "b", .expected_period_ns = 100 * kMs});
    const auto sample = [](std::int64_t t_ms, models::SignalId id) {
        return models::Sample{t_ms * kMs, 1.0, id, models::Quality::good()};
    };
    runtime::Engine saved_from(registry, runtime::EngineConfig{});
    const std::vector<models::Sample> batch = {
        sample(0, 0),   sample(0, 1), sample(100, 0), models::as_late(sample(50, 0)),
        sample(90, 0),     // older than a's newest: out of order
        sample(200, 9),    // no such signal
        sample(1000, 0)};  // b, silent since 0 ms, is stale by now
    ASSERT_TRUE(saved_from.sink().push(batch));
    saved_from.step(runtime::kDataDriven);
    const auto saved = saved_from.save_state(60'000 * kMs);

    runtime::Engine restored(registry, runtime::EngineConfig{});
    restored.restore_state(*saved);
    const runtime::EngineStats before = saved_from.stats(), after = restored.stats();
    EXPECT_EQ(after.appended, before.appended);
    EXPECT_EQ(after.appended, 4u);
    EXPECT_EQ(after.unknown_signal, 1u);
    EXPECT_EQ(after.out_of_order, 1u);
    EXPECT_EQ(after.data_time_ns, 1000 * kMs);
    EXPECT_EQ(restored.late_samples(), 1u);
    EXPECT_EQ(restored.data_time(), saved_from.data_time());
    EXPECT_TRUE(restored.model().is_stale(1));
    EXPECT_FALSE(restored.model().is_stale(0));
}

TEST(Checkpoint, AtOrBeforeFindsTheLatestCheckpointNotAfterTheTime) {
    fovea::testing::TempDir dir("checkpoint_find");
    const runtime::app::ReplayLogs logs = simulated_log(dir, "--for 25s");
    auto replay = open_replay(logs);
    runtime::Checkpointer checkpointer(*replay.session, {.every_ns = 10'000'000'000});
    replay.session->engine().add_observer(checkpointer);
    play(*replay.session);
    ASSERT_EQ(checkpointer.size(), 3u) << "the first tick, 10 s and 20 s";
    EXPECT_EQ(checkpointer.at_or_before(9'999'999'999)->t_ns, 10'000'000);
    EXPECT_EQ(checkpointer.at_or_before(10'000'000'000)->t_ns, 10'000'000'000);
    EXPECT_EQ(checkpointer.at_or_before(60'000'000'000)->t_ns, 20'000'000'000);
    EXPECT_FALSE(checkpointer.at_or_before(0));

    // Bounded: beyond max_count every other one goes and the spacing doubles, so the
    // whole log stays covered.
    auto again = open_replay(logs);
    runtime::Checkpointer thinned(*again.session, {.every_ns = 1'000'000'000, .max_count = 8});
    again.session->engine().add_observer(thinned);
    play(*again.session);
    const auto all = thinned.all();
    ASSERT_LE(all.size(), 8u);
    ASSERT_GE(all.size(), 4u);
    EXPECT_EQ(all.front().t_ns, 10'000'000);
    EXPECT_GE(all.back().t_ns, 16'000'000'000);
    for (std::size_t i = 1; i < all.size(); ++i) EXPECT_LT(all[i - 1].t_ns, all[i].t_ns);
}

// Everything a session's checkpoint file holds for its state now: compared whole, two
// sessions in the same state give the same bytes.
std::string state_bytes(runtime::Session& session, const runtime::CheckpointKey& key) {
    return runtime::format_checkpoints(key, {0, {runtime::take_checkpoint(session, 0)}});
}

// Checkpoints written to bytes and read back into a fresh session of the project restore
// the state exactly: from there B gives A's rows, samples and staleness changes, and at the
// end A and B are in the same state, byte for byte, with the same snapshots. A member the
// file left out would differ by then (the alarms' KPI windows, timers, rate histories and
// DOI smoothing all act on the rows or the snapshots of the 4-minute scenario).
TEST(CheckpointFile, ReadBackCheckpointsRestoreTheStateExactly) {
    fovea::testing::TempDir dir("checkpoint_file");
    const runtime::app::ReplayLogs logs = simulated_log(dir);
    const Straight a = play_straight(
        logs, [](const runtime::Project&) { return runtime::kept_checkpoint_options(); });
    runtime::Session& session_a = *a.replay.session;
    const auto taken = a.checkpointer->all();
    ASSERT_GE(taken.size(), 23u) << "every 10 s of the 4-minute log";

    const auto key = runtime::checkpoint_key(session_a.project(), logs.can_logs, {});
    ASSERT_TRUE(key) << key.error().str();
    const std::string bytes = runtime::format_checkpoints(*key, {7, taken});
    auto index = adapters::can::build_log_index(logs.can_logs[0]);
    ASSERT_TRUE(index) << index.error().str();
    std::size_t checked = 0;
    for (std::size_t k : {std::size_t{5}, std::size_t{12}, taken.size() - 3}) {
        SCOPED_TRACE("checkpoint at " + std::to_string(taken[k].t_ns));
        auto restored = resumed_replay(logs, *index, taken[k].t_ns);
        runtime::Session& b = *restored.session;
        auto read = runtime::parse_checkpoints(bytes, *key, b);
        ASSERT_TRUE(read) << read.error();
        EXPECT_EQ(read->start_ns, 7);
        ASSERT_EQ(read->checkpoints.size(), taken.size());
        // What is read writes the same bytes again.
        EXPECT_EQ(runtime::format_checkpoints(*key, *read), bytes);
        const runtime::Checkpoint& checkpoint = read->checkpoints[k];
        ASSERT_EQ(checkpoint.t_ns, taken[k].t_ns);
        runtime::restore_checkpoint(b, checkpoint);
        const auto out_b = play_recorded(b);
        if (expect_continues_as(a, k, b, *out_b)) ++checked;
        EXPECT_EQ(state_bytes(b, *key), state_bytes(session_a, *key));
    }
    EXPECT_GE(checked, 2u) << "alarms fire after the checkpoints";
}

// A file is used only for the replay it was made by, and only whole: another project or
// changed logs, a damaged byte, a cut-off file or another format version are refused with
// the reason; read_checkpoints() finds the file keep_checkpoints() wrote beside the log.
TEST(CheckpointFile, FilesOfAnotherReplayOrDamagedOnesAreRefused) {
    fovea::testing::TempDir dir("checkpoint_refused");
    const runtime::app::ReplayLogs logs = simulated_log(dir, "--for 25s");
    const fs::path log = logs.can_logs[0];
    auto replay = open_replay(logs);
    runtime::Checkpointer checkpointer(*replay.session, runtime::kept_checkpoint_options());
    replay.session->engine().add_observer(checkpointer);
    play(*replay.session);
    const auto key = runtime::checkpoint_key(replay.session->project(), {log}, {});
    ASSERT_TRUE(key) << key.error().str();
    const runtime::KeptCheckpoints kept{0, checkpointer.all()};
    const std::string bytes = runtime::format_checkpoints(*key, kept);

    auto fresh = open_replay(logs);
    const auto refused = [&](std::string_view text, const runtime::CheckpointKey& k) {
        auto read = runtime::parse_checkpoints(text, k, *fresh.session);
        return read ? std::string("accepted") : read.error();
    };
    EXPECT_EQ(refused(bytes, *key), "accepted");
    runtime::CheckpointKey other_project = *key;
    ++other_project.project;
    EXPECT_NE(refused(bytes, other_project).find("another project"), std::string::npos);
    runtime::CheckpointKey touched = *key;
    ++touched.logs[0].mtime_ns;
    EXPECT_NE(refused(bytes, touched).find("the logs changed"), std::string::npos);
    std::string damaged = bytes;
    damaged[damaged.size() / 2] ^= 0x10;
    EXPECT_NE(refused(damaged, *key).find("damaged"), std::string::npos);
    EXPECT_NE(refused(std::string_view(bytes).substr(0, bytes.size() - 9), *key).find("damaged"),
              std::string::npos);
    std::string newer = bytes;
    newer.replace(newer.find(" 1 "), 3, " 9 ");
    EXPECT_NE(refused(newer, *key).find("another version"), std::string::npos);
    EXPECT_NE(refused("garbage", *key).find("not a checkpoint file"), std::string::npos);

    const auto file = runtime::keep_checkpoints(log, *key, kept);
    ASSERT_TRUE(file) << file.error().str();
    EXPECT_EQ(*file, runtime::checkpoints_beside(log));
    const auto read = runtime::read_checkpoints(log, *key, *fresh.session);
    ASSERT_TRUE(read.kept) << read.refused;
    EXPECT_EQ(read.kept->checkpoints.size(), kept.checkpoints.size());
    EXPECT_EQ(read.file, *file);
    const auto not_ours = runtime::read_checkpoints(log, other_project, *fresh.session);
    EXPECT_FALSE(not_ours.kept);
    EXPECT_NE(not_ours.refused.find(file->string() + ": made for another project"),
              std::string::npos)
        << not_ours.refused;
}

}  // namespace
