// Edit mode's changes to the board's set of groups (issue #20 item 5): a group's keys
// replaced, groups added and removed by name, an anchor moved, while the session runs on.
#include <algorithm>

#include "runtime/app/board/board_view.h"
#include "runtime/project.h"

namespace fovea::runtime::app::board {

doi::ScreenDoi BoardView::screen_doi_for(const runtime::SessionView& session,
                                         const BoardContent& content) {
    std::vector<runtime::doi::GroupInfo> groups;
    std::vector<std::size_t> stage_groups;
    for (const auto& g : content.groups) {
        groups.push_back({g.name, g.signals});
        stage_groups.push_back(g.project_group);
    }
    return doi::ScreenDoi(session.project().doi, std::move(groups), std::move(stage_groups));
}

void BoardView::replace_group(GroupContent group) {
    for (std::size_t g = 0; g < content_.groups.size(); ++g) {
        if (content_.groups[g].name != group.name) continue;
        group.project_group = content_.groups[g].project_group;
        content_.groups[g] = std::move(group);
        const GroupContent& shown = content_.groups[g];
        groups_[g].name = shown.name;
        groups_[g].level_sizes = shown.level_sizes;
        groups_[g].anchor = shown.anchor;
        // The old tree's levels are gone: no transition from one of them.
        shown_level_[g] = -1;
        transitions_[g] = {};
        advance(inputs_.now_ns());
        update();
        return;
    }
}

void BoardView::add_group(GroupContent group, std::size_t at) {
    for (const auto& g : content_.groups)
        if (g.name == group.name) return;
    at = std::min(at, content_.groups.size());
    const auto offset = static_cast<std::ptrdiff_t>(at);
    content_.groups.insert(content_.groups.begin() + offset, std::move(group));
    shown_level_.insert(shown_level_.begin() + offset, -1);
    transitions_.insert(transitions_.begin() + offset, LevelTransition{});
    transition_start_ms_.insert(transition_start_ms_.begin() + offset, 0);
    layout_.insert_group(at);  // the others stay where they are (warm start)
    if (selected_ && *selected_ >= at) ++*selected_;
    groups_changed();
}

void BoardView::remove_group(const std::string& name) {
    for (std::size_t g = 0; g < content_.groups.size(); ++g) {
        if (content_.groups[g].name != name) continue;
        const auto offset = static_cast<std::ptrdiff_t>(g);
        content_.groups.erase(content_.groups.begin() + offset);
        shown_level_.erase(shown_level_.begin() + offset);
        transitions_.erase(transitions_.begin() + offset);
        transition_start_ms_.erase(transition_start_ms_.begin() + offset);
        layout_.erase_group(g);
        if (selected_ && *selected_ == g) selected_.reset();
        if (selected_ && *selected_ > g) --*selected_;
        groups_changed();
        return;
    }
}

void BoardView::follow_stage_groups(const std::vector<models::display::GroupConfig>& groups) {
    for (auto& shown : content_.groups)
        for (std::size_t i = 0; i < groups.size(); ++i)
            if (groups[i].name == shown.name) shown.project_group = i;
    content_.project_groups = groups.size();
    screen_doi_ = screen_doi_for(*session_, content_);
}

void BoardView::groups_changed() {
    // The layout's groups view names and sizes inside content_.groups, which moved.
    groups_.clear();
    for (const auto& g : content_.groups)
        groups_.push_back({g.name, 0.0f, g.level_sizes, g.anchor});
    screen_doi_ = screen_doi_for(*session_, content_);
    pinned_groups_.assign(content_.groups.size(), 0);
    set_pinned_signals(std::set<models::SignalId>(pinned_signals_.begin(), pinned_signals_.end()));
    advance(inputs_.now_ns());
    update();
}

void BoardView::move_anchor(const std::string& name, glm::vec3 position) {
    for (std::size_t g = 0; g < content_.groups.size(); ++g)
        if (content_.groups[g].anchor_name == name) {
            content_.groups[g].anchor = position;
            groups_[g].anchor = position;
        }
    update();
}

}  // namespace fovea::runtime::app::board
