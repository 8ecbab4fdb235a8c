#include "runtime/app/sample_log_source.h"

#include <algorithm>
#include <charconv>
#include <chrono>
#include <fstream>
#include <sstream>

#include <fmt/format.h>

namespace fovea::runtime::app {

namespace {

using models::Quality;
using models::QualityReason;
using models::Severity;

constexpr std::string_view kHeader = "time,signal,value,unit,quality";

// RFC 4180 fields; `columns` receives the 1-based column where each field starts.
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

// "12.345678" (up to nine decimals) to ns, exactly.
bool parse_seconds(std::string_view s, std::int64_t& ns) {
    bool negative = !s.empty() && s.front() == '-';
    if (negative) s.remove_prefix(1);
    const auto dot = s.find('.');
    const std::string_view whole = s.substr(0, dot);
    const std::string_view frac =
        dot == std::string_view::npos ? std::string_view{} : s.substr(dot + 1);
    if (whole.empty() || frac.size() > 9) return false;
    std::int64_t seconds = 0, fraction = 0;
    auto [end, ec] = std::from_chars(whole.data(), whole.data() + whole.size(), seconds);
    if (ec != std::errc{} || end != whole.data() + whole.size()) return false;
    if (!frac.empty()) {
        auto [fend, fec] = std::from_chars(frac.data(), frac.data() + frac.size(), fraction);
        if (fec != std::errc{} || fend != frac.data() + frac.size()) return false;
        for (std::size_t k = frac.size(); k < 9; ++k) fraction *= 10;
    }
    ns = seconds * 1'000'000'000 + fraction;
    if (negative) ns = -ns;
    return true;
}

// The inverse of models::format_quality().
bool parse_quality(std::string_view s, Quality& q) {
    const auto slash = s.find('/');
    const std::string_view severity = s.substr(0, slash);
    const std::string_view reason =
        slash == std::string_view::npos ? std::string_view{} : s.substr(slash + 1);
    bool found = false;
    for (Severity v : {Severity::Good, Severity::Uncertain, Severity::Bad})
        if (models::to_string(v) == severity) q.severity = v, found = true;
    if (!found) return false;
    q.reason = QualityReason::None;
    if (reason.empty()) return true;
    for (int r = 1; r <= static_cast<int>(QualityReason::DeviceFailure); ++r)
        if (models::to_string(static_cast<QualityReason>(r)) == reason) {
            q.reason = static_cast<QualityReason>(r);
            return true;
        }
    return false;
}

}  // namespace

SampleLogSource::SampleLogSource(SampleLogConfig config, const models::SignalRegistry& registry)
    : config_(std::move(config)),
      pacer_(config_.pacer       ? config_.pacer
             : config_.speed > 0 ? std::make_shared<adapters::replay::ReplayPacer>(config_.speed)
                                 : nullptr) {
    for (const auto& f : config_.files) read_file(f, registry);
    std::stable_sort(
        samples_.begin(), samples_.end(),
        [](const models::Sample& a, const models::Sample& b) { return a.t_ns < b.t_ns; });
}

SampleLogSource::~SampleLogSource() {
    stop();
}

void SampleLogSource::read_file(const std::filesystem::path& file,
                                const models::SignalRegistry& registry) {
    const std::string shown = file.string();
    auto error = [&](int line, int column, std::string message) {
        ++errors_;
        if (diagnostics_.items().size() < kMaxDiagnostics)
            diagnostics_.error(shown, line, column, std::move(message));
    };
    std::ifstream in(file, std::ios::binary);
    if (!in) {
        error(0, 0, std::filesystem::exists(file) ? "cannot read the file" : "no such file");
        return;
    }
    std::string line;
    std::vector<std::string> fields;
    std::vector<int> columns;
    int number = 0;
    while (std::getline(in, line)) {
        ++number;
        if (!line.empty() && line.back() == '\r') line.pop_back();
        if (number == 1) {
            if (line != kHeader) {
                error(
                    1, 1,
                    fmt::format("not a Fovea sample log: the first line must be \"{}\"", kHeader));
                return;
            }
            continue;
        }
        if (line.empty()) continue;
        ++rows_;
        if (!split_csv(line, fields, columns) || fields.size() != 5) {
            error(number, 1, "expected 5 comma-separated fields: time,signal,value,unit,quality");
            continue;
        }
        models::Sample s;
        if (!parse_seconds(fields[0], s.t_ns)) {
            error(number, columns[0], fmt::format("\"{}\" is not a time in seconds", fields[0]));
            continue;
        }
        const auto id = registry.find(fields[1]);
        if (!id) {
            error(number, columns[1], fmt::format("signal '{}' is not in the project", fields[1]));
            continue;
        }
        s.signal = *id;
        const auto& v = fields[2];
        const auto [end, ec] = std::from_chars(v.data(), v.data() + v.size(), s.value);
        if (ec != std::errc{} || end != v.data() + v.size()) {
            error(number, columns[2], fmt::format("\"{}\" is not a number", v));
            continue;
        }
        if (!parse_quality(fields[4], s.quality)) {
            error(
                number, columns[4],
                fmt::format("\"{}\" is not a quality (good, uncertain/stale, bad/...)", fields[4]));
            continue;
        }
        samples_.push_back(s);
    }
}

void SampleLogSource::start(models::SampleSink& sink) {
    if (thread_.joinable()) return;
    stop_requested_.store(false);
    state_.store(static_cast<int>(adapters::LinkState::Up));
    thread_ = std::thread([this, &sink] { run(sink); });
}

void SampleLogSource::stop() {
    stop_requested_.store(true);
    if (thread_.joinable()) thread_.join();
}

void SampleLogSource::run(models::SampleSink& sink) {
    constexpr std::size_t kBatch = 4096;
    std::size_t i = 0;
    const auto reached = [&](std::int64_t t) {
        const models::Sample mark = models::data_time_mark(t);
        (void)sink.push(std::span(&mark, 1));
    };
    while (i < samples_.size() && !stop_requested_.load()) {
        if (pacer_ && !pacer_->due(samples_[i].t_ns) &&
            !pacer_->wait_until_due(samples_[i].t_ns, stop_requested_, reached))
            break;
        // What is due goes out in one batch.
        std::size_t end = i + 1;
        while (end < samples_.size() && end - i < kBatch &&
               (!pacer_ || pacer_->due(samples_[end].t_ns)))
            ++end;
        const std::span<const models::Sample> batch(samples_.data() + i, end - i);
        if (!sink.push(batch)) {
            dropped_.fetch_add(samples_.size() - i);
            break;
        }
        pushed_.fetch_add(batch.size());
        i = end;
    }
    state_.store(static_cast<int>(adapters::LinkState::Finished));
    finished_.store(true);
    announce_finished();
}

std::optional<std::int64_t> SampleLogSource::data_time_now() const {
    if (!pacer_ || finished_.load()) return std::nullopt;
    return pacer_->data_time_now();
}

adapters::SourceStatus SampleLogSource::status() const {
    adapters::SourceStatus s;
    s.state = static_cast<adapters::LinkState>(state_.load());
    s.frames = rows_;
    s.samples = pushed_.load();
    s.dropped = dropped_.load();
    s.errors = errors_;
    if (!diagnostics_.empty()) s.last_error = diagnostics_.items().back().str();
    return s;
}

models::Diagnostics SampleLogSource::diagnostics() const {
    return diagnostics_;
}

}  // namespace fovea::runtime::app
