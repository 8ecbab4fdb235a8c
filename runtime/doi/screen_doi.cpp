#include "runtime/doi/screen_doi.h"

#include <algorithm>

namespace fovea::runtime::doi {

ScreenDoi::ScreenDoi(const DoiSettings& settings, std::vector<GroupInfo> groups)
    : settings_(settings),
      groups_(std::move(groups)),
      doi_(groups_.size(), 0.0f),
      alarm_(groups_.size(), 0.0f) {}

void ScreenDoi::update(const DoiSnapshot* stage, const FocusInput& focus) {
    for (std::size_t g = 0; g < groups_.size(); ++g) {
        float d = stage && g < stage->groups.size() ? stage->groups[g] : 0.0f;
        if (shows_pinned(groups_[g].signals, focus.pinned)) d = 1.0f;
        d = std::max(d, lens_interest(focus, settings_, g));
        doi_[g] = std::clamp(d, 0.0f, 1.0f);
        alarm_[g] = stage && g < stage->group_alarms.size() ? stage->group_alarms[g] : 0.0f;
    }
}

}  // namespace fovea::runtime::doi
