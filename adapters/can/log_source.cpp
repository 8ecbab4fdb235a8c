#include "adapters/can/log_source.h"

#include <chrono>
#include <memory>

#include "adapters/can/log_reader.h"

namespace fovea::adapters::can {

LogSource::LogSource(LogSourceConfig config)
    : config_(std::move(config)),
      pacer_(config_.pacer       ? config_.pacer
             : config_.speed > 0 ? std::make_shared<replay::ReplayPacer>(config_.speed)
                                 : nullptr) {}

LogSource::~LogSource() {
    stop();
}

void LogSource::start(models::SampleSink& sink) {
    if (thread_.joinable()) return;
    stop_requested_.store(false);
    status_.set_state(LinkState::Up);
    thread_ = std::thread([this, &sink] { run(sink); });
}

void LogSource::stop() {
    if (!thread_.joinable()) return;
    stop_requested_.store(true);
    thread_.join();
    if (!finished_.load()) status_.set_state(LinkState::Stopped);
}

namespace {

struct Input {
    std::unique_ptr<LogReader> reader;
    std::atomic<std::uint64_t>* bytes_read;  // the source's, summed over its logs
    std::vector<CanFrame> frames = std::vector<CanFrame>(512);
    std::size_t pos = 0, count = 0;
    bool done = false;
    std::vector<int>
        bus_of;  // the log's bus index -> LogBus index, -1 unmapped, -2 not looked up yet

    const CanFrame* head() {
        if (pos == count && !done) {
            const std::uint64_t before = reader->stats().bytes;
            count = reader->read(frames);
            pos = 0;
            done = count == 0;
            bytes_read->fetch_add(reader->stats().bytes - before, std::memory_order_relaxed);
        }
        return pos < count ? &frames[pos] : nullptr;
    }
};

// A resumed log: drops the frames from its index entry up to the first one at or after
// t_ns, which a straight replay had consumed when its engine reached t_ns.
void skip_before(Input& in, std::int64_t t_ns) {
    while (const CanFrame* f = in.head()) {
        if (f->t_ns >= t_ns) return;
        ++in.pos;
    }
}

int find_bus(const std::vector<LogBus>& buses, const std::string& name) {
    int any = -1;
    for (std::size_t i = 0; i < buses.size(); ++i) {
        if (buses[i].interface == name) return static_cast<int>(i);
        if (buses[i].interface == "*" && any < 0) any = static_cast<int>(i);
    }
    return any;
}

}  // namespace

void LogSource::run(models::SampleSink& sink) {
    std::string first_error;  // status().last_error: the first problem
    std::vector<Input> inputs;
    for (std::size_t i = 0; i < config_.logs.size(); ++i) {
        const auto& path = config_.logs[i];
        auto reader = config_.resume && i < config_.resume->indexes.size()
                          ? open_log_at(path, config_.resume->indexes[i],
                                        config_.resume->t_ns - config_.time_offset_ns)
                          : open_log(path);
        if (!reader) {
            std::lock_guard lock(mutex_);
            diagnostics_.add(reader.error());
            if (first_error.empty()) status_.set_last_error(first_error = reader.error().str());
            continue;
        }
        inputs.push_back({std::move(*reader), &bytes_read_});
        if (config_.resume)
            skip_before(inputs.back(), config_.resume->t_ns - config_.time_offset_ns);
    }
    std::vector<Decoder> decoders;
    std::size_t max_signals = 0;
    for (const auto& bus : config_.buses) {
        decoders.emplace_back(bus.databases, bus.options);
        max_signals = std::max(max_signals, decoders.back().max_signals());
    }
    std::vector<DecodedValue> values(max_signals);
    std::vector<models::Sample> batch;
    batch.reserve(4096);
    auto flush = [&] {
        if (batch.empty()) return;
        if (sink.push(batch))
            status_.add_samples(batch.size());
        else
            status_.add_dropped(batch.size());
        batch.clear();
    };
    while (!stop_requested_.load(std::memory_order_relaxed)) {
        Input* next = nullptr;  // the log whose next frame is earliest (ties: the earlier log)
        for (auto& in : inputs)
            if (const CanFrame* f = in.head(); f && (!next || f->t_ns < next->head()->t_ns))
                next = &in;
        if (!next) break;
        const CanFrame& f = next->frames[next->pos];
        if (pacer_ && !pacer_->due(f.t_ns)) {
            flush();  // what is due goes out before we wait
            const auto reached = [&](std::int64_t t) {
                const models::Sample mark = models::data_time_mark(t + config_.time_offset_ns);
                (void)sink.push(std::span(&mark, 1));
            };
            if (!pacer_->wait_until_due(f.t_ns, stop_requested_, reached)) break;
        }
        ++next->pos;
        status_.add_frames();
        if (next->bus_of.size() <= f.bus) next->bus_of.resize(f.bus + 1u, -2);
        int& bus = next->bus_of[f.bus];
        if (bus == -2) bus = find_bus(config_.buses, next->reader->bus_names()[f.bus]);
        if (bus < 0) {
            unmapped_.fetch_add(1, std::memory_order_relaxed);
            continue;
        }
        Decoder::Result result{};
        const std::size_t n = decoders[static_cast<std::size_t>(bus)].decode(f, values, &result);
        if (result == Decoder::Result::Unknown) unknown_.fetch_add(1, std::memory_order_relaxed);
        const auto& ids = config_.buses[static_cast<std::size_t>(bus)].ids;
        for (std::size_t k = 0; k < n; ++k) {
            const auto s = values[k].signal;
            if (s < ids.size() && ids[s] != models::kInvalidSignal)
                batch.push_back(
                    {f.t_ns + config_.time_offset_ns, values[k].value, ids[s], values[k].quality});
        }
        if (batch.size() >= 4096) flush();
    }
    flush();
    const bool complete = !stop_requested_.load();
    {
        std::lock_guard lock(mutex_);
        for (const auto& in : inputs) {
            diagnostics_.append(in.reader->diagnostics());
            status_.add_errors(in.reader->stats().malformed);
            if (const std::error_code ec = in.reader->io_error(); ec && first_error.empty())
                status_.set_last_error(first_error = ec.message());
        }
        if (first_error.empty() && !diagnostics_.items().empty())
            status_.set_last_error(diagnostics_.items().front().str());
    }
    if (complete) {
        finished_.store(true);
        status_.set_state(LinkState::Finished);
        announce_finished();
    }
}

std::optional<std::int64_t> LogSource::data_time_now() const {
    if (!pacer_ || finished_.load()) return std::nullopt;
    const auto t = pacer_->data_time_now();
    if (!t) return std::nullopt;
    return *t + config_.time_offset_ns;
}

SourceStatus LogSource::status() const {
    return status_.snapshot();
}

LogSourceStats LogSource::stats() const {
    return {.unknown_frames = unknown_.load(std::memory_order_relaxed),
            .unmapped_frames = unmapped_.load(std::memory_order_relaxed),
            .bytes_read = bytes_read_.load(std::memory_order_relaxed)};
}

models::Diagnostics LogSource::diagnostics() const {
    std::lock_guard lock(mutex_);
    return diagnostics_;
}

}  // namespace fovea::adapters::can
