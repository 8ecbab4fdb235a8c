// fovea index LOG...: builds each log's index ahead of time (adapters/can/log_index.h),
// kept beside the log or in the cache, so that the first seek into it need not read
// the whole log; with --project, also the checkpoints of a replay of the logs in that
// project (runtime/checkpoint_file.h), so `fovea replay --from` starts near its target.

#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <CLI/CLI.hpp>

#include "adapters/can/log_index_file.h"
#include "runtime/app/cli.h"
#include "runtime/app/cli_values.h"
#include "runtime/app/commands.h"
#include "runtime/app/dbc_options.h"
#include "runtime/app/replay_checkpoints.h"
#include "runtime/app/replay_setup.h"
#include "runtime/app/terminal_progress.h"

namespace fovea::runtime::app {

namespace can = adapters::can;

namespace {

std::string_view origin_word(can::KeptIndex::Origin origin) {
    switch (origin) {
        case can::KeptIndex::Origin::Reused:
            return "up to date";
        case can::KeptIndex::Origin::Built:
            return "built";
        case can::KeptIndex::Origin::Rebuilt:
            return "rebuilt";
    }
    return "?";
}

int index_logs(const std::vector<std::string>& logs) {
    int status = kOk;
    for (const std::string& log : logs) {
        std::error_code ec;
        const std::uint64_t size = std::filesystem::file_size(log, ec);
        TerminalProgress progress("fovea index " + log, ec ? 0 : size);
        auto kept =
            can::load_or_build_index(log, [&](std::uint64_t bytes) { progress.update(bytes); });
        progress.finish();
        if (!kept) {
            fmt::print(stderr, "{}\n", kept.error().str());
            status = kInputError;
            continue;
        }
        const can::LogIndex& index = kept->index;
        if (!kept->note.empty()) fmt::print(stderr, "fovea index: {}\n", kept->note);
        const bool start_only = index.entries.size() == 1 && index.frames > can::kFramesPerEntry;
        fmt::print(
            "{}: {}, {} frames, {} {}{}; index {}: {}\n", log, can::log_format_name(index.format),
            index.frames, index.entries.size(), index.entries.size() == 1 ? "entry" : "entries",
            start_only ? " (no place to resume at after the start: seeks read from the start)" : "",
            origin_word(kept->origin), kept->file.empty() ? "not kept" : kept->file.string());
        if (kept->file.empty()) status = kInputError;
    }
    return status;
}

// --project: one replay of all the logs (merged by time, as `fovea replay` plays them).
int keep_checkpoints_of(const std::string& project, const std::vector<std::string>& log_names,
                        const std::vector<std::string>& buses) {
    const std::vector<std::filesystem::path> logs(log_names.begin(), log_names.end());
    const auto sorted = sort_logs(logs, buses);
    if (!sorted) {
        fmt::print(stderr, "fovea index: {}\n", sorted.error().message);
        return kUsageError;
    }
    if (!sorted->sample_logs.empty()) {
        fmt::print(stderr,
                   "fovea index: --project takes CAN logs only (a sample log has no index)\n");
        return kUsageError;
    }
    auto session = open_session(project, {}, logs, {.sources_from_logs = true});
    if (!session) {
        fmt::print(stderr, "{}", session.error().str());
        return kInputError;
    }
    std::uint64_t total = 0;
    for (const auto& log : logs) {
        std::error_code no_size;
        total += std::filesystem::file_size(log, no_size);
    }
    TerminalProgress progress("fovea index --project " + logs.front().string(), total);
    auto kept = keep_replay_checkpoints(std::move(*session), *sorted,
                                        [&](std::uint64_t bytes) { progress.update(bytes); });
    progress.finish();
    if (!kept) {
        fmt::print(stderr, "{}", kept.error().str());
        return kInputError;
    }
    fmt::print("{}: {} checkpoints of {}, every {:.0f} s of data time; kept in {}\n",
               logs.front().string(), kept->count, project, kept->every_ns / 1e9,
               kept->file.string());
    return kOk;
}

}  // namespace

Command declare_index(CLI::App& fovea) {
    auto* command = fovea.add_subcommand(
        "index", "index CAN logs ahead of time (where each part starts, for seeks)");
    auto logs = std::make_shared<std::vector<std::string>>();
    auto project = std::make_shared<std::string>();
    auto buses = std::make_shared<std::vector<std::string>>();
    command->add_option("LOG", *logs, "candump, ASC, TRC, BLF or MDF4 logs")->required();
    command->add_option("--project", *project,
                        "also keep the checkpoints of a replay of the logs in this project, "
                        "for `fovea replay PROJECT --from`");
    repeatable(command->add_option("--bus", *buses,
                                   "with --project: as for `fovea replay` (the checkpoints are "
                                   "for replays with the same --bus)"))
        ->type_name("LOGBUS=PROJECTBUS");
    command->footer(
        "The index of LOG is kept beside it as LOG.fovea-index, or in $XDG_CACHE_HOME/fovea "
        "(~/.cache/fovea) when the log's folder cannot be written. It is reused while the "
        "log's size and modification time stay the same, and rebuilt when they change or the "
        "index is damaged. candump, TRC and ASC logs (by line; with relative timestamps the "
        "time a line counts from too), BLF logs (by container and object) and MDF4 logs (by "
        "each data group's record position and reorder window) are indexed every 4096 "
        "frames.\n\n"
        "With --project, the logs are then replayed once in PROJECT at full speed, and the "
        "state of its engine, alarms and DOI is kept every 10 s of data time (up to 1024 "
        "checkpoints; further apart on longer logs) in LOG.fovea-checkpoints beside the first "
        "log, or in the cache. `fovea replay PROJECT --from T` and the replay window start "
        "from the latest one before T. They are used only while the logs, the project file, its "
        "DBCs and shelving file and the --bus mappings are those they were kept for; else the "
        "replay says why on standard error and plays from the start.\n\n"
        "On a terminal, a progress line on standard error shows the percent read, MB/s and "
        "the time left.\n\n"
        "examples: fovea index drive.log\n"
        "          fovea index --project car.toml drive.log\n\n" +
        std::string(kExitCodes));
    return {command, [logs, project, buses] {
                const int status = index_logs(*logs);
                if (status != kOk || project->empty()) return status;
                return keep_checkpoints_of(*project, *logs, *buses);
            }};
}

}  // namespace fovea::runtime::app
