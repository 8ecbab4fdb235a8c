// Samples that arrived late (Sample::historical, store and forward): the engine puts
// them into the histories' past in time order, reports them apart from the live ones,
// moves no data time with them, and the alarm engine raises nothing from them; the
// journal gets one late_data row per node per gap (runtime/late_data_journal.h).

#include <gtest/gtest.h>

#include <algorithm>
#include <memory>
#include <vector>

#include "models/late_sample.h"
#include "runtime/alarms/alarm_engine.h"
#include "runtime/clock.h"
#include "runtime/engine.h"
#include "runtime/late_data_journal.h"

namespace fovea::runtime {
namespace {

using models::Quality;
using models::Sample;

constexpr std::int64_t kMs = 1'000'000;

Sample live(std::int64_t t_ms, double v, models::SignalId id = 0) {
    return {t_ms * kMs, v, id, Quality::good()};
}
Sample late(std::int64_t t_ms, double v, models::SignalId id = 0) {
    return models::as_late({t_ms * kMs, v, id, Quality::good()});
}

struct Seen : EngineObserver {
    std::vector<Sample> live, late;
    std::vector<std::int64_t> times;
    void on_samples(std::span<const Sample> s) override {
        live.insert(live.end(), s.begin(), s.end());
    }
    void on_late_samples(std::span<const Sample> s) override {
        late.insert(late.end(), s.begin(), s.end());
    }
    void on_time(std::int64_t t) override { times.push_back(t); }
};

struct Rows : alarms::JournalListener {
    std::vector<alarms::JournalEntry> rows;
    void on_journal(const alarms::JournalEntry& e) override { rows.push_back(e); }
};

models::SignalRegistry registry_of(std::initializer_list<const char*> names) {
    models::SignalRegistry r;
    for (const char* n : names) (void)r.add({.name = n, .expected_period_ns = 100 * kMs});
    return r;
}

void feed(Engine& engine, std::vector<Sample> batch) {
    ASSERT_TRUE(engine.sink().push(batch));
    engine.step(kDataDriven);
}

std::vector<std::int64_t> history_ms(const Engine& engine, models::SignalId id) {
    std::vector<Sample> out;
    engine.model().history(id).read_window(INT64_MIN, INT64_MAX, out);
    std::vector<std::int64_t> t;
    for (const Sample& s : out) t.push_back(s.t_ns / kMs);
    return t;
}

TEST(EngineLate, LateSamplesGoIntoThePastInTimeOrderOnce) {
    auto registry = registry_of({"a", "b"});
    Engine engine(registry, EngineConfig{});
    Seen seen;
    engine.add_observer(seen);
    feed(engine, {live(0, 1), live(100, 1), live(500, 1), live(0, 2, 1)});
    // Out of order within the batch, a time already held (100), a duplicate (300 twice).
    feed(engine,
         {late(300, 3), late(200, 2), late(100, 9), live(600, 1), late(300, 7), late(400, 4, 1)});
    EXPECT_EQ(history_ms(engine, 0), (std::vector<std::int64_t>{0, 100, 200, 300, 500, 600}));
    EXPECT_EQ(history_ms(engine, 1), (std::vector<std::int64_t>{0, 400}));
    std::vector<Sample> out;
    engine.model().history(0).read_window(300 * kMs, 300 * kMs, out);
    EXPECT_EQ(out.at(0).value, 3);  // the first to arrive
    engine.model().history(0).read_window(100 * kMs, 100 * kMs, out);
    EXPECT_EQ(out.at(0).value, 1);  // the live one stays
    // Reported apart, in the order they came, only what went in.
    ASSERT_EQ(seen.late.size(), 3u);
    EXPECT_EQ(seen.late[0].t_ns, 300 * kMs);
    EXPECT_EQ(seen.late[0].value, 3);
    EXPECT_EQ(seen.late[1].t_ns, 200 * kMs);
    EXPECT_EQ(seen.late[2].signal, 1u);
    EXPECT_EQ(seen.live.size(), 5u);
    EXPECT_EQ(engine.late_samples(), 3u);
    EXPECT_EQ(engine.stats().out_of_order, 0u);
    // The latest is the live 600, so current quality is what it says.
    EXPECT_EQ(engine.model().latest(0)->t_ns, 600 * kMs);
}

TEST(EngineLate, LateSamplesMoveNoDataTime) {
    auto registry = registry_of({"a"});
    Engine engine(registry, EngineConfig{});
    Seen seen;
    engine.add_observer(seen);
    feed(engine, {live(0, 1)});
    const std::size_t ticks = seen.times.size();
    feed(engine, {late(5000, 1)});  // newer than anything live, but late
    EXPECT_EQ(engine.data_time(), 0);
    EXPECT_EQ(seen.times.size(), ticks);
    EXPECT_EQ(history_ms(engine, 0), (std::vector<std::int64_t>{0, 5000}));
}

TEST(EngineLate, NoAlarmIsRaisedOrClearedFromTheLateData) {
    auto registry = registry_of({"edge1.temp"});
    alarms::AlarmConfig hi;
    hi.name = "hot";
    hi.kind = alarms::AlarmKind::Hi;
    hi.signals = {"edge1.temp"};
    hi.limit = 50;
    auto created = alarms::AlarmEngine::create({hi}, {}, 3.0, registry);
    ASSERT_TRUE(created);
    auto& alarm_engine = **created;
    Rows rows;
    alarm_engine.add_listener(rows);
    Engine engine(registry, EngineConfig{});
    engine.add_observer(alarm_engine);
    LateDataJournal late_journal({{"edge1", {0}}}, registry.size(), alarm_engine);
    engine.add_observer(late_journal);

    feed(engine, {live(0, 10), live(100, 10)});
    // The node is lost: its signal goes Bad (what GroupState gives on a death).
    feed(engine, {Sample{200 * kMs, 0, 0, Quality::bad(models::QualityReason::NoCommunication)}});
    // Back: live data resume, and the backlog of the gap comes late, far over the limit.
    feed(engine, {live(1000, 10)});
    feed(engine, {late(300, 99), late(400, 99), late(500, 10), live(1100, 10)});
    feed(engine, {late(600, 99)});
    for (const auto& r : rows.rows) EXPECT_NE(r.event, alarms::JournalEvent::Activate);
    // The next loss starts the next gap: the first one's row is written then.
    feed(engine, {Sample{1200 * kMs, 0, 0, Quality::bad(models::QualityReason::NoCommunication)}});
    feed(engine, {live(2000, 10), late(1300, 10)});
    late_journal.finish();
    std::vector<alarms::JournalEntry> late_rows;
    for (const auto& r : rows.rows)
        if (r.event == alarms::JournalEvent::LateData) late_rows.push_back(r);
    ASSERT_EQ(late_rows.size(), 2u);
    EXPECT_EQ(late_rows[0].value, 4);
    EXPECT_EQ(late_rows[0].t_ns, 1200 * kMs);
    EXPECT_EQ(late_rows[0].note,
              "node 'edge1': data from 0.300000 s to 0.600000 s arrived late (4 samples)");
    EXPECT_EQ(late_rows[1].value, 1);
    EXPECT_EQ(late_rows[1].t_ns, 2000 * kMs);
    EXPECT_EQ(history_ms(engine, 0), (std::vector<std::int64_t>{0, 100, 200, 300, 400, 500, 600,
                                                                1000, 1100, 1200, 1300, 2000}));
    // A live sample over the limit still alarms.
    feed(engine, {live(2100, 99)});
    EXPECT_TRUE(std::any_of(rows.rows.begin(), rows.rows.end(), [](const auto& r) {
        return r.event == alarms::JournalEvent::Activate && r.t_ns == 2100 * kMs;
    }));
}

TEST(EngineLate, TheJournalRowIsWrittenAsCsv) {
    auto registry = registry_of({"edge1.temp"});
    alarms::JournalEntry e{.t_ns = 2 * 1'000'000'000LL,
                           .rule = alarms::kNoRule,
                           .event = alarms::JournalEvent::LateData,
                           .value = 4,
                           .note = "node 'edge1': data from 0.3 s to 0.6 s arrived late"};
    fmt::memory_buffer row;
    alarms::JournalCsvWriter::format_row(row, e, {}, registry);
    EXPECT_EQ(fmt::to_string(row),
              "2.000000,,,,,4,,,late_data,node 'edge1': data from 0.3 s to 0.6 s arrived late");
}

}  // namespace
}  // namespace fovea::runtime
