#pragma once
// Level-of-detail assignment under a screen budget (thesis 7.2.3 and 7.3.3): every
// instrument group has a tree of levels, coarse to fine, each with its screen area;
// the board shows each group at one level. By default the levels follow DOI order (below);
// with keep_doi_order = false the budget picks the levels that maximise the DOI-weighted
// detail
//     sum_i doi_i * detail_i(level_i),   detail_i(l) = l / (levels_i - 1)
// subject to sum_i area_i(level_i) <= available area * fill.
// That is a multiple-choice knapsack. It is solved by the greedy on each group's
// upper convex hull (the LP relaxation; exact when everything fits), then exactly by
// branch and bound on the "core": the groups whose upgrades compete for the last
// pixels (Pisinger's core idea). With no more groups than the core, the answer is
// the optimum; beyond that, the groups outside the core keep their LP levels, which
// in practice loses nothing (and never more than one upgrade's worth).
//
// DOI cap (7.3.3: "the level of detail will decrease with decreasing degree of
// interest"): optionally a group may rise only to the level its DOI calls for,
// round(doi * (levels - 1)), so a roomy screen does not show context in full detail.
//
// DOI order (7.3.3: "the instruments with the highest degree of interest will be
// represented using the highest LOD"): with keep_doi_order (the default) the levels are
// not the most detail per pixel but handed out by interest. Groups are served in order
// of DOI, highest first; each rises to the highest level that still fits with every
// group after it at its base, groups of equal DOI taking turns one level at a time. So
// no group shows a higher level than a group of higher DOI could have taken in its
// place; a lower-DOI group goes higher only where the higher one has no room for its
// next level, or its DOI cap stops it. Cheap upgrades of many medium-DOI groups can no
// longer outbid one alarmed group's expensive top level (the knapsack's answer).
//
// Floors: a group never goes below its `floor` (the level its alarm DOI calls for), in
// either mode, whatever the budget; floors are met before anything else is handed out,
// and a floor above the DOI cap raises the cap to it.
//
// Hysteresis, so levels do not flicker: the level shown last frame earns a bonus of
// hysteresis * doi in the objective (a competitor must be better by that much to
// take its place), and the DOI cap keeps a level until the DOI has fallen a further
// cap_hysteresis below the threshold that raised it.
//
// Deterministic: the same input gives the same levels (ties go to the smaller area,
// then the lower group index). In DOI order a group that showed more than its base
// level last frame is served as if its DOI were higher by hysteresis * doi. Work is bounded by
// max_nodes, never by a clock. Thread contract: one LodBudget per caller (it keeps scratch
// buffers); no shared state.

#include <cstddef>
#include <span>
#include <vector>

namespace fovea::layouts {

struct LodGroup {
    float doi = 0.0f;              // degree of interest in [0, 1]
    std::span<const float> areas;  // screen area per level, coarse to fine (px^2); non-empty
    int current = -1;              // level shown last frame; -1: none (no hysteresis)
    int floor = 0;                 // lowest level allowed (an alarm's); clamped to the levels
};

struct LodConfig {
    float available_area = 0.0f;  // px^2, usually the board's width * height
    float fill = 0.4f;            // fraction of it instruments may cover (room to move apart)
    float hysteresis = 0.05f;     // bonus per unit DOI for keeping last frame's level
    bool cap_by_doi = true;
    bool keep_doi_order = true;    // false: the most DOI-weighted detail per pixel (the knapsack)
    float cap_hysteresis = 0.05f;  // DOI below the raising threshold at which a level is kept
    std::size_t core_size = 12;    // groups solved exactly around the greedy's split
    std::size_t max_nodes = 4096;  // branch-and-bound work limit

    bool operator==(const LodConfig&) const = default;
};

struct LodResult {
    std::vector<int> levels;      // one per group
    double value = 0.0;           // sum doi * detail (without the hysteresis bonus)
    double area = 0.0;            // total area of the chosen levels
    double budget = 0.0;          // available_area * fill
    bool fits = true;             // false: even the smallest levels exceed the budget
    bool proven_optimal = false;  // the search covered every group within max_nodes (in DOI
                                  // order: every group reached its cap)
    std::size_t nodes = 0;        // branch-and-bound nodes visited
};

// The level a group's DOI allows (the cap), with the hysteresis band around `current`.
int doi_level_cap(float doi, int levels, int current, float cap_hysteresis);

class LodBudget {
  public:
    // `out` is reused across frames to avoid allocation.
    void assign(std::span<const LodGroup> groups, const LodConfig& config, LodResult& out);
    LodResult assign(std::span<const LodGroup> groups, const LodConfig& config) {
        LodResult r;
        assign(groups, config, r);
        return r;
    }

  private:
    struct Option {          // one allowed level of one group
        double area = 0.0;   // above the group's base level
        double value = 0.0;  // objective, bonus included, above the base level
        int level = 0;
    };
    struct Upgrade {  // one step along a group's upper convex hull
        double area = 0.0, value = 0.0, efficiency = 0.0;
        std::size_t group = 0;
        int level = 0;
    };

    void build_options(std::span<const LodGroup> groups, const LodConfig& config, LodResult& out);
    void build_hulls();
    void fill_by_doi_order(std::span<const LodGroup> groups, const LodConfig& config,
                           double capacity, LodResult& out);
    bool raise_one_level(std::size_t group, double& capacity, std::vector<int>& levels);
    std::size_t greedy(double capacity, std::vector<int>& levels, double& split_efficiency);
    void solve_core(double capacity_after_lp, double split_efficiency, const LodConfig& config,
                    LodResult& out);
    void search(std::size_t depth, double capacity, double value);
    double lp_bound(std::size_t depth, double capacity) const;
    double objective(std::span<const int> levels) const;

    // Per group: options sorted by level, base option, offsets into options_.
    std::vector<Option> options_;
    std::vector<std::size_t> first_option_;  // size groups + 1
    std::vector<int> base_level_;
    std::vector<double> base_area_, base_value_;
    std::vector<Upgrade> upgrades_;  // all hull steps, best efficiency first
    std::vector<int> lp_level_;      // greedy levels (LP part only, before the fill-in)
    // Branch and bound over the core.
    std::vector<std::size_t> core_;           // group indices
    std::vector<Upgrade> core_upgrades_;      // hull steps of core groups, by efficiency
    std::vector<std::size_t> core_position_;  // group -> depth in core_, or npos
    std::vector<int> chosen_, best_choice_;   // per core depth
    double best_value_ = 0.0;
    std::size_t nodes_ = 0, max_nodes_ = 0;
    bool exhausted_ = false;
    std::vector<int> scratch_levels_;
    // DOI order: groups by priority, the area of each group's current level above its base.
    std::vector<std::size_t> order_;
    std::vector<double> priority_, level_area_;
};

}  // namespace fovea::layouts
