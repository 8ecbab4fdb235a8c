#include "runtime/view_boards.h"

namespace fovea::runtime {

namespace {

bool any_planar_anchor(const Project& project, const std::vector<std::size_t>& groups) {
    for (std::size_t g : groups)
        for (const auto& a : project.anchors)
            if (a.name == project.groups[g].anchor && a.planar) return true;
    return false;
}

ViewBoard view_board(const Project& project, const models::scene::View& view) {
    ViewBoard board;
    board.name = view.name;
    for (const auto& name : view.groups)
        for (std::size_t g = 0; g < project.groups.size(); ++g)
            if (project.groups[g].name == name) board.groups.push_back(g);
    if (view.model || view.backdrop) {
        board.model = view.model;
        board.backdrop = view.backdrop;
        board.backdrop_where = view.backdrop_where;
    } else {
        board.model = project.model;
        board.backdrop = project.backdrop;
        board.backdrop_where = project.backdrop_where;
    }
    board.camera = view.camera.value_or(project.camera);
    board.planar = board.backdrop || (!board.model && any_planar_anchor(project, board.groups));
    return board;
}

}  // namespace

std::vector<ViewBoard> view_boards(const Project& project) {
    std::vector<ViewBoard> boards;
    for (const auto& view : project.views) boards.push_back(view_board(project, view));
    if (!boards.empty()) return boards;
    ViewBoard whole;
    whole.model = project.model;
    whole.backdrop = project.backdrop;
    whole.backdrop_where = project.backdrop_where;
    whole.camera = project.camera;
    whole.planar = planar_board(project);
    for (std::size_t g = 0; g < project.groups.size(); ++g) whole.groups.push_back(g);
    boards.push_back(std::move(whole));
    return boards;
}

std::optional<std::size_t> find_view(const Project& project, std::string_view name) {
    for (std::size_t v = 0; v < project.views.size(); ++v)
        if (project.views[v].name == name) return v;
    return std::nullopt;
}

}  // namespace fovea::runtime
