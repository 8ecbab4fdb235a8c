#pragma once
// The DOI the board shows per group: the DOI stage's (alarms, pins, lens and focus
// region, combined by DoiEngine and smoothed on data time) raised at once by the
// operator's own focus at this display tick (pins and the lens around the pointer,
// focus_interest.h). The stage steps only when data time moves, so without this a
// paused replay would not answer the pointer; the stage's value catches up as soon as
// data time moves again. Both halves use the same definitions, so the screen never
// shows an interest the engine would not give.
// Pure: time and inputs passed in. Thread contract: one thread (the GUI's).

#include <cstddef>
#include <span>
#include <vector>

#include "runtime/doi/doi_settings.h"
#include "runtime/doi/focus_interest.h"
#include "runtime/doi/snapshot.h"

namespace fovea::runtime::doi {

class ScreenDoi {
  public:
    // `groups` are the stage's own, in its order.
    ScreenDoi(const DoiSettings& settings, std::vector<GroupInfo> groups);
    // A board of some of the stage's groups (a view): `stage_groups[g]` is the stage's
    // index of group g, by which the stage's snapshot and the FocusInput's rectangles
    // are read.
    ScreenDoi(const DoiSettings& settings, std::vector<GroupInfo> groups,
              std::vector<std::size_t> stage_groups);

    // `stage` may be null (nothing published yet: only the operator's focus counts).
    void update(const DoiSnapshot* stage, const FocusInput& focus);

    std::span<const float> groups() const { return doi_; }
    float group(std::size_t g) const { return g < doi_.size() ? doi_[g] : 0.0f; }
    // The alarm part of the stage's DOI for group g (the board's level floor).
    float alarm(std::size_t g) const { return g < alarm_.size() ? alarm_[g] : 0.0f; }

  private:
    DoiSettings settings_;
    std::vector<GroupInfo> groups_;
    std::vector<std::size_t> stage_groups_;
    std::vector<float> doi_, alarm_;
};

}  // namespace fovea::runtime::doi
