#include "runtime/app/replay_checkpoints.h"

#include <algorithm>
#include <chrono>

#include "adapters/can/log_index_file.h"
#include "adapters/can/log_source.h"
#include "adapters/replay/pacer.h"

namespace fovea::runtime::app {

models::Expected<CheckpointKey, models::Diagnostic> replay_key(const Project& project,
                                                               const ReplayLogs& logs) {
    std::vector<std::string> mappings;
    for (const auto& m : logs.bus_map) mappings.push_back(m.log_bus + "=" + m.project_bus);
    return checkpoint_key(project, logs.can_logs, mappings);
}

models::Expected<KeptSummary, models::Diagnostics> keep_replay_checkpoints(
    std::unique_ptr<runtime::Session> session, const ReplayLogs& logs,
    const std::function<void(std::uint64_t bytes)>& progress) {
    models::Diagnostics problems;
    // The key before the replay: a log written while it plays is not the one it read.
    auto key = replay_key(session->project(), logs);
    if (!key) {
        problems.add(key.error());
        return models::unexpected(std::move(problems));
    }
    auto pacer =
        std::make_shared<adapters::replay::ReplayPacer>(adapters::replay::ReplayPacer::kFullSpeed);
    auto made = make_replay(std::move(session), logs, pacer);
    if (!made) return models::unexpected(std::move(made).error());
    runtime::Session& replay = *made->session;
    Checkpointer checkpointer(replay, kept_checkpoint_options());
    replay.engine().add_observer(checkpointer);
    replay.start();
    while (!replay.wait_finished(std::chrono::steady_clock::now() + std::chrono::milliseconds(100)))
        if (progress && made->can) progress(made->can->stats().bytes_read);
    replay.stop();
    if (progress && made->can) progress(made->can->stats().bytes_read);

    const KeptCheckpoints kept{pacer->start().value_or(0), checkpointer.all()};
    auto file = keep_checkpoints(logs.can_logs.front(), *key, kept);
    if (!file) {
        problems.add(file.error());
        return models::unexpected(std::move(problems));
    }
    const std::int64_t every =
        kept.checkpoints.size() > 1 ? kept.checkpoints[1].t_ns - kept.checkpoints[0].t_ns : 0;
    return KeptSummary{*file, kept.checkpoints.size(), every};
}

KeptLookup kept_start(runtime::Session& fresh, const ReplayLogs& logs, std::int64_t offset_ns) {
    KeptLookup lookup;
    if (logs.can_logs.empty()) return lookup;
    auto key = replay_key(fresh.project(), logs);
    if (!key) return lookup;  // the replay itself says what cannot be read
    ReadCheckpoints read = read_checkpoints(logs.can_logs.front(), *key, fresh);
    lookup.refused = std::move(read.refused);
    if (!read.kept) return lookup;
    const std::int64_t target = read.kept->start_ns + offset_ns;
    const auto& all = read.kept->checkpoints;
    const auto after =
        std::lower_bound(all.begin(), all.end(), target,
                         [](const Checkpoint& c, std::int64_t t) { return c.t_ns < t; });
    if (after == all.begin()) return lookup;
    std::vector<adapters::can::LogIndex> indexes;
    for (const auto& log : logs.can_logs) {
        auto kept = adapters::can::load_or_build_index(log);
        if (!kept) return lookup;
        indexes.push_back(std::move(kept->index));
    }
    const Checkpoint& checkpoint = *std::prev(after);
    lookup.start =
        KeptStart{read.kept->start_ns, checkpoint,
                  adapters::can::LogResume{checkpoint.t_ns, std::move(indexes)}, read.file};
    return lookup;
}

}  // namespace fovea::runtime::app
