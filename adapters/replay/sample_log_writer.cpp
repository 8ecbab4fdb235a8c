#include "adapters/replay/sample_log_writer.h"

#include <iterator>

#include "adapters/replay/sample_log_format.h"

namespace fovea::adapters::replay {

SampleLogWriter::SampleLogWriter(const models::SignalRegistry& registry, std::FILE* out,
                                 ArrivalColumn arrival)
    : registry_(registry), out_(out), arrival_(arrival) {
    buffer_.append(arrival == ArrivalColumn::With ? kSampleLogArrivalHeader : kSampleLogHeader);
    buffer_.push_back('\n');
}

SampleLogWriter::~SampleLogWriter() {
    flush();
}

void SampleLogWriter::write(std::span<const models::Sample> samples, bool late) {
    for (const auto& s : samples) {
        const auto& info = registry_.info(s.signal);
        append_seconds(buffer_, s.t_ns);
        buffer_.push_back(',');
        append_csv_field(buffer_, info.name);
        fmt::format_to(std::back_inserter(buffer_), ",{},", s.value);
        append_csv_field(buffer_, info.unit);
        buffer_.push_back(',');
        buffer_.append(models::format_quality(s.quality));
        if (arrival_ == ArrivalColumn::With) {
            buffer_.push_back(',');
            if (late) buffer_.append(kLateArrival);
        }
        buffer_.push_back('\n');
    }
    rows_ += samples.size();
    if (buffer_.size() > (1u << 20)) flush();
}

bool SampleLogWriter::flush() {
    if (buffer_.size() > 0 &&
        std::fwrite(buffer_.data(), 1, buffer_.size(), out_) != buffer_.size())
        failed_ = true;
    buffer_.clear();
    if (std::fflush(out_) != 0) failed_ = true;
    return !failed_;
}

}  // namespace fovea::adapters::replay
