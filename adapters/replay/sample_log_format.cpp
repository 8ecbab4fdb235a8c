#include "adapters/replay/sample_log_format.h"

#include <charconv>
#include <iterator>

namespace fovea::adapters::replay {

std::optional<std::size_t> sample_log_fields(std::string_view header) {
    if (header == kSampleLogHeader) return kSampleLogColumns;
    if (header == kSampleLogArrivalHeader) return kSampleLogArrivalColumns;
    return std::nullopt;
}

void append_seconds(fmt::memory_buffer& out, std::int64_t t_ns) {
    // Round to the microsecond, then split, so negative times print as "-0.000001".
    const std::int64_t us = (t_ns >= 0 ? t_ns + 500 : t_ns - 500) / 1000;
    const std::uint64_t magnitude =
        us < 0 ? static_cast<std::uint64_t>(-(us + 1)) + 1 : static_cast<std::uint64_t>(us);
    fmt::format_to(std::back_inserter(out), "{}{}.{:06}", us < 0 ? "-" : "", magnitude / 1'000'000,
                   magnitude % 1'000'000);
}

std::optional<std::int64_t> parse_seconds(std::string_view s) {
    const bool negative = !s.empty() && s.front() == '-';
    if (negative) s.remove_prefix(1);
    const auto dot = s.find('.');
    const std::string_view whole = s.substr(0, dot);
    const std::string_view frac =
        dot == std::string_view::npos ? std::string_view{} : s.substr(dot + 1);
    if (whole.empty() || frac.size() > 9) return std::nullopt;
    std::int64_t seconds = 0, fraction = 0;
    auto [end, ec] = std::from_chars(whole.data(), whole.data() + whole.size(), seconds);
    if (ec != std::errc{} || end != whole.data() + whole.size()) return std::nullopt;
    if (!frac.empty()) {
        auto [fend, fec] = std::from_chars(frac.data(), frac.data() + frac.size(), fraction);
        if (fec != std::errc{} || fend != frac.data() + frac.size()) return std::nullopt;
        for (std::size_t k = frac.size(); k < 9; ++k) fraction *= 10;
    }
    const std::int64_t ns = seconds * 1'000'000'000 + fraction;
    return negative ? -ns : ns;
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

bool split_csv(std::string_view line, std::vector<std::string>& fields, std::vector<int>& columns) {
    fields.clear();
    columns.clear();
    std::size_t i = 0;
    for (;;) {
        columns.push_back(static_cast<int>(i) + 1);
        std::string field;
        if (i < line.size() && line[i] == '"') {
            ++i;
            for (;;) {
                if (i >= line.size()) return false;  // unterminated quote
                if (line[i] == '"') {
                    if (i + 1 < line.size() && line[i + 1] == '"') {
                        field += '"';
                        i += 2;
                        continue;
                    }
                    ++i;
                    break;
                }
                field += line[i++];
            }
            if (i < line.size() && line[i] != ',') return false;
        } else {
            const auto comma = line.find(',', i);
            field = std::string(line.substr(
                i, comma == std::string_view::npos ? std::string_view::npos : comma - i));
            i = comma == std::string_view::npos ? line.size() : comma;
        }
        fields.push_back(std::move(field));
        if (i >= line.size()) return true;
        ++i;  // the comma
    }
}

std::optional<models::Quality> parse_quality(std::string_view s) {
    using models::QualityReason;
    using models::Severity;
    const auto slash = s.find('/');
    const std::string_view severity = s.substr(0, slash);
    const std::string_view reason =
        slash == std::string_view::npos ? std::string_view{} : s.substr(slash + 1);
    models::Quality q;
    bool found = false;
    for (Severity v : {Severity::Good, Severity::Uncertain, Severity::Bad})
        if (models::to_string(v) == severity) q.severity = v, found = true;
    if (!found) return std::nullopt;
    q.reason = QualityReason::None;
    if (reason.empty()) return q;
    for (int r = 1; r <= static_cast<int>(QualityReason::NotAvailable); ++r)
        if (models::to_string(static_cast<QualityReason>(r)) == reason) {
            q.reason = static_cast<QualityReason>(r);
            return q;
        }
    return std::nullopt;
}

}  // namespace fovea::adapters::replay
