#pragma once
// `fovea replay --report report.html`: one self-contained HTML file (no scripts, no
// network; plots are inline SVG) that sums up a replay for an engineer: the alarm
// timeline per rule, the alarm KPIs of EEMUA 191 / ISA-18.2 against their targets, the
// most frequent, chattering and standing alarms, each activation's trace of its signal,
// every signal's data quality over time, and what the logs held that was not data.
// Every section has an id (summary, timeline, kpis, frequent, chattering, standing,
// traces, quality, source) so tools and tests can find it.
// Thread contract: a pure function of its input.

#include <cstdint>
#include <string>
#include <vector>

#include "models/signal_registry.h"
#include "runtime/alarms/alarm_config.h"
#include "runtime/alarms/kpi.h"
#include "runtime/alarms/rule.h"
#include "runtime/report/report_collector.h"

namespace fovea::runtime::report {

// What the replay's source read (the CAN log reader and decoder, or a sample log).
struct SourceCounts {
    std::vector<std::string> logs;
    std::uint64_t frames = 0;           // records read (frames, or sample rows)
    std::uint64_t samples = 0;          // samples they gave
    std::uint64_t unknown_frames = 0;   // IDs no DBC message has
    std::uint64_t unmapped_frames = 0;  // on buses the project does not map
    std::uint64_t malformed = 0;        // lines or records that could not be read
    std::uint64_t out_of_order = 0;     // samples older than their signal's last, dropped
};

struct ReportInput {
    std::string project;
    const ReportData* data = nullptr;
    const std::vector<alarms::Rule>* rules = nullptr;
    const models::SignalRegistry* registry = nullptr;
    alarms::AlarmSettings settings;
    alarms::KpiView kpis;
    std::vector<std::uint64_t> annunciations;  // per rule, as the KPI tracker counted them
    SourceCounts source;
    std::int64_t trace_margin_ns = 30'000'000'000;  // shown before and after an activation
    std::size_t max_traces = 50;                    // activations with a trace, the first ones
};

std::string html_report(const ReportInput& in);

}  // namespace fovea::runtime::report
