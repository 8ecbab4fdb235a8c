#include "layouts/spring_solver.h"

#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>

namespace fovea::layouts {

namespace {

constexpr float kTouch = 1e-3f;  // px: rectangles this close count as touching, not overlapping
constexpr float kMinGain = 1.0f / 256.0f;
constexpr float kGainRecovery = 1.2f;  // per iteration without a reversal
// Separation: an instrument pushed this many passes in a row is jammed along the axis
// of least penetration (typically against a border); its pairs then try the other axis.
constexpr int kStuckPasses = 6;

}  // namespace

bool instruments_fit(std::span<const SpringInstrument> instruments, const SpringConfig& config) {
    const float usable_w = config.screen.x - 2.0f * config.margin;
    const float usable_h = config.screen.y - 2.0f * config.margin;
    for (const SpringInstrument& s : instruments)
        if (s.size.x > usable_w || s.size.y > usable_h) return false;
    return area_fits(instruments, config);
}

bool area_fits(std::span<const SpringInstrument> instruments, const SpringConfig& config) {
    const float usable_w = std::max(config.screen.x - 2.0f * config.margin, 0.0f);
    const float usable_h = std::max(config.screen.y - 2.0f * config.margin, 0.0f);
    double area = 0.0;
    for (const SpringInstrument& s : instruments)
        area += static_cast<double>(std::max(s.size.x, 0.0f)) * std::max(s.size.y, 0.0f);
    return area <= static_cast<double>(usable_w) * usable_h;
}

SpringSolver::SpringSolver(const SpringConfig& config) : config_(config) {}

void SpringSolver::set_config(const SpringConfig& config) {
    if (!(config == config_)) settled_ = false;  // a new screen or tuning lays out again
    config_ = config;
}

void SpringSolver::reset() {
    from_scratch_ = true;
    settled_ = false;
    fresh_.clear();
}

namespace {

// Per-instrument state vectors of the old count `n` get the slot; others (empty, or
// rebuilt by update() anyway) are left alone.
template <typename T>
void insert_slot(std::vector<T>& v, std::size_t n, std::size_t at, T value) {
    if (v.size() == n) v.insert(v.begin() + static_cast<std::ptrdiff_t>(at), value);
}
template <typename T>
void erase_slot(std::vector<T>& v, std::size_t n, std::size_t at) {
    if (v.size() == n) v.erase(v.begin() + static_cast<std::ptrdiff_t>(at));
}

}  // namespace

void SpringSolver::insert(std::size_t at) {
    const std::size_t n = centres_.size();
    if (from_scratch_ || at > n) return;  // laid out anew anyway
    fresh_.resize(n, 0);
    insert_slot(fresh_, n, at, std::uint8_t{1});
    insert_slot(centres_, n, at, glm::vec2(0.0f));
    insert_slot(sizes_, n, at, glm::vec2(0.0f));
    insert_slot(targets_, n, at, glm::vec2(0.0f));
    insert_slot(gain_, n, at, 1.0f);
    insert_slot(last_move_, n, at, glm::vec2(0.0f));
    insert_slot(touched_, n, at, std::uint8_t{0});
    settled_ = false;
}

void SpringSolver::erase(std::size_t at) {
    const std::size_t n = centres_.size();
    if (from_scratch_ || at >= n) return;
    fresh_.resize(n, 0);
    erase_slot(fresh_, n, at);
    erase_slot(centres_, n, at);
    erase_slot(sizes_, n, at);
    erase_slot(targets_, n, at);
    erase_slot(gain_, n, at);
    erase_slot(last_move_, n, at);
    erase_slot(touched_, n, at);
    settled_ = false;
}

glm::vec2 SpringSolver::clamp_centre(glm::vec2 centre, glm::vec2 size) const {
    const auto axis = [&](float c, float extent, float s) {
        const float lo = config_.margin + s * 0.5f;
        const float hi = extent - config_.margin - s * 0.5f;
        if (lo > hi)
            return extent * 0.5f;  // larger than the screen: centred (and reported by fits)
        return std::clamp(std::isfinite(c) ? c : extent * 0.5f, lo, hi);
    };
    return {axis(centre.x, config_.screen.x, size.x), axis(centre.y, config_.screen.y, size.y)};
}

bool SpringSolver::same_inputs(std::span<const SpringInstrument> instruments) const {
    if (from_scratch_ || instruments.size() != centres_.size()) return false;
    for (std::size_t i = 0; i < instruments.size(); ++i) {
        const glm::vec2 size = glm::max(instruments[i].size, glm::vec2(0.0f));
        if (size != sizes_[i] || clamp_centre(instruments[i].target, size) != targets_[i])
            return false;
    }
    return true;
}

void SpringSolver::update(std::span<const SpringInstrument> instruments) {
    // At rest (settled last time) with nothing changed: iterating again could only
    // shuffle a crowd that the annealing had frozen, so the layout stays exactly as shown.
    at_rest_ = settled_ && same_inputs(instruments);
    if (at_rest_) return;
    const std::size_t n = instruments.size();
    bool reheat = from_scratch_ || n != centres_.size();
    const std::size_t kept = from_scratch_ ? 0 : std::min(n, centres_.size());
    largest_ = glm::vec2(0.0f);
    for (const SpringInstrument& s : instruments) largest_ = glm::max(largest_, s.size);
    const float jump =
        config_.reheat_distance > 0.0f ? config_.reheat_distance : std::max(largest_.x, largest_.y);
    centres_.resize(n);
    sizes_.resize(n);
    targets_.resize(n);
    lo_.resize(n);
    hi_.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
        const glm::vec2 size = glm::max(instruments[i].size, glm::vec2(0.0f));
        const glm::vec2 target = clamp_centre(instruments[i].target, size);
        if (i >= kept || (i < fresh_.size() && fresh_[i])) {
            centres_[i] = target;
        } else {
            if (size != sizes_[i] || glm::length(target - targets_[i]) > jump) reheat = true;
            // Carried along with its anchor: when the model turns, neighbours' anchors
            // move alike, so the layout moves as a whole and the springs only correct.
            centres_[i] = clamp_centre(centres_[i] + (target - targets_[i]), size);
        }
        sizes_[i] = size;
        targets_[i] = target;
        // Where the centre may go: lo == hi (the middle) on an axis the instrument cannot fit.
        lo_[i] = clamp_centre(glm::vec2(-1e30f), size);
        hi_[i] = clamp_centre(glm::vec2(1e30f), size);
    }
    fresh_.clear();
    if (reheat) {
        stiffness_ = config_.stiffness_start;
        gain_.assign(n, 1.0f);
        last_move_.assign(n, glm::vec2(0.0f));
        touched_.assign(n, 0);
    }
    temperature_ = 1.0f;
    annealed_iterations_ = 0;
    pairs_valid_ = false;  // sizes may have changed
    from_scratch_ = false;
    shown_ = centres_;
    status_ = SolveStatus{};
    status_.fits = instruments_fit(instruments, config_);
    area_fits_ = area_fits(instruments, config_);
    status_.stiffness = stiffness_;
}

SolveStatus SpringSolver::solve(int max_iterations) {
    status_.iterations = 0;
    status_.separation_passes = 0;
    if (at_rest_) return status_;  // what is shown is what was shown, status included
    bool settled = centres_.empty();
    for (int it = 0; it < max_iterations && !settled; ++it) {
        status_.max_move = iterate(stiffness_);
        ++status_.iterations;
        stiffness_ = std::min(config_.stiffness_max, stiffness_ * config_.anneal_rate);
        if (stiffness_ >= config_.stiffness_max && ++annealed_iterations_ > config_.cooling_delay)
            temperature_ *= config_.cooling_rate;
        settled = status_.max_move < config_.tolerance && stiffness_ >= config_.stiffness_max;
    }
    separate();
    // At rest only when iterating again cannot improve what is shown: nothing overlaps,
    // or more area than the screen. A converged model whose separation left overlaps
    // keeps iterating from frame to frame (its crowd still shifts and may clear them)
    // while the board's fallback lowers the levels.
    settled_ = settled && (status_.overlaps == 0 || !area_fits_);
    status_.stable = settled && status_.overlaps == 0;
    status_.stiffness = stiffness_;
    return status_;
}

float SpringSolver::iterate(float stiffness) {
    const std::size_t n = centres_.size();
    previous_ = centres_;
    // A free instrument may not jump deeper into a neighbour than half the minimum
    // distance in one iteration either.
    const float free_pull = std::max(config_.max_pull, 0.5f * config_.min_distance);
    for (std::size_t i = 0; i < n; ++i) {
        glm::vec2 pull = stiffness * (targets_[i] - centres_[i]);
        const float length = glm::length(pull);
        const float cap = touched_[i] ? config_.max_pull : free_pull;
        if (length > cap) pull *= cap / length;
        centres_[i] += pull;
    }
    if (!pairs_valid_ || config_.brute_force || moved_from_list(centres_)) collect_pairs(centres_);
    pairs_valid_ = true;
    std::fill(touched_.begin(), touched_.end(), 0);
    // The first pass looks at every listed pair; later passes only at the pairs the
    // pass before had to push (those are the crowded ones; a contact that a pass
    // creates elsewhere is found by the next iteration).
    pushed_pairs_.clear();
    for (std::uint32_t k = 0; k < pairs_.size(); ++k)
        if (try_push(centres_, pairs_[k][0], pairs_[k][1], Push::Axis)) {
            touched_[pairs_[k][0]] = touched_[pairs_[k][1]] = 1;
            pushed_pairs_.push_back(k);
        }
    for (int pass = 1; pass < config_.repulsion_passes && !pushed_pairs_.empty(); ++pass) {
        std::size_t kept = 0;
        for (const std::uint32_t k : pushed_pairs_)
            if (try_push(centres_, pairs_[k][0], pairs_[k][1], Push::Centres))
                pushed_pairs_[kept++] = k;
        pushed_pairs_.resize(kept);
    }
    damp_moves();
    float max_move = 0.0f;
    for (std::size_t i = 0; i < n; ++i)
        max_move = std::max(max_move, glm::length(centres_[i] - previous_[i]));
    return max_move;
}

void SpringSolver::damp_moves() {
    // A move against the previous one is the start of an oscillation: scale this
    // instrument's moves down until it stops; they recover while it moves steadily.
    for (std::size_t i = 0; i < centres_.size(); ++i) {
        const glm::vec2 move = centres_[i] - previous_[i];
        if (glm::dot(move, last_move_[i]) < 0.0f)
            gain_[i] = std::max(gain_[i] * config_.damping, kMinGain);
        else
            gain_[i] = std::min(1.0f, gain_[i] * kGainRecovery);
        last_move_[i] = move * (gain_[i] * temperature_);
        centres_[i] = previous_[i] + last_move_[i];
    }
}

bool SpringSolver::moved_from_list(const std::vector<glm::vec2>& at) const {
    // Half the slack of collect_pairs: two instruments that each moved less cannot have
    // closed the slack between an unlisted pair.
    const float half_slack = 1.5f * config_.min_distance;
    for (std::size_t k = 0; k < at.size(); ++k) {
        const glm::vec2 moved = glm::abs(at[k] - anchor_of_list_[k]);
        if (moved.x > half_slack || moved.y > half_slack) return true;
    }
    return false;
}

void SpringSolver::collect_pairs(const std::vector<glm::vec2>& at) {
    // Pairs within the minimum distance plus a slack, so pushes within the passes that
    // use the list cannot bring an unlisted pair into contact.
    const std::size_t n = at.size();
    const float reach_extra = 3.0f * config_.min_distance;
    pairs_.clear();
    anchor_of_list_ = at;
    const auto consider = [&](std::size_t i, std::size_t j) {
        const glm::vec2 d = glm::abs(at[j] - at[i]);
        const glm::vec2 reach = (sizes_[i] + sizes_[j]) * 0.5f + reach_extra;
        if (d.x < reach.x && d.y < reach.y)
            pairs_.push_back({static_cast<std::uint32_t>(i), static_cast<std::uint32_t>(j)});
    };
    if (config_.brute_force) {
        for (std::size_t i = 0; i < n; ++i)
            for (std::size_t j = i + 1; j < n; ++j) consider(i, j);
        return;
    }
    grid_.build(at, glm::vec2(0.0f), config_.screen, largest_ + glm::vec2(reach_extra));
    grid_.for_each_close_pair(consider);
}

void SpringSolver::push_apart(std::vector<glm::vec2>& at, std::size_t i, std::size_t j, glm::vec2 d,
                              float px, float py, Push how) const {
    if (how == Push::Centres && glm::dot(d, d) > 1e-6f) {
        // Along the line between the centres, just far enough to clear one axis.
        const glm::vec2 u = glm::normalize(d);
        const float depth = std::min(std::abs(u.x) > 1e-6f ? px / std::abs(u.x) : 1e30f,
                                     std::abs(u.y) > 1e-6f ? py / std::abs(u.y) : 1e30f);
        at[i] = glm::clamp(at[i] - u * (depth * 0.5f), lo_[i], hi_[i]);
        at[j] = glm::clamp(at[j] + u * (depth * 0.5f), lo_[j], hi_[j]);
        return;
    }
    // Along one axis: i goes the negative way when the centres coincide (deterministic).
    // A partner against the border cannot give way, so the other moves the whole depth;
    // when both are pinned that way, the other axis is tried.
    const auto pinned = [&](std::size_t k, int axis, float towards) {
        return towards < 0.0f ? at[k][axis] <= lo_[k][axis] + kTouch
                              : at[k][axis] >= hi_[k][axis] - kTouch;
    };
    int axis = (px <= py) != (how == Push::OverlapsOtherAxis) ? 0 : 1;
    float sign = d[axis] >= 0.0f ? 1.0f : -1.0f;
    bool i_blocked = pinned(i, axis, -sign), j_blocked = pinned(j, axis, sign);
    if (i_blocked && j_blocked) {
        axis = 1 - axis;
        sign = d[axis] >= 0.0f ? 1.0f : -1.0f;
        i_blocked = pinned(i, axis, -sign);
        j_blocked = pinned(j, axis, sign);
    }
    const float depth = axis == 0 ? px : py;
    const float share_i = i_blocked == j_blocked ? 0.5f : (i_blocked ? 0.0f : 1.0f);
    at[i][axis] = std::clamp(at[i][axis] - sign * depth * share_i, lo_[i][axis], hi_[i][axis]);
    at[j][axis] =
        std::clamp(at[j][axis] + sign * depth * (1.0f - share_i), lo_[j][axis], hi_[j][axis]);
}

void SpringSolver::separate() {
    // Springs released, only pairs that overlap as drawn are pushed (to the minimum
    // distance). A pass that pushes nothing ends it: nothing listed overlaps, and the
    // list is rebuilt before anything could have moved far enough to meet an unlisted
    // neighbour, so what is shown has no overlap.
    const std::size_t n = centres_.size();
    shown_ = centres_;
    if (!area_fits_) {
        // More area than screen: no pushing can clear every overlap, and 128 passes of
        // trying only reshuffle the heap frame by frame. The model is shown as it is
        // (its repulsion already spreads the crowd as far as the springs let it). One
        // instrument too large for the screen on its own is not such a case: the others
        // still need (and can get) their overlaps cleared.
        status_.overlaps = count_overlaps();
        return;
    }
    if (!pairs_valid_ || config_.brute_force || moved_from_list(shown_)) collect_pairs(shown_);
    pairs_valid_ = true;
    stuck_passes_.assign(n, 0);
    std::vector<std::uint8_t>& pushed = shown_pushed_;
    pushed.resize(n);
    bool clean = false;
    int passes = 0;
    while (passes < config_.separation_passes) {
        std::fill(pushed.begin(), pushed.end(), 0);
        bool any = false;
        for (const auto& [i, j] : pairs_) {
            const bool jammed =
                std::max(stuck_passes_[i], stuck_passes_[j]) / kStuckPasses % 2 == 1;
            if (try_push(shown_, i, j, jammed ? Push::OverlapsOtherAxis : Push::OverlapsOnly)) {
                pushed[i] = pushed[j] = 1;
                any = true;
            }
        }
        if (!any) {
            clean = true;
            break;
        }
        ++passes;
        for (std::size_t k = 0; k < n; ++k)
            stuck_passes_[k] =
                pushed[k] ? static_cast<std::uint8_t>(std::min(stuck_passes_[k] + 1, 250)) : 0;
        if (config_.brute_force || moved_from_list(shown_)) collect_pairs(shown_);
    }
    status_.separation_passes = passes;
    status_.overlaps = clean ? 0 : count_overlaps();
}

std::size_t SpringSolver::count_overlaps() {
    std::size_t overlaps = 0;
    const auto overlap = [&](std::size_t i, std::size_t j) {
        const glm::vec2 d = glm::abs(shown_[j] - shown_[i]);
        const glm::vec2 reach = (sizes_[i] + sizes_[j]) * 0.5f - kTouch;
        if (d.x < reach.x && d.y < reach.y) ++overlaps;
    };
    const std::size_t n = shown_.size();
    if (config_.brute_force) {
        for (std::size_t i = 0; i < n; ++i)
            for (std::size_t j = i + 1; j < n; ++j) overlap(i, j);
        return overlaps;
    }
    grid_.build(shown_, glm::vec2(0.0f), config_.screen, largest_);
    for (std::size_t i = 0; i < n; ++i) {
        grid_.candidates(i, candidates_);
        for (std::uint32_t j : candidates_) overlap(i, j);
    }
    return overlaps;
}

}  // namespace fovea::layouts
