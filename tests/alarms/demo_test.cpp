// The demo scenario end to end, on one thread: the demo vehicle's samples through the
// engine into the alarm engine and the DOI stage. The journal must match the golden
// file checked in beside this test, whatever the batching, with or without the
// signal index; and the coolant group's DOI must rise and fall with its alarms.
//
// To regenerate the golden file after an intended change of the demo or the engine:
//   FOVEA_UPDATE_GOLDEN=1 build/tests/alarms_tests --gtest_filter='Demo.*Golden*'
// and read the diff before committing it.

#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <map>

#include "adapters/sim/demo_can.h"
#include "adapters/sim/demo_vehicle.h"
#include "runtime/alarms/alarm_engine.h"
#include "runtime/clock.h"
#include "runtime/doi/doi_stage.h"
#include "runtime/engine.h"
#include "runtime/project.h"
#include "tests/support/files.h"

namespace fovea::runtime::alarms {
namespace {

namespace fs = std::filesystem;
constexpr std::int64_t kS = 1'000'000'000;
constexpr std::int64_t kCycleNs = 240 * kS;

const fs::path kDemo = fs::path(FOVEA_SOURCE_DIR) / "models/demo/demo.toml";
const fs::path kGolden = fs::path(FOVEA_SOURCE_DIR) / "tests/alarms/golden/demo_journal.csv";

struct TextJournal final : JournalListener {
    TextJournal(const std::vector<Rule>& r, const models::SignalRegistry& g)
        : rules(r), registry(g) {
        buffer.append(JournalCsvWriter::kHeader);
    }
    void on_journal(const JournalEntry& e) override {
        JournalCsvWriter::format_row(buffer, e, rules, registry);
        buffer.push_back('\n');
        rows.push_back(e);
    }
    const std::vector<Rule>& rules;
    const models::SignalRegistry& registry;
    fmt::memory_buffer buffer;
    std::vector<JournalEntry> rows;
};

// The coolant group's DOI at every DOI step.
struct DoiTrace final : runtime::EngineObserver {
    DoiTrace(const runtime::doi::DoiStage& s, std::size_t g) : stage(s), group(g) {}
    void on_time(std::int64_t) override {
        const auto snap = stage.snapshot();
        if (trace.empty() || trace.back().first != snap->t_ns)
            trace.emplace_back(snap->t_ns, snap->groups[group]);
    }
    const runtime::doi::DoiStage& stage;
    std::size_t group;
    std::vector<std::pair<std::int64_t, float>> trace;
};

struct DemoRun {
    std::string journal;
    std::vector<JournalEntry> rows;
    std::vector<std::pair<std::int64_t, float>> coolant_doi;
    std::vector<std::string> rule_names;
};

// Acknowledgements to apply at a data time: (time, alarm).
using Acks = std::vector<std::pair<std::int64_t, std::string>>;

DemoRun run_demo(std::int64_t batch_ns, AlarmEngineOptions options = {}, const Acks& acks = {}) {
    auto project = runtime::load_project(kDemo);
    EXPECT_TRUE(project) << project.error().str();
    models::SignalRegistry registry;
    std::vector<models::SignalId> ids;
    for (const auto& s : adapters::sim::demo_signals())
        ids.push_back(*registry.add(
            {std::string(s.name), std::string(s.unit), s.min, s.max, "vehicle", s.period_ns}));
    auto created = AlarmEngine::create(project->alarms, project->alarm_settings,
                                       project->stale_factor, registry, options);
    EXPECT_TRUE(created) << created.error().str();
    AlarmEngine& alarms = **created;
    runtime::doi::DoiStage doi(project->doi, project->groups, registry, alarms);
    std::size_t coolant = 0;
    while (project->groups[coolant].name != "coolant") ++coolant;
    DoiTrace trace(doi, coolant);
    TextJournal journal(alarms.rules(), registry);
    alarms.add_listener(journal);

    runtime::EngineConfig config;
    config.stale_factor = project->stale_factor;
    config.history.max_capacity = 1 << 15;
    runtime::Engine engine(registry, config);
    engine.add_observer(alarms);
    engine.add_observer(doi);
    engine.add_observer(trace);

    // As the simulator bus delivers them: the vehicle's samples through the demo DBC's
    // CAN frames and back (adapters/sim/demo_can.h), so values carry the DBC's quantisation.
    models::Diagnostics dbc_problems;
    auto dbc = adapters::sim::load_sim_dbc({}, dbc_problems);
    EXPECT_TRUE(dbc) << dbc_problems.str();
    auto link = adapters::sim::DemoCanLink::create(std::move(*dbc));
    EXPECT_TRUE(link) << link.error().str();
    std::vector<models::SignalId> catalog(ids.size());
    for (std::size_t i = 0; i < catalog.size(); ++i) catalog[i] = static_cast<models::SignalId>(i);
    adapters::sim::DemoVehicle vehicle(catalog, project->buses.front().seed);
    std::vector<models::Sample> generated, batch;
    std::vector<adapters::can::CanFrame> frames;
    std::size_t next_ack = 0;
    for (std::int64_t until = batch_ns; until - batch_ns < kCycleNs; until += batch_ns) {
        const std::int64_t end = std::min(until, kCycleNs);
        generated.clear(), frames.clear(), batch.clear();
        vehicle.generate(end, generated);
        (*link)->encode(generated, frames);
        (*link)->decode(frames, ids, batch);
        engine.sink().push(batch);
        engine.step(runtime::kDataDriven);
        // Operator actions land between batches, at exact data times.
        while (next_ack < acks.size() && acks[next_ack].first <= end) {
            OperatorCommand c;
            c.alarm = acks[next_ack].second;
            c.user = "test";
            EXPECT_TRUE(alarms.apply(c, acks[next_ack].first).accepted) << c.alarm;
            ++next_ack;
        }
    }
    DemoRun run;
    run.journal = fmt::to_string(journal.buffer);
    run.rows = journal.rows;
    run.coolant_doi = trace.trace;
    for (const auto& r : alarms.rules()) run.rule_names.push_back(r.name);
    return run;
}

TEST(Demo, JournalMatchesTheGoldenFile) {
    const DemoRun run = run_demo(100'000'000);  // 100 ms batches, as the simulator pushes them
    if (std::getenv("FOVEA_UPDATE_GOLDEN")) {
        fs::create_directories(kGolden.parent_path());
        std::ofstream(kGolden, std::ios::binary) << run.journal;
        GTEST_SKIP() << "wrote " << kGolden;
    }
    ASSERT_TRUE(fs::exists(kGolden)) << kGolden;
    EXPECT_EQ(run.journal, fovea::testing::read_file(kGolden));
}

TEST(Demo, JournalIsTheSameWhateverTheBatchingAndWithoutTheSignalIndex) {
    const DemoRun reference = run_demo(100'000'000);
    EXPECT_EQ(run_demo(7'000'000).journal, reference.journal) << "7 ms batches";
    EXPECT_EQ(run_demo(3 * kS).journal, reference.journal) << "3 s batches";
    EXPECT_EQ(run_demo(100'000'000, {.index_by_signal = false}).journal, reference.journal)
        << "every rule on every sample";
}

// The scenario in adapters/sim/demo_vehicle.h, alarm by alarm.
TEST(Demo, AlarmsComeWhenTheScenarioSaysAndClearWhenItRecovers) {
    const DemoRun run = run_demo(100'000'000);
    std::map<std::string, std::vector<std::pair<JournalEvent, double>>> by_rule;
    for (const auto& e : run.rows)
        if (e.rule != kNoRule)
            by_rule[run.rule_names[e.rule]].emplace_back(e.event,
                                                         static_cast<double>(e.t_ns) * 1e-9);
    auto expect_once = [&](const std::string& name, double on_from, double on_to, double off_from,
                           double off_to) {
        const auto& ev = by_rule[name];
        ASSERT_EQ(ev.size(), 2u) << name << " should activate and clear exactly once";
        EXPECT_EQ(ev[0].first, JournalEvent::Activate) << name;
        EXPECT_GE(ev[0].second, on_from) << name;
        EXPECT_LE(ev[0].second, on_to) << name;
        EXPECT_EQ(ev[1].first, JournalEvent::Clear) << name;
        EXPECT_GE(ev[1].second, off_from) << name;
        EXPECT_LE(ev[1].second, off_to) << name;
    };
    expect_once("TyrePressureLowRL", 45, 60, 176,
                184);  // slow puncture 20-70 s, re-inflated 176-184 s
    expect_once("CoolantRisingFast", 65, 80, 85, 100);  // the overheat builds 60-100 s
    expect_once("CoolantHigh", 75, 90, 130, 175);       // recovers 130-175 s
    expect_once("CoolantOverheat", 85, 100, 130, 160);  // peaks near 118 degC
    expect_once("WheelSpeedDeviation", 90, 105, 150,
                158);  // the drift 90-105 s, recovery 150-158 s
    expect_once("OilPressureStale", 120, 120.5, 150, 150.1);  // silent 120-150 s
    EXPECT_TRUE(by_rule["OilPressureLow"].empty());
    EXPECT_TRUE(by_rule["BatteryLow"].empty());
    // The door opens while the car stands: recorded, never shown.
    bool door_activated_hidden = false;
    for (const auto& e : run.rows)
        if (e.rule != kNoRule && run.rule_names[e.rule] == "DoorOpenWhileDriving") {
            EXPECT_NE(e.to, AlarmState::Unacknowledged);
            door_activated_hidden |=
                e.event == JournalEvent::Activate && e.to == AlarmState::SuppressedByDesign;
        }
    EXPECT_TRUE(door_activated_hidden);
}

TEST(Demo, TheCoolantGroupsDoiRisesAndFallsWithItsAlarm) {
    // The operator acknowledges the coolant alarms at 160 s, after they have cleared.
    const Acks acks{
        {160 * kS, "CoolantRisingFast"}, {160 * kS, "CoolantHigh"}, {160 * kS, "CoolantOverheat"}};
    const DemoRun run = run_demo(100'000'000, {}, acks);
    auto doi_at = [&](double t_s) {
        const auto t = static_cast<std::int64_t>(t_s * 1e9);
        float v = 0;
        for (const auto& [tt, d] : run.coolant_doi)
            if (tt <= t) v = d;
        return v;
    };
    double first_activation = 0;
    for (const auto& e : run.rows)
        if (e.rule != kNoRule && e.event == JournalEvent::Activate &&
            (run.rule_names[e.rule] == "CoolantRisingFast" ||
             run.rule_names[e.rule] == "CoolantHigh")) {
            first_activation = static_cast<double>(e.t_ns) * 1e-9;
            break;
        }
    ASSERT_GT(first_activation, 60.0);
    EXPECT_EQ(doi_at(first_activation - 0.1), 0.0f) << "context before the alarm";
    EXPECT_GT(doi_at(first_activation + 1.0), 0.5f) << "rises within a second";
    EXPECT_GT(doi_at(first_activation + 0.2), doi_at(first_activation + 0.02))
        << "smoothly, not in one jump";
    EXPECT_NEAR(doi_at(110), 1.0f, 1e-6) << "CoolantOverheat (critical, unacknowledged)";
    EXPECT_NEAR(doi_at(158), 0.85f, 1e-3) << "returned to normal, not yet acknowledged";
    // Acknowledged at 160 s: fades over [doi] fade (30 s) to nothing.
    float previous = doi_at(160.5);
    for (double t = 161; t <= 191; t += 1.0) {
        EXPECT_LE(doi_at(t), previous) << t;
        previous = doi_at(t);
    }
    EXPECT_NEAR(doi_at(175), 0.85f * 0.5f, 0.02f) << "half way through the fade";
    EXPECT_EQ(doi_at(195), 0.0f) << "and lands on zero";
    // Every value is an interest: in [0, 1].
    for (const auto& [t, d] : run.coolant_doi) {
        EXPECT_GE(d, 0.0f);
        EXPECT_LE(d, 1.0f);
    }
}

}  // namespace
}  // namespace fovea::runtime::alarms
