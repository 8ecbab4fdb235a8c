// fovea decode: CAN logs (candump, ASC, TRC, BLF, MDF4) to CSV, decoded with DBC files or as raw
// frames.

#include <cstdio>
#include <cstring>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <CLI/CLI.hpp>

#include "adapters/can/decoder.h"
#include "adapters/can/frame_csv.h"
#include "adapters/can/log_reader.h"
#include "runtime/app/cli.h"
#include "runtime/app/cli_values.h"
#include "runtime/app/commands.h"

namespace fovea::runtime::app {

namespace can = adapters::can;

namespace {

struct DecodeOptions {
    std::vector<std::string> dbcs;
    bool frames = false;
    bool j1939 = false;
    std::vector<std::string> logs;
};

// Output through one large buffer: the CSV of a big log is written in blocks.
class Output {
  public:
    ~Output() { flush(); }
    std::string& text() { return buffer_; }
    void maybe_flush() {
        if (buffer_.size() >= (1u << 20)) flush();
    }
    bool flush() {
        ok_ = ok_ && std::fwrite(buffer_.data(), 1, buffer_.size(), stdout) == buffer_.size();
        buffer_.clear();
        return ok_ && std::fflush(stdout) == 0;
    }

  private:
    std::string buffer_;
    bool ok_ = true;
};

void append_csv_field(std::string& out, std::string_view s) {
    if (s.find_first_of(",\"\n\r") == std::string_view::npos) {
        out += s;
        return;
    }
    out += '"';
    for (char c : s) {
        if (c == '"') out += '"';
        out += c;
    }
    out += '"';
}

// Per log: each unknown ID and each message with a wrong length, with the first line
// it was seen on and how often.
struct Seen {
    std::uint64_t first_line = 0;
    std::uint64_t count = 0;
    std::uint32_t length = 0;
};

void report_log_problems(const std::string& log, const std::map<std::uint32_t, Seen>& unknown,
                         const std::map<std::pair<int, std::uint32_t>, Seen>& mismatched,
                         const can::Decoder& decoder) {
    for (const auto& [key, seen] : unknown)
        fmt::print(
            stderr,
            "{}:{}: warning: {} ID 0x{:X} matches no message in the DBC files ({} frame{})\n", log,
            seen.first_line, key & 0x80000000u ? "extended" : "standard", key & 0x1FFFFFFFu,
            seen.count, seen.count == 1 ? "" : "s");
    for (const auto& [key, seen] : mismatched) {
        const auto& m = decoder.message(static_cast<std::uint32_t>(key.first));
        fmt::print(
            stderr,
            "{}:{}: warning: frames of '{}' carry {} bytes, the DBC says {} ({} frame{}{})\n", log,
            seen.first_line, m.name, seen.length, m.size, seen.count, seen.count == 1 ? "" : "s",
            seen.length < m.size ? "; signals that do not fit are not decoded" : "");
    }
}

bool report_reader(const can::LogReader& reader) {
    for (const auto& d : reader.diagnostics().items()) fmt::print(stderr, "{}\n", d.str());
    const auto& s = reader.stats();
    if (s.malformed > reader.diagnostics().items().size())
        fmt::print(stderr, "fovea decode: ... and {} more malformed records\n",
                   s.malformed - reader.diagnostics().items().size());
    if (reader.io_error())
        fmt::print(stderr, "fovea decode: reading failed: {}\n", reader.io_error().message());
    return s.malformed == 0 && !reader.io_error();
}

bool decode_log(const std::string& log, can::Decoder* decoder, Output& out) {
    auto opened = can::open_log(log);
    if (!opened) {
        fmt::print(stderr, "{}\n", opened.error().str());
        return false;
    }
    can::LogReader& reader = **opened;
    std::vector<can::CanFrame> batch(1024);
    std::vector<std::uint64_t> lines(batch.size());
    std::vector<can::DecodedValue> values(decoder ? decoder->max_signals() : 0);
    std::map<std::uint32_t, Seen> unknown;
    std::map<std::pair<int, std::uint32_t>, Seen> mismatched;
    while (const std::size_t n = reader.read(batch, lines)) {
        for (std::size_t i = 0; i < n; ++i) {
            const can::CanFrame& f = batch[i];
            const std::string& bus = reader.bus_names()[f.bus];
            std::string& text = out.text();
            if (!decoder) {
                can::append_frame_csv(text, f, bus);
                continue;
            }
            can::Decoder::Result result{};
            const std::size_t count = decoder->decode(f, values, &result);
            if (result == can::Decoder::Result::Unknown) {
                auto& seen = unknown[f.id | (f.extended() ? 0x80000000u : 0)];
                if (seen.count++ == 0) seen.first_line = lines[i];
                continue;
            }
            if (result != can::Decoder::Result::Decoded) continue;
            const int index = decoder->find(f);
            const auto& message = decoder->message(static_cast<std::uint32_t>(index));
            if (f.len != message.size) {
                auto& seen = mismatched[{index, f.len}];
                if (seen.count++ == 0) seen.first_line = lines[i], seen.length = f.len;
            }
            for (std::size_t k = 0; k < count; ++k) {
                const auto& v = values[k];
                const auto& s = *decoder->signal(v.signal).def;
                can::append_time(text, f.t_ns);
                text += ',';
                append_csv_field(text, bus);
                text += ',';
                can::append_id(text, f);
                text += ',';
                text += message.name;
                text += ',';
                text += s.name;
                text += ',';
                fmt::format_to(std::back_inserter(text), "{}", v.value);
                text += ',';
                append_csv_field(text, s.unit);
                text += ',';
                if (const std::string* label = decoder->label(v)) append_csv_field(text, *label);
                text += '\n';
            }
        }
        out.maybe_flush();
    }
    if (decoder) report_log_problems(log, unknown, mismatched, *decoder);
    return report_reader(reader);
}

int decode(const DecodeOptions& o) {
    const auto& dbcs = o.dbcs;
    bool ok = true;
    std::unique_ptr<can::Decoder> decoder;
    if (!dbcs.empty()) {
        models::Diagnostics diagnostics;
        std::vector<can::Database> databases;
        for (const auto& path : dbcs)
            if (auto db = can::load_dbc(path, diagnostics)) databases.push_back(std::move(*db));
        decoder = std::make_unique<can::Decoder>(std::move(databases), can::DecoderOptions{o.j1939},
                                                 &diagnostics);
        fmt::print(stderr, "{}", diagnostics.str());
        if (diagnostics.has_errors() || decoder->databases().size() != dbcs.size())
            return kInputError;
    }
    Output out;
    if (decoder)
        out.text() += "time,bus,id,message,signal,value,unit,label\n";
    else
        out.text() += std::string(can::kFrameCsvHeader) + '\n';
    for (const auto& log : o.logs) ok = decode_log(log, decoder.get(), out) && ok;
    if (!out.flush()) {
        fmt::print(stderr, "fovea decode: writing the output failed: {}\n", std::strerror(errno));
        return kInputError;
    }
    if (decoder) {
        const auto& s = decoder->stats();
        fmt::print(
            stderr,
            "fovea decode: {} frames, {} decoded into {} values, {} with unknown IDs, {} shorter "
            "and {} "
            "longer than their message ({} signals did not fit), {} remote or error frames\n",
            s.frames, s.decoded, s.signals, s.unknown, s.short_frames, s.long_frames,
            s.signals_missing, s.ignored);
    }
    return ok ? kOk : kInputError;
}

}  // namespace

Command declare_decode(CLI::App& fovea) {
    auto* command =
        fovea.add_subcommand("decode", "decode CAN logs (candump, ASC, TRC, BLF, MDF4) to CSV");
    auto o = std::make_shared<DecodeOptions>();
    command
        ->add_option("LOG", o->logs,
                     "a candump (-l, -L, -t), Vector ASC, PEAK TRC, Vector BLF or ASAM MDF4 log, "
                     "told by its "
                     "content; - for standard input (text formats)")
        ->required();
    auto* input = command->add_option_group("input", "give either --dbc (one or more) or --frames");
    repeatable(
        input->add_option("--dbc", o->dbcs, "decode signals with this DBC (repeat for more)"))
        ->type_name("DBC");
    input->add_flag("--frames", o->frames, "write the raw frames instead");
    input->require_option(1);
    command->add_flag("--j1939", o->j1939, "match extended frames by J1939 PGN for every DBC");
    command->footer(
        "Writes CSV on standard output: time,bus,id,message,signal,value,unit,label with --dbc, "
        "or the raw frames time,bus,id,ext,fd,brs,esi,rtr,err,dlc,data with --frames. Malformed "
        "lines (file:line:col) or records (file:offset, for BLF and MDF4), unknown IDs and frames "
        "whose length differs from the DBC are counted and reported "
        "on standard error.\n\n"
        "examples: fovea decode --dbc car.dbc drive.log > decoded.csv\n"
        "          fovea decode --frames drive.asc\n\n" +
        std::string(kExitCodes));
    return {command, [o] { return decode(*o); }};
}

}  // namespace fovea::runtime::app
