#pragma once
// What a headless run or replay writes as it goes: the --alarms journal, the journal kept
// in memory for --expect-alarms, the --samples CSV and the --report. Declared once for
// `run`, `replay` and `edge`; attached to the session before it starts, finished after it
// stopped.

#include <cstdio>
#include <memory>
#include <optional>
#include <string>
#include <string_view>

#include <CLI/CLI.hpp>

#include "models/diagnostic.h"
#include "models/expected.h"
#include "runtime/app/alarm_cli.h"
#include "runtime/report/html_report.h"
#include "runtime/report/report_collector.h"
#include "runtime/sample_log_observer.h"
#include "runtime/session.h"

namespace fovea::runtime::app {

// The output options as given; empty: not asked for.
struct OutputOptions {
    std::string alarms, expect_alarms, samples, report;
    std::int64_t tolerance_ns = 0;  // --tolerance, with --expect-alarms
    bool any() const {
        return !alarms.empty() || !expect_alarms.empty() || !samples.empty() || !report.empty();
    }
};

// What each command offers and how its help words them.
struct OutputHelp {
    std::string_view samples;        // what --samples writes
    std::string_view expect_alarms;  // empty: no --expect-alarms
    bool report = false;             // --report (a replay's batch report)
};
void declare_output_options(CLI::App& command, OutputOptions& o, const OutputHelp& help);

// --expect-alarms, read before the run so that a bad file fails before anything starts.
models::Expected<std::optional<ExpectedJournal>, models::Diagnostic> read_expected(
    const OutputOptions& o);

struct RunOutputs {
    struct FileCloser {
        void operator()(std::FILE* f) const {
            if (f && f != stdout) std::fclose(f);
        }
    };

    std::unique_ptr<JournalFile> journal;  // --alarms
    std::unique_ptr<JournalFile> checked;  // kept in memory for --expect-alarms
    std::unique_ptr<std::FILE, FileCloser> samples_file;
    std::unique_ptr<runtime::SampleLogObserver> samples;  // --samples

    // Empty paths attach nothing; "-" writes to stdout. The journal is kept in memory
    // when `expected` is given. Errors: a file that cannot be written, no memory for the
    // kept journal.
    // With `keep` given, the journals and --samples hold only the rows whose time it
    // accepts (`fovea replay --from/--to`).
    static models::Expected<RunOutputs, models::Diagnostic> attach(
        runtime::Session& session, const OutputOptions& o,
        const std::optional<ExpectedJournal>& expected, const JournalFile::KeepTime& keep = {});
    // Writes the rest. False, after saying what failed (messages start with `command`),
    // when a write failed.
    bool finish(std::string_view command);

    // --report (html_report.h): the collector, attached before the start; the file is
    // opened at once, so a path that cannot be written fails before the replay.
    std::unique_ptr<report::ReportCollector> report;
    std::unique_ptr<std::FILE, FileCloser> report_file;
    // After the session stopped: writes the report (nothing without --report). False,
    // after saying so, when the write failed.
    bool write_report(runtime::Session& session, report::SourceCounts source,
                      std::string_view command);
};

}  // namespace fovea::runtime::app
