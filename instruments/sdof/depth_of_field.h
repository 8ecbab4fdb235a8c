#pragma once
// The time-dependent part of SDOF (thesis section 6.5.2): each item's blur follows
// blur(r) of its relevance, adapted to the calibration and to the relevance levels
// present (section 6.5.1); changes are animated by interpolating b, not r, because the
// blur function has a step at t and interpolating r would make items jump (changes too
// small to see as a jump, as from a DOI that drifts, are taken over at once); and, if
// switched on, auto-focus turns every item sharp after the operator has been idle for
// a while, until the next activity or the next change of which items are relevant.
//
// Time is passed in: `now_ns` is display time (a monotonic clock of the GUI), not data
// time, so animations run at the same pace in live and replayed sessions. A clock
// that goes backwards ends running animations at their targets.
// Thread contract: one thread (the GUI thread) owns an instance.

#include <cstdint>
#include <span>
#include <vector>

#include "instruments/sdof/blur_function.h"

namespace fovea::instruments::sdof {

struct DepthOfFieldConfig {
    BlurFunction blur;
    Calibration calibration;
    std::int64_t transition_ns = 400'000'000;  // how long a change of blur takes; 0: at once
    bool auto_focus = true;
    std::int64_t auto_focus_after_ns = 10'000'000'000;  // idle time before all turns sharp
};

class DepthOfField {
  public:
    explicit DepthOfField(const DepthOfFieldConfig& config = {});

    // Takes effect at the next update(), animated like any other change.
    void set_config(const DepthOfFieldConfig& config);
    const DepthOfFieldConfig& config() const { return config_; }

    // The operator moved the pointer, typed or clicked: restarts the idle time.
    void note_activity(std::int64_t now_ns);

    // Relevance of every item (index = item; the count may change between calls, new
    // items start at their target). Returns each item's b at `now_ns`, valid until
    // the next call.
    std::span<const float> update(std::span<const float> relevance, std::int64_t now_ns);

    std::span<const float> blur() const { return current_; }
    // True while some item is still moving towards its target: keep redrawing.
    bool animating() const { return animating_; }
    // True while auto-focus holds every item sharp.
    bool auto_focused() const { return auto_focused_; }
    // Whether the calibrated minimal blur difference separates every relevance level
    // of the last update (see adapt()).
    bool differences_visible() const { return differences_visible_; }

  private:
    struct Motion {
        float from = 0.0f;
        float to = 0.0f;
        std::int64_t start_ns = 0;
    };
    float position(const Motion& m, std::int64_t now_ns) const;

    DepthOfFieldConfig config_;
    std::vector<Motion> motions_;
    std::vector<float> current_;
    std::vector<char> relevant_;  // r >= t at the last update
    std::vector<float> targets_;
    bool started_ = false;
    std::int64_t last_activity_ns_ = 0;
    bool animating_ = false;
    bool auto_focused_ = false;
    bool differences_visible_ = true;
};

}  // namespace fovea::instruments::sdof
