// fovea convert: a CAN log of any readable format (candump, ASC, TRC, BLF, MDF4) written
// as candump, ASC or BLF.

#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <CLI/CLI.hpp>

#include "adapters/can/log_format.h"
#include "adapters/can/log_reader.h"
#include "adapters/can/log_writer.h"
#include "runtime/app/cli.h"
#include "runtime/app/commands.h"
#include "runtime/app/terminal_progress.h"

namespace fovea::runtime::app {

namespace can = adapters::can;

namespace {

struct ConvertOptions {
    std::string in;
    std::string out;
    std::string to;  // the output format when not told by OUT's extension
};

void report_reader(const can::LogReader& reader) {
    for (const auto& d : reader.diagnostics().items()) fmt::print(stderr, "{}\n", d.str());
    const auto& s = reader.stats();
    if (s.malformed > reader.diagnostics().items().size())
        fmt::print(stderr, "fovea convert: ... and {} more malformed records\n",
                   s.malformed - reader.diagnostics().items().size());
    if (reader.io_error())
        fmt::print(stderr, "fovea convert: reading failed: {}\n", reader.io_error().message());
}

int convert(const CLI::App& command, const ConvertOptions& o) {
    can::LogFormat format = can::format_for_output(o.out);
    if (!o.to.empty()) {
        const auto named = can::parse_log_format(o.to);
        if (!named || !can::is_writable(*named))
            return usage_error(command, fmt::format("--to {}: choose candump, asc or blf", o.to));
        format = *named;
    }
    auto opened = can::open_log(o.in);
    if (!opened) {
        fmt::print(stderr, "{}\n", opened.error().str());
        return kInputError;
    }
    can::LogReader& reader = **opened;
    auto created = can::create_log_writer(o.out, format, reader.measurement_start_ns());
    if (!created) {
        fmt::print(stderr, "{}\n", created.error().str());
        return kInputError;
    }
    can::LogWriter& writer = **created;
    std::vector<can::CanFrame> batch(4096);
    std::optional<std::int64_t> first_failed;
    std::error_code no_size;  // standard input: no total, no percent
    const std::uint64_t size = o.in == "-" ? 0 : std::filesystem::file_size(o.in, no_size);
    TerminalProgress progress("fovea convert " + o.in, no_size ? 0 : size);
    while (const std::size_t n = reader.read(batch)) {
        for (std::size_t i = 0; i < n; ++i)
            if (!writer.write(batch[i], reader.bus_names()[batch[i].bus]) && !first_failed)
                first_failed = batch[i].t_ns;
        progress.update(reader.stats().bytes);
    }
    progress.finish();
    const bool written = writer.finish();
    report_reader(reader);
    for (const auto& [bus, channel] : writer.channels())
        if (bus != std::to_string(channel))
            fmt::print(stderr, "fovea convert: bus {} is channel {} in {}\n", bus, channel, o.out);
    if (writer.frames_failed() > 0)
        fmt::print(stderr, "{}: error: {} frames could not be written (the first at {} ns: {})\n",
                   o.out, writer.frames_failed(), *first_failed,
                   written ? "before the log's start time" : "writing failed");
    else if (!written)
        fmt::print(stderr, "{}: error: writing the log failed\n", o.out);
    fmt::print(stderr, "fovea convert: {} frames from {} ({}) to {} ({})\n",
               writer.frames_written(), o.in, can::log_format_name(reader.format()), o.out,
               can::log_format_name(format));
    const bool ok = written && writer.frames_failed() == 0 && reader.stats().malformed == 0 &&
                    !reader.io_error();
    return ok ? kOk : kInputError;
}

}  // namespace

Command declare_convert(CLI::App& fovea) {
    auto* command = fovea.add_subcommand("convert", "convert a CAN log to candump, ASC or BLF");
    auto o = std::make_shared<ConvertOptions>();
    command
        ->add_option("IN", o->in,
                     "a candump, Vector ASC, PEAK TRC, Vector BLF or ASAM MDF4 log, told by its "
                     "content; - for standard input (text formats)")
        ->required();
    command
        ->add_option("OUT", o->out,
                     "the log to write: .blf is BLF, .asc is ASC, anything else candump -l; - "
                     "for standard output (candump, ASC)")
        ->required();
    command->add_option("--to", o->to, "write this format whatever OUT's extension")
        ->type_name("candump|asc|blf");
    command->footer(
        "Every frame is kept: time (candump and ASC to the microsecond, BLF to the "
        "nanosecond), bus, ID, flags, length and data. ASC and BLF number their channels: "
        "buses named by a number (as ASC, TRC, BLF and MDF4 name theirs) keep it, others get "
        "the next free number, printed on standard error. Malformed records of IN are "
        "reported as file:line:col or file:offset and make the exit code 1. On a terminal, a "
        "progress line on standard error shows the percent read, MB/s and the time left.\n\n"
        "examples: fovea convert drive.blf drive.log\n"
        "          fovea convert 00000001.MF4 trace.asc\n"
        "          candump -L can0 | fovea convert - capture.blf\n\n" +
        std::string(kExitCodes));
    return {command, [command, o] { return convert(*command, *o); }};
}

}  // namespace fovea::runtime::app
