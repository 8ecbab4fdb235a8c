#include "runtime/doi/screen_doi.h"

#include <algorithm>
#include <numeric>

namespace fovea::runtime::doi {

namespace {
std::vector<std::size_t> identity(std::size_t n) {
    std::vector<std::size_t> indices(n);
    std::iota(indices.begin(), indices.end(), std::size_t{0});
    return indices;
}
}  // namespace

ScreenDoi::ScreenDoi(const DoiSettings& settings, std::vector<GroupInfo> groups)
    : ScreenDoi(settings, groups, identity(groups.size())) {}

ScreenDoi::ScreenDoi(const DoiSettings& settings, std::vector<GroupInfo> groups,
                     std::vector<std::size_t> stage_groups)
    : settings_(settings),
      groups_(std::move(groups)),
      stage_groups_(std::move(stage_groups)),
      doi_(groups_.size(), 0.0f),
      alarm_(groups_.size(), 0.0f) {}

void ScreenDoi::update(const DoiSnapshot* stage, const FocusInput& focus) {
    for (std::size_t g = 0; g < groups_.size(); ++g) {
        const std::size_t s = g < stage_groups_.size() ? stage_groups_[g] : g;
        float d = stage && s < stage->groups.size() ? stage->groups[s] : 0.0f;
        d = std::max(d, pinned_interest(groups_[g].signals, focus));
        d = std::max(d, lens_interest(focus, settings_, s));
        doi_[g] = std::clamp(d, 0.0f, 1.0f);
        alarm_[g] = stage && s < stage->group_alarms.size() ? stage->group_alarms[s] : 0.0f;
    }
}

}  // namespace fovea::runtime::doi
