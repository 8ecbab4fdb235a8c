#include "runtime/app/run_outputs.h"

#include <cerrno>
#include <cstring>

#include <fmt/format.h>

#include "runtime/app/cli_values.h"

namespace fovea::runtime::app {

void declare_output_options(CLI::App& command, OutputOptions& o, const OutputHelp& help) {
    command.add_option("--samples", o.samples, std::string(help.samples))->type_name("out.csv");
    command
        .add_option("--alarms", o.alarms,
                    "write the alarm journal "
                    "(time,signal,rule,from,to,value,quality,priority,event,note)")
        ->type_name("out.csv");
    if (!help.expect_alarms.empty()) {
        CLI::Option* expect =
            command.add_option("--expect-alarms", o.expect_alarms, std::string(help.expect_alarms))
                ->type_name("expected.csv");
        command
            .add_option("--tolerance", o.tolerance_ns,
                        "with --expect-alarms: rows match when all but their times and values "
                        "agree and their times, each from its journal's first row, differ by "
                        "at most this (a log played onto a bus, whose kernel stamps frames "
                        "anew)")
            ->type_name("DURATION")
            ->transform(duration_ns("50ms, 1s", false))
            ->needs(expect);  // a usage error (exit 2) without it
    }
    if (help.report)
        command
            .add_option("--report", o.report,
                        "write a batch report: one self-contained HTML file with the alarm "
                        "timeline, the alarm KPIs, the most frequent, chattering and standing "
                        "alarms, each activation's trace, data quality per signal and what the "
                        "logs held that was not data")
            ->type_name("report.html");
}

models::Expected<std::optional<ExpectedJournal>, models::Diagnostic> read_expected(
    const OutputOptions& o) {
    if (o.expect_alarms.empty()) return std::optional<ExpectedJournal>();
    auto read = ExpectedJournal::read(o.expect_alarms, o.tolerance_ns);
    if (!read) return models::unexpected(std::move(read).error());
    return std::optional<ExpectedJournal>(std::move(*read));
}

models::Expected<RunOutputs, models::Diagnostic> RunOutputs::attach(
    runtime::Session& session, const OutputOptions& o,
    const std::optional<ExpectedJournal>& expected, const JournalFile::KeepTime& keep) {
    const std::string& samples = o.samples;
    const std::string& alarms = o.alarms;
    const bool keep_journal = expected.has_value();
    RunOutputs out;
    if (!samples.empty()) {
        out.samples_file.reset(samples == "-" ? stdout : std::fopen(samples.c_str(), "wb"));
        if (!out.samples_file)
            return models::unexpected(models::Diagnostic{
                .message = fmt::format("cannot write '{}': {}", samples, std::strerror(errno))});
        // Only Sparkplug buses deliver late samples (store and forward): their logs say
        // which, other logs keep the five fields.
        const auto arrival = session.project().sparkplug_buses.empty()
                                 ? adapters::replay::ArrivalColumn::Without
                                 : adapters::replay::ArrivalColumn::With;
        out.samples = std::make_unique<runtime::SampleLogObserver>(
            session.registry(), out.samples_file.get(), arrival, keep);
        session.engine().add_observer(*out.samples);
    }
    if (!alarms.empty()) {
        auto opened = JournalFile::open(session, alarms, keep);
        if (!opened) return models::unexpected(opened.error());
        out.journal = std::move(*opened);
    }
    if (keep_journal) {
        auto kept = JournalFile::in_memory(session, keep);
        if (!kept) return models::unexpected(kept.error());
        out.checked = std::move(*kept);
    }
    if (!o.report.empty()) {
        out.report_file.reset(std::fopen(o.report.c_str(), "wb"));
        if (!out.report_file)
            return models::unexpected(models::Diagnostic{
                .message = fmt::format("cannot write '{}': {}", o.report, std::strerror(errno))});
        out.report =
            std::make_unique<report::ReportCollector>(session.registry(), session.alarms().rules());
        session.engine().add_observer(*out.report);
        session.alarms().add_listener(*out.report);
    }
    return out;
}

bool RunOutputs::finish(std::string_view command) {
    bool ok = true;
    if (journal && !journal->finish()) {
        fmt::print(stderr, "{}: writing the alarm journal failed: {}\n", command,
                   std::strerror(errno));
        ok = false;
    }
    if (samples && !samples->flush()) {
        fmt::print(stderr, "{}: writing the samples failed: {}\n", command, std::strerror(errno));
        ok = false;
    }
    return ok;
}

bool RunOutputs::write_report(runtime::Session& session, report::SourceCounts source,
                              std::string_view command) {
    if (!report) return true;
    // The engine thread has stopped: the alarm engine's state is ours to read.
    auto& alarms = session.alarms();
    alarms.publish();
    const report::ReportData data = report->data();
    report::ReportInput in{.project = session.project().name,
                           .data = &data,
                           .rules = &alarms.rules(),
                           .registry = &session.registry(),
                           .settings = session.project().alarm_settings,
                           .kpis = alarms.snapshot()->kpis,
                           .source = std::move(source)};
    for (std::uint32_t r = 0; r < alarms.rules().size(); ++r)
        in.annunciations.push_back(alarms.kpis().annunciations(r));
    const std::string html = report::html_report(in);
    const bool ok = std::fwrite(html.data(), 1, html.size(), report_file.get()) == html.size() &&
                    std::fflush(report_file.get()) == 0;
    if (!ok)
        fmt::print(stderr, "{}: writing the report failed: {}\n", command, std::strerror(errno));
    return ok;
}

}  // namespace fovea::runtime::app
