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

}  // namespace fovea::runtime::app
