#include "layouts/spring_solver.h"

#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>

namespace fovea::layouts {

namespace {

constexpr float kTouch = 1e-3f;      // px: rectangles this close count as touching, not overlapping
constexpr float kMinGain = 1.0f / 256.0f;
constexpr float kGainRecovery = 1.2f;  // per iteration without a reversal

}  // namespace

bool instruments_fit(std::span<const SpringInstrument> instruments, const SpringConfig& config) {
    const float usable_w = config.screen.x - 2.0f * config.margin;
    const float usable_h = config.screen.y - 2.0f * config.margin;
    double area = 0.0;
    for (const SpringInstrument& s : instruments) {
        if (s.size.x > usable_w || s.size.y > usable_h) return false;
        area += static_cast<double>(s.size.x) * s.size.y;
    }
    return area <= static_cast<double>(std::max(usable_w, 0.0f)) * std::max(usable_h, 0.0f);
}

SpringSolver::SpringSolver(const SpringConfig& config) : config_(config) {}

void SpringSolver::set_config(const SpringConfig& config) { config_ = config; }

void SpringSolver::reset() { from_scratch_ = true; }

glm::vec2 SpringSolver::clamp_centre(glm::vec2 centre, glm::vec2 size) const {
    const auto axis = [&](float c, float extent, float s) {
        const float lo = config_.margin + s * 0.5f;
        const float hi = extent - config_.margin - s * 0.5f;
        if (lo > hi) return extent * 0.5f;  // larger than the screen: centred (and reported by fits)
        return std::clamp(std::isfinite(c) ? c : extent * 0.5f, lo, hi);
    };
    return {axis(centre.x, config_.screen.x, size.x), axis(centre.y, config_.screen.y, size.y)};
}

void SpringSolver::update(std::span<const SpringInstrument> instruments) {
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
    for (std::size_t i = 0; i < n; ++i) {
        const glm::vec2 size = glm::max(instruments[i].size, glm::vec2(0.0f));
        const glm::vec2 target = clamp_centre(instruments[i].target, size);
        if (i >= kept) {
            centres_[i] = target;
        } else if (size != sizes_[i] || glm::length(target - targets_[i]) > jump) {
            reheat = true;
        }
        sizes_[i] = size;
        targets_[i] = target;
    }
    if (reheat) {
        stiffness_ = config_.stiffness_start;
        gain_.assign(n, 1.0f);
        last_move_.assign(n, glm::vec2(0.0f));
    }
    temperature_ = 1.0f;
    annealed_iterations_ = 0;
    from_scratch_ = false;
    shown_ = centres_;
    status_ = SolveStatus{};
    status_.fits = instruments_fit(instruments, config_);
    status_.stiffness = stiffness_;
}

SolveStatus SpringSolver::solve(int max_iterations) {
    status_.iterations = 0;
    status_.separation_passes = 0;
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
    status_.stable = settled && status_.overlaps == 0;
    status_.stiffness = stiffness_;
    return status_;
}

float SpringSolver::iterate(float stiffness) {
    previous_ = centres_;
    for (std::size_t i = 0; i < centres_.size(); ++i) centres_[i] += stiffness * (targets_[i] - centres_[i]);
    repel_all(centres_);
    damp_moves();
    float max_move = 0.0f;
    for (std::size_t i = 0; i < centres_.size(); ++i)
        max_move = std::max(max_move, glm::length(centres_[i] - previous_[i]));
    return max_move;
}

void SpringSolver::damp_moves() {
    // A move against the previous one is the start of an oscillation: scale this
    // instrument's moves down until it stops; they recover while it moves steadily.
    for (std::size_t i = 0; i < centres_.size(); ++i) {
        const glm::vec2 move = centres_[i] - previous_[i];
        if (glm::dot(move, last_move_[i]) < 0.0f) gain_[i] = std::max(gain_[i] * config_.damping, kMinGain);
        else gain_[i] = std::min(1.0f, gain_[i] * kGainRecovery);
        last_move_[i] = move * (gain_[i] * temperature_);
        centres_[i] = previous_[i] + last_move_[i];
    }
}

void SpringSolver::build_grid(const std::vector<glm::vec2>& at, float gap) {
    if (!config_.brute_force) grid_.build(at, glm::vec2(0.0f), config_.screen, largest_ + glm::vec2(gap));
}

bool SpringSolver::push_apart(std::vector<glm::vec2>& at, std::size_t i, std::size_t j, float gap,
                              bool only_overlaps) const {
    const glm::vec2 d = at[j] - at[i];
    const glm::vec2 reach = (sizes_[i] + sizes_[j]) * 0.5f;
    const float px = reach.x + gap - std::abs(d.x);
    if (px <= 0.0f) return false;
    const float py = reach.y + gap - std::abs(d.y);
    if (py <= 0.0f) return false;
    if (only_overlaps && (px <= gap + kTouch || py <= gap + kTouch)) return false;
    // Apart along the axis of least penetration; i goes the negative way when the
    // centres coincide on that axis (deterministic).
    const int axis = px <= py ? 0 : 1;
    const float depth = axis == 0 ? px : py;
    const float sign = d[axis] >= 0.0f ? 1.0f : -1.0f;
    // A partner against the border cannot give way, so the other one moves the whole depth.
    const float lo = config_.margin + kTouch, hi = config_.screen[axis] - config_.margin - kTouch;
    const auto pinned = [&](std::size_t k, float towards) {
        const float half = sizes_[k][axis] * 0.5f;
        return towards < 0.0f ? at[k][axis] - half <= lo : at[k][axis] + half >= hi;
    };
    const bool i_blocked = pinned(i, -sign), j_blocked = pinned(j, sign);
    const float share_i = i_blocked == j_blocked ? 0.5f : (i_blocked ? 0.0f : 1.0f);
    at[i][axis] -= sign * depth * share_i;
    at[j][axis] += sign * depth * (1.0f - share_i);
    at[i] = clamp_centre(at[i], sizes_[i]);
    at[j] = clamp_centre(at[j], sizes_[j]);
    return true;
}

void SpringSolver::repel_all(std::vector<glm::vec2>& at) {
    const float gap = config_.min_distance;
    const std::size_t n = at.size();
    if (config_.brute_force) {
        for (std::size_t i = 0; i < n; ++i)
            for (std::size_t j = i + 1; j < n; ++j) push_apart(at, i, j, gap, false);
        return;
    }
    build_grid(at, gap);
    for (std::size_t i = 0; i < n; ++i) {
        grid_.candidates(i, candidates_);
        for (std::uint32_t j : candidates_) push_apart(at, i, j, gap, false);
    }
}

void SpringSolver::separate() {
    // Springs released, only pairs that overlap as drawn are pushed (to the minimum
    // distance). The first pass looks at every pair; later ones only at pairs with an
    // instrument that moved, since nothing else changed. A pass that pushes nothing
    // ends it: what is shown then has no overlap.
    const std::size_t n = centres_.size();
    const float gap = config_.min_distance;
    shown_ = centres_;
    active_.resize(n);
    for (std::size_t i = 0; i < n; ++i) active_[i] = static_cast<std::uint32_t>(i);
    moved_.assign(n, 1);
    status_.overlaps = 0;
    while (!active_.empty()) {
        if (status_.separation_passes == config_.separation_passes) {
            status_.overlaps = count_overlaps();
            return;
        }
        build_grid(shown_, gap);
        next_active_.clear();
        const auto visit = [&](std::size_t i, std::size_t j) {
            if (!push_apart(shown_, i, j, gap, true)) return;
            for (std::size_t k : {i, j})
                if (moved_[k] != 2) {
                    moved_[k] = 2;
                    next_active_.push_back(static_cast<std::uint32_t>(k));
                }
        };
        for (std::uint32_t i : active_) {
            if (config_.brute_force) {
                for (std::size_t j = 0; j < n; ++j)
                    if (j != i && !(moved_[j] != 0 && j < i)) visit(std::min<std::size_t>(i, j), std::max<std::size_t>(i, j));
                continue;
            }
            grid_.neighbours(i, candidates_);
            // A pair of two active instruments is visited once, from the lower index.
            for (std::uint32_t j : candidates_)
                if (!(moved_[j] != 0 && j < i)) visit(std::min<std::size_t>(i, j), std::max<std::size_t>(i, j));
        }
        if (next_active_.empty()) break;
        ++status_.separation_passes;
        for (std::uint32_t i : active_) moved_[i] = 0;
        for (std::uint32_t i : next_active_) moved_[i] = 1;
        std::sort(next_active_.begin(), next_active_.end());
        active_.swap(next_active_);
    }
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
    build_grid(shown_, 0.0f);
    for (std::size_t i = 0; i < n; ++i) {
        grid_.candidates(i, candidates_);
        for (std::uint32_t j : candidates_) overlap(i, j);
    }
    return overlaps;
}

}  // namespace fovea::layouts
