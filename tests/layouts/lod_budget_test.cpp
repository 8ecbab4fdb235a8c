#include "layouts/lod_budget.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

namespace fovea::layouts {
namespace {

struct Case {
    std::vector<std::vector<float>> areas;
    std::vector<float> doi;
    std::vector<int> current;
    std::vector<LodGroup> groups() const {
        std::vector<LodGroup> g;
        for (std::size_t i = 0; i < areas.size(); ++i) g.push_back({doi[i], areas[i], current[i]});
        return g;
    }
};

// The objective as lod_budget.h defines it, bonus included.
double objective(const Case& c, const LodConfig& cfg, std::span<const int> levels) {
    double v = 0.0;
    for (std::size_t i = 0; i < levels.size(); ++i) {
        const int n = static_cast<int>(c.areas[i].size());
        const double detail = n > 1 ? static_cast<double>(levels[i]) / (n - 1) : 0.0;
        v += c.doi[i] * detail + (levels[i] == c.current[i] ? cfg.hysteresis * c.doi[i] : 0.0);
    }
    return v;
}

double area(const Case& c, std::span<const int> levels) {
    double a = 0.0;
    for (std::size_t i = 0; i < levels.size(); ++i)
        a += c.areas[i][static_cast<std::size_t>(levels[i])];
    return a;
}

int cap(const Case& c, const LodConfig& cfg, std::size_t i) {
    const int n = static_cast<int>(c.areas[i].size());
    return cfg.cap_by_doi ? doi_level_cap(c.doi[i], n, c.current[i], cfg.cap_hysteresis) : n - 1;
}

// Every combination of allowed levels: the best objective within the budget.
double brute_force(const Case& c, const LodConfig& cfg) {
    const double budget = static_cast<double>(cfg.available_area) * cfg.fill;
    std::vector<int> levels(c.areas.size(), 0);
    double best = -1.0;
    for (;;) {
        if (area(c, levels) <= budget + 1e-6) best = std::max(best, objective(c, cfg, levels));
        std::size_t i = 0;
        while (i < levels.size() && levels[i] == cap(c, cfg, i)) levels[i++] = 0;
        if (i == levels.size()) break;
        ++levels[i];
    }
    return best;
}

Case random_case(std::mt19937& rng, std::size_t groups, int max_levels) {
    std::uniform_int_distribution<int> levels(1, max_levels);
    std::uniform_real_distribution<float> unit(0.0f, 1.0f), base(100.0f, 600.0f),
        growth(1.3f, 4.0f);
    Case c;
    for (std::size_t i = 0; i < groups; ++i) {
        const int n = levels(rng);
        std::vector<float> a{base(rng)};
        for (int l = 1; l < n; ++l) a.push_back(a.back() * growth(rng));
        if (n > 2 && unit(rng) < 0.2f) std::swap(a[1], a[2]);  // not every tree grows monotonically
        c.areas.push_back(a);
        const float d = unit(rng);
        c.doi.push_back(d < 0.15f ? 0.0f : d > 0.85f ? 1.0f : d);
        c.current.push_back(std::uniform_int_distribution<int>(-1, n - 1)(rng));
    }
    return c;
}

LodConfig budget_between(const Case& c, std::mt19937& rng) {
    double lo = 0.0, hi = 0.0;
    for (const auto& a : c.areas) {
        lo += *std::min_element(a.begin(), a.end());
        hi += *std::max_element(a.begin(), a.end());
    }
    LodConfig cfg;
    cfg.fill = 0.5f;
    cfg.available_area =
        static_cast<float>(std::uniform_real_distribution<double>(lo, hi * 1.05)(rng) / cfg.fill);
    return cfg;
}

TEST(LodBudget, OptimalOnSmallCasesAgainstBruteForce) {
    std::mt19937 rng(7);
    LodBudget lod;
    int checked = 0;
    for (int trial = 0; trial < 600; ++trial) {
        const Case c = random_case(rng, 1 + trial % 7, 4);
        LodConfig cfg = budget_between(c, rng);
        cfg.keep_doi_order = false;  // the knapsack's own optimum
        cfg.cap_by_doi = trial % 2 == 0;
        cfg.hysteresis = trial % 3 == 0 ? 0.0f : 0.05f;
        const LodResult r = lod.assign(c.groups(), cfg);
        const double best = brute_force(c, cfg);
        ASSERT_EQ(r.levels.size(), c.areas.size());
        if (best < 0.0) {  // nothing fits
            EXPECT_FALSE(r.fits) << trial;
            continue;
        }
        ++checked;
        EXPECT_TRUE(r.fits) << trial;
        EXPECT_TRUE(r.proven_optimal) << trial;
        EXPECT_LE(r.area, r.budget + 1e-3) << trial;
        for (std::size_t i = 0; i < c.areas.size(); ++i)
            EXPECT_LE(r.levels[i], cap(c, cfg, i)) << trial;
        EXPECT_NEAR(objective(c, cfg, r.levels), best, 1e-9) << "trial " << trial;
    }
    EXPECT_GT(checked, 500);
}

// For many groups the answer must be feasible and within one upgrade of the LP bound
// (the Lagrangian dual, minimised over the price of area, bounds every solution).
TEST(LodBudget, FiveHundredGroupsAreWithinOneUpgradeOfTheBound) {
    std::mt19937 rng(11);
    const Case c = random_case(rng, 500, 4);
    LodConfig cfg = budget_between(c, rng);
    cfg.keep_doi_order = false;  // the knapsack's own bound
    const LodResult r = LodBudget().assign(c.groups(), cfg);
    ASSERT_TRUE(r.fits);
    EXPECT_LE(r.area, r.budget + 1e-3);
    const double budget = r.budget;
    const auto dual = [&](double price) {
        double ub = price * budget;
        for (std::size_t i = 0; i < c.areas.size(); ++i) {
            double best = -1e300;
            for (int l = 0; l <= cap(c, cfg, i); ++l) {
                const int n = static_cast<int>(c.areas[i].size());
                const double v = c.doi[i] * (n > 1 ? static_cast<double>(l) / (n - 1) : 0.0) +
                                 (l == c.current[i] ? cfg.hysteresis * c.doi[i] : 0.0);
                best = std::max(best, v - price * c.areas[i][static_cast<std::size_t>(l)]);
            }
            ub += best;
        }
        return ub;
    };
    double lo = 0.0, hi = 1.0;  // the dual is convex in the price: ternary search
    for (int k = 0; k < 200; ++k) {
        const double a = lo + (hi - lo) / 3, b = hi - (hi - lo) / 3;
        (dual(a) < dual(b) ? hi : lo) = dual(a) < dual(b) ? b : a;
    }
    const double bound = dual(lo);
    const double ours = objective(c, cfg, r.levels);
    EXPECT_LE(ours, bound + 1e-6);
    EXPECT_GE(ours, bound - (1.0 + cfg.hysteresis));  // one group's whole value at most
}

TEST(LodBudget, DeterministicForTheSameInput) {
    std::mt19937 rng(3);
    const Case c = random_case(rng, 300, 4);
    const LodConfig cfg = budget_between(c, rng);
    LodBudget a, b;
    const LodResult first = a.assign(c.groups(), cfg);
    b.assign(random_case(rng, 40, 3).groups(), cfg);  // scratch state from another input
    EXPECT_EQ(b.assign(c.groups(), cfg).levels, first.levels);
    EXPECT_EQ(a.assign(c.groups(), cfg).levels, first.levels);
}

TEST(LodBudget, InterestWinsTheLastPixels) {
    const std::vector<float> areas{100, 400};
    const std::vector<LodGroup> groups{{0.3f, areas, -1}, {0.9f, areas, -1}};
    LodConfig cfg;
    cfg.cap_by_doi = false;
    cfg.fill = 1.0f;
    cfg.available_area = 550;  // one of them can grow
    EXPECT_EQ(LodBudget().assign(groups, cfg).levels, (std::vector<int>{0, 1}));
    cfg.available_area = 800;  // both can
    EXPECT_EQ(LodBudget().assign(groups, cfg).levels, (std::vector<int>{1, 1}));
}

TEST(LodBudget, NoInterestKeepsTheCoarsestLevelEvenWithRoom) {
    const std::vector<float> areas{100, 400, 900};
    const std::vector<LodGroup> groups{{0.0f, areas, 2}};
    LodConfig cfg;
    cfg.cap_by_doi = false;
    cfg.available_area = 1e6f;
    EXPECT_EQ(LodBudget().assign(groups, cfg).levels, (std::vector<int>{0}));
}

TEST(LodBudget, DoiCapsTheLevel) {
    const std::vector<float> areas{100, 200, 300, 400};
    LodConfig cfg;
    cfg.available_area = 1e6f;
    // Level l is called for at doi * 3 >= l - 1/2.
    EXPECT_EQ(LodBudget().assign(std::vector<LodGroup>{{0.15f, areas, -1}}, cfg).levels[0], 0);
    EXPECT_EQ(LodBudget().assign(std::vector<LodGroup>{{0.2f, areas, -1}}, cfg).levels[0], 1);
    EXPECT_EQ(LodBudget().assign(std::vector<LodGroup>{{0.5f, areas, -1}}, cfg).levels[0], 2);
    EXPECT_EQ(LodBudget().assign(std::vector<LodGroup>{{0.84f, areas, -1}}, cfg).levels[0], 3);
    EXPECT_EQ(doi_level_cap(0.16f, 4, 3, 0.05f), 1);  // the band only keeps what is close
}

TEST(LodBudget, NothingFitsSaysSoAndShowsTheSmallest) {
    const std::vector<float> areas{500, 100, 900};  // level 1 is the smallest
    const std::vector<LodGroup> groups{{1.0f, areas, -1}, {1.0f, areas, -1}};
    LodConfig cfg;
    cfg.available_area = 150;
    cfg.fill = 1.0f;
    const LodResult r = LodBudget().assign(groups, cfg);
    EXPECT_FALSE(r.fits);
    EXPECT_EQ(r.levels, (std::vector<int>{1, 1}));
}

// Two groups compete for room for one upgrade while their DOIs wobble across each
// other. Hysteresis keeps the first winner; without it the level flips back and forth.
int flips(float hysteresis, float cap_hysteresis) {
    const std::vector<float> areas{100, 400};
    LodConfig cfg;
    cfg.available_area = 550;
    cfg.fill = 1.0f;
    cfg.hysteresis = hysteresis;
    cfg.cap_hysteresis = cap_hysteresis;
    LodBudget lod;
    std::vector<int> levels{-1, -1};
    int changes = 0;
    for (int frame = 0; frame < 200; ++frame) {
        const float wobble = 0.01f * std::sin(frame * 0.7f);
        const std::vector<LodGroup> groups{{0.8f + wobble, areas, levels[0]},
                                           {0.8f - wobble, areas, levels[1]}};
        const LodResult r = lod.assign(groups, cfg);
        if (frame > 0 && r.levels != levels) ++changes;
        levels = r.levels;
    }
    return changes;
}

TEST(LodBudget, HysteresisStopsFlicker) {
    EXPECT_EQ(flips(0.05f, 0.05f), 0);
    EXPECT_GT(flips(0.0f, 0.0f), 10);
}

TEST(LodBudget, CapHysteresisHoldsALevelNearItsThreshold) {
    const std::vector<float> areas{100, 200, 300};  // level 1 is called for from doi 0.25
    LodConfig cfg;
    cfg.available_area = 1e6f;
    const auto run = [&](float band) {
        cfg.cap_hysteresis = band;
        LodBudget lod;
        int level = -1, changes = 0;
        for (int frame = 0; frame < 100; ++frame) {
            const float doi = frame % 2 ? 0.24f : 0.26f;
            const int next = lod.assign(std::vector<LodGroup>{{doi, areas, level}}, cfg).levels[0];
            if (frame > 0 && next != level) ++changes;
            level = next;
        }
        return changes;
    };
    EXPECT_EQ(run(0.05f), 0);
    EXPECT_GT(run(0.0f), 50);
}

// The demo at 100 s (issue #20 item 7): one alarmed group whose top level is large, and
// medium-interest groups with cheap upgrades. Most detail per pixel gives the pixels to
// the cheap upgrades; DOI order gives them to the alarm (thesis 7.3.3).
TEST(LodBudget, AnAlarmedGroupsTopLevelBeatsCheapUpgradesOfMediumInterest) {
    const std::vector<float> alarmed{100, 1000}, medium{100, 250};
    std::vector<LodGroup> groups{{0.9f, alarmed, -1}};
    for (int i = 0; i < 5; ++i) groups.push_back({0.5f, medium, -1});
    LodConfig cfg;
    cfg.fill = 1.0f;
    cfg.available_area = 600 + 900;  // the bases and the alarmed group's upgrade
    EXPECT_EQ(LodBudget().assign(groups, cfg).levels, (std::vector<int>{1, 0, 0, 0, 0, 0}));
    cfg.available_area = 600 + 900 + 300;  // room for two medium upgrades besides
    EXPECT_EQ(LodBudget().assign(groups, cfg).levels, (std::vector<int>{1, 1, 1, 0, 0, 0}));
    cfg.keep_doi_order = false;
    cfg.available_area = 600 + 900;
    EXPECT_EQ(LodBudget().assign(groups, cfg).levels, (std::vector<int>{0, 1, 1, 1, 1, 1}));
}

// The lens and pins give DOI 1 to what they touch; an alarm at 0.7 still keeps the
// level its floor asks for, in both modes, and even when nothing else fits.
TEST(LodBudget, AnAlarmFloorHoldsAgainstHigherInterest) {
    const std::vector<float> areas{100, 400, 900};
    for (const bool order : {true, false}) {
        std::vector<LodGroup> groups{{0.7f, areas, -1, 1}, {1.0f, areas, -1}, {0.95f, areas, -1}};
        LodConfig cfg;
        cfg.keep_doi_order = order;
        cfg.fill = 1.0f;
        cfg.available_area = 600 + 800;  // the lensed groups could take all of it
        EXPECT_EQ(LodBudget().assign(groups, cfg).levels, (std::vector<int>{1, 2, 0})) << order;
        cfg.available_area = 100;  // not even the bases fit: the floor still holds
        const LodResult r = LodBudget().assign(groups, cfg);
        EXPECT_FALSE(r.fits);
        EXPECT_EQ(r.levels, (std::vector<int>{1, 0, 0})) << order;
        groups[0].doi = 0.0f;  // a floor above the DOI cap raises the cap to it
        groups[0].floor = 2;
        cfg.available_area = 1e6f;
        EXPECT_EQ(LodBudget().assign(groups, cfg).levels[0], 2) << order;
    }
}

// The property of DOI order on random trees: whenever a group shows a higher level than
// a group of higher DOI, that group could not have risen above its own level even with
// the lower group's upgrade handed back. Floors always hold.
TEST(LodBudget, NoGroupOutranksAHigherInterestThatCouldTakeItsLevel) {
    std::mt19937 rng(19);
    int outranked = 0;
    for (int trial = 0; trial < 600; ++trial) {
        Case c = random_case(rng, 2 + trial % 9, 5);
        std::fill(c.current.begin(), c.current.end(), -1);
        LodConfig cfg = budget_between(c, rng);
        cfg.cap_by_doi = trial % 2 == 0;
        std::vector<LodGroup> groups = c.groups();
        for (std::size_t i = 0; i < groups.size(); ++i)
            if (trial % 3 == 0 && i % 4 == 0)
                groups[i].floor = static_cast<int>(c.areas[i].size()) / 2;
        const LodResult r = LodBudget().assign(groups, cfg);
        if (!r.fits) continue;
        ASSERT_LE(r.area, r.budget + 1e-3) << trial;
        const double slack = r.budget - r.area;
        const auto top = [&](std::size_t i) { return std::max(cap(c, cfg, i), groups[i].floor); };
        for (std::size_t i = 0; i < groups.size(); ++i) {
            EXPECT_GE(r.levels[i], groups[i].floor) << trial;
            EXPECT_LE(r.levels[i], top(i)) << trial;
        }
        for (std::size_t i = 0; i < groups.size(); ++i)
            for (std::size_t j = 0; j < groups.size(); ++j) {
                if (!(c.doi[i] > c.doi[j]) || r.levels[j] <= r.levels[i]) continue;
                ++outranked;
                const auto& aj = c.areas[j];
                double smallest_j = aj[static_cast<std::size_t>(groups[j].floor)];
                for (int l = groups[j].floor; l <= top(j); ++l)
                    smallest_j = std::min<double>(smallest_j, aj[static_cast<std::size_t>(l)]);
                const double handed_back = aj[static_cast<std::size_t>(r.levels[j])] - smallest_j;
                const auto& ai = c.areas[i];
                for (int l = r.levels[i] + 1; l <= top(i); ++l)
                    EXPECT_GT(
                        ai[static_cast<std::size_t>(l)] - ai[static_cast<std::size_t>(r.levels[i])],
                        slack + handed_back - 1e-3)
                        << "trial " << trial << ": group " << i << " could take level " << l;
            }
    }
    EXPECT_GT(outranked, 20);  // the property was put to the test
}

}  // namespace
}  // namespace fovea::layouts
