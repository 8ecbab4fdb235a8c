#include "runtime/sample_csv.h"

namespace fovea::runtime {

void append_seconds(fmt::memory_buffer& out, std::int64_t t_ns) {
    // Round to the microsecond, then split, so negative times print as "-0.000001".
    const std::int64_t us = (t_ns >= 0 ? t_ns + 500 : t_ns - 500) / 1000;
    const std::uint64_t magnitude =
        us < 0 ? static_cast<std::uint64_t>(-(us + 1)) + 1 : static_cast<std::uint64_t>(us);
    fmt::format_to(std::back_inserter(out), "{}{}.{:06}", us < 0 ? "-" : "", magnitude / 1'000'000,
                   magnitude % 1'000'000);
}

void append_csv_field(fmt::memory_buffer& out, std::string_view field) {
    if (field.find_first_of(",\"\r\n") == std::string_view::npos) {
        out.append(field);
        return;
    }
    out.push_back('"');
    for (char c : field) {
        if (c == '"') out.push_back('"');
        out.push_back(c);
    }
    out.push_back('"');
}

SampleCsvWriter::SampleCsvWriter(const models::SignalRegistry& registry, std::FILE* out)
    : registry_(registry), out_(out) {
    fmt::format_to(std::back_inserter(buffer_), "time,signal,value,unit,quality\n");
}

SampleCsvWriter::~SampleCsvWriter() {
    flush();
}

void SampleCsvWriter::on_samples(std::span<const models::Sample> samples) {
    for (const auto& s : samples) {
        const auto& info = registry_.info(s.signal);
        append_seconds(buffer_, s.t_ns);
        buffer_.push_back(',');
        append_csv_field(buffer_, info.name);
        fmt::format_to(std::back_inserter(buffer_), ",{},", s.value);
        append_csv_field(buffer_, info.unit);
        buffer_.push_back(',');
        buffer_.append(models::format_quality(s.quality));
        buffer_.push_back('\n');
    }
    rows_ += samples.size();
    if (buffer_.size() > (1u << 20)) flush();
}

bool SampleCsvWriter::flush() {
    if (buffer_.size() > 0 &&
        std::fwrite(buffer_.data(), 1, buffer_.size(), out_) != buffer_.size())
        failed_ = true;
    buffer_.clear();
    if (std::fflush(out_) != 0) failed_ = true;
    return !failed_;
}

}  // namespace fovea::runtime
