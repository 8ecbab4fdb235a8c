#include "runtime/late_data_journal.h"

#include <algorithm>

#include <fmt/format.h>

#include "adapters/replay/sample_log_format.h"

namespace fovea::runtime {

namespace {

std::string seconds(std::int64_t t_ns) {
    fmt::memory_buffer out;
    adapters::replay::append_seconds(out, t_ns);
    return fmt::to_string(out);
}

}  // namespace

LateDataJournal::LateDataJournal(std::vector<adapters::sparkplug::NodeSignals> nodes,
                                 std::size_t signals, alarms::AlarmEngine& alarms)
    : nodes_(std::move(nodes)), node_of_(signals, kNoNode), runs_(nodes_.size()), alarms_(alarms) {
    for (std::uint32_t n = 0; n < nodes_.size(); ++n)
        for (const models::SignalId id : nodes_[n].signals)
            if (id < node_of_.size()) node_of_[id] = n;
}

void LateDataJournal::on_samples(std::span<const models::Sample> samples) {
    for (const models::Sample& s : samples) {
        now_ = std::max(now_, s.t_ns);
        // A node that goes Bad for want of communication starts its next gap.
        if (s.quality.is_bad() && s.quality.reason == models::QualityReason::NoCommunication &&
            s.signal < node_of_.size() && node_of_[s.signal] != kNoNode)
            close(node_of_[s.signal], s.t_ns);
    }
}

void LateDataJournal::on_late_samples(std::span<const models::Sample> samples) {
    for (const models::Sample& s : samples) {
        if (s.signal >= node_of_.size() || node_of_[s.signal] == kNoNode) continue;
        Run& run = runs_[node_of_[s.signal]];
        if (run.samples == 0) run.first_ns = run.last_ns = s.t_ns;
        run.first_ns = std::min(run.first_ns, s.t_ns);
        run.last_ns = std::max(run.last_ns, s.t_ns);
        ++run.samples;
    }
}

void LateDataJournal::on_time(std::int64_t t_ns) {
    now_ = std::max(now_, t_ns);
}

void LateDataJournal::finish() {
    for (std::uint32_t n = 0; n < runs_.size(); ++n) close(n, now_);
}

void LateDataJournal::close(std::uint32_t node, std::int64_t t_ns) {
    Run& run = runs_[node];
    if (run.samples == 0) return;
    alarms::JournalEntry row;
    row.t_ns = std::max(t_ns, now_);
    row.rule = alarms::kNoRule;
    row.event = alarms::JournalEvent::LateData;
    row.value = static_cast<double>(run.samples);
    row.note =
        fmt::format("node '{}': data from {} s to {} s arrived late ({} samples)",
                    nodes_[node].node, seconds(run.first_ns), seconds(run.last_ns), run.samples);
    alarms_.journal(row);
    run = {};
}

}  // namespace fovea::runtime
