#pragma once
// Collision avoidance by a spring model (thesis 7.3.2): a spring pulls each instrument
// from its current position towards its desired one (the projected anchor); two
// instruments closer than the minimum distance repel each other, and not at all
// beyond it. Instruments are rectangles, not circles: they repel along the axis of
// least penetration. Every instrument stays inside the screen. The springs' stiffness
// grows from iteration to iteration ("simulates annealing to avoid oscillations
// between two stable solutions"): weak springs first let crowded instruments spread,
// stiff springs then pull each as close to its anchor as its neighbours allow.
//
// Integration is position-based, so it needs no time step: each iteration the springs
// move every instrument stiffness * extension towards its target, then one
// Gauss-Seidel pass pushes every pair closer than the minimum distance apart by the
// depth of their penetration (half each, or all of it by the one a border does not
// pin). Where springs and neighbours balance with a little overlap left, the shown
// positions push that apart (see centres()).
//
// Between frames the solver keeps its positions (warm start): instruments glide after
// their anchors as the model rotates instead of being laid out anew. Changing an
// instrument's size or moving its target far re-anneals from the weak springs.
//
// Work budget: solve() runs at most the iterations it is given and can be called
// again to continue, so a caller with a time budget measures time itself between calls.
// Deterministic: the same inputs give bit-identical positions, with either neighbour
// search (the grid returns pairs in the all-pairs order).
// Thread contract: one solver per board, used by one thread (the GUI thread).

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
    glm::vec2 screen{0.0f};       // board size, px
    float margin = 4.0f;          // keep instruments this far inside the border
    float min_distance = 6.0f;    // repulsion acts while two edges are closer than this
    // Stiffness: the fraction of its spring's extension a free instrument closes in one
    // iteration. Annealed from start to max by anneal_rate per iteration.
    float stiffness_start = 0.02f;
    float stiffness_max = 0.3f;
    float anneal_rate = 1.08f;
    float tolerance = 0.05f;      // px: stable once no instrument moves farther per iteration
    float reheat_distance = 0.0f; // a target jump beyond this re-anneals; 0: the largest instrument size
    // Against limit cycles (two neighbours trading places forever): an instrument whose
    // move reverses direction has its moves scaled down by `damping`; and once the
    // springs are annealed, after cooling_delay more iterations every move is scaled by
    // a temperature that falls by cooling_rate per iteration, so solve() always ends.
    float damping = 0.5f;
    int cooling_delay = 24;
    float cooling_rate = 0.85f;
    int separation_passes = 128;  // for pushing apart what overlaps at the springs' balance
    bool brute_force = false;     // O(n^2) all-pairs neighbour search: the reference for tests and benches
};

struct SolveStatus {
    int iterations = 0;         // spring iterations in the last solve() call
    int separation_passes = 0;  // passes that pushed overlaps apart for display
    bool stable = false;        // annealed, nothing moves beyond tolerance, nothing shown overlaps
    std::size_t overlaps = 0;   // pairs of shown rectangles that overlap (without the minimum distance)
    bool fits = true;           // total area fits the usable screen and each instrument fits on its own
    float max_move = 0.0f;      // largest move in the last iteration, px
    float stiffness = 0.0f;     // current spring stiffness
};

class SpringSolver {
public:
    explicit SpringSolver(const SpringConfig& config = {});

    // A new screen size or tuning; keeps positions (clamped at the next iteration).
    void set_config(const SpringConfig& config);
    const SpringConfig& config() const { return config_; }

    // This frame's instruments; index i is the same instrument as last frame's index i.
    // New indices start at their targets; if the count changes, everything re-anneals.
    void update(std::span<const SpringInstrument> instruments);
    // The next update() lays out from scratch (everything starts at its target).
    void reset();

    // Iterates the spring model until stable or `max_iterations` are spent, then
    // derives the shown positions (see centres()).
    SolveStatus solve(int max_iterations);
    const SolveStatus& status() const { return status_; }

    std::size_t size() const { return shown_.size(); }
    // Where to draw each instrument: the spring model's positions with any overlap
    // left at its balance pushed apart (springs released; at most
    // SpringConfig::separation_passes passes, each touching only what moved). The
    // spring model keeps its own positions for the next frame, so a frame never starts
    // from a pushed-apart state that the springs would first pull back together.
    std::span<const glm::vec2> centres() const { return shown_; }
    Rect rect(std::size_t i) const { return Rect::centred(shown_[i], sizes_[i]); }
    // The spring model's own positions (what the next frame starts from).
    std::span<const glm::vec2> model_centres() const { return centres_; }

    // Overlapping pairs among the shown rectangles (a full pass; for checks).
    std::size_t count_overlaps();

private:
    float iterate(float stiffness);
    void damp_moves();
    // One Gauss-Seidel pass pushing apart every pair closer than the minimum distance.
    void repel_all(std::vector<glm::vec2>& at);
    void separate();
    // Pushes i and j (i < j) apart if closer than `gap`; with only_overlaps, only if
    // they overlap as drawn. Returns whether it pushed.
    bool push_apart(std::vector<glm::vec2>& at, std::size_t i, std::size_t j, float gap, bool only_overlaps) const;
    void build_grid(const std::vector<glm::vec2>& at, float gap);
    glm::vec2 clamp_centre(glm::vec2 centre, glm::vec2 size) const;

    SpringConfig config_;
    std::vector<glm::vec2> centres_;  // the spring model
    std::vector<glm::vec2> shown_;    // displayed: centres_ separated
    std::vector<glm::vec2> sizes_, targets_, previous_, last_move_;
    std::vector<float> gain_;         // per instrument, from damping
    glm::vec2 largest_{0.0f};
    float stiffness_ = 0.0f;
    float temperature_ = 1.0f;
    int annealed_iterations_ = 0;
    bool from_scratch_ = true;
    SolveStatus status_;
    detail::NeighbourGrid grid_;
    std::vector<std::uint32_t> candidates_, active_, next_active_;
    std::vector<std::uint8_t> moved_;
};

// Total area of the instruments against the usable screen (inside the margin).
bool instruments_fit(std::span<const SpringInstrument> instruments, const SpringConfig& config);

}  // namespace fovea::layouts
