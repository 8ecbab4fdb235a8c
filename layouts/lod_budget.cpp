#include "layouts/lod_budget.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace fovea::layouts {

namespace {

constexpr double kEps = 1e-12;
constexpr std::size_t kNone = std::numeric_limits<std::size_t>::max();

float clean_doi(float doi) {
    return std::isfinite(doi) ? std::clamp(doi, 0.0f, 1.0f) : 0.0f;
}

double detail(int level, int levels) {
    return levels > 1 ? static_cast<double>(level) / (levels - 1) : 0.0;
}

}  // namespace

int doi_level_cap(float doi, int levels, int current, float cap_hysteresis) {
    if (levels <= 1) return 0;
    const double x = static_cast<double>(clean_doi(doi)) * (levels - 1);
    // Level l is called for once doi * (levels - 1) >= l - 1/2.
    const int raised = static_cast<int>(std::floor(x + 0.5));
    int cap = std::min(raised, levels - 1);
    if (current > cap && current < levels) {
        const int kept = static_cast<int>(
            std::floor(x + 0.5 + static_cast<double>(cap_hysteresis) * (levels - 1)));
        cap = std::max(cap, std::min(current, kept));
    }
    return cap;
}

void LodBudget::build_options(std::span<const LodGroup> groups, const LodConfig& config,
                              LodResult& out) {
    const std::size_t n = groups.size();
    options_.clear();
    first_option_.assign(1, 0);
    base_level_.assign(n, 0);
    base_area_.assign(n, 0.0);
    base_value_.assign(n, 0.0);
    for (std::size_t g = 0; g < n; ++g) {
        const LodGroup& group = groups[g];
        const int levels = static_cast<int>(group.areas.size());
        const double doi = clean_doi(group.doi);
        const int floor = levels == 0 ? 0 : std::clamp(group.floor, 0, levels - 1);
        const int cap = levels == 0 ? 0
                        : config.cap_by_doi
                            ? doi_level_cap(group.doi, levels, group.current, config.cap_hysteresis)
                            : levels - 1;
        const std::size_t first = options_.size();
        for (int l = floor; l <= std::max(cap, floor); ++l) {
            const double area =
                levels == 0 ? 0.0 : std::max(0.0, static_cast<double>(group.areas[l]));
            const double bonus =
                l == group.current ? static_cast<double>(config.hysteresis) * doi : 0.0;
            options_.push_back({area, doi * detail(l, levels) + bonus, l});
        }
        // The base is the smallest level (ties: more value, then the lower level).
        std::size_t base = first;
        for (std::size_t o = first + 1; o < options_.size(); ++o) {
            const Option& a = options_[o];
            const Option& b = options_[base];
            if (a.area < b.area || (a.area == b.area && a.value > b.value)) base = o;
        }
        base_level_[g] = options_[base].level;
        base_area_[g] = options_[base].area;
        base_value_[g] = options_[base].value;
        for (std::size_t o = first; o < options_.size(); ++o) {
            options_[o].area -= base_area_[g];
            options_[o].value -= base_value_[g];
        }
        // Best value first, so the search dives towards good solutions.
        std::sort(options_.begin() + static_cast<std::ptrdiff_t>(first), options_.end(),
                  [](const Option& a, const Option& b) {
                      if (a.value != b.value) return a.value > b.value;
                      if (a.area != b.area) return a.area < b.area;
                      return a.level < b.level;
                  });
        first_option_.push_back(options_.size());
    }
    out.levels = base_level_;
}

void LodBudget::build_hulls() {
    upgrades_.clear();
    struct Point {
        double area, value;
        int level;
    };
    std::vector<Point> candidates, hull;
    for (std::size_t g = 0; g + 1 < first_option_.size(); ++g) {
        candidates.clear();
        for (std::size_t o = first_option_[g]; o < first_option_[g + 1]; ++o)
            if (options_[o].area > 0.0 && options_[o].value > kEps)
                candidates.push_back({options_[o].area, options_[o].value, options_[o].level});
        std::sort(candidates.begin(), candidates.end(), [](const Point& a, const Point& b) {
            return a.area != b.area ? a.area < b.area : a.value > b.value;
        });
        // Upper convex hull from the base (0, 0): each kept step is less efficient
        // (value per area) than the one before, as the LP relaxation needs.
        hull.assign(1, Point{0.0, 0.0, base_level_[g]});
        for (const Point& c : candidates) {
            if (c.value <= hull.back().value + kEps) continue;
            while (hull.size() >= 2) {
                const Point& a = hull[hull.size() - 2];
                const Point& b = hull.back();
                const double cross = (b.area - a.area) * (c.value - a.value) -
                                     (b.value - a.value) * (c.area - a.area);
                if (cross < 0.0) break;  // b lies above the chord a-c: keep it
                hull.pop_back();
            }
            hull.push_back(c);
        }
        for (std::size_t k = 1; k < hull.size(); ++k) {
            const double da = hull[k].area - hull[k - 1].area;
            const double dv = hull[k].value - hull[k - 1].value;
            upgrades_.push_back({da, dv, dv / da, g, hull[k].level});
        }
    }
    std::stable_sort(upgrades_.begin(), upgrades_.end(), [](const Upgrade& a, const Upgrade& b) {
        return a.efficiency > b.efficiency;
    });
}

// Takes hull steps by efficiency while they fit; after the first that does not (the
// LP's split step) keeps filling with smaller steps of other groups. Returns the
// position of the split in upgrades_ (upgrades_.size() when everything fits).
std::size_t LodBudget::greedy(double capacity, std::vector<int>& levels, double& split_efficiency) {
    std::vector<char> blocked(base_level_.size(), 0);
    lp_level_ = base_level_;
    std::size_t split = upgrades_.size();
    for (std::size_t k = 0; k < upgrades_.size(); ++k) {
        const Upgrade& u = upgrades_[k];
        if (blocked[u.group]) continue;
        if (u.area <= capacity + kEps) {
            capacity -= u.area;
            levels[u.group] = u.level;
            if (split == upgrades_.size()) lp_level_[u.group] = u.level;
        } else {
            blocked[u.group] = 1;
            if (split == upgrades_.size()) {
                split = k;
                split_efficiency = u.efficiency;
            }
        }
    }
    return split;
}

double LodBudget::lp_bound(std::size_t depth, double capacity) const {
    double value = 0.0;
    for (const Upgrade& u : core_upgrades_) {
        if (core_position_[u.group] < depth) continue;  // already fixed above this node
        if (u.area <= capacity) {
            capacity -= u.area;
            value += u.value;
        } else {
            return value + capacity * u.efficiency;
        }
    }
    return value;
}

void LodBudget::search(std::size_t depth, double capacity, double value) {
    if (++nodes_ > max_nodes_) {
        exhausted_ = true;
        return;
    }
    if (depth == core_.size()) {
        if (value > best_value_ + kEps) {
            best_value_ = value;
            best_choice_ = chosen_;
        }
        return;
    }
    if (value + lp_bound(depth, capacity) <= best_value_ + kEps) return;
    const std::size_t g = core_[depth];
    for (std::size_t o = first_option_[g]; o < first_option_[g + 1] && !exhausted_; ++o) {
        const Option& option = options_[o];
        if (option.area > capacity + kEps) continue;
        chosen_[depth] = option.level;
        search(depth + 1, capacity - option.area, value + option.value);
    }
}

void LodBudget::solve_core(double capacity_after_lp, double split_efficiency,
                           const LodConfig& config, LodResult& out) {
    const std::size_t n = base_level_.size();
    // The core: groups with a hull step closest in efficiency to the split.
    std::vector<double> distance(n, std::numeric_limits<double>::infinity());
    for (const Upgrade& u : upgrades_)
        distance[u.group] = std::min(distance[u.group], std::abs(u.efficiency - split_efficiency));
    std::vector<std::size_t> order;
    for (std::size_t g = 0; g < n; ++g)
        if (std::isfinite(distance[g])) order.push_back(g);
    const std::size_t with_upgrades = order.size();
    const std::size_t k = std::min(std::max<std::size_t>(config.core_size, 1), order.size());
    std::partial_sort(order.begin(), order.begin() + static_cast<std::ptrdiff_t>(k), order.end(),
                      [&](std::size_t a, std::size_t b) {
                          return distance[a] != distance[b] ? distance[a] < distance[b] : a < b;
                      });
    core_.assign(order.begin(), order.begin() + static_cast<std::ptrdiff_t>(k));
    core_position_.assign(n, kNone);
    for (std::size_t d = 0; d < core_.size(); ++d) core_position_[core_[d]] = d;

    // The core gets what the LP left plus what its own LP steps used.
    double capacity = capacity_after_lp;
    core_upgrades_.clear();
    for (const Upgrade& u : upgrades_) {
        if (core_position_[u.group] == kNone) continue;
        core_upgrades_.push_back(u);
    }
    chosen_.assign(core_.size(), 0);
    best_choice_.assign(core_.size(), 0);
    best_value_ = 0.0;
    for (std::size_t d = 0; d < core_.size(); ++d) {
        const std::size_t g = core_[d];
        best_choice_[d] = lp_level_[g];
        for (std::size_t o = first_option_[g]; o < first_option_[g + 1]; ++o)
            if (options_[o].level == lp_level_[g]) {
                capacity += options_[o].area;
                best_value_ += options_[o].value;
            }
    }
    nodes_ = 0;
    max_nodes_ = config.max_nodes;
    exhausted_ = false;
    search(0, capacity, 0.0);

    scratch_levels_ = lp_level_;
    for (std::size_t d = 0; d < core_.size(); ++d) scratch_levels_[core_[d]] = best_choice_[d];
    if (objective(scratch_levels_) > objective(out.levels) + kEps) out.levels = scratch_levels_;
    out.nodes = nodes_;
    out.proven_optimal = !exhausted_ && core_.size() == with_upgrades;
}

// The lowest level above the group's present one whose extra area fits; false when none.
bool LodBudget::raise_one_level(std::size_t group, double& capacity, std::vector<int>& levels) {
    const Option* step = nullptr;
    for (std::size_t o = first_option_[group]; o < first_option_[group + 1]; ++o) {
        const Option& option = options_[o];
        if (option.level <= levels[group] || (step && option.level > step->level)) continue;
        if (option.area - level_area_[group] <= capacity + kEps) step = &option;
    }
    if (!step) return false;
    capacity -= step->area - level_area_[group];
    level_area_[group] = step->area;
    levels[group] = step->level;
    return true;
}

void LodBudget::fill_by_doi_order(std::span<const LodGroup> groups, const LodConfig& config,
                                  double capacity, LodResult& out) {
    const std::size_t n = groups.size();
    order_.clear();
    priority_.assign(n, 0.0);
    level_area_.assign(n, 0.0);
    for (std::size_t g = 0; g < n; ++g) {
        const double doi = clean_doi(groups[g].doi);
        if (doi <= 0.0) continue;  // no interest, no detail (as in the knapsack)
        const bool held = groups[g].current > base_level_[g];
        priority_[g] = doi * (held ? 1.0 + static_cast<double>(config.hysteresis) : 1.0);
        order_.push_back(g);
    }
    std::stable_sort(order_.begin(), order_.end(),
                     [&](std::size_t a, std::size_t b) { return priority_[a] > priority_[b]; });
    bool everyone_at_cap = true;
    for (std::size_t start = 0, end = 0; start < order_.size(); start = end) {
        while (end < order_.size() && priority_[order_[end]] == priority_[order_[start]]) ++end;
        // Equal interest takes turns, one level each, until none of them can rise.
        for (bool raised = true; raised;) {
            raised = false;
            for (std::size_t k = start; k < end; ++k)
                raised = raise_one_level(order_[k], capacity, out.levels) || raised;
        }
        for (std::size_t k = start; k < end; ++k) {
            const std::size_t g = order_[k];
            for (std::size_t o = first_option_[g]; o < first_option_[g + 1]; ++o)
                everyone_at_cap = everyone_at_cap && options_[o].level <= out.levels[g];
        }
    }
    out.proven_optimal = everyone_at_cap;
}

double LodBudget::objective(std::span<const int> levels) const {
    double total = 0.0;
    for (std::size_t g = 0; g < levels.size(); ++g)
        for (std::size_t o = first_option_[g]; o < first_option_[g + 1]; ++o)
            if (options_[o].level == levels[g]) total += options_[o].value;
    return total;
}

void LodBudget::assign(std::span<const LodGroup> groups, const LodConfig& config, LodResult& out) {
    out.value = out.area = 0.0;
    out.fits = true;
    out.proven_optimal = false;
    out.nodes = 0;
    out.budget = static_cast<double>(std::max(config.available_area, 0.0f)) *
                 std::clamp(static_cast<double>(config.fill), 0.0, 1.0);
    build_options(groups, config, out);
    double capacity = out.budget;
    for (double a : base_area_) capacity -= a;
    if (capacity < -kEps * std::max(1.0, out.budget)) {
        // Not even the coarsest levels fit: show those and say so.
        out.fits = false;
        out.proven_optimal = true;
    } else {
        capacity = std::max(capacity, 0.0);
        if (config.keep_doi_order) {
            fill_by_doi_order(groups, config, capacity, out);
        } else {
            build_hulls();
            double split_efficiency = 0.0;
            const std::size_t split = greedy(capacity, out.levels, split_efficiency);
            if (split == upgrades_.size()) {
                out.proven_optimal = true;  // every group got its best level
            } else {
                double after_lp = capacity;
                for (std::size_t k = 0; k < split; ++k) after_lp -= upgrades_[k].area;
                solve_core(after_lp, split_efficiency, config, out);
            }
        }
    }
    for (std::size_t g = 0; g < groups.size(); ++g) {
        const int levels = static_cast<int>(groups[g].areas.size());
        const int l = out.levels[g];
        out.value += clean_doi(groups[g].doi) * detail(l, levels);
        out.area +=
            levels == 0 ? 0.0 : std::max(0.0f, groups[g].areas[static_cast<std::size_t>(l)]);
    }
}

}  // namespace fovea::layouts
