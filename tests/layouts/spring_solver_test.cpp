#include "layouts/spring_solver.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <random>
#include <string>

#include <glm/geometric.hpp>

#include "layouts/detail/neighbour_grid.h"
#include "tests/layouts/random_layout.h"

namespace fovea::layouts {
namespace {

using testing::random_instruments;
using testing::shown_overlaps;

constexpr glm::vec2 kScreen(1920.0f, 1080.0f);

SpringConfig config(bool brute_force = false) {
    SpringConfig c;
    c.screen = kScreen;
    c.brute_force = brute_force;
    return c;
}

float mean_half_diagonal(const std::vector<SpringInstrument>& in) {
    double sum = 0.0;
    for (const auto& s : in) sum += 0.5 * glm::length(s.size);
    return static_cast<float>(sum / in.size());
}

float mean_distance(const SpringSolver& solver, const std::vector<SpringInstrument>& in) {
    double sum = 0.0;
    for (std::size_t i = 0; i < in.size(); ++i)
        sum += glm::length(solver.centres()[i] - in[i].target);
    return static_cast<float>(sum / in.size());
}

// The properties the issue asks for, with random anchors anywhere on the screen and
// instruments covering up to 55% of it: after convergence nothing overlaps (checked
// pair by pair, independently of the solver), everything is inside the screen, and
// instruments stay close to their anchors: on average nearer than half their own
// diagonal (most still touch the point they belong to) when they are small against
// the screen; within one diagonal when ten of them fill 40-55% of it (each up to half
// the screen's height, so crowds must give way by whole instruments).
TEST(SpringSolver, RandomAnchorsConvergeWithoutOverlapOnScreenNearAnchors) {
    const Rect screen{4.0f, 4.0f, kScreen.x - 8.0f, kScreen.y - 8.0f};  // inside the margin
    for (std::size_t n : {10u, 60u, 200u, 500u}) {
        for (float fill : {0.15f, 0.4f, 0.55f}) {
            for (std::uint32_t seed : {1u, 2u, 3u}) {
                const auto in = random_instruments(n, fill, seed, kScreen);
                SpringSolver solver(config());
                solver.update(in);
                const SolveStatus st = solver.solve(1000);
                const std::string what = "n " + std::to_string(n) + " fill " +
                                         std::to_string(fill) + " seed " + std::to_string(seed);
                EXPECT_TRUE(st.stable) << what;
                EXPECT_TRUE(st.fits) << what;
                EXPECT_EQ(st.overlaps, 0u) << what;
                EXPECT_EQ(shown_overlaps(solver), 0u) << what;
                for (std::size_t i = 0; i < n; ++i)
                    ASSERT_TRUE(solver.rect(i).inside(screen, 1e-3f)) << what;
                EXPECT_LT(mean_distance(solver, in),
                          mean_half_diagonal(in) * (n >= 60 ? 1.0f : 2.0f))
                    << what;
            }
        }
    }
}

TEST(SpringSolver, GridAndAllPairsMeetTheSameProperties) {
    const auto in = random_instruments(300, 0.35f, 9, kScreen);
    SpringSolver grid(config(false)), all_pairs(config(true));
    grid.update(in);
    all_pairs.update(in);
    const SolveStatus a = grid.solve(1000), b = all_pairs.solve(1000);
    EXPECT_TRUE(a.stable);
    EXPECT_TRUE(b.stable);
    EXPECT_EQ(shown_overlaps(grid), 0u);
    EXPECT_EQ(shown_overlaps(all_pairs), 0u);
    // The same model, pairs visited in another order: the layouts are alike.
    EXPECT_NEAR(mean_distance(grid, in), mean_distance(all_pairs, in),
                0.1f * mean_distance(all_pairs, in));
}

TEST(SpringSolver, SameInputGivesBitIdenticalLayouts) {
    const auto in = random_instruments(400, 0.35f, 5, kScreen);
    auto moved = in;
    for (auto& s : moved) s.target += glm::vec2(3.0f, -2.0f);
    SpringSolver a(config()), b(config());
    for (SpringSolver* s : {&a, &b}) {
        s->update(in);
        s->solve(1000);
        s->update(moved);
        s->solve(1000);
    }
    ASSERT_EQ(a.size(), b.size());
    EXPECT_EQ(std::memcmp(a.centres().data(), b.centres().data(), a.size() * sizeof(glm::vec2)), 0);
}

TEST(SpringSolver, LoneInstrumentSitsOnItsAnchor) {
    SpringSolver solver(config());
    const std::vector<SpringInstrument> one{{{120.0f, 80.0f}, {700.0f, 400.0f}}};
    solver.update(one);
    EXPECT_TRUE(solver.solve(1000).stable);
    EXPECT_LT(glm::length(solver.centres()[0] - one[0].target), 0.5f);
}

TEST(SpringSolver, InstrumentsOnOneAnchorSpreadAroundIt) {
    std::vector<SpringInstrument> same(6, SpringInstrument{{90.0f, 50.0f}, {900.0f, 500.0f}});
    SpringSolver solver(config());
    solver.update(same);
    EXPECT_TRUE(solver.solve(1000).stable);
    EXPECT_EQ(shown_overlaps(solver), 0u);
    // Six 90x50 instruments packed round one point: none more than three heights away.
    for (std::size_t i = 0; i < same.size(); ++i)
        EXPECT_LT(glm::length(solver.centres()[i] - same[i].target), 160.0f);
}

TEST(SpringSolver, AnchorsOffScreenAreHeldInside) {
    const std::vector<SpringInstrument> in{
        {{100, 60}, {-300, 5000}}, {{100, 60}, {2500, -40}}, {{100, 60}, {-300, 5000}}};
    SpringSolver solver(config());
    solver.update(in);
    EXPECT_TRUE(solver.solve(1000).stable);
    const Rect screen{0, 0, kScreen.x, kScreen.y};
    for (std::size_t i = 0; i < in.size(); ++i) EXPECT_TRUE(solver.rect(i).inside(screen));
    EXPECT_EQ(shown_overlaps(solver), 0u);
    // The twins pointing into the bottom-left corner: one holds the corner, the other
    // sits against the left border beside it.
    const Rect low = solver.rect(0).y > solver.rect(2).y ? solver.rect(0) : solver.rect(2);
    const Rect high = solver.rect(0).y > solver.rect(2).y ? solver.rect(2) : solver.rect(0);
    EXPECT_NEAR(low.x, 4.0f, 0.5f);
    EXPECT_NEAR(low.bottom(), kScreen.y - 4.0f, 0.5f);
    EXPECT_NEAR(high.x, 4.0f, 0.5f);
}

TEST(SpringSolver, TooMuchAreaIsReportedNotHidden) {
    const auto in = random_instruments(200, 1.3f, 4, kScreen);  // 130% of the screen
    SpringSolver solver(config());
    solver.update(in);
    const SolveStatus st = solver.solve(300);
    EXPECT_FALSE(st.fits);
    EXPECT_FALSE(st.stable);
    EXPECT_GT(st.overlaps, 0u);
    EXPECT_EQ(st.overlaps, shown_overlaps(solver));
}

// One instrument wider than the screen makes the board not fit (fits false), but the
// area is not exhausted: the rest must still be separated from each other for display
// (skipping separation for any unfit board drew overlapping instruments).
TEST(SpringSolver, OneOversizedInstrumentDoesNotStopTheOthersSeparation) {
    auto in = random_instruments(120, 0.3f, 5, kScreen);
    in.push_back({{kScreen.x + 200.0f, 60.0f}, {960.0f, 1040.0f}});
    SpringSolver solver(config());
    solver.update(in);
    const SolveStatus st = solver.solve(1000);
    EXPECT_FALSE(st.fits);
    EXPECT_TRUE(area_fits(in, config()));
    std::size_t others = 0;
    for (std::size_t i = 0; i + 1 < in.size(); ++i)
        for (std::size_t j = i + 1; j + 1 < in.size(); ++j) {
            const Rect a = solver.rect(i), b = solver.rect(j);
            const float w = std::min(a.right(), b.right()) - std::max(a.x, b.x);
            const float h = std::min(a.bottom(), b.bottom()) - std::max(a.y, b.y);
            if (w > 1e-3f && h > 1e-3f) ++others;
        }
    EXPECT_EQ(others, 0u);
}

TEST(SpringSolver, WarmStartNeedsFewIterations) {
    auto in = random_instruments(500, 0.35f, 8, kScreen);
    SpringSolver solver(config());
    solver.update(in);
    const SolveStatus cold = solver.solve(1000);
    for (auto& s : in) s.target += glm::vec2(2.0f, 1.0f);
    solver.update(in);
    const SolveStatus warm = solver.solve(1000);
    EXPECT_TRUE(cold.stable);
    EXPECT_TRUE(warm.stable);
    EXPECT_LT(warm.iterations * 2, cold.iterations);
    EXPECT_EQ(shown_overlaps(solver), 0u);
}

TEST(SpringSolver, StiffnessAnnealsUpwardAndReheatsOnResize) {
    SpringConfig c = config();
    auto in = random_instruments(50, 0.3f, 2, kScreen);
    SpringSolver solver(c);
    solver.update(in);
    EXPECT_FLOAT_EQ(solver.solve(1).stiffness, c.stiffness_start * c.anneal_rate);
    EXPECT_FLOAT_EQ(solver.solve(1).stiffness, c.stiffness_start * c.anneal_rate * c.anneal_rate);
    EXPECT_FLOAT_EQ(solver.solve(1000).stiffness, c.stiffness_max);
    solver.update(in);  // nothing changed: stays annealed
    EXPECT_FLOAT_EQ(solver.status().stiffness, c.stiffness_max);
    in[7].size *= 2.0f;  // a level change
    solver.update(in);
    EXPECT_FLOAT_EQ(solver.status().stiffness, c.stiffness_start);
}

// At rest, nothing changing, the layout is not iterated again: positions stay the same
// to the bit frame after frame (no jitter), whether the instruments fit or, crowded
// beyond the screen's area, cannot; a moved anchor wakes it up again.
TEST(SpringSolver, RestIsExactlyStableUntilAnInputChanges) {
    for (const float fill : {0.35f, 1.3f}) {
        const std::string what = "fill " + std::to_string(fill);
        auto in = random_instruments(500, fill, 9, kScreen);
        SpringSolver solver(config());
        solver.update(in);
        SolveStatus st = solver.solve(1000);
        EXPECT_EQ(st.fits, fill < 1.0f) << what;
        EXPECT_EQ(st.stable, fill < 1.0f) << what;
        EXPECT_EQ(st.overlaps, shown_overlaps(solver)) << what;
        const std::vector<glm::vec2> settled(solver.centres().begin(), solver.centres().end());
        for (int frame = 0; frame < 30; ++frame) {
            solver.update(in);
            EXPECT_EQ(solver.solve(1000).iterations, 0) << what;
            ASSERT_EQ(std::memcmp(settled.data(), solver.centres().data(),
                                  settled.size() * sizeof(glm::vec2)),
                      0)
                << what << ", frame " << frame;
        }
        in[42].target += glm::vec2(20.0f, 0.0f);
        solver.update(in);
        EXPECT_GT(solver.solve(1000).iterations, 0) << what;
    }
}

TEST(SpringSolver, IterationBudgetIsRespected) {
    const auto in = random_instruments(300, 0.35f, 6, kScreen);
    SpringSolver solver(config());
    solver.update(in);
    const SolveStatus st = solver.solve(3);
    EXPECT_EQ(st.iterations, 3);
    EXPECT_FALSE(st.stable);
    // Continuing where it stopped reaches the same state as one long call.
    const SolveStatus rest = solver.solve(1000);
    EXPECT_TRUE(rest.stable);
}

// Crowded instruments keep trading places for ever if nothing stops them; damping
// and the falling temperature do, within a bounded number of iterations.
TEST(SpringSolver, ShufflingCrowdsAreCooledDown) {
    const auto in = random_instruments(200, 0.4f, 3, kScreen);
    SpringConfig free_running = config();
    free_running.damping = 1.0f;
    free_running.cooling_delay = 1 << 30;
    SpringSolver without(free_running), with(config());
    without.update(in);
    with.update(in);
    EXPECT_FALSE(without.solve(1000).stable);
    const SolveStatus st = with.solve(1000);
    EXPECT_TRUE(st.stable);
    EXPECT_LT(st.iterations, 100);
    EXPECT_EQ(shown_overlaps(with), 0u);
}

TEST(NeighbourGrid, FindsEveryPairWithinACell) {
    std::mt19937 rng(1);
    std::uniform_real_distribution<float> x(-50.0f, 1050.0f), y(-50.0f, 650.0f);  // some outside
    std::vector<glm::vec2> points(400);
    for (auto& p : points) p = {x(rng), y(rng)};
    const glm::vec2 cell(37.0f, 23.0f);
    detail::NeighbourGrid grid;
    grid.build(points, glm::vec2(0.0f), glm::vec2(1000.0f, 600.0f), cell);
    std::vector<std::uint32_t> found;
    for (std::size_t i = 0; i < points.size(); ++i) {
        grid.candidates(i, found);
        EXPECT_TRUE(std::is_sorted(found.begin(), found.end()));
        for (std::size_t j = i + 1; j < points.size(); ++j) {
            const glm::vec2 d = glm::abs(points[j] - points[i]);
            const bool close = d.x < cell.x && d.y < cell.y;
            if (close) {
                EXPECT_TRUE(std::binary_search(found.begin(), found.end(), j)) << i << " " << j;
            }
        }
        for (std::uint32_t j : found) EXPECT_GT(j, i);
    }
}

}  // namespace
}  // namespace fovea::layouts
