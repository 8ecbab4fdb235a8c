#pragma once
// What a batch report (html_report.h) needs from a replay, gathered as it runs: every
// alarm journal entry, the traces of the signals the alarm rules watch, and how long each
// signal's value was good, uncertain, bad or stale.
// Thread contract: an EngineObserver and JournalListener, engine thread only; data() once
// the engine has stopped.

#include <cstdint>
#include <span>
#include <vector>

#include "models/sample.h"
#include "models/signal_registry.h"
#include "runtime/alarms/journal.h"
#include "runtime/alarms/rule.h"
#include "runtime/engine.h"

namespace fovea::runtime::report {

// Data time a signal spent in each state, between its first sample and the end.
struct SignalTime {
    std::uint64_t samples = 0;
    std::int64_t first_ns = -1;  // -1: never heard
    std::int64_t good_ns = 0, uncertain_ns = 0, bad_ns = 0;
    std::int64_t stale_ns = 0;  // part of the above: no update within its period
};

// One watched signal's samples in time order. A long log keeps every k-th sample, k
// doubling whenever kMaxTracePoints is reached, so memory stays bounded.
struct Trace {
    std::vector<std::int64_t> t_ns;
    std::vector<double> values;
    std::uint32_t keep_every = 1;
};
inline constexpr std::size_t kMaxTracePoints = 1u << 18;

struct ReportData {
    std::vector<alarms::JournalEntry> journal;
    std::vector<SignalTime> signals;          // by SignalId
    std::vector<Trace> traces;                // by SignalId; empty for unwatched signals
    std::vector<char> watched;                // by SignalId: an alarm rule reads it
    std::int64_t first_ns = -1, end_ns = -1;  // data time seen
};

class ReportCollector final : public EngineObserver, public alarms::JournalListener {
  public:
    ReportCollector(const models::SignalRegistry& registry, const std::vector<alarms::Rule>& rules);

    void on_samples(std::span<const models::Sample> samples) override;
    void on_staleness(models::SignalId signal, std::int64_t t_ns, bool stale) override;
    void on_time(std::int64_t t_ns) override;
    void on_journal(const alarms::JournalEntry& entry) override;

    // The data up to the last time seen, with every signal's open interval closed there.
    ReportData data() const;

  private:
    struct Open {
        std::int64_t since_ns = -1;  // the last sample (or the start of staleness)
        models::Severity severity = models::Severity::Good;
        bool stale = false;
        std::uint64_t seen = 0;  // samples offered to the trace (for keep_every)
    };
    void close(models::SignalId id, std::int64_t until_ns, SignalTime& into) const;

    ReportData data_;
    std::vector<Open> open_;
};

}  // namespace fovea::runtime::report
