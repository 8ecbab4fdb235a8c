// fovea index LOG...: builds each log's index ahead of time (adapters/can/log_index.h),
// kept beside the log or in the cache, so that the first seek into it need not read
// the whole log.

#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <CLI/CLI.hpp>

#include "adapters/can/log_index_file.h"
#include "runtime/app/cli.h"
#include "runtime/app/commands.h"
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
            start_only ? " (this log cannot resume at an offset: seeks read from the start)" : "",
            origin_word(kept->origin), kept->file.empty() ? "not kept" : kept->file.string());
        if (kept->file.empty()) status = kInputError;
    }
    return status;
}

}  // namespace

Command declare_index(CLI::App& fovea) {
    auto* command = fovea.add_subcommand(
        "index", "index CAN logs ahead of time (where each part starts, for seeks)");
    auto logs = std::make_shared<std::vector<std::string>>();
    command->add_option("LOG", *logs, "candump, ASC, TRC, BLF or MDF4 logs")->required();
    command->footer(
        "The index of LOG is kept beside it as LOG.fovea-index, or in $XDG_CACHE_HOME/fovea "
        "(~/.cache/fovea) when the log's folder cannot be written. It is reused while the "
        "log's size and modification time stay the same, and rebuilt when they change or the "
        "index is damaged. candump, TRC and ASC logs (by line; with relative timestamps the "
        "time a line counts from too) and BLF logs (by container and object) are indexed "
        "every 4096 frames; MDF4 logs get an index with their frame count and time span, "
        "and seeks in them read from the start.\n\n"
        "On a terminal, a progress line on standard error shows the percent read, MB/s and "
        "the time left.\n\n"
        "example: fovea index drive.log\n\n" +
        std::string(kExitCodes));
    return {command, [logs] { return index_logs(*logs); }};
}

}  // namespace fovea::runtime::app
