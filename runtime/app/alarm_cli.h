#pragma once
// What `fovea run` and `fovea replay` share about alarms: the --alarms journal file
// and the end-of-run alarm report (states and EEMUA 191 KPIs) on stderr.

#include <cstdio>
#include <memory>
#include <string>

#include "runtime/alarms/journal.h"
#include "runtime/session.h"

namespace fovea::app {

// The journal CSV attached to the session's alarm engine. Open before start().
class JournalFile {
  public:
    // "-" writes to stdout. Returns nullptr and sets `error` when the file cannot be opened.
    static std::unique_ptr<JournalFile> open(runtime::Session& session, const std::string& path,
                                             std::string& error);
    ~JournalFile();
    // Writes the rest; false after any write error.
    bool finish();
    std::uint64_t rows() const { return writer_->rows(); }

  private:
    JournalFile() = default;
    std::FILE* file_ = nullptr;
    std::unique_ptr<alarms::JournalCsvWriter> writer_;
};

// After the session stopped: every alarm that is not normal, and the KPIs.
void print_alarm_summary(runtime::Session& session);

}  // namespace fovea::app
