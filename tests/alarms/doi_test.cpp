// The DOI engine: each source, their max combination, smoothing and rate limit; and the
// screen's DOI, which raises the engine's at once by the operator's pins and lens.

#include "runtime/doi/doi_engine.h"

#include <gtest/gtest.h>

#include "runtime/doi/screen_doi.h"

namespace fovea::runtime::doi {
namespace {

using models::AlarmPriority;
using runtime::alarms::AlarmState;
using runtime::alarms::AlarmView;
constexpr std::int64_t kS = 1'000'000'000;
constexpr std::int64_t kMs = 1'000'000;

AlarmView in_state(AlarmState s, AlarmState previous = AlarmState::Normal, std::int64_t since = 0) {
    AlarmView v;
    v.state = s;
    v.previous_state = previous;
    v.since_ns = since;
    return v;
}

TEST(DoiAlarm, UnacknowledgedAboveReturnedAboveAcknowledgedAndHiddenIsNothing) {
    const doi::DoiSettings d;
    auto doi = [&](AlarmState s) {
        return DoiEngine::alarm_interest(in_state(s), models::AlarmPriority::Critical, 0, false, d);
    };
    EXPECT_FLOAT_EQ(doi(AlarmState::Unacknowledged), 1.0f);
    EXPECT_FLOAT_EQ(doi(AlarmState::ReturnedUnacknowledged), 0.85f);
    EXPECT_FLOAT_EQ(doi(AlarmState::Acknowledged), 0.6f);
    EXPECT_EQ(doi(AlarmState::Normal), 0.0f);
    EXPECT_EQ(doi(AlarmState::Shelved), 0.0f);
    EXPECT_EQ(doi(AlarmState::SuppressedByDesign), 0.0f);
    EXPECT_EQ(doi(AlarmState::OutOfService), 0.0f);
    const AlarmView unack = in_state(AlarmState::Unacknowledged);
    EXPECT_GT(DoiEngine::alarm_interest(unack, models::AlarmPriority::High, 0, false, d),
              DoiEngine::alarm_interest(unack, models::AlarmPriority::Medium, 0, false, d));
    EXPECT_GT(DoiEngine::alarm_interest(unack, models::AlarmPriority::Medium, 0, false, d),
              DoiEngine::alarm_interest(unack, models::AlarmPriority::Low, 0, false, d));
}

TEST(DoiAlarm, FadesLinearlyAfterReturnToNormal) {
    doi::DoiSettings d;
    d.fade_ns = 10 * kS;
    const AlarmView v = in_state(AlarmState::Normal, AlarmState::Acknowledged, 100 * kS);
    auto at = [&](std::int64_t t) {
        return DoiEngine::alarm_interest(v, models::AlarmPriority::Critical, t, false, d);
    };
    EXPECT_FLOAT_EQ(at(100 * kS), 0.6f);
    EXPECT_FLOAT_EQ(at(105 * kS), 0.3f);
    EXPECT_EQ(at(110 * kS), 0.0f);
    EXPECT_EQ(at(200 * kS), 0.0f);
}

TEST(DoiAlarm, DuringAFloodTheFirstOutStandsOut) {
    const doi::DoiSettings d;
    AlarmView first = in_state(AlarmState::Acknowledged);
    first.first_out = true;
    const AlarmView other = in_state(AlarmState::Unacknowledged);
    EXPECT_EQ(DoiEngine::alarm_interest(first, models::AlarmPriority::Low, 0, true, d), 1.0f);
    EXPECT_FLOAT_EQ(DoiEngine::alarm_interest(other, models::AlarmPriority::Critical, 0, true, d),
                    0.7f);
}

TEST(DoiLens, FullInsideTheInnerRadiusNothingBeyondTheOuterSmoothBetween) {
    const doi::DoiSettings d;  // inner 48 px, radius 240 px
    const layouts::FocusArea lens = magic_lens({1000, 500}, d);
    auto at = [&](float distance) {
        return layouts::interest(lens, glm::vec2(1000 + distance, 500));
    };
    EXPECT_EQ(at(0), 1.0f);
    EXPECT_EQ(at(48), 1.0f);
    EXPECT_EQ(at(240), 0.0f);
    EXPECT_NEAR(at(144), 0.5f, 1e-6);
    float previous = 1.0f;
    for (float r = 48; r <= 240; r += 4) {
        EXPECT_LE(at(r), previous) << r;
        previous = at(r);
    }
    // A group's rectangle counts at its point nearest the pointer: 0 inside, and 5 px
    // from a pointer 3 px right of it and 4 px below (halfway through a 0..10 px lens).
    const layouts::Rect rect{100, 100, 50, 20};
    EXPECT_EQ(layouts::interest(layouts::FocusArea{{120, 110}, 0, 10}, rect), 1.0f);
    EXPECT_FLOAT_EQ(layouts::interest(layouts::FocusArea{{153, 124}, 0, 10}, rect), 0.5f);
}

// Two groups sharing a signal ("gear"), one alarm rule on "coolant".
struct Board {
    Board() {
        runtime::alarms::Rule r;
        r.name = "CoolantHigh";
        r.signal_ids = {0};
        r.priority = models::AlarmPriority::High;
        rules.push_back(r);
        groups = {{"engine", {0, 1}}, {"drive", {2, 3}}, {"gearbox", {3}}};
    }
    DoiEngine engine(const doi::DoiSettings& d = {}) const {
        return DoiEngine(d, 4, groups, rules);
    }
    std::vector<runtime::alarms::Rule> rules;
    std::vector<GroupInfo> groups;
};

FocusInput screen() {
    FocusInput f;
    f.viewport_width = 1000, f.viewport_height = 600;
    f.groups = {{100, 100, 80, 40, true}, {600, 400, 80, 40, true}, {850, 100, 80, 40, true}};
    return f;
}

TEST(DoiEngine, SourcesCombineWithMaxPerSignalAndPerGroup) {
    const Board board;
    doi::DoiSettings d;
    d.rise_ns = 0;  // no smoothing: the targets themselves
    d.max_rate = 1e9;
    DoiEngine e = board.engine(d);
    std::vector<AlarmView> alarms{in_state(AlarmState::Acknowledged)};
    FocusInput f = screen();
    f.pointer_inside = true;
    f.pointer_x = 640, f.pointer_y = 420;  // on the "drive" group
    f.pinned = {1};
    e.step(0, alarms, false, f);
    e.step(10 * kMs, alarms, false, f);
    const auto s = e.signals();
    const auto g = e.groups();
    EXPECT_FLOAT_EQ(s[0], 0.6f * 0.9f) << "coolant: acknowledged, high priority";
    EXPECT_EQ(s[1], 1.0f) << "pinned";
    EXPECT_EQ(s[2], 1.0f) << "under the lens, in 'drive'";
    EXPECT_EQ(s[3], 1.0f) << "gear is shown by 'drive' too";
    EXPECT_EQ(g[0], 1.0f) << "engine: max of its coolant alarm and the pinned signal";
    EXPECT_EQ(g[1], 1.0f) << "drive: under the lens";
    EXPECT_EQ(g[2], 0.0f) << "gearbox shares a signal with 'drive' but is far from the pointer";
}

// The explore brush pins its signals with its DOI at the replay cursor (issue #22 item 4):
// a pin of weight w gives its signal and every group showing it w, the operator's pins
// (no weight) still 1, in the engine and on the screen alike.
TEST(DoiEngine, AWeightedPinGivesItsWeightAndAnOperatorsPinStaysWhole) {
    const Board board;
    doi::DoiSettings d;
    d.rise_ns = 0;  // no smoothing: the targets themselves
    d.max_rate = 1e9;
    DoiEngine e = board.engine(d);
    FocusInput f = screen();
    f.pinned = {2, 3, 1};
    f.pin_weights = {0.4f, 0.25f};  // signal 1 has none: the operator's
    e.step(0, {}, false, f);
    e.step(10 * kMs, {}, false, f);
    EXPECT_FLOAT_EQ(e.signals()[2], 0.4f);
    EXPECT_FLOAT_EQ(e.signals()[3], 0.25f);
    EXPECT_EQ(e.signals()[1], 1.0f);
    EXPECT_EQ(e.signals()[0], 0.0f);
    EXPECT_EQ(e.groups()[0], 1.0f) << "engine shows the operator's pin";
    EXPECT_FLOAT_EQ(e.groups()[1], 0.4f) << "drive: the higher of its weighted pins";
    EXPECT_FLOAT_EQ(e.groups()[2], 0.25f) << "gearbox shows only gear";
    ScreenDoi screen_doi(d, board.groups);
    DoiSnapshot stage;
    stage.groups = {0.0f, 0.1f, 0.5f};
    screen_doi.update(&stage, f);
    EXPECT_FLOAT_EQ(screen_doi.group(1), 0.4f);
    EXPECT_FLOAT_EQ(screen_doi.group(2), 0.5f) << "the stage's, where it is higher";
    f.pin_weights = {0.0f, 0.0f};
    screen_doi.update(&stage, f);
    EXPECT_FLOAT_EQ(screen_doi.group(1), 0.1f) << "a pin of weight 0 gives nothing";
}

// Thesis 7.4: a value leaving the group's valid range raises the group's DOI with no
// [[alarm]] of its own, as the implicit (level-holding) part; back inside, it is gone.
TEST(DoiEngine, LeavingTheValidRangeRaisesTheGroupsDoi) {
    Board board;
    board.groups[1].valid.min = 0.0;  // "drive": signals 2 and 3
    board.groups[1].valid.max = 100.0;
    doi::DoiSettings d;
    d.rise_ns = d.fall_ns = 0;
    d.max_rate = 1e9;
    DoiEngine e = board.engine(d);
    const auto at = [&](std::int64_t t, double value) {
        e.observe(std::vector<models::Sample>{{t, value, 2, {}}});
        e.step(t, {}, false, screen());
    };
    at(0, 50.0);
    EXPECT_EQ(e.groups()[1], 0.0f) << "inside its range";
    EXPECT_EQ(e.group_alarms()[1], 0.0f);
    at(10 * kMs, 120.0);
    EXPECT_FLOAT_EQ(e.group_targets()[1], 0.8f) << "above valid_max";
    EXPECT_FLOAT_EQ(e.group_alarms()[1], 0.8f) << "holds the level, as an alarm does";
    EXPECT_FLOAT_EQ(e.groups()[1], 0.8f);
    EXPECT_EQ(e.groups()[0], 0.0f) << "'engine' has no valid range";
    EXPECT_EQ(e.groups()[2], 0.0f) << "'gearbox' shows signal 3 only";
    at(20 * kMs, -1.0);
    EXPECT_FLOAT_EQ(e.group_targets()[1], 0.8f) << "below valid_min";
    at(30 * kMs, 100.0);
    EXPECT_EQ(e.group_targets()[1], 0.0f) << "the bound itself is valid";
    EXPECT_EQ(e.group_alarms()[1], 0.0f);
}

TEST(DoiEngine, TheFocusRegionFavoursGroupsNearTheGoldenSectionPoint) {
    const Board board;
    doi::DoiSettings d;
    d.region = doi::DoiSettings::Region::Golden;  // (382, 229) on 1000 x 600
    d.region_radius_px = 400;
    d.rise_ns = 0;
    d.max_rate = 1e9;
    DoiEngine e = board.engine(d);
    e.step(0, {}, false, screen());
    e.step(1, {}, false, screen());
    const auto g = e.groups();
    EXPECT_GT(g[0], g[1])
        << "engine (at 100,100) is nearer to the golden point than drive (600,400)";
    EXPECT_GT(g[1], g[2]);
    EXPECT_LE(g[0], static_cast<float>(d.region_weight));
}

TEST(DoiEngine, SmoothedAndRateLimitedSoFocusDoesNotJump) {
    const Board board;
    DoiEngine e = board.engine();  // rise 150 ms, fall 800 ms, at most 2 per second
    const std::vector<AlarmView> on{in_state(AlarmState::Unacknowledged)};
    e.step(0, {}, false, {});
    e.step(100 * kMs, on, false, {});
    EXPECT_LE(e.signals()[0], 0.2f + 1e-6f) << "at most max_rate x dt";
    EXPECT_GT(e.signals()[0], 0.0f);
    float previous = e.signals()[0];
    for (int k = 2; k < 30; ++k) {
        e.step(k * 100 * kMs, on, false, {});
        EXPECT_GE(e.signals()[0], previous);
        EXPECT_LE(e.signals()[0] - previous, 0.2f + 1e-6f);
        previous = e.signals()[0];
    }
    EXPECT_EQ(e.signals()[0], 0.9f) << "lands exactly on the target";
    e.step(3 * kS, {}, false, {});
    EXPECT_LT(e.signals()[0], 0.9f);
    EXPECT_GT(e.signals()[0], 0.7f) << "falls more slowly than it rises";
}

TEST(DoiEngine, DeterministicForTheSameInputs) {
    const Board board;
    DoiEngine a = board.engine(), b = board.engine();
    FocusInput f = screen();
    f.pointer_inside = true;
    for (int k = 0; k < 200; ++k) {
        f.pointer_x = static_cast<float>(100 + 5 * k), f.pointer_y = 300;
        const std::vector<AlarmView> alarms{
            in_state(k % 50 < 25 ? AlarmState::Unacknowledged : AlarmState::Normal,
                     AlarmState::Acknowledged, k * 20 * kMs)};
        a.step(k * 20 * kMs, alarms, false, f);
        b.step(k * 20 * kMs, alarms, false, f);
        ASSERT_EQ(std::vector<float>(a.groups().begin(), a.groups().end()),
                  std::vector<float>(b.groups().begin(), b.groups().end()));
        for (float v : a.groups()) {
            ASSERT_GE(v, 0.0f);
            ASSERT_LE(v, 1.0f);
        }
    }
    const auto snap = a.make_snapshot();
    EXPECT_EQ(snap->groups.size(), 3u);
    EXPECT_EQ(snap->t_ns, 199 * 20 * kMs);
}

// The stage's DOI raised at once: a pin to 1, the lens as it measures, nothing else
// changed (the region and the alarms are the stage's, smoothed).
TEST(ScreenDoi, RaisesTheStagesDoiAtOnceByPinsAndTheLens) {
    const Board board;
    ScreenDoi screen_doi(doi::DoiSettings{}, board.groups);
    DoiSnapshot stage;
    stage.groups = {0.25f, 0.5f, 0.75f};
    FocusInput f = screen();
    screen_doi.update(&stage, f);
    EXPECT_EQ(std::vector<float>(screen_doi.groups().begin(), screen_doi.groups().end()),
              stage.groups)
        << "no pointer, no pins: the stage's";
    f.pinned = {3};  // gear: shown by drive and gearbox
    f.pointer_inside = true;
    f.pointer_x = 140, f.pointer_y = 120;  // on the engine group
    screen_doi.update(&stage, f);
    EXPECT_EQ(screen_doi.group(0), 1.0f) << "under the lens";
    EXPECT_EQ(screen_doi.group(1), 1.0f) << "pinned";
    EXPECT_EQ(screen_doi.group(2), 1.0f) << "pinned";
    f.pinned.clear();
    f.pointer_x = 180 + 144, f.pointer_y = 120;  // 144 px right of it: halfway through the lens
    screen_doi.update(&stage, f);
    EXPECT_NEAR(screen_doi.group(0), 0.5f, 1e-6f);
    EXPECT_EQ(screen_doi.group(1), 0.5f);
    f.pointer_inside = false;
    screen_doi.update(nullptr, f);
    EXPECT_EQ(screen_doi.group(0), 0.0f) << "no stage yet and no focus: nothing";
}

// One definition: what the screen shows at once is what the engine settles on for the
// same pins and pointer (no alarms, no region).
TEST(ScreenDoi, ShowsAtOnceWhatTheEngineSettlesOnForTheSameFocus) {
    const Board board;
    doi::DoiSettings d;
    d.region = doi::DoiSettings::Region::None;
    DoiEngine engine = board.engine(d);
    ScreenDoi screen_doi(d, board.groups);
    FocusInput f = screen();
    f.pointer_inside = true;
    f.pointer_x = 640, f.pointer_y = 440 + 144;  // halfway through the lens below drive
    f.pinned = {0};
    screen_doi.update(nullptr, f);
    for (int k = 0; k < 500; ++k) engine.step(k * 20 * kMs, {}, false, f);
    ASSERT_GT(screen_doi.group(1), 0.0f);
    ASSERT_LT(screen_doi.group(1), 1.0f);
    for (std::size_t g = 0; g < board.groups.size(); ++g)
        EXPECT_FLOAT_EQ(screen_doi.group(g), engine.groups()[g]) << board.groups[g].name;
}

}  // namespace
}  // namespace fovea::runtime::doi
