#pragma once
// What `fovea run` and `fovea replay` share about alarms: the --alarms journal file,
// the --expect-alarms check against an expected journal, and the end-of-run alarm
// report (states and EEMUA 191 KPIs) on stderr.

#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "models/diagnostic.h"
#include "models/expected.h"
#include "runtime/alarms/journal.h"
#include "runtime/session.h"

namespace fovea::runtime::app {

// The journal CSV attached to the session's alarm engine. Open before start().
class JournalFile {
  public:
    // Which rows it writes, by their time (`fovea replay --from/--to`); empty: every row.
    using KeepTime = std::function<bool(std::int64_t t_ns)>;

    // "-" writes to stdout.
    static models::Expected<std::unique_ptr<JournalFile>, models::Diagnostic> open(
        runtime::Session& session, const std::string& path, KeepTime keep = {});
    // The journal kept in memory, for text().
    static models::Expected<std::unique_ptr<JournalFile>, models::Diagnostic> in_memory(
        runtime::Session& session, KeepTime keep = {});
    ~JournalFile();
    // Writes the rest; false after any write error.
    bool finish();
    std::uint64_t rows() const { return writer_->rows(); }
    // An in-memory journal's CSV so far (call after finish()); empty for a file.
    std::string text() const;

  private:
    JournalFile() = default;
    void attach(runtime::Session& session, KeepTime keep);
    std::FILE* file_ = nullptr;
    char* memory_ = nullptr;  // open_memstream's buffer
    std::size_t memory_size_ = 0;
    std::unique_ptr<alarms::JournalCsvWriter> writer_;
    std::unique_ptr<alarms::JournalListener> kept_rows_;  // between the engine and writer_
};

// How a journal differs from the expected one: the differing lines with the expected
// file's line numbers, for the user (no lines: they agree).
struct JournalDifferences {
    std::size_t lines = 0;
    std::string report;
};

// The journal a run must give (--expect-alarms), read before it starts: a file that
// `--alarms` wrote, e.g. from a reference replay.
// With a tolerance (--tolerance, for a log played onto a bus whose kernel stamps the
// frames anew), rows are the same event when they agree in every field but the time and
// the value (the latest value when a delay ran out depends on the frames' timing) and
// their times, each taken relative to its own journal's first row, differ by at most the
// tolerance.
struct ExpectedJournal {
    std::filesystem::path path;
    std::vector<std::string> lines;  // without line breaks (CRLF tolerated)
    std::int64_t tolerance_ns = 0;   // 0: rows compared byte for byte
    // Errors: the file cannot be read, or is no journal (located at its first line), or,
    // with a tolerance, a row whose time is no time (located at it).
    static models::Expected<ExpectedJournal, models::Diagnostic> read(
        const std::filesystem::path& path, std::int64_t tolerance_ns = 0);
    JournalDifferences compare(const std::string& journal) const;
};

// After the session stopped: whether `checked` (an in-memory journal) has the expected
// lines. Prints that they match, or what differs; returns kOk, kCheckFailed, or
// kInputError when the journal could not be kept. `command` starts the messages.
int check_journal(std::string_view command, const ExpectedJournal& expected, JournalFile& checked);

// After the session stopped: every alarm that is not normal, and the KPIs.
void print_alarm_summary(runtime::Session& session);

}  // namespace fovea::runtime::app
