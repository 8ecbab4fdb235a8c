#include "runtime/app/board/follow_groups.h"

#include <algorithm>

#include "runtime/view_boards.h"

namespace fovea::runtime::app::board {

void follow_groups(BoardView& board, const runtime::Project& project,
                   const models::SignalRegistry& registry, std::span<const std::string> touched) {
    // Groups after an added or removed one moved in the project's list, which the
    // session's DOI stage follows: first, so the board's groups read their own DOI.
    board.follow_stage_groups(project.groups);
    for (const auto& name : touched) board.remove_group(name);
    for (const auto& view : runtime::view_boards(project)) {
        if (view.name != board.content().view) continue;
        // In the view's order, so each one's place is its place in the list: the groups
        // before it are on the board already.
        for (std::size_t at = 0; at < view.groups.size(); ++at) {
            const std::size_t index = view.groups[at];
            if (std::find(touched.begin(), touched.end(), project.groups[index].name) ==
                touched.end())
                continue;
            models::Diagnostics unknown;  // the signals were checked by reread_project()
            board.add_group(group_content(project, index, registry, unknown), at);
        }
    }
}

}  // namespace fovea::runtime::app::board
