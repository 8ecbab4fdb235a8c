#pragma once
// The alarm journal: one entry per accepted event of every alarm (activations while
// shelved or suppressed included, so nothing is ever lost), plus quality changes of
// alarms that are not normal, first-out marks, flood start/end and late data.
//
// CSV columns: time,signal,rule,from,to,value,quality,priority,event,note
// time in seconds (six decimals, exact), states and events by their stable names
// (alarm_state.h), values in shortest round-trip form: the same input gives the same
// bytes. Rows come in processing order; a row stamped by a delay or the staleness
// check may be up to one engine tick (10 ms) older than the row before it.
// Thread contract: listeners are called on the engine thread.

#include <cstdint>
#include <cstdio>
#include <string>
#include <string_view>
#include <vector>

#include <fmt/format.h>

#include "models/quality.h"
#include "models/sample.h"
#include "models/signal_registry.h"
#include "runtime/alarms/alarm_state.h"
#include "runtime/alarms/rule.h"

namespace fovea::runtime::alarms {

enum class JournalEvent : std::uint8_t {
    // The AlarmEvent values first, in the same order.
    Activate,
    Clear,
    Acknowledge,
    Realarm,
    ShelveOneShot,
    ShelveTimed,
    Unshelve,
    ShelveExpired,
    Suppress,
    Unsuppress,
    RemoveFromService,
    ReturnToService,
    Questionable,  // an input of a non-normal alarm lost Good quality
    QualityGood,   // ... and got it back
    FirstOut,      // this alarm was the first of a flood (EEMUA 191)
    FloodStart,    // rule = kNoRule
    FloodEnd,      // rule = kNoRule
    LateData,      // rule = kNoRule: a node's data of a time range arrived late (store and
                   // forward); value = samples, note = the node and the range
};
std::string_view to_string(JournalEvent e);
inline JournalEvent journal_event(AlarmEvent e) {
    return static_cast<JournalEvent>(e);
}

struct JournalEntry {
    std::int64_t t_ns = 0;
    std::uint32_t rule = kNoRule;
    models::SignalId signal = models::kInvalidSignal;
    AlarmState from = AlarmState::Normal;
    AlarmState to = AlarmState::Normal;
    JournalEvent event = JournalEvent::Activate;
    double value = 0.0;  // flood rows: alarms in the KPI window
    models::Quality quality;
    models::AlarmPriority priority = models::AlarmPriority::Medium;
    std::string note;  // operator and reason, "hidden", "first-out of the flood at 12.5 s" ...
};

class JournalListener {
  public:
    virtual ~JournalListener() = default;
    virtual void on_journal(const JournalEntry& entry) = 0;
};

// Writes the journal as CSV. Rows are buffered; flush() writes them out.
class JournalCsvWriter final : public JournalListener {
  public:
    JournalCsvWriter(const std::vector<Rule>& rules, const models::SignalRegistry& registry,
                     std::FILE* out);
    ~JournalCsvWriter() override;
    void on_journal(const JournalEntry& entry) override;
    bool flush();  // false after any write error
    std::uint64_t rows() const { return rows_; }

    static constexpr std::string_view kHeader =
        "time,signal,rule,from,to,value,quality,priority,event,note\n";
    // One row without its line break, for tests and logs.
    static void format_row(fmt::memory_buffer& out, const JournalEntry& e,
                           const std::vector<Rule>& rules, const models::SignalRegistry& registry);

  private:
    const std::vector<Rule>& rules_;
    const models::SignalRegistry& registry_;
    std::FILE* out_;
    fmt::memory_buffer buffer_;
    std::uint64_t rows_ = 0;
    bool failed_ = false;
};

}  // namespace fovea::runtime::alarms
