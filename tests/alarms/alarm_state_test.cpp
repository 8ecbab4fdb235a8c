// The ISA-18.2 state model as a table: every (state, event) pair, accepted or rejected.

#include "runtime/alarms/alarm_state.h"

#include <gtest/gtest.h>

#include <array>
#include <optional>

#include <fmt/format.h>

namespace fovea::runtime::alarms {
namespace {

using S = AlarmState;
using E = AlarmEvent;

// A canonical status for each shown state, condition inactive where it can be.
AlarmStatus status_in(S s) {
    AlarmStatus st;
    switch (s) {
        case S::Normal:
            break;
        case S::Unacknowledged:
            st.active = true, st.acknowledgement = S::Unacknowledged;
            break;
        case S::Acknowledged:
            st.active = true, st.acknowledgement = S::Acknowledged;
            break;
        case S::ReturnedUnacknowledged:
            st.acknowledgement = S::ReturnedUnacknowledged;
            break;
        case S::Shelved:
            st.shelve = ShelveKind::Timed;
            break;
        case S::SuppressedByDesign:
            st.suppressed = true;
            break;
        case S::OutOfService:
            st.out_of_service = true;
            break;
    }
    return st;
}

constexpr std::array<S, kStateCount> kStates{
    S::Normal,  S::Unacknowledged,     S::Acknowledged, S::ReturnedUnacknowledged,
    S::Shelved, S::SuppressedByDesign, S::OutOfService};
constexpr std::array<E, kEventCount> kEvents{
    E::Activate,      E::Clear,       E::Acknowledge,       E::Realarm,
    E::ShelveOneShot, E::ShelveTimed, E::Unshelve,          E::ShelveExpired,
    E::Suppress,      E::Unsuppress,  E::RemoveFromService, E::ReturnToService};

constexpr std::optional<S> R = std::nullopt;  // rejected
// The ISA-18.2 letters: A normal, B unack, C ack, D rtn_unack, E shelved, F suppressed,
// G out of service.
constexpr std::optional<S> A = S::Normal, B = S::Unacknowledged, C = S::Acknowledged,
                           D = S::ReturnedUnacknowledged, E_ = S::Shelved,
                           F = S::SuppressedByDesign, G = S::OutOfService;

// kTable[state][event]: the state after the event, or R.
// clang-format off
const std::array<std::array<std::optional<S>, kEventCount>, kStateCount> kTable{{
    //    activate clear ack realarm shelve1 shelveT unshelve expired suppress unsuppress remove return
    /*A*/ {B,      R,    R,  R,      E_,     E_,     R,       R,      F,       R,         G,     R},
    /*B*/ {R,      D,    C,  R,      E_,     E_,     R,       R,      F,       R,         G,     R},
    /*C*/ {R,      A,    R,  B,      E_,     E_,     R,       R,      F,       R,         G,     R},
    /*D*/ {B,      R,    A,  R,      E_,     E_,     R,       R,      F,       R,         G,     R},
    /*E*/ {E_,     R,    R,  R,      R,      R,      A,       A,      F,       R,         G,     R},
    /*F*/ {F,      R,    R,  R,      R,      R,      R,       R,      R,       A,         G,     R},
    /*G*/ {G,      R,    R,  R,      R,      R,      R,       R,      G,       R,         R,     A},
}};
// clang-format on

TEST(AlarmStateTable, EveryStateEventPairIsAcceptedOrRejectedAsTheTableSays) {
    int checked = 0;
    for (std::size_t si = 0; si < kStates.size(); ++si) {
        for (std::size_t ei = 0; ei < kEvents.size(); ++ei) {
            AlarmStatus st = status_in(kStates[si]);
            ASSERT_EQ(st.state(), kStates[si]);
            const AlarmStatus before = st;
            const Transition t = apply(st, kEvents[ei]);
            const auto expected = kTable[si][ei];
            const std::string where =
                fmt::format("{} + {}", to_string(kStates[si]), to_string(kEvents[ei]));
            EXPECT_EQ(t.from, kStates[si]) << where;
            if (!expected) {
                EXPECT_FALSE(t.accepted) << where << " should be rejected";
                EXPECT_FALSE(t.rejection.empty()) << where << ": a rejection says why";
                EXPECT_EQ(st.state(), kStates[si]) << where;
                EXPECT_EQ(st.active, before.active)
                    << where << ": a rejected event changes nothing";
                EXPECT_EQ(st.shelve, before.shelve) << where;
            } else {
                EXPECT_TRUE(t.accepted) << where << " rejected: " << t.rejection;
                EXPECT_EQ(t.to, *expected) << where << " went to " << to_string(t.to);
                EXPECT_EQ(st.state(), *expected) << where;
            }
            ++checked;
        }
    }
    EXPECT_EQ(checked, 84);
}

// The hidden states with an active condition: coming back shows a new, unacknowledged alarm.
TEST(AlarmStateTable, AnActiveAlarmComesBackUnacknowledgedFromEveryHiddenState) {
    struct Case {
        AlarmStatus status;
        E back;
    };
    AlarmStatus shelved, suppressed, oos;
    shelved.active = suppressed.active = oos.active = true;
    shelved.shelve = ShelveKind::Timed;
    suppressed.suppressed = true;
    oos.out_of_service = true;
    for (auto [st, back] : {Case{shelved, E::Unshelve}, Case{shelved, E::ShelveExpired},
                            Case{suppressed, E::Unsuppress}, Case{oos, E::ReturnToService}}) {
        const Transition t = apply(st, back);
        EXPECT_TRUE(t.accepted) << to_string(back);
        EXPECT_EQ(t.to, S::Unacknowledged) << to_string(back);
    }
}

TEST(AlarmStateTable, ActivationAndClearWhileHiddenAreRecordedNotLost) {
    AlarmStatus st;
    ASSERT_TRUE(apply(st, E::ShelveTimed).accepted);
    const Transition on = apply(st, E::Activate);
    EXPECT_TRUE(on.accepted);
    EXPECT_EQ(on.to, S::Shelved);
    EXPECT_TRUE(st.active);
    // Still active when unshelved: the operator is told now.
    EXPECT_EQ(apply(st, E::Unshelve).to, S::Unacknowledged);
}

TEST(AlarmStateTable, OneShotShelvingEndsWhenTheConditionClears) {
    AlarmStatus st;
    st.active = true;
    st.acknowledgement = S::Unacknowledged;
    ASSERT_TRUE(apply(st, E::ShelveOneShot).accepted);
    EXPECT_EQ(apply(st, E::Clear).to, S::Normal);
    EXPECT_EQ(st.shelve, ShelveKind::None);
    // Timed shelving does not end on clear.
    AlarmStatus timed;
    timed.active = true;
    ASSERT_TRUE(apply(timed, E::ShelveTimed).accepted);
    EXPECT_EQ(apply(timed, E::Clear).to, S::Shelved);
}

// Overlapping reasons: the strongest is shown, and none is forgotten.
TEST(AlarmStateTable, ShelvingSurvivesASuppressionThatCameOnTop) {
    AlarmStatus st;
    ASSERT_TRUE(apply(st, E::ShelveTimed).accepted);
    EXPECT_EQ(apply(st, E::Suppress).to, S::SuppressedByDesign);
    EXPECT_EQ(apply(st, E::RemoveFromService).to, S::OutOfService);
    EXPECT_EQ(apply(st, E::ReturnToService).to, S::SuppressedByDesign);
    EXPECT_EQ(apply(st, E::Unsuppress).to, S::Shelved);
    EXPECT_EQ(apply(st, E::Unshelve).to, S::Normal);
}

TEST(AlarmStateTable, NamesAreStable) {
    // The journal's columns depend on these; changing one breaks every golden file.
    EXPECT_EQ(to_string(S::ReturnedUnacknowledged), "rtn_unack");
    EXPECT_EQ(to_string(S::SuppressedByDesign), "suppressed");
    EXPECT_EQ(to_string(E::ShelveTimed), "shelve_timed");
    EXPECT_EQ(to_string(E::RemoveFromService), "out_of_service");
}

}  // namespace
}  // namespace fovea::runtime::alarms
