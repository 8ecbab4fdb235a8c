// The thread contract under ThreadSanitizer: the GUI thread requests commands, reads
// alarm snapshots and posts focus input and groups while the engine thread evaluates.

#include <gtest/gtest.h>

#include <atomic>
#include <thread>

#include "runtime/alarms/alarm_engine.h"
#include "runtime/doi/doi_stage.h"

namespace fovea::runtime::alarms {
namespace {

constexpr std::int64_t kMs = 1'000'000;

TEST(AlarmThreads, GuiRequestsAndSnapshotsRaceFreeWithTheEngineThread) {
    models::SignalRegistry registry;
    (void)registry.add({.name = "temp"});
    alarms::AlarmConfig hi;
    hi.name = "High";
    hi.kind = alarms::AlarmKind::Hi;
    hi.signals = {"temp"};
    hi.limit = 100;
    models::display::GroupConfig group;
    group.name = "engine";
    group.signals = {"temp"};
    auto created = AlarmEngine::create({hi}, {}, 3.0, registry);
    ASSERT_TRUE(created);
    AlarmEngine& engine = **created;
    runtime::doi::DoiStage doi({}, {group}, registry, engine);

    std::atomic<bool> done{false};
    std::thread engine_thread([&] {
        for (std::int64_t k = 0; k < 20000; ++k) {
            const models::Sample s{k * 10 * kMs, (k / 50) % 2 ? 150.0 : 50.0, 0, {}};
            engine.on_samples(std::span(&s, 1));
            engine.on_time(k * 10 * kMs + 5 * kMs);
            doi.on_time(k * 10 * kMs + 5 * kMs);
        }
        done.store(true);
    });
    std::uint64_t seen = 0, last_sequence = 0;
    while (!done.load()) {
        OperatorCommand c;
        c.alarm = "High";
        engine.request(c);
        const auto snap = engine.snapshot();
        EXPECT_GE(snap->sequence, last_sequence);
        last_sequence = snap->sequence;
        seen += snap->alarms.size();
        auto focus = std::make_shared<runtime::doi::FocusInput>();
        focus->pinned = {0};
        doi.set_focus(std::move(focus));
        // Edit mode's groups, posted while the engine thread steps on them.
        if (seen % 2)
            doi.set_groups({group});
        else
            doi.set_groups({group, group});
        const auto groups = doi.snapshot()->groups;
        EXPECT_TRUE(groups.size() == 1 || groups.size() == 2) << groups.size();
        EXPECT_LE(groups.at(0), 1.0f);
        std::this_thread::yield();
    }
    engine_thread.join();
    EXPECT_GT(seen, 0u);
    EXPECT_GT(engine.snapshot()->commands_applied + engine.snapshot()->commands_rejected, 0u);
}

}  // namespace
}  // namespace fovea::runtime::alarms
