#include "runtime/alarms/journal.h"

#include "adapters/replay/sample_log_format.h"

namespace fovea::runtime::alarms {

std::string_view to_string(JournalEvent e) {
    if (e <= JournalEvent::ReturnToService) return to_string(static_cast<AlarmEvent>(e));
    switch (e) {
        case JournalEvent::Questionable:
            return "questionable";
        case JournalEvent::QualityGood:
            return "quality_good";
        case JournalEvent::FirstOut:
            return "first_out";
        case JournalEvent::FloodStart:
            return "flood_start";
        case JournalEvent::FloodEnd:
            return "flood_end";
        case JournalEvent::LateData:
            return "late_data";
        default:
            break;
    }
    return "invalid";
}

JournalCsvWriter::JournalCsvWriter(const std::vector<Rule>& rules,
                                   const models::SignalRegistry& registry, std::FILE* out)
    : rules_(rules), registry_(registry), out_(out) {
    buffer_.append(kHeader);
}

JournalCsvWriter::~JournalCsvWriter() {
    flush();
}

void JournalCsvWriter::format_row(fmt::memory_buffer& out, const JournalEntry& e,
                                  const std::vector<Rule>& rules,
                                  const models::SignalRegistry& registry) {
    const bool flood = e.rule == kNoRule;
    adapters::replay::append_seconds(out, e.t_ns);
    if (e.event == JournalEvent::LateData) {
        // No signal, rule, states, quality or priority: the count and the note say it.
        fmt::format_to(std::back_inserter(out), ",,,,,{},,,late_data,", e.value);
        adapters::replay::append_csv_field(out, e.note);
        return;
    }
    out.push_back(',');
    if (e.signal != models::kInvalidSignal)
        adapters::replay::append_csv_field(out, registry.info(e.signal).name);
    out.push_back(',');
    adapters::replay::append_csv_field(
        out, flood ? std::string_view("(flood)") : std::string_view(rules[e.rule].name));
    if (flood) {
        fmt::format_to(std::back_inserter(out), ",{},{},{},,,",
                       e.event == JournalEvent::FloodStart ? "normal" : "flood",
                       e.event == JournalEvent::FloodStart ? "flood" : "normal", e.value);
    } else {
        fmt::format_to(std::back_inserter(out), ",{},{},{},{},{},", to_string(e.from),
                       to_string(e.to), e.value, models::format_quality(e.quality),
                       models::to_string(e.priority));
    }
    out.append(to_string(e.event));
    out.push_back(',');
    adapters::replay::append_csv_field(out, e.note);
}

void JournalCsvWriter::on_journal(const JournalEntry& entry) {
    format_row(buffer_, entry, rules_, registry_);
    buffer_.push_back('\n');
    ++rows_;
    if (buffer_.size() > (1u << 16)) flush();
}

bool JournalCsvWriter::flush() {
    if (buffer_.size() > 0 &&
        std::fwrite(buffer_.data(), 1, buffer_.size(), out_) != buffer_.size())
        failed_ = true;
    buffer_.clear();
    if (std::fflush(out_) != 0) failed_ = true;
    return !failed_;
}

}  // namespace fovea::runtime::alarms
