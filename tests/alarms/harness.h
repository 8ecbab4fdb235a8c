#pragma once
// A fake-clock harness for the alarm engine: signals and rules built in code, samples
// and ticks fed at exact data times, the journal kept as rows and as text.

#include <memory>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "models/signal_registry.h"
#include "runtime/alarms/alarm_engine.h"
#include "runtime/alarms/journal.h"

namespace fovea::runtime::alarms::testing {

constexpr std::int64_t kMs = 1'000'000;
constexpr std::int64_t kS = 1'000'000'000;

// "signal op value", as [[alarm]] suppress_when writes it.
inline alarms::SignalCondition when(std::string signal, alarms::SignalCondition::Op op,
                                    double value) {
    alarms::SignalCondition c;
    c.signal = std::move(signal);
    c.op = op;
    c.value = value;
    return c;
}

struct Rows final : JournalListener {
    std::vector<JournalEntry> rows;
    void on_journal(const JournalEntry& e) override { rows.push_back(e); }
};

class Harness {
  public:
    models::SignalId signal(const std::string& name, std::int64_t period_ns = 0) {
        return *registry.add({.name = name, .expected_period_ns = period_ns});
    }
    alarms::AlarmConfig& rule(const std::string& name, alarms::AlarmKind kind,
                              std::vector<std::string> signals, double limit = 0.0) {
        alarms::AlarmConfig a;
        a.name = name;
        a.kind = kind;
        a.signals = std::move(signals);
        a.limit = limit;
        configs.push_back(std::move(a));
        return configs.back();
    }
    void build(const alarms::AlarmSettings& settings = {}, std::vector<ShelvedRecord> restored = {},
               AlarmEngineOptions options = {}) {
        auto rules = compile_rules(configs, registry);
        ASSERT_TRUE(rules) << rules.error().str();
        engine = std::make_unique<AlarmEngine>(std::move(*rules), settings, registry.size(),
                                               std::move(restored), options);
        engine->add_listener(journal);
    }
    void feed(models::SignalId id, std::int64_t t_ns, double value,
              models::Quality q = models::Quality::good()) {
        const models::Sample s{t_ns, value, id, q};
        engine->on_samples(std::span(&s, 1));
    }
    void tick(std::int64_t t_ns) { engine->on_time(t_ns); }
    AlarmEngine::CommandResult command(OperatorCommand::Action action, const std::string& alarm,
                                       std::int64_t t_ns, std::int64_t duration_ns = 0,
                                       std::string reason = "test") {
        OperatorCommand c;
        c.action = action;
        c.alarm = alarm;
        c.duration_ns = duration_ns;
        c.user = "tester";
        c.reason = std::move(reason);
        return engine->apply(c, t_ns);
    }
    const AlarmView& view(const std::string& name) const {
        return engine->views()[*engine->find(name)];
    }
    AlarmState state(const std::string& name) const { return view(name).state; }

    // "3.000000 CoolantHigh normal->unack activate" per row (flood rows: "(flood)").
    std::vector<std::string> lines() const {
        std::vector<std::string> out;
        for (const auto& e : journal.rows) {
            fmt::memory_buffer b;
            JournalCsvWriter::format_row(b, e, engine->rules(), registry);
            out.push_back(fmt::to_string(b));
        }
        return out;
    }
    std::vector<std::string> events() const {
        std::vector<std::string> out;
        for (const auto& e : journal.rows)
            out.push_back(fmt::format("{:.3f} {} {}->{} {}", static_cast<double>(e.t_ns) * 1e-9,
                                      e.rule == kNoRule ? "(flood)" : engine->rules()[e.rule].name,
                                      to_string(e.from), to_string(e.to), to_string(e.event)));
        return out;
    }
    std::size_t count(JournalEvent event) const {
        std::size_t n = 0;
        for (const auto& e : journal.rows) n += e.event == event;
        return n;
    }

    models::SignalRegistry registry;
    std::vector<alarms::AlarmConfig> configs;
    std::unique_ptr<AlarmEngine> engine;
    Rows journal;
};

}  // namespace fovea::runtime::alarms::testing
