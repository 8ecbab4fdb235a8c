#pragma once
// Collision avoidance by a spring model (thesis 7.3.2): a spring pulls each instrument
// from its current position towards its desired one (the projected anchor); two
// instruments closer than the minimum distance repel each other, and not at all
// beyond it. Instruments are rectangles, not circles. Every instrument stays inside
// the screen. The springs' stiffness grows from iteration to iteration ("simulates
// annealing to avoid oscillations between two stable solutions"): weak springs first
// let crowded instruments spread, stiff springs then pull each as close to its anchor
// as its neighbours allow.
//
// Integration is position-based, so it needs no time step. Each iteration:
//  1. springs: every instrument moves stiffness * extension towards its target; one
//     that touched a neighbour last iteration by at most max_pull, so springs cannot
//     press a crowd together faster than the repulsion takes it apart again;
//  2. repulsion: Gauss-Seidel passes push every pair closer than the minimum distance
//     apart by the depth of their penetration (half each, or all of it by the one a
//     border does not pin). The first pass pushes along the axis of least penetration
//     (rectangles side by side move sideways); a pair still too close in a later pass
//     is pushed along the line between its centres, so an instrument squeezed between
//     two neighbours escapes at an angle instead of being pushed back and forth;
//  3. damping: an instrument whose move reverses direction has its moves scaled down.
// Once the springs are annealed and a few more iterations have passed, a temperature
// scales every move down, so a crowd that keeps shuffling is frozen and solve() ends.
//
// What is shown (centres()) is the model with any remaining overlap pushed apart
// (springs released), so the drawing never overlaps when it can be helped; the model
// keeps its own positions for the next frame (warm start): instruments glide after
// their anchors as the model rotates instead of being laid out anew. Changing an
// instrument's size or moving its target far re-anneals from the weak springs. A layout
// at rest (the last solve() settled with nothing shown overlapping, or with more area
// than the screen) whose inputs do not change is not iterated again: solve() keeps
// every position and the status as they were, so a still board does not shuffle and
// costs nothing. When the instruments' total area exceeds the screen's
// (area_fits() false), no separation can help and the model is shown as is; one
// instrument larger than the screen alone does not stop the others' separation.
//
// Neighbours come from a uniform grid (cells as large as the largest instrument plus
// three times the minimum distance) collected into a list of close pairs, which passes and
// iterations reuse until some instrument has moved 1.5 minimum distances
// since, so an iteration costs O(n). brute_force is the naive solver the benchmarks
// compare against: it tests all n^2 pairs for every pass (same model, pairs visited in
// index order rather than cell by cell, so results differ in rounding only).
//
// Work budget: solve() runs at most the iterations it is given and can be called
// again to continue, so a caller with a time budget measures time itself between
// calls. Deterministic: the same inputs give bit-identical positions.
// Thread contract: one solver per board, used by one thread (the GUI thread).

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include <glm/vec2.hpp>

#include "layouts/detail/neighbour_grid.h"
#include "layouts/rect.h"

namespace fovea::layouts {

struct SpringInstrument {
    glm::vec2 size{0.0f};    // width, height in px
    glm::vec2 target{0.0f};  // desired centre (the projected anchor), px
};

struct SpringConfig {
    glm::vec2 screen{0.0f};     // board size, px
    float margin = 4.0f;        // keep instruments this far inside the border
    float min_distance = 6.0f;  // repulsion acts while two edges are closer than this
    // Stiffness: the fraction of its spring's extension a free instrument closes in one
    // iteration. Annealed from start to max by anneal_rate per iteration.
    float stiffness_start = 0.02f;
    float stiffness_max = 0.3f;
    float anneal_rate = 1.08f;
    float max_pull = 0.5f;     // px per iteration for an instrument in contact
    int repulsion_passes = 2;  // Gauss-Seidel passes per iteration
    float tolerance = 0.05f;   // px: stable once no instrument moves farther per iteration
    float reheat_distance =
        0.0f;               // a target jump beyond this re-anneals; 0: the largest instrument size
    float damping = 0.5f;   // move scale after a reversal (recovers by 1.2x per steady iteration)
    int cooling_delay = 8;  // annealed iterations before the temperature starts to fall
    float cooling_rate = 0.7f;    // temperature factor per iteration after that
    int separation_passes = 128;  // for pushing apart what still overlaps, for display
    bool brute_force = false;     // naive O(n^2) pair search every pass (the benchmarks' baseline)

    bool operator==(const SpringConfig&) const = default;
};

struct SolveStatus {
    int iterations = 0;         // spring iterations in the last solve() call
    int separation_passes = 0;  // passes that pushed overlaps apart for display
    bool stable = false;        // annealed, nothing moves beyond tolerance, nothing shown overlaps
    std::size_t overlaps =
        0;                  // pairs of shown rectangles that overlap (without the minimum distance)
    bool fits = true;       // total area fits the usable screen and each instrument fits on its own
    float max_move = 0.0f;  // largest move in the last iteration, px
    float stiffness = 0.0f;  // current spring stiffness
};

class SpringSolver {
  public:
    explicit SpringSolver(const SpringConfig& config = {});

    // A new screen size or tuning; keeps positions. Takes effect with the next update().
    void set_config(const SpringConfig& config);
    const SpringConfig& config() const { return config_; }

    // This frame's instruments; index i is the same instrument as last frame's index i.
    // New indices start at their targets; if the count changes, everything re-anneals.
    void update(std::span<const SpringInstrument> instruments);
    // The next update() lays out from scratch (everything starts at its target).
    void reset();
    // An instrument added at index `at` (later ones move up by one) or the one at `at`
    // removed, every other keeping its position (warm start across a change of the
    // instrument count, where update() alone would lay out anew): the next update()
    // starts an added one at its target and re-anneals only if a size changed.
    void insert(std::size_t at);
    void erase(std::size_t at);

    // Iterates the spring model until stable or `max_iterations` are spent, then
    // derives the shown positions.
    SolveStatus solve(int max_iterations);
    const SolveStatus& status() const { return status_; }

    std::size_t size() const { return shown_.size(); }
    // Where to draw each instrument: the model's positions with any overlap left
    // pushed apart (at most SpringConfig::separation_passes passes).
    std::span<const glm::vec2> centres() const { return shown_; }
    Rect rect(std::size_t i) const { return Rect::centred(shown_[i], sizes_[i]); }
    // The spring model's own positions (what the next frame starts from).
    std::span<const glm::vec2> model_centres() const { return centres_; }

    // Overlapping pairs among the shown rectangles (a full check).
    std::size_t count_overlaps();

  private:
    enum class Push { Axis, Centres, OverlapsOnly, OverlapsOtherAxis };

    // Whether `instruments` are this layout's own (same count, sizes and targets).
    bool same_inputs(std::span<const SpringInstrument> instruments) const;
    float iterate(float stiffness);
    void damp_moves();
    void separate();
    // Pairs that may come closer than the minimum distance before the list is rebuilt.
    void collect_pairs(const std::vector<glm::vec2>& at);
    bool moved_from_list(const std::vector<glm::vec2>& at) const;
    // Pushes i and j apart as `how` says if they are closer than the minimum distance
    // (or, for display, overlap) by more than a touch; returns whether it did. Pushing
    // less would be noise that keeps a settled layout awake.
    bool try_push(std::vector<glm::vec2>& at, std::size_t i, std::size_t j, Push how) const {
        const float gap = config_.min_distance;
        const float limit =
            how == Push::OverlapsOnly || how == Push::OverlapsOtherAxis ? gap + 1e-3f : 1e-3f;
        const glm::vec2 d = at[j] - at[i];
        const float px = (sizes_[i].x + sizes_[j].x) * 0.5f + gap - (d.x < 0.0f ? -d.x : d.x);
        if (px <= limit) return false;
        const float py = (sizes_[i].y + sizes_[j].y) * 0.5f + gap - (d.y < 0.0f ? -d.y : d.y);
        if (py <= limit) return false;
        push_apart(at, i, j, d, px, py, how);
        return true;
    }
    void push_apart(std::vector<glm::vec2>& at, std::size_t i, std::size_t j, glm::vec2 d, float px,
                    float py, Push how) const;
    glm::vec2 clamp_centre(glm::vec2 centre, glm::vec2 size) const;

    SpringConfig config_;
    std::vector<glm::vec2> centres_;  // the spring model
    std::vector<glm::vec2> shown_;    // displayed: centres_ separated
    std::vector<glm::vec2> sizes_, targets_, previous_, last_move_, anchor_of_list_;
    std::vector<glm::vec2> lo_, hi_;  // where each centre may go, inside the screen's margin
    std::vector<float> gain_;         // per instrument, from damping
    std::vector<std::uint8_t> touched_, shown_pushed_, stuck_passes_;
    glm::vec2 largest_{0.0f};
    float stiffness_ = 0.0f;
    float temperature_ = 1.0f;
    int annealed_iterations_ = 0;
    bool from_scratch_ = true;
    bool settled_ = false;   // the last solve() ended at rest
    bool at_rest_ = false;   // settled_ and update() brought nothing new: solve() keeps all
    bool area_fits_ = true;  // area_fits() of the last update()
    std::vector<std::uint8_t> fresh_;  // inserted since the last update(): start at the target
    SolveStatus status_;
    detail::NeighbourGrid grid_;
    std::vector<std::uint32_t> candidates_, pushed_pairs_;
    std::vector<std::array<std::uint32_t, 2>> pairs_;
    bool pairs_valid_ = false;
};

// Each instrument fits the usable screen (inside the margin) and so does their total area.
bool instruments_fit(std::span<const SpringInstrument> instruments, const SpringConfig& config);
// The instruments' total area is at most the usable screen's (sizes alone not checked).
bool area_fits(std::span<const SpringInstrument> instruments, const SpringConfig& config);

}  // namespace fovea::layouts
