#include "adapters/modbus/health.h"

#include <algorithm>

namespace fovea::adapters::modbus {

using models::Quality;
using models::QualityReason;

std::string_view to_string(Outcome o) {
    switch (o) {
        case Outcome::Ok:
            return "ok";
        case Outcome::Timeout:
            return "timeout";
        case Outcome::Exception:
            return "exception";
        case Outcome::Malformed:
            return "malformed reply";
        case Outcome::LinkLost:
            return "link lost";
    }
    return "invalid";
}

Quality quality_for_exception(int code) {
    switch (code) {
        case 0x01:  // illegal function
        case 0x02:  // illegal data address
        case 0x03:  // illegal data value
            return Quality::bad(QualityReason::ConfigurationError);
        case 0x05:  // acknowledge: accepted, still processing
        case 0x06:  // server device busy
            return Quality::uncertain(QualityReason::Transient);
        case 0x0A:  // gateway path unavailable
        case 0x0B:  // gateway target device failed to respond
            return Quality::bad(QualityReason::NoCommunication);
        default:  // 4 server device failure, 7, 8 memory parity, and codes the spec does not define
            return Quality::bad(QualityReason::DeviceFailure);
    }
}

std::optional<Quality> RequestHealth::on_result(const PollResult& result,
                                                const DeviceConfig& device) {
    Quality q = published_;
    switch (result.outcome) {
        case Outcome::Ok:
            missed_ = 0;
            published_ = Quality::good();
            return published_;
        case Outcome::Timeout:
            ++missed_;
            if (missed_ >= device.bad_after)
                q = Quality::bad(QualityReason::NoCommunication);
            else if (missed_ >= device.uncertain_after)
                q = Quality::uncertain(QualityReason::LastUsable);
            break;
        case Outcome::Exception:
            missed_ = 0;  // it answered
            q = quality_for_exception(result.exception);
            break;
        case Outcome::Malformed:
            missed_ = 0;
            q = Quality::bad(QualityReason::DeviceFailure);
            break;
        case Outcome::LinkLost:
            q = Quality::bad(QualityReason::NoCommunication);
            break;
    }
    if (q == published_) return std::nullopt;
    published_ = q;
    return q;
}

std::int64_t Backoff::next() {
    const std::int64_t now = next_;
    next_ = std::min(max_, next_ > max_ / 2 ? max_ : next_ * 2);
    return now;
}

int PollSchedule::add(std::int64_t period_ns, std::int64_t first_due_ns) {
    entries_.push_back({std::max<std::int64_t>(period_ns, 1), first_due_ns});
    return static_cast<int>(entries_.size()) - 1;
}

int PollSchedule::next() const {
    int best = 0;
    for (int i = 1; i < static_cast<int>(entries_.size()); ++i)
        if (entries_[i].due < entries_[best].due) best = i;
    return best;
}

std::int64_t PollSchedule::completed(int entry, std::int64_t now_ns) {
    Entry& e = entries_[entry];
    const std::int64_t late = now_ns > e.due ? (now_ns - e.due) / e.period : 0;
    e.due += (late + 1) * e.period;
    skipped_ += late;
    return late;
}

void PollSchedule::defer(int entry, std::int64_t until_ns) {
    entries_[entry].due = std::max(entries_[entry].due, until_ns);
}

}  // namespace fovea::adapters::modbus
