#include "runtime/doi/focus_interest.h"

#include <algorithm>

namespace fovea::runtime::doi {

layouts::FocusArea magic_lens(glm::vec2 pointer, const DoiSettings& settings) {
    return {pointer, static_cast<float>(settings.lens_inner_px),
            static_cast<float>(settings.lens_radius_px)};
}

float lens_interest(const FocusInput& focus, const DoiSettings& settings, std::size_t group) {
    if (!focus.pointer_inside || group >= focus.groups.size() || !focus.groups[group].visible)
        return 0.0f;
    const auto& r = focus.groups[group];
    return layouts::interest(magic_lens({focus.pointer_x, focus.pointer_y}, settings),
                             layouts::Rect{r.x, r.y, r.width, r.height});
}

bool shows_pinned(std::span<const models::SignalId> group_signals,
                  std::span<const models::SignalId> pinned) {
    return std::any_of(group_signals.begin(), group_signals.end(), [&](models::SignalId s) {
        return std::find(pinned.begin(), pinned.end(), s) != pinned.end();
    });
}

float pin_weight(const FocusInput& focus, std::size_t index) {
    return index < focus.pin_weights.size() ? std::clamp(focus.pin_weights[index], 0.0f, 1.0f)
                                            : 1.0f;
}

float pinned_interest(std::span<const models::SignalId> group_signals, const FocusInput& focus) {
    float interest = 0.0f;
    for (std::size_t i = 0; i < focus.pinned.size(); ++i)
        if (std::find(group_signals.begin(), group_signals.end(), focus.pinned[i]) !=
            group_signals.end())
            interest = std::max(interest, pin_weight(focus, i));
    return interest;
}

}  // namespace fovea::runtime::doi
