#include "adapters/modbus/modbus_source.h"

#include <cassert>
#include <chrono>
#include <cmath>
#include <limits>

#include <fmt/format.h>

#include "adapters/modbus/decode.h"
#include "adapters/modbus/detail/client.h"

namespace fovea::adapters::modbus {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::int64_t steady_ns() {
    return std::chrono::duration_cast<std::chrono::nanoseconds>(
               std::chrono::steady_clock::now().time_since_epoch())
        .count();
}

// Sample time: wall time, the scale LiveClock and every live source use.
std::int64_t wall_ns() {
    return std::chrono::duration_cast<std::chrono::nanoseconds>(
               std::chrono::system_clock::now().time_since_epoch())
        .count();
}

}  // namespace

struct ModbusSource::RequestState {
    Request request;
    RequestHealth health;
    std::vector<std::uint16_t> words;  // sized to the request: FC 3/4
    std::vector<std::uint8_t> bits;    // sized to the request: FC 1/2
};

struct ModbusSource::GroupState {
    int device = 0;
    int group = 0;
    const DeviceConfig* config = nullptr;
    std::vector<RequestState> requests;
    std::vector<double> last_good;  // per point of the group
    int entry = 0;                  // in the schedule
    Backoff offline_backoff{1, 1};
};

struct ModbusSource::PendingWrite {
    PointRef where;
    WriteRecord record;
};

ModbusSource::ModbusSource(LineConfig config) : config_(std::move(config)) {
    std::int64_t backoff_min = std::numeric_limits<std::int64_t>::max(), backoff_max = 0;
    for (int d = 0; d < static_cast<int>(config_.devices.size()); ++d) {
        const DeviceConfig& device = config_.devices[d];
        assert(check_device(device, config_.transport).empty());
        backoff_min = std::min(backoff_min, device.backoff_min_ns);
        backoff_max = std::max(backoff_max, device.backoff_max_ns);
        write_logs_.push_back(std::make_unique<WriteLog>(device.write_log));
        for (int g = 0; g < static_cast<int>(device.polls.size()); ++g) {
            const PollGroupConfig& poll = device.polls[g];
            GroupState state;
            state.device = d;
            state.group = g;
            state.config = &device;
            state.last_good.assign(poll.points.size(), kNaN);
            state.offline_backoff = Backoff(device.backoff_min_ns, device.backoff_max_ns);
            for (Request& r : plan_group(poll, device)) {
                RequestState rs;
                if (is_bit_table(r.table))
                    rs.bits.resize(r.count);
                else
                    rs.words.resize(r.count);
                rs.request = std::move(r);
                state.requests.push_back(std::move(rs));
            }
            for (int i = 0; i < static_cast<int>(poll.points.size()); ++i)
                by_signal_[poll.points[i].signal] = {d, g, i};
            groups_.push_back(std::move(state));
        }
    }
    // Serial devices share their port; its reopening backs off like the most patient one.
    link_backoff_ =
        std::make_unique<Backoff>(config_.devices.empty() ? 100'000'000 : backoff_min,
                                  config_.devices.empty() ? 10'000'000'000 : backoff_max);
}

ModbusSource::~ModbusSource() {
    stop();
}

const PointConfig& ModbusSource::point(const PointRef& r) const {
    return config_.devices[r.device].polls[r.group].points[r.point];
}

void ModbusSource::start(models::SampleSink& sink) {
    if (thread_.joinable()) return;
    {
        std::lock_guard lock(mutex_);
        stop_requested_ = false;
    }
    status_.set_state(LinkState::Connecting);
    thread_ = std::thread([this, &sink] { run(sink); });
}

void ModbusSource::stop() {
    if (!thread_.joinable()) return;
    {
        std::lock_guard lock(mutex_);
        stop_requested_ = true;
    }
    wake_.notify_all();
    thread_.join();
    status_.set_state(LinkState::Stopped);
}

SourceStatus ModbusSource::status() const {
    return status_.snapshot();
}

ModbusStats ModbusSource::stats() const {
    std::lock_guard lock(mutex_);
    return stats_;
}

bool ModbusSource::wait_until(std::int64_t steady_deadline_ns) {
    std::unique_lock lock(mutex_);
    // Only a deadline still ahead is waited for: a timed wait costs the timer slack
    // (about 50 us) even when it is already due.
    if (steady_ns() < steady_deadline_ns) {
        const auto deadline =
            std::chrono::steady_clock::time_point(std::chrono::nanoseconds(steady_deadline_ns));
        wake_.wait_until(lock, deadline,
                         [&] { return stop_requested_ || !pending_writes_.empty(); });
    }
    return !stop_requested_;
}

bool ModbusSource::stopping() const {
    std::lock_guard lock(mutex_);
    return stop_requested_;
}

void ModbusSource::run(models::SampleSink& sink) {
    detail::Client client(config_);
    PollSchedule schedule;
    const std::int64_t start = steady_ns();
    for (auto& g : groups_)
        g.entry = schedule.add(config_.devices[g.device].polls[g.group].period_ns, start);
    std::vector<models::Sample> batch;
    reconnect_at_ = start;
    while (wait_until(0)) {
        if (!client.connected()) {
            if (steady_ns() < reconnect_at_) {
                if (!wait_until(reconnect_at_)) break;
                run_writes(client);  // woken by a write: it fails, there is no link
                continue;
            }
            if (!reconnect(client, batch)) {
                deliver(sink, batch);
                continue;
            }
        }
        run_writes(client);
        const int entry = schedule.next();
        if (!wait_until(schedule.due(entry))) break;
        if (steady_ns() < schedule.due(entry)) continue;  // woken early by a write request
        GroupState& g = groups_[entry];
        poll_group(client, g, batch);
        deliver(sink, batch);
        const std::int64_t now = steady_ns();
        const std::int64_t skipped = schedule.completed(entry, now);
        bool offline = true;
        for (const auto& r : g.requests)
            offline = offline && r.health.missed() >= g.config->bad_after;
        if (offline)
            schedule.defer(entry, now + g.offline_backoff.next());
        else
            g.offline_backoff.reset();
        std::lock_guard lock(mutex_);
        stats_.skipped_cycles += static_cast<std::uint64_t>(skipped);
        stats_.bytes_discarded = client.bytes_discarded();
    }
    client.close();
}

bool ModbusSource::reconnect(detail::Client& client, std::vector<models::Sample>& batch) {
    auto connected = client.connect();
    if (connected) {
        link_backoff_->reset();
        status_.set_state(LinkState::Up);
        std::lock_guard lock(mutex_);
        ++stats_.connects;
        return true;
    }
    {
        std::lock_guard lock(mutex_);
        ++stats_.connect_failures;
    }
    status_.add_errors();
    link_lost(client, connected.error(), batch);
    return false;
}

void ModbusSource::link_lost(detail::Client& client, const std::string& why,
                             std::vector<models::Sample>& batch) {
    client.close();
    const std::int64_t t = wall_ns();
    for (auto& g : groups_)
        for (auto& r : g.requests) publish(g, r, {Outcome::LinkLost}, t, batch);
    reconnect_at_ = steady_ns() + link_backoff_->next();
    status_.set_last_error(why);
    status_.set_state(LinkState::Down);
}

void ModbusSource::poll_group(detail::Client& client, GroupState& g,
                              std::vector<models::Sample>& batch) {
    client.select_device(*g.config);
    bool all_ok = true;
    for (RequestState& r : g.requests) {
        if (stopping()) return;
        if (!client.connected()) {
            // A timeout or a lie closed the TCP connection: a fresh one cannot carry a late
            // reply, so carry on with the next request on it.
            if (!reconnect(client, batch)) return;
            client.select_device(*g.config);
        }
        const PollResult result =
            client.read(r.request.table, r.request.address, r.request.count, r.words, r.bits);
        const std::int64_t t = wall_ns();
        {
            status_.add_frames();
            if (result.outcome != Outcome::Ok) status_.add_errors();
            std::lock_guard lock(mutex_);
            ++stats_.polls;
            switch (result.outcome) {
                case Outcome::Ok:
                    ++stats_.ok;
                    break;
                case Outcome::Timeout:
                    ++stats_.timeouts;
                    break;
                case Outcome::Exception:
                    ++stats_.exceptions;
                    ++stats_.exception_codes[result.exception < 16 ? result.exception : 0];
                    break;
                case Outcome::Malformed:
                    ++stats_.malformed;
                    break;
                case Outcome::LinkLost:
                    ++stats_.link_losses;
                    break;
            }
        }
        if (result.outcome == Outcome::LinkLost) {
            link_lost(client, fmt::format("{}: {}", g.config->name, result.message), batch);
            return;
        }
        publish(g, r, result, t, batch);
        if (result.outcome == Outcome::Ok) continue;
        all_ok = false;
        status_.set_last_error(fmt::format("{}: {} {} {}+{}: {}", g.config->name,
                                           to_string(result.outcome), to_string(r.request.table),
                                           r.request.address, r.request.count, result.message));
        if (result.outcome == Outcome::Timeout || result.outcome == Outcome::Malformed)
            client.recover();
    }
    status_.set_state(all_ok ? LinkState::Up : LinkState::Degraded);
}

void ModbusSource::publish(GroupState& g, RequestState& r, const PollResult& result,
                           std::int64_t t_ns, std::vector<models::Sample>& batch) {
    const std::optional<models::Quality> q = r.health.on_result(result, *g.config);
    const auto& points = config_.devices[g.device].polls[g.group].points;
    std::uint64_t out_of_range = 0, sensor_failures = 0;
    if (result.outcome == Outcome::Ok) {
        for (std::uint32_t i : r.request.points) {
            const PointConfig& p = points[i];
            const int offset = p.address - r.request.address;
            std::uint16_t bit_word = 0;
            std::span<const std::uint16_t> words;
            if (is_bit_table(p.table)) {
                bit_word = r.bits[offset];
                words = {&bit_word, 1};
            } else {
                words = std::span<const std::uint16_t>(r.words).subspan(offset, width_of(p.type));
            }
            const double raw = decode_raw(p, words);
            const models::Quality vq = value_quality(p, raw);
            const double value = std::isfinite(raw) ? to_physical(p, raw) : kNaN;
            if (vq.is_good()) g.last_good[i] = value;
            if (vq.reason == models::QualityReason::EngineeringUnitsExceeded) ++out_of_range;
            if (vq.reason == models::QualityReason::SensorFailure) ++sensor_failures;
            batch.push_back({t_ns, value, p.id, vq});
        }
    } else if (q) {
        for (std::uint32_t i : r.request.points) {
            const double value = q->severity == models::Severity::Uncertain ? g.last_good[i] : kNaN;
            batch.push_back({t_ns, value, points[i].id, *q});
        }
    }
    if (out_of_range || sensor_failures) {
        std::lock_guard lock(mutex_);
        stats_.out_of_range += out_of_range;
        stats_.sensor_failures += sensor_failures;
    }
}

void ModbusSource::deliver(models::SampleSink& sink, std::vector<models::Sample>& batch) {
    if (batch.empty()) return;
    const std::size_t taken = sink.offer(batch);
    status_.add_samples(taken);
    status_.add_dropped(batch.size() - taken);
    batch.clear();
}

models::Expected<std::uint64_t, std::string> ModbusSource::request_write(std::string_view signal,
                                                                         double value,
                                                                         std::string origin) {
    WriteRecord record;
    record.t_ns = wall_ns();
    record.signal = std::string(signal);
    record.value = value;
    record.origin = std::move(origin);
    const auto it = by_signal_.find(signal);
    if (it == by_signal_.end()) {
        record.device = config_.name;
        record.detail = fmt::format("no register of {} feeds signal '{}'", config_.name, signal);
    } else {
        const PointConfig& p = point(it->second);
        record.device = config_.devices[it->second.device].name;
        record.table = p.table;
        record.address = static_cast<std::uint16_t>(p.address);
        if (!p.writable) {
            record.detail = "the register is not marked writable in the project";
        } else if (auto raw = encode(p, value)) {
            record.raw = std::move(*raw);
        } else {
            record.detail = std::move(raw).error();
        }
    }
    const bool accepted = record.raw.size() > 0;
    const std::string detail = record.detail;
    if (!accepted) {
        WriteLog& log = *write_logs_[it == by_signal_.end() ? 0 : it->second.device];
        {
            std::lock_guard lock(mutex_);
            ++stats_.writes_refused;
        }
        log.append(std::move(record));
        if (auto e = log.error()) status_.set_last_error(std::move(*e));
        return models::unexpected(detail);
    }
    std::uint64_t number;
    {
        std::lock_guard lock(mutex_);
        number = ++stats_.writes;
        pending_writes_.push_back({it->second, std::move(record)});
    }
    wake_.notify_all();
    return number;
}

void ModbusSource::run_writes(detail::Client& client) {
    for (;;) {
        PendingWrite w;
        {
            std::lock_guard lock(mutex_);
            if (pending_writes_.empty()) return;
            w = std::move(pending_writes_.front());
            pending_writes_.pop_front();
        }
        const DeviceConfig& device = config_.devices[w.where.device];
        PollResult result{Outcome::LinkLost, 0, "not connected"};
        if (client.connected()) {
            client.select_device(device);
            result = client.write(w.record.table, w.record.address, w.record.raw);
            if (result.outcome == Outcome::Timeout || result.outcome == Outcome::Malformed)
                client.recover();
        }
        w.record.t_ns = wall_ns();
        w.record.result = result.outcome == Outcome::Ok ? WriteRecord::Result::Written
                                                        : WriteRecord::Result::Failed;
        if (result.outcome != Outcome::Ok)
            w.record.detail = fmt::format("{}: {}", to_string(result.outcome), result.message);
        if (result.outcome != Outcome::Ok) {
            std::lock_guard lock(mutex_);
            ++stats_.writes_failed;
        }
        WriteLog& log = *write_logs_[w.where.device];
        log.append(std::move(w.record));
        if (auto e = log.error()) status_.set_last_error(std::move(*e));
    }
}

std::vector<WriteRecord> ModbusSource::writes() const {
    std::vector<WriteRecord> out;
    for (const auto& log : write_logs_) {
        auto r = log->records();
        out.insert(out.end(), r.begin(), r.end());
    }
    return out;
}

}  // namespace fovea::adapters::modbus
