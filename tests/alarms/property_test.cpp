// Properties over random operator and process histories: no activation is ever lost,
// whatever the operator does (shelving, suppression, removal from service), and the
// shown state always agrees with the condition.

#include <gtest/gtest.h>

#include <random>

#include "tests/alarms/harness.h"

namespace fovea::runtime::alarms {
namespace {

using namespace fovea::runtime::alarms::testing;
using models::Quality;
using Action = OperatorCommand::Action;

bool hidden(AlarmState s) {
    return s == AlarmState::Shelved || s == AlarmState::SuppressedByDesign ||
           s == AlarmState::OutOfService;
}

TEST(NoActivationLost, EvenWhileShelvedSuppressedOrOutOfService) {
    for (std::uint32_t seed = 1; seed <= 60; ++seed) {
        Harness h;
        const auto x = h.signal("x");
        const auto gate = h.signal("gate");
        auto& rule = h.rule("X", alarms::AlarmKind::Hi, {"x"}, 0.5);
        rule.suppress_when.push_back(when("gate", alarms::SignalCondition::Op::Greater, 0.8));
        h.build();
        std::mt19937 rng(seed);
        std::uniform_real_distribution<double> unit(0.0, 1.0);
        // The reference: rising edges of "the last usable x is above 0.5".
        bool above = false;
        std::uint64_t expected = 0;
        std::int64_t t = 0;
        for (int step = 0; step < 3000; ++step) {
            t += 10 * kMs;
            const double pick = unit(rng);
            if (pick < 0.55) {
                const double v = unit(rng);
                const bool bad = unit(rng) < 0.1;
                h.feed(x, t, v,
                       bad ? Quality::bad(models::QualityReason::SensorFailure) : Quality::good());
                if (!bad) {
                    expected += !above && v > 0.5;
                    above = v > 0.5;
                }
            } else if (pick < 0.7) {
                h.feed(gate, t, unit(rng));
            } else if (pick < 0.9) {
                static constexpr Action kActions[] = {
                    Action::Acknowledge, Action::ShelveOneShot,     Action::ShelveTimed,
                    Action::Unshelve,    Action::RemoveFromService, Action::ReturnToService};
                const Action a = kActions[rng() % 6];
                h.command(a, "X", t, static_cast<std::int64_t>(unit(rng) * 2e9) + 1);
            } else {
                h.tick(t);
            }
            const AlarmView& v = h.view("X");
            ASSERT_EQ(v.active, above) << "seed " << seed << " step " << step;
            if (!hidden(v.state)) {
                ASSERT_EQ(
                    v.state == AlarmState::Unacknowledged || v.state == AlarmState::Acknowledged,
                    v.active)
                    << "seed " << seed << " step " << step << " state " << to_string(v.state);
            }
        }
        EXPECT_EQ(h.view("X").activations, expected) << "seed " << seed;
        EXPECT_EQ(h.count(JournalEvent::Activate), expected) << "seed " << seed;
        // Every time the alarm came back into view while active, it came back unacknowledged.
        for (const auto& e : h.journal.rows) {
            if (hidden(e.from) && !hidden(e.to) && e.event != JournalEvent::Clear) {
                EXPECT_TRUE(e.to == AlarmState::Unacknowledged || e.to == AlarmState::Normal)
                    << to_string(e.to);
            }
        }
    }
}

}  // namespace
}  // namespace fovea::runtime::alarms
