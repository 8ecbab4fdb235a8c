#include "adapters/replay/sample_log_source.h"

#include <algorithm>
#include <charconv>
#include <fstream>

#include <fmt/format.h>

#include "adapters/replay/sample_log_format.h"
#include "models/expected.h"
#include "models/late_sample.h"

namespace fovea::adapters::replay {

namespace {

// One row's fields as a sample, or the column and message of what is wrong with it.
struct RowError {
    int column;
    std::string message;
};

models::Expected<models::Sample, RowError> parse_row(const std::vector<std::string>& fields,
                                                     const std::vector<int>& columns,
                                                     const models::SignalRegistry& registry) {
    models::Sample s;
    const std::string& time = fields[kTimeColumn];
    const auto t_ns = parse_seconds(time);
    if (!t_ns)
        return models::unexpected(
            RowError{columns[kTimeColumn], fmt::format("\"{}\" is not a time in seconds", time)});
    s.t_ns = *t_ns;
    const std::string& signal = fields[kSignalColumn];
    const auto id = registry.find(signal);
    if (!id)
        return models::unexpected(RowError{
            columns[kSignalColumn], fmt::format("signal '{}' is not in the project", signal)});
    s.signal = *id;
    const std::string& v = fields[kValueColumn];
    const auto [end, ec] = std::from_chars(v.data(), v.data() + v.size(), s.value);
    if (ec != std::errc{} || end != v.data() + v.size())
        return models::unexpected(
            RowError{columns[kValueColumn], fmt::format("\"{}\" is not a number", v)});
    const std::string& quality_text = fields[kQualityColumn];
    const auto quality = parse_quality(quality_text);
    if (!quality)
        return models::unexpected(RowError{
            columns[kQualityColumn],
            fmt::format("\"{}\" is not a quality (good, uncertain/stale, bad/...)", quality_text)});
    s.quality = *quality;
    return s;
}

}  // namespace

SampleLogSource::SampleLogSource(SampleLogConfig config, const models::SignalRegistry& registry)
    : config_(std::move(config)),
      pacer_(config_.pacer       ? config_.pacer
             : config_.speed > 0 ? std::make_shared<ReplayPacer>(config_.speed)
                                 : nullptr) {
    std::vector<Placed> rows;
    for (const auto& f : config_.files) read_file(f, registry, rows);
    if (!diagnostics_.empty()) status_.set_last_error(diagnostics_.items().back().str());
    std::stable_sort(rows.begin(), rows.end(),
                     [](const Placed& a, const Placed& b) { return a.place_ns < b.place_ns; });
    samples_.reserve(rows.size());
    for (const Placed& row : rows) samples_.push_back(row.sample);
}

SampleLogSource::~SampleLogSource() {
    stop();
}

void SampleLogSource::read_file(const std::filesystem::path& file,
                                const models::SignalRegistry& registry, std::vector<Placed>& rows) {
    const std::string shown = file.string();
    auto error = [&](int line, int column, std::string message) {
        status_.add_errors();
        if (diagnostics_.items().size() < kMaxDiagnostics)
            diagnostics_.error(shown, line, column, std::move(message));
    };
    std::ifstream in(file, std::ios::binary);
    if (!in) {
        error(0, 0, std::filesystem::exists(file) ? "cannot read the file" : "no such file");
        return;
    }
    std::string line, header;
    std::vector<std::string> fields;
    std::vector<int> columns;
    std::size_t field_count = 0;
    // Per signal, the newest time of this file's rows so far: in a log without the
    // arrival field, a row older than that arrived late in the recorded session
    // (sample_log_observer.h writes in arrival order) and is replayed as late.
    std::vector<std::int64_t> newest(registry.size(), INT64_MIN);
    // Where a late row goes: after the live row it arrived after (INT64_MIN: before any).
    std::int64_t arrived_after_ns = INT64_MIN;
    for (int number = 1; std::getline(in, line); ++number) {
        if (!line.empty() && line.back() == '\r') line.pop_back();
        if (number == 1) {
            const auto count = sample_log_fields(line);
            if (!count) {
                error(1, 1,
                      fmt::format("not a Fovea sample log: the first line must be \"{}\" or "
                                  "\"{}\"",
                                  kSampleLogHeader, kSampleLogArrivalHeader));
                return;
            }
            field_count = *count;
            header = line;
            continue;
        }
        if (line.empty()) continue;
        status_.add_frames();
        if (!split_csv(line, fields, columns) || fields.size() != field_count) {
            error(number, 1,
                  fmt::format("expected {} comma-separated fields: {}", field_count, header));
            continue;
        }
        auto sample = parse_row(fields, columns, registry);
        if (!sample) {
            error(number, sample.error().column, std::move(sample.error().message));
            continue;
        }
        bool late = false;
        if (field_count == kSampleLogArrivalColumns) {
            const std::string& arrival = fields[kArrivalColumn];
            if (!arrival.empty() && arrival != kLateArrival) {
                error(number, columns[kArrivalColumn],
                      fmt::format("\"{}\" is not an arrival (\"{}\", or empty for a live sample)",
                                  arrival, kLateArrival));
                continue;
            }
            late = !arrival.empty();
        } else {
            late = sample->t_ns < newest[sample->signal];
        }
        if (late) {
            rows.push_back({arrived_after_ns, models::as_late(*sample)});
            continue;
        }
        newest[sample->signal] = std::max(newest[sample->signal], sample->t_ns);
        arrived_after_ns = sample->t_ns;
        rows.push_back({sample->t_ns, *sample});
    }
}

void SampleLogSource::start(models::SampleSink& sink) {
    if (thread_.joinable()) return;
    stop_requested_.store(false);
    status_.set_state(LinkState::Up);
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
            status_.add_dropped(samples_.size() - i);
            break;
        }
        status_.add_samples(batch.size());
        i = end;
    }
    status_.set_state(LinkState::Finished);
    finished_.store(true);
    announce_finished();
}

std::optional<std::int64_t> SampleLogSource::data_time_now() const {
    if (!pacer_ || finished_.load()) return std::nullopt;
    return pacer_->data_time_now();
}

SourceStatus SampleLogSource::status() const {
    return status_.snapshot();
}

models::Diagnostics SampleLogSource::diagnostics() const {
    return diagnostics_;
}

}  // namespace fovea::adapters::replay
