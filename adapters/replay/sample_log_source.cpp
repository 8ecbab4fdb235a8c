#include "adapters/replay/sample_log_source.h"

#include <algorithm>
#include <charconv>
#include <fstream>

#include <fmt/format.h>

#include "adapters/replay/sample_log_format.h"
#include "models/late_sample.h"

namespace fovea::adapters::replay {

SampleLogSource::SampleLogSource(SampleLogConfig config, const models::SignalRegistry& registry)
    : config_(std::move(config)),
      pacer_(config_.pacer       ? config_.pacer
             : config_.speed > 0 ? std::make_shared<ReplayPacer>(config_.speed)
                                 : nullptr) {
    for (const auto& f : config_.files) read_file(f, registry);
    if (!diagnostics_.empty()) status_.set_last_error(diagnostics_.items().back().str());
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
        status_.add_errors();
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
    // Per signal, the newest time of this file's rows so far: a row older than that
    // arrived late in the recorded session (sample_log_observer.h writes in arrival
    // order) and is replayed as late, into the past, as it was then.
    std::vector<std::int64_t> newest(registry.size(), INT64_MIN);
    while (std::getline(in, line)) {
        ++number;
        if (!line.empty() && line.back() == '\r') line.pop_back();
        if (number == 1) {
            if (line != kSampleLogHeader) {
                error(1, 1,
                      fmt::format("not a Fovea sample log: the first line must be \"{}\"",
                                  kSampleLogHeader));
                return;
            }
            continue;
        }
        if (line.empty()) continue;
        status_.add_frames();
        if (!split_csv(line, fields, columns) || fields.size() != kSampleLogColumns) {
            error(number, 1,
                  fmt::format("expected {} comma-separated fields: {}", +kSampleLogColumns,
                              kSampleLogHeader));
            continue;
        }
        models::Sample s;
        const std::string& time = fields[kTimeColumn];
        const auto t_ns = parse_seconds(time);
        if (!t_ns) {
            error(number, columns[kTimeColumn],
                  fmt::format("\"{}\" is not a time in seconds", time));
            continue;
        }
        s.t_ns = *t_ns;
        const std::string& signal = fields[kSignalColumn];
        const auto id = registry.find(signal);
        if (!id) {
            error(number, columns[kSignalColumn],
                  fmt::format("signal '{}' is not in the project", signal));
            continue;
        }
        s.signal = *id;
        const std::string& v = fields[kValueColumn];
        const auto [end, ec] = std::from_chars(v.data(), v.data() + v.size(), s.value);
        if (ec != std::errc{} || end != v.data() + v.size()) {
            error(number, columns[kValueColumn], fmt::format("\"{}\" is not a number", v));
            continue;
        }
        const std::string& quality_text = fields[kQualityColumn];
        const auto quality = parse_quality(quality_text);
        if (!quality) {
            error(number, columns[kQualityColumn],
                  fmt::format("\"{}\" is not a quality (good, uncertain/stale, bad/...)",
                              quality_text));
            continue;
        }
        s.quality = *quality;
        if (s.t_ns < newest[s.signal]) {
            samples_.push_back(models::as_late(s));
            continue;
        }
        newest[s.signal] = s.t_ns;
        samples_.push_back(s);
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
