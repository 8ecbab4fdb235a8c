#include "runtime/app/run_outputs.h"

#include <cerrno>
#include <cstring>

#include <fmt/format.h>

namespace fovea::runtime::app {

models::Expected<RunOutputs, models::Diagnostic> RunOutputs::attach(runtime::Session& session,
                                                                    const std::string& alarms,
                                                                    bool keep_journal,
                                                                    const std::string& samples) {
    RunOutputs out;
    if (!samples.empty()) {
        out.samples_file.reset(samples == "-" ? stdout : std::fopen(samples.c_str(), "wb"));
        if (!out.samples_file)
            return models::unexpected(models::Diagnostic{
                .message = fmt::format("cannot write '{}': {}", samples, std::strerror(errno))});
        out.samples = std::make_unique<runtime::SampleLogObserver>(session.registry(),
                                                                   out.samples_file.get());
        session.engine().add_observer(*out.samples);
    }
    if (!alarms.empty()) {
        auto opened = JournalFile::open(session, alarms);
        if (!opened) return models::unexpected(opened.error());
        out.journal = std::move(*opened);
    }
    if (keep_journal) {
        auto kept = JournalFile::in_memory(session);
        if (!kept) return models::unexpected(kept.error());
        out.checked = std::move(*kept);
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

models::Expected<void, models::Diagnostic> RunOutputs::attach_report(runtime::Session& session,
                                                                     const std::string& path) {
    if (path.empty()) return {};
    report_file.reset(std::fopen(path.c_str(), "wb"));
    if (!report_file)
        return models::unexpected(models::Diagnostic{
            .message = fmt::format("cannot write '{}': {}", path, std::strerror(errno))});
    report =
        std::make_unique<report::ReportCollector>(session.registry(), session.alarms().rules());
    session.engine().add_observer(*report);
    session.alarms().add_listener(*report);
    return {};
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
