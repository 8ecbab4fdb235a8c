#include "runtime/report/report_collector.h"

#include <algorithm>

namespace fovea::runtime::report {

ReportCollector::ReportCollector(const models::SignalRegistry& registry,
                                 const std::vector<alarms::Rule>& rules)
    : open_(registry.size()) {
    data_.signals.resize(registry.size());
    data_.traces.resize(registry.size());
    data_.watched.assign(registry.size(), 0);
    for (const alarms::Rule& r : rules)
        for (models::SignalId id : r.signal_ids)
            if (id < data_.watched.size()) data_.watched[id] = 1;
}

void ReportCollector::close(models::SignalId id, std::int64_t until_ns, SignalTime& into) const {
    const Open& o = open_[id];
    if (o.since_ns < 0 || until_ns <= o.since_ns) return;
    const std::int64_t span = until_ns - o.since_ns;
    switch (o.severity) {
        case models::Severity::Good:
            into.good_ns += span;
            break;
        case models::Severity::Uncertain:
            into.uncertain_ns += span;
            break;
        case models::Severity::Bad:
            into.bad_ns += span;
            break;
    }
    if (o.stale) into.stale_ns += span;
}

void ReportCollector::on_samples(std::span<const models::Sample> samples) {
    for (const models::Sample& s : samples) {
        if (s.signal >= open_.size()) continue;  // a data-time mark, not a sample
        SignalTime& st = data_.signals[s.signal];
        Open& o = open_[s.signal];
        close(s.signal, s.t_ns, st);
        if (st.first_ns < 0) st.first_ns = s.t_ns;
        ++st.samples;
        o = {s.t_ns, s.quality.severity, false, o.seen + 1};
        if (data_.first_ns < 0) data_.first_ns = s.t_ns;
        data_.end_ns = std::max(data_.end_ns, s.t_ns);
        if (!data_.watched[s.signal] || (o.seen - 1) % data_.traces[s.signal].keep_every) continue;
        Trace& tr = data_.traces[s.signal];
        tr.t_ns.push_back(s.t_ns);
        tr.values.push_back(s.value);
        if (tr.t_ns.size() >= kMaxTracePoints) {
            // Keep every second point, and from now on every (2k)-th sample.
            std::size_t w = 0;
            for (std::size_t r = 0; r < tr.t_ns.size(); r += 2, ++w)
                tr.t_ns[w] = tr.t_ns[r], tr.values[w] = tr.values[r];
            tr.t_ns.resize(w);
            tr.values.resize(w);
            tr.keep_every *= 2;
        }
    }
}

void ReportCollector::on_staleness(models::SignalId signal, std::int64_t t_ns, bool stale) {
    if (signal >= open_.size() || !stale) return;  // fresh again: the new sample closes it
    SignalTime& st = data_.signals[signal];
    close(signal, t_ns, st);
    Open& o = open_[signal];
    o.since_ns = t_ns;
    o.stale = true;
}

void ReportCollector::on_time(std::int64_t t_ns) {
    if (data_.first_ns < 0) data_.first_ns = t_ns;
    data_.end_ns = std::max(data_.end_ns, t_ns);
}

void ReportCollector::on_journal(const alarms::JournalEntry& entry) {
    data_.journal.push_back(entry);
}

ReportData ReportCollector::data() const {
    ReportData d = data_;
    for (models::SignalId id = 0; id < open_.size(); ++id) close(id, d.end_ns, d.signals[id]);
    return d;
}

}  // namespace fovea::runtime::report
