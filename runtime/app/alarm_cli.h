#pragma once
// What `fovea run` and `fovea replay` share about alarms: the --alarms journal file,
// the --expect-alarms check against an expected journal, and the end-of-run alarm
// report (states and EEMUA 191 KPIs) on stderr.

#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "runtime/alarms/journal.h"
#include "runtime/session.h"

namespace fovea::runtime::app {

// The journal CSV attached to the session's alarm engine. Open before start().
class JournalFile {
  public:
    // "-" writes to stdout. Returns nullptr and sets `error` when the file cannot be opened.
    static std::unique_ptr<JournalFile> open(runtime::Session& session, const std::string& path,
                                             std::string& error);
    // The journal kept in memory, for text() (nullptr if memory cannot be had).
    static std::unique_ptr<JournalFile> in_memory(runtime::Session& session);
    ~JournalFile();
    // Writes the rest; false after any write error.
    bool finish();
    std::uint64_t rows() const { return writer_->rows(); }
    // An in-memory journal's CSV so far (call after finish()); empty for a file.
    std::string text() const;

  private:
    JournalFile() = default;
    void attach(runtime::Session& session);
    std::FILE* file_ = nullptr;
    char* memory_ = nullptr;  // open_memstream's buffer
    std::size_t memory_size_ = 0;
    std::unique_ptr<alarms::JournalCsvWriter> writer_;
};

// The journal a run must give (--expect-alarms), read before it starts: a file that
// `--alarms` wrote, e.g. from a reference replay.
struct ExpectedJournal {
    std::filesystem::path path;
    std::vector<std::string> lines;  // without line breaks (CRLF tolerated)
    // Returns nullopt and sets `error` when the file cannot be read or is no journal.
    static std::optional<ExpectedJournal> read(const std::filesystem::path& path,
                                               std::string& error);
    // Empty when `journal` (CSV text) has exactly these lines; else what differs, with
    // the expected file's line numbers, for the user.
    std::string differences(const std::string& journal) const;
};

// After the session stopped: whether `checked` (an in-memory journal) has the expected
// lines. Prints that they match, or what differs; returns kOk, kCheckFailed, or
// kInputError when the journal could not be kept. `command` starts the messages.
int check_journal(std::string_view command, const ExpectedJournal& expected, JournalFile& checked);

// After the session stopped: every alarm that is not normal, and the KPIs.
void print_alarm_summary(runtime::Session& session);

}  // namespace fovea::runtime::app
