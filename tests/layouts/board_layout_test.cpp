#include "layouts/board_layout.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <utility>

#include <glm/geometric.hpp>

namespace fovea::layouts {
namespace {

using models::scene::OrbitCamera;

constexpr glm::vec2 kScreen(1600.0f, 900.0f);

// Level sizes like the instruments issue's trees: LED, numeric, multi, singles.
const std::vector<glm::vec2> kFourLevels{{24, 24}, {90, 40}, {160, 110}, {300, 140}};
const std::vector<glm::vec2> kThreeLevels{{24, 24}, {90, 40}, {140, 140}};

// The demo's groups and anchors (models/demo/demo.toml).
std::vector<BoardGroup> demo_groups(float doi_coolant, float doi_others) {
    return {
        {"coolant", doi_coolant, kFourLevels, glm::vec3(1.45f, 0.0f, 0.75f)},
        {"oil", doi_others, kThreeLevels, glm::vec3(1.45f, 0.0f, 0.75f)},
        {"wheels", doi_others, kFourLevels, glm::vec3(0.0f, 0.0f, 0.32f)},
        {"tyres", doi_others, kFourLevels, glm::vec3(-1.35f, 0.78f, 0.32f)},
        {"drive", doi_others, kThreeLevels, glm::vec3(0.55f, 0.35f, 1.05f)},
        {"electrical", doi_others, kThreeLevels, glm::vec3(1.7f, 0.45f, 0.7f)},
        {"transmission", doi_others, kThreeLevels, glm::vec3(0.9f, 0.0f, 0.45f)},
    };
}

OrbitCamera car_camera() {
    OrbitCamera c;
    models::scene::Bounds car;
    car.add({-2.2f, -0.9f, 0.0f});
    car.add({2.2f, 0.9f, 1.45f});
    c.frame(car, kScreen.x / kScreen.y);
    return c;
}

std::size_t overlaps(const BoardFrame& f) {
    std::size_t n = 0;
    for (std::size_t i = 0; i < f.instruments.size(); ++i)
        for (std::size_t j = i + 1; j < f.instruments.size(); ++j)
            n += overlap_area(f.instruments[i].rect, f.instruments[j].rect) > 1e-3f ? 1 : 0;
    return n;
}

void expect_sound(const BoardFrame& f, const std::string& what) {
    EXPECT_EQ(overlaps(f), 0u) << what;
    EXPECT_TRUE(f.fits) << what;
    const Rect screen{0, 0, f.size.x, f.size.y};
    for (const auto& p : f.instruments) EXPECT_TRUE(p.rect.inside(screen, 1e-3f)) << what;
}

TEST(BoardLayout, DemoBoardFocusesTheAlarmingGroup) {
    BoardLayout board;
    const auto groups = demo_groups(1.0f, 0.2f);
    const BoardFrame& f = board.update(groups, car_camera(), kScreen);
    expect_sound(f, "demo");
    EXPECT_EQ(f.instruments[0].level, 3);  // full detail for the overheating engine
    for (std::size_t g = 1; g < groups.size(); ++g)
        EXPECT_LE(f.instruments[g].level, 1) << groups[g].name;
    EXPECT_LE(f.lod.area, f.lod.budget);
    // The two instruments on the engine anchor both sit close to it, with leader lines.
    for (std::size_t g : {0u, 1u}) {
        EXPECT_TRUE(f.instruments[g].anchor.on_screen);
        EXPECT_LT(glm::length(f.instruments[g].rect.centre() - f.instruments[g].anchor.pixel),
                  300.0f);
    }
}

// The demo at 100 s with the lens over the centre (issue #20 item 7): the tyres and
// wheels have unacknowledged alarms (DOI 0.9), the lens gives every other group DOI 1
// on a small screen. The alarmed groups keep the level their alarm calls for
// (round(0.9 x 3) = 3); the lensed groups share what is left.
TEST(BoardLayout, AlarmedGroupsKeepTheirLevelUnderTheLens) {
    auto groups = demo_groups(1.0f, 1.0f);
    for (std::size_t g : {2u, 3u}) groups[g].doi = groups[g].alarm_doi = 0.9f;
    const glm::vec2 screen(960.0f, 540.0f);
    BoardLayout board;
    OrbitCamera camera = car_camera();
    for (int frame = 0; frame < 30; ++frame) {
        const BoardFrame& f = board.update(groups, camera, screen);
        EXPECT_EQ(f.instruments[2].level, 3) << "wheels, frame " << frame;
        EXPECT_EQ(f.instruments[3].level, 3) << "tyres, frame " << frame;
        EXPECT_TRUE(f.fits) << frame;
        camera.orbit(2.0f, 0.0f);
    }
}

TEST(BoardLayout, OrbitingKeepsLevelsAndMovesInstrumentsSmoothly) {
    BoardLayout board;
    OrbitCamera camera = car_camera();
    const auto groups = demo_groups(0.9f, 0.5f);
    std::vector<PlacedInstrument> last = board.update(groups, camera, kScreen).instruments;
    int level_changes = 0;
    for (int frame = 0; frame < 180; ++frame) {  // one degree per frame, half a turn
        camera.orbit(1.0f, 0.0f);
        const BoardFrame& f = board.update(groups, camera, kScreen);
        expect_sound(f, "frame " + std::to_string(frame));
        for (std::size_t g = 0; g < groups.size(); ++g) {
            level_changes += f.instruments[g].level != last[g].level;
            const float anchor_move =
                glm::length(f.instruments[g].anchor.pixel - last[g].anchor.pixel);
            const float move = glm::length(f.instruments[g].rect.centre() - last[g].rect.centre());
            EXPECT_LT(move, 3.0f * anchor_move + 12.0f)
                << "frame " << frame << " " << groups[g].name;
        }
        last = f.instruments;
    }
    EXPECT_EQ(level_changes, 0);
}

// Coherence with many instruments: 60 anchors spread through the car, 20% of the
// screen covered. A half-degree turn moves anchors by 1-4 px; instruments must follow
// in kind, not jump.
TEST(BoardLayout, SmallCameraChangeGivesSmallMovements) {
    std::mt19937 rng(2);
    std::uniform_real_distribution<float> x(-2.2f, 2.2f), y(-0.9f, 0.9f), z(0.0f, 1.45f),
        unit(0.0f, 1.0f);
    std::vector<std::vector<glm::vec2>> sizes(60);
    std::vector<BoardGroup> groups(60);
    for (std::size_t g = 0; g < groups.size(); ++g) {
        const float w = 50.0f + 70.0f * unit(rng),
                    h = 30.0f + 40.0f * unit(rng);  // ~20% of the screen in all
        sizes[g] = {{w, h}};
        groups[g] = {"g", 1.0f, sizes[g], glm::vec3(x(rng), y(rng), z(rng))};
    }
    BoardLayout board;
    OrbitCamera camera = car_camera();
    for (int frame = 0; frame < 10; ++frame) board.update(groups, camera, kScreen);  // settle
    std::vector<PlacedInstrument> last = board.frame().instruments;
    for (int frame = 0; frame < 40; ++frame) {
        camera.orbit(0.5f, 0.0f);
        const BoardFrame& f = board.update(groups, camera, kScreen);
        expect_sound(f, "frame " + std::to_string(frame));
        std::vector<float> moves, anchor_moves;
        for (std::size_t g = 0; g < groups.size(); ++g) {
            moves.push_back(glm::length(f.instruments[g].rect.centre() - last[g].rect.centre()));
            anchor_moves.push_back(
                glm::length(f.instruments[g].anchor.pixel - last[g].anchor.pixel));
        }
        last = f.instruments;
        std::sort(moves.begin(), moves.end());
        std::sort(anchor_moves.begin(), anchor_moves.end());
        const auto at = [](const std::vector<float>& v, float q) {
            return v[static_cast<std::size_t>(q * (v.size() - 1))];
        };
        EXPECT_LE(at(moves, 0.5f), 2.0f * at(anchor_moves, 0.5f) + 1.0f)
            << "median, frame " << frame;
        EXPECT_LE(at(moves, 0.95f), 2.0f * at(anchor_moves, 0.95f) + 3.0f)
            << "95th percentile, frame " << frame;
        EXPECT_LE(moves.back(), 5.0f * anchor_moves.back() + 15.0f) << "largest, frame " << frame;
    }
}

TEST(BoardLayout, TooSmallAScreenFallsBackToLowerLevels) {
    BoardLayout board;
    const auto groups = demo_groups(1.0f, 1.0f);  // everyone wants full detail
    const BoardFrame& roomy = board.update(groups, car_camera(), {2400, 1400});
    int roomy_levels = 0;
    for (const auto& p : roomy.instruments) roomy_levels += p.level;
    const BoardFrame& tight = board.update(groups, car_camera(), {520, 300});
    int tight_levels = 0;
    for (const auto& p : tight.instruments) tight_levels += p.level;
    EXPECT_LT(tight_levels, roomy_levels);
    expect_sound(tight, "tight");
    // Far too small even for LEDs: shown, and said so.
    const BoardFrame& hopeless = board.update(groups, car_camera(), {60, 40});
    EXPECT_FALSE(hopeless.fits);
    EXPECT_FALSE(hopeless.lod.fits);
    for (const auto& p : hopeless.instruments) EXPECT_EQ(p.level, 0);
}

// 500 groups on anchors spread over the car (25 x 5 x 4, as the board bench's), DOI
// varied so the budget hands out every level: no overlap once settled, the settled board
// unchanged to the bit over many frames with the same inputs, and the same inputs giving
// the same board.
std::vector<BoardGroup> five_hundred_groups() {
    std::vector<BoardGroup> groups;
    for (int i = 0; i < 500; ++i)
        groups.push_back({"g", static_cast<float>(i % 17) / 16.0f,
                          i % 3 == 0 ? kThreeLevels : kFourLevels,
                          glm::vec3(-2.0f + 4.0f * static_cast<float>(i % 25) / 24.0f,
                                    -0.9f + 1.8f * static_cast<float>((i / 25) % 5) / 4.0f,
                                    0.2f + 1.2f * static_cast<float>(i / 125) / 3.0f)});
    return groups;
}

bool same(const Rect& a, const Rect& b) {
    return a.x == b.x && a.y == b.y && a.w == b.w && a.h == b.h;
}

std::vector<Rect> settle(BoardLayout& board, const std::vector<BoardGroup>& groups) {
    const glm::vec2 screen(1920.0f, 1080.0f);
    const OrbitCamera camera = car_camera();
    for (int frame = 0; frame < 20 && !board.update(groups, camera, screen).solve.stable; ++frame) {
    }
    std::vector<Rect> rects;
    for (const auto& p : board.frame().instruments) rects.push_back(p.rect);
    return rects;
}

TEST(BoardLayout, FiveHundredGroupsSettleWithoutOverlapAndStayAtRest) {
    const auto groups = five_hundred_groups();
    BoardLayout board;
    const std::vector<Rect> settled = settle(board, groups);
    ASSERT_TRUE(board.frame().solve.stable);
    expect_sound(board.frame(), "500 groups");
    EXPECT_GT(*std::max_element(board.frame().lod.levels.begin(), board.frame().lod.levels.end()),
              0);
    for (int frame = 0; frame < 60; ++frame) {
        const BoardFrame& f = board.update(groups, car_camera(), {1920.0f, 1080.0f});
        EXPECT_EQ(f.solve.iterations, 0) << "frame " << frame;
        for (std::size_t g = 0; g < groups.size(); ++g)
            ASSERT_TRUE(same(f.instruments[g].rect, settled[g]))
                << "group " << g << ", frame " << frame;
    }
    BoardLayout again;
    const std::vector<Rect> twice = settle(again, groups);
    for (std::size_t g = 0; g < groups.size(); ++g) EXPECT_TRUE(same(twice[g], settled[g])) << g;
}

// The largest and the mean distance the groups of `before` moved to `after`, where
// group g of `before` is group g + (g >= skip_at ? 1 : 0) of `after` when after has one
// more (an added group at skip_at), or the other way round when it has one less.
std::pair<float, float> moves(const std::vector<Rect>& before, const std::vector<Rect>& after,
                              std::size_t skip_at) {
    float largest = 0.0f, sum = 0.0f;
    const bool grew = after.size() > before.size();
    const std::size_t n = std::min(before.size(), after.size());
    for (std::size_t k = 0; k < n; ++k) {
        const std::size_t b = !grew && k >= skip_at ? k + 1 : k;
        const std::size_t a = grew && k >= skip_at ? k + 1 : k;
        const float d = glm::length(after[a].centre() - before[b].centre());
        largest = std::max(largest, d);
        sum += d;
    }
    return {largest, sum / static_cast<float>(n)};
}

// Edit mode adds and deletes groups while the board is shown (issue #20): the others
// keep their places (warm start) instead of the board being laid out anew, where every
// instrument would jump. A group added amid 100 others pushes its neighbours aside and
// no further; deleting it again leaves them about where they were.
TEST(BoardLayout, AGroupAddedOrRemovedLeavesTheOthersWhereTheyWere) {
    std::vector<BoardGroup> groups;
    const auto all = five_hundred_groups();
    for (std::size_t i = 0; i < all.size(); i += 5) groups.push_back(all[i]);
    BoardLayout board;
    const std::vector<Rect> before = settle(board, groups);
    expect_sound(board.frame(), "100 groups");
    constexpr std::size_t kAt = 30;
    auto grown = groups;
    grown.insert(grown.begin() + kAt, {"new", 0.5f, kThreeLevels, glm::vec3(0.1f, 0.05f, 0.8f)});
    board.insert_group(kAt);
    const std::vector<Rect> added = settle(board, grown);
    expect_sound(board.frame(), "one added");
    BoardLayout cold;
    const std::vector<Rect> cold_added = settle(cold, grown);
    const auto [warm_max, warm_mean] = moves(before, added, kAt);
    const auto [cold_max, cold_mean] = moves(before, cold_added, kAt);
    // Measured: warm at most 81 px (the new group's neighbours), 10 px on average;
    // laid out anew, up to 790 px and 88 px on average.
    EXPECT_LT(warm_max, 150.0f);
    EXPECT_LT(warm_mean, 20.0f);
    EXPECT_GT(cold_mean, 3.0f * warm_mean) << "cold max " << cold_max;
    board.erase_group(kAt);
    const std::vector<Rect> removed = settle(board, groups);
    expect_sound(board.frame(), "removed again");
    const auto [back_max, back_mean] = moves(before, removed, groups.size());
    EXPECT_LT(back_max, 150.0f);  // measured 92 px
    EXPECT_LT(back_mean, 30.0f);  // measured 16 px
}

TEST(BoardLayout, UnanchoredGroupsQueueAtTheRightEdge) {
    BoardLayout board;
    const std::vector<BoardGroup> groups{{"a", 0.0f, kThreeLevels, std::nullopt},
                                         {"b", 0.0f, kThreeLevels, std::nullopt},
                                         {"c", 0.0f, kThreeLevels, glm::vec3(0.0f)}};
    const BoardFrame& f = board.update(groups, car_camera(), kScreen);
    expect_sound(f, "parked");
    EXPECT_FALSE(f.instruments[0].anchored);
    EXPECT_FALSE(f.instruments[0].leader.drawn);
    EXPECT_NEAR(f.instruments[0].rect.right(), kScreen.x - 4.0f, 0.5f);
    EXPECT_NEAR(f.instruments[1].rect.right(), kScreen.x - 4.0f, 0.5f);
    EXPECT_LT(f.instruments[0].rect.y, f.instruments[1].rect.y);
    EXPECT_TRUE(f.instruments[2].anchored);
}

}  // namespace
}  // namespace fovea::layouts
