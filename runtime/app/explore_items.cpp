#include "runtime/app/explore_items.h"

#include <algorithm>
#include <limits>
#include <unordered_map>

#include <fmt/format.h>

#include "instruments/explore/grid.h"
#include "runtime/app/headless_run.h"
#include "runtime/engine.h"

namespace fovea::runtime::app {

namespace {

namespace explore = instruments::explore;

// Feeds the chosen signals' samples to a resampler. Engine thread only; read after the
// session has stopped.
class GridObserver final : public runtime::EngineObserver {
  public:
    GridObserver(std::vector<explore::GridResampler::Signal> signals,
                 std::unordered_map<models::SignalId, std::size_t> columns, std::int64_t period_ns)
        : resampler_(std::move(signals), period_ns), columns_(std::move(columns)) {}

    void on_samples(std::span<const models::Sample> samples) override {
        for (const models::Sample& s : samples) {
            // The data's end is its newest sample of any signal, chosen or not.
            newest_ns_ = std::max(newest_ns_, s.t_ns);
            if (const auto c = columns_.find(s.signal); c != columns_.end())
                resampler_.add(c->second, s.t_ns, s.value);
        }
    }
    explore::GridData finish() { return resampler_.finish(newest_ns_); }

  private:
    explore::GridResampler resampler_;
    std::unordered_map<models::SignalId, std::size_t> columns_;
    std::int64_t newest_ns_ = std::numeric_limits<std::int64_t>::min();
};

}  // namespace

models::Expected<ExploreItems, std::string> replay_items(
    std::unique_ptr<runtime::Session> session_from_logs, const ReplayLogs& logs,
    const std::vector<std::string>& signals, std::int64_t period_ns, bool interruptible,
    std::stop_token cancel) {
    const models::SignalRegistry& registry = session_from_logs->registry();
    std::vector<explore::GridResampler::Signal> columns;
    std::unordered_map<models::SignalId, std::size_t> ids;
    for (const std::string& name : signals) {
        const auto id = registry.find(name);
        if (!id)
            return models::unexpected(fmt::format("no signal '{}' in {}", name,
                                                  session_from_logs->project().file.string()));
        if (ids.contains(*id)) continue;  // an axis may repeat; the grid holds it once
        ids.emplace(*id, columns.size());
        columns.push_back({name, registry.info(*id).unit});
    }
    GridObserver observer(std::move(columns), std::move(ids), period_ns);
    auto made = make_replay(std::move(session_from_logs), logs, nullptr);
    if (!made) return models::unexpected(made.error().str());
    Replay& replay = *made;
    replay.session->engine().add_observer(observer);
    // A stop request wakes the run, which then ends as reached (and stops the session).
    const std::stop_callback wake(cancel, [&replay] { replay.session->wake(); });
    const RunOutcome outcome = run_session(
        *replay.session,
        {.interruptible = interruptible, .reached = [&cancel] { return cancel.stop_requested(); }});
    if (outcome.end == RunEnd::Reached) return models::unexpected(std::string(kCancelled));
    ExploreItems out;
    out.summary = replay.warnings.str() + replay_summary(replay, out.clean);
    auto grid = std::make_shared<const explore::GridData>(observer.finish());
    auto table = explore::ItemTable::select(std::move(grid), signals);
    if (!table) return models::unexpected(table.error());
    out.table = std::move(*table);
    return out;
}

}  // namespace fovea::runtime::app
