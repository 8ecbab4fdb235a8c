#include "adapters/can/log_writer.h"

#include <cerrno>
#include <charconv>
#include <cinttypes>
#include <cstdio>
#include <cstring>

#include <fmt/format.h>

#include "adapters/can/blf_writer.h"
#include "adapters/can/candump.h"
#include "adapters/can/detail/civil_time.h"

namespace fovea::adapters::can {

std::uint32_t LogWriter::channel(std::string_view bus) {
    for (const auto& [name, number] : channels_)
        if (name == bus) return number;
    std::uint32_t number = 0;
    const auto [end, error] = std::from_chars(bus.data(), bus.data() + bus.size(), number);
    const bool numbered = error == std::errc() && end == bus.data() + bus.size() && number > 0 &&
                          number <= 0xFFFF && bus[0] != '0';
    const auto taken = [&](std::uint32_t n) {
        for (const auto& c : channels_)
            if (c.second == n) return true;
        return false;
    };
    if (!numbered || taken(number)) {
        number = 1;
        while (taken(number)) ++number;
    }
    channels_.emplace_back(std::string(bus), number);
    return number;
}

namespace {

// The start of a log without one: the first frame's time, cut to whole seconds.
std::int64_t whole_seconds(std::int64_t t_ns) {
    std::int64_t s = t_ns / 1'000'000'000;
    if (t_ns % 1'000'000'000 < 0) --s;
    return s * 1'000'000'000;
}

class CandumpLogWriter final : public LogWriter {
  public:
    CandumpLogWriter(std::FILE* file, bool owned) : file_(file), owned_(owned), writer_(file) {}
    ~CandumpLogWriter() override {
        if (owned_ && file_) std::fclose(file_);
    }
    bool write(const CanFrame& f, std::string_view bus) override {
        const bool ok = writer_.write(f, bus);
        ++(ok ? written_ : failed_);
        return ok;
    }
    bool finish() override {
        bool ok = writer_.flush();
        if (owned_ && file_) ok = std::fclose(file_) == 0 && ok;
        file_ = nullptr;
        return ok;
    }

  private:
    std::FILE* file_;
    bool owned_;
    CandumpWriter writer_;
};

// Vector ASC as python-can's ASCWriter and CANoe write it: a "date" header, hex base,
// absolute timestamps (seconds since the start, 6 decimals), classic lines
// "<t> <ch>  <id>[x]  Rx   d <dlc> <bytes>", remote "r <dlc>", CAN FD lines
// "<t> CANFD <ch> Rx <id>[x] <brs> <esi> <dlc> <len> <bytes> ... <flags>" (flags: FDF
// 0x1000, BRS 0x2000, ESI 0x4000), "<t> <ch>  ErrorFrame" and, on an FD channel,
// "<t> CANFD <ch> Rx   ErrorFrame".
class AscWriter final : public LogWriter {
  public:
    AscWriter(std::FILE* file, bool owned, std::optional<std::int64_t> start_ns)
        : file_(file), owned_(owned), start_ns_(start_ns) {}
    ~AscWriter() override {
        if (owned_ && file_) std::fclose(file_);
    }
    bool write(const CanFrame& f, std::string_view bus) override;
    bool finish() override;

  private:
    void header();
    bool flush_if_full();

    std::FILE* file_;
    bool owned_;
    std::optional<std::int64_t> start_ns_;
    bool started_ = false;
    std::string buffer_;
    bool ok_ = true;
};

std::string asc_date(std::int64_t t_ns) {
    static constexpr const char* kDays[] = {"Thu", "Fri", "Sat", "Sun", "Mon", "Tue", "Wed"};
    static constexpr const char* kMonths[] = {"Jan", "Feb", "Mar", "Apr", "May", "Jun",
                                              "Jul", "Aug", "Sep", "Oct", "Nov", "Dec"};
    std::int64_t ms = t_ns / 1'000'000;
    if (t_ns % 1'000'000 < 0) --ms;
    std::int64_t days = ms / 86'400'000;
    std::int64_t in_day = ms % 86'400'000;
    if (in_day < 0) in_day += 86'400'000, --days;
    const auto date = detail::civil_from_days(days);
    const int hour = static_cast<int>(in_day / 3'600'000);
    return fmt::format("{} {} {:02} {:02}:{:02}:{:02}.{:03} {} {}", kDays[((days % 7) + 7) % 7],
                       kMonths[date.month - 1], date.day, hour % 12 == 0 ? 12 : hour % 12,
                       in_day / 60'000 % 60, in_day / 1000 % 60, in_day % 1000,
                       hour < 12 ? "am" : "pm", date.year);
}

void AscWriter::header() {
    const std::string date = asc_date(*start_ns_);
    buffer_ +=
        fmt::format("date {}\nbase hex  timestamps absolute\ninternal events logged\n", date);
    buffer_ += fmt::format("Begin Triggerblock {}\n   0.000000 Start of measurement\n", date);
    started_ = true;
}

// The DLC of an FD length (ISO 11898-1:2015 table 5), rounded up to the next length.
unsigned fd_dlc(unsigned len) {
    static constexpr unsigned kLengths[] = {12, 16, 20, 24, 32, 48, 64};
    if (len <= 8) return len;
    for (unsigned i = 0; i < 7; ++i)
        if (len <= kLengths[i]) return 9 + i;
    return 15;
}

bool AscWriter::write(const CanFrame& f, std::string_view bus) {
    if (!start_ns_) start_ns_ = whole_seconds(f.t_ns);
    if (!started_) header();
    if (f.t_ns < *start_ns_) {
        ++failed_;
        return false;
    }
    const std::uint64_t us = static_cast<std::uint64_t>(f.t_ns - *start_ns_) / 1000;
    const std::uint32_t ch = channel(bus);
    auto out = std::back_inserter(buffer_);
    fmt::format_to(out, "{:4}.{:06} ", us / 1'000'000, us % 1'000'000);
    const std::string id = f.extended() ? fmt::format("{:X}x", f.id) : fmt::format("{:X}", f.id);
    if (f.error() && f.fd()) {
        fmt::format_to(out, "CANFD {:3} Rx   ErrorFrame\n", ch);
    } else if (f.error()) {
        fmt::format_to(out, "{}  ErrorFrame\n", ch);
    } else if (f.fd()) {
        const unsigned flags = 0x1000u | (f.flags & CanFrame::kBrs ? 0x2000u : 0) |
                               (f.flags & CanFrame::kEsi ? 0x4000u : 0);
        fmt::format_to(out, "CANFD {:3} Rx   {:>9} {} {} {:x} {:2}", ch, id,
                       f.flags & CanFrame::kBrs ? 1 : 0, f.flags & CanFrame::kEsi ? 1 : 0,
                       fd_dlc(f.len), f.len);
        for (unsigned i = 0; i < f.len; ++i) fmt::format_to(out, " {:02X}", f.data[i]);
        fmt::format_to(out, "        0    0 {:8X}        0        0        0        0        0\n",
                       flags);
    } else if (f.remote()) {
        fmt::format_to(out, "{}  {:<15} Rx   r {:x}\n", ch, id, f.len);
    } else {
        fmt::format_to(out, "{}  {:<15} Rx   d {:x}", ch, id, f.len);
        for (unsigned i = 0; i < f.len && i < 8; ++i) fmt::format_to(out, " {:02X}", f.data[i]);
        buffer_ += '\n';
    }
    ++written_;
    return flush_if_full();
}

bool AscWriter::flush_if_full() {
    if (buffer_.size() < (1u << 20)) return ok_;
    ok_ = ok_ && std::fwrite(buffer_.data(), 1, buffer_.size(), file_) == buffer_.size();
    buffer_.clear();
    return ok_;
}

bool AscWriter::finish() {
    if (!file_) return ok_;
    if (started_) buffer_ += "End TriggerBlock\n";
    ok_ = ok_ && std::fwrite(buffer_.data(), 1, buffer_.size(), file_) == buffer_.size();
    buffer_.clear();
    ok_ = std::fflush(file_) == 0 && ok_;
    if (owned_) ok_ = std::fclose(file_) == 0 && ok_;
    file_ = nullptr;
    return ok_;
}

}  // namespace

bool is_writable(LogFormat format) {
    return format == LogFormat::Candump || format == LogFormat::Asc || format == LogFormat::Blf;
}

LogFormat format_for_output(const std::filesystem::path& path) {
    std::string ext = path.extension().string();
    for (char& ch : ext) ch = static_cast<char>(ch >= 'A' && ch <= 'Z' ? ch - 'A' + 'a' : ch);
    if (ext == ".blf") return LogFormat::Blf;
    if (ext == ".asc") return LogFormat::Asc;
    return LogFormat::Candump;
}

models::Expected<std::unique_ptr<LogWriter>> create_log_writer(
    const std::filesystem::path& path, LogFormat format, std::optional<std::int64_t> start_ns) {
    const std::string name = path.string();
    const auto error = [&](std::string message) {
        return models::unexpected(
            models::Diagnostic{models::Diagnostic::Level::Error, name, 0, 0, std::move(message)});
    };
    if (!is_writable(format))
        return error(fmt::format("{} logs cannot be written (candump, ASC and BLF can)",
                                 log_format_name(format)));
    const bool standard_output = name == "-";
    if (standard_output && format == LogFormat::Blf)
        return error(
            "a BLF log cannot go to standard output (its header is rewritten at the "
            "end): give a file");
    std::FILE* file = standard_output ? stdout : std::fopen(name.c_str(), "wb");
    if (!file) return error(std::string("cannot create the log: ") + std::strerror(errno));
    const bool owned = !standard_output;
    if (format == LogFormat::Blf) return std::unique_ptr<LogWriter>(new BlfWriter(file, start_ns));
    if (format == LogFormat::Asc)
        return std::unique_ptr<LogWriter>(new AscWriter(file, owned, start_ns));
    return std::unique_ptr<LogWriter>(new CandumpLogWriter(file, owned));
}

}  // namespace fovea::adapters::can
