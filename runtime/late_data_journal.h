#pragma once
// The alarm journal's late_data rows (store and forward, issue #23): for each edge node,
// one row per gap saying that its data from T1 to T2 arrived late, with the number of
// samples. The samples themselves went into the histories (engine.h, late_sample.h)
// and raised no alarm; this row is what the journal keeps of the gap.
// A gap's late samples are collected until the node goes Bad again (a live
// bad/no_communication sample: its death or a lost broker, the start of the next gap) or
// the session ends (finish()); the row is stamped with the data time then, because an
// edge resends its backlog beside its live data and only then is the range known.
// Thread contract: an EngineObserver (engine thread); finish() on the engine thread or
// after it stopped.

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "adapters/sparkplug/group_state.h"
#include "models/sample.h"
#include "runtime/alarms/alarm_engine.h"
#include "runtime/engine.h"

namespace fovea::runtime {

class LateDataJournal final : public EngineObserver {
  public:
    LateDataJournal(std::vector<adapters::sparkplug::NodeSignals> nodes, std::size_t signals,
                    alarms::AlarmEngine& alarms);

    void on_samples(std::span<const models::Sample> samples) override;
    void on_late_samples(std::span<const models::Sample> samples) override;
    void on_time(std::int64_t t_ns) override;
    // Writes the rows of the gaps still open (the end of the session).
    void finish();

  private:
    struct Run {
        std::int64_t first_ns = 0;
        std::int64_t last_ns = 0;
        std::uint64_t samples = 0;
    };
    static constexpr std::uint32_t kNoNode = UINT32_MAX;
    void close(std::uint32_t node, std::int64_t t_ns);

    std::vector<adapters::sparkplug::NodeSignals> nodes_;
    std::vector<std::uint32_t> node_of_;  // per signal
    std::vector<Run> runs_;               // per node; samples == 0: none open
    alarms::AlarmEngine& alarms_;
    std::int64_t now_ = INT64_MIN;
};

}  // namespace fovea::runtime
