#include "instruments/sdof/depth_of_field.h"

#include <algorithm>
#include <cmath>

namespace fovea::instruments::sdof {

namespace {
// Slow in, slow out: the eye follows a change that starts and ends gently.
float smoothstep(float x) {
    return x * x * (3.0f - 2.0f * x);
}
// A change of target smaller than this is taken over at once instead of starting a
// new transition: too small to see as a jump, and a DOI that drifts (the DOI engine
// smooths in time) would otherwise restart the slow start of the easing every frame
// and lag far behind. Half the calibrated least visible difference, else 1/4 pixel.
float invisible_jump(const Calibration& c) {
    return c.min_blur_difference > 0.0f ? 0.5f * c.min_blur_difference : 0.25f;
}
}  // namespace

DepthOfField::DepthOfField(const DepthOfFieldConfig& config) : config_(config) {}

void DepthOfField::set_config(const DepthOfFieldConfig& config) {
    config_ = config;
}

void DepthOfField::note_activity(std::int64_t now_ns) {
    last_activity_ns_ = std::max(last_activity_ns_, now_ns);
}

float DepthOfField::position(const Motion& m, std::int64_t now_ns) const {
    if (config_.transition_ns <= 0 || now_ns < m.start_ns) return m.to;
    const double progress =
        static_cast<double>(now_ns - m.start_ns) / static_cast<double>(config_.transition_ns);
    if (progress >= 1.0) return m.to;
    return m.from + (m.to - m.from) * smoothstep(static_cast<float>(progress));
}

std::span<const float> DepthOfField::update(std::span<const float> relevance, std::int64_t now_ns) {
    if (!started_) {
        started_ = true;
        last_activity_ns_ = now_ns;
    }
    const std::size_t n = relevance.size();
    const std::size_t old = motions_.size();

    // A change of which items are relevant is news: it ends auto-focus like activity.
    relevant_.resize(n, 0);
    bool focus_changed = false;
    for (std::size_t i = 0; i < n; ++i) {
        const char now_relevant =
            !(relevance[i] < config_.blur.threshold);  // NaN counts as relevant
        if (i < old && now_relevant != relevant_[i]) focus_changed = true;
        relevant_[i] = now_relevant;
    }
    if (focus_changed) note_activity(now_ns);
    auto_focused_ = config_.auto_focus && now_ns - last_activity_ns_ >= config_.auto_focus_after_ns;

    const Adapted adapted = adapt(config_.blur, config_.calibration, relevance);
    differences_visible_ = adapted.differences_visible;
    targets_.resize(n);
    for (std::size_t i = 0; i < n; ++i)
        targets_[i] = auto_focused_ ? 0.0f : adapted.blur(relevance[i]);

    motions_.resize(n);
    current_.resize(n);
    const float jump = invisible_jump(config_.calibration);
    animating_ = false;
    for (std::size_t i = 0; i < n; ++i) {
        Motion& m = motions_[i];
        if (i >= old) {
            m = {targets_[i], targets_[i], now_ns};
        } else if (std::abs(targets_[i] - m.to) > jump) {
            m = {position(m, now_ns), targets_[i], now_ns};
        } else {
            // Shift the whole motion: a running transition goes on, offset by the change.
            const float change = targets_[i] - m.to;
            m.from += change;
            m.to = targets_[i];
        }
        current_[i] = position(m, now_ns);
        if (current_[i] != m.to) animating_ = true;
    }
    return current_;
}

}  // namespace fovea::instruments::sdof
