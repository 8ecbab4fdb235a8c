#include "layouts/board_layout.h"

#include <algorithm>

namespace fovea::layouts {

namespace {

glm::vec2 size_at(const BoardGroup& g, int level) {
    if (g.level_sizes.empty()) return glm::vec2(0.0f);
    const auto l =
        static_cast<std::size_t>(std::clamp(level, 0, static_cast<int>(g.level_sizes.size()) - 1));
    return glm::max(g.level_sizes[l], glm::vec2(0.0f));
}

}  // namespace

BoardLayout::BoardLayout(const BoardConfig& config) : config_(config), solver_(config.spring) {}

void BoardLayout::reset() {
    solver_.reset();
    previous_levels_.clear();
    budget_scale_ = 1.0f;
    frames_without_overlap_ = 0;
}

void BoardLayout::insert_group(std::size_t at) {
    if (at > previous_levels_.size()) return;
    previous_levels_.insert(previous_levels_.begin() + static_cast<std::ptrdiff_t>(at), -1);
    solver_.insert(at);
}

void BoardLayout::erase_group(std::size_t at) {
    if (at >= previous_levels_.size()) return;
    previous_levels_.erase(previous_levels_.begin() + static_cast<std::ptrdiff_t>(at));
    solver_.erase(at);
}

void BoardLayout::choose_levels(std::span<const BoardGroup> groups, glm::vec2 screen) {
    const float gap = config_.spring.min_distance;
    areas_.clear();
    for (const BoardGroup& g : groups)
        for (const glm::vec2& s : g.level_sizes) {
            const glm::vec2 size = glm::max(s, glm::vec2(0.0f));
            areas_.push_back((size.x + gap) * (size.y + gap));
        }
    lod_groups_.resize(groups.size());
    std::size_t offset = 0;
    for (std::size_t g = 0; g < groups.size(); ++g) {
        const std::size_t levels = groups[g].level_sizes.size();
        // An alarm keeps the level its own DOI calls for (7.3.3's implicit interest),
        // however the lens, focus region or pins share out the rest.
        const int floor = groups[g].alarm_doi > 0.0f
                              ? doi_level_cap(groups[g].alarm_doi, static_cast<int>(levels),
                                              previous_levels_[g], config_.lod.cap_hysteresis)
                              : 0;
        lod_groups_[g] = {groups[g].doi, std::span<const float>(areas_).subspan(offset, levels),
                          previous_levels_[g], floor};
        offset += levels;
    }
    LodConfig lod = config_.lod;
    lod.available_area = screen.x * screen.y;
    lod.fill = config_.lod.fill * budget_scale_;
    lod_.assign(lod_groups_, lod, frame_.lod);
}

glm::vec2 BoardLayout::parked_target(std::size_t nth, std::size_t count, glm::vec2 size,
                                     glm::vec2 screen) const {
    // Unanchored groups queue up along the right edge, in their order.
    const float x = screen.x - config_.spring.margin - size.x * 0.5f;
    const float y = screen.y * (static_cast<float>(nth) + 0.5f) /
                    static_cast<float>(std::max<std::size_t>(count, 1));
    return {x, y};
}

void BoardLayout::place(std::span<const BoardGroup> groups) {
    std::size_t parked = 0;
    for (const BoardGroup& g : groups) parked += g.anchor ? 0 : 1;
    springs_.resize(groups.size());
    std::size_t nth = 0, anchored = 0;
    for (std::size_t g = 0; g < groups.size(); ++g) {
        const glm::vec2 size = size_at(groups[g], frame_.lod.levels[g]);
        const glm::vec2 target = groups[g].anchor ? projected_[anchored++].pixel
                                                  : parked_target(nth++, parked, size, screen_);
        springs_[g] = {size, target};
    }
    solver_.update(springs_);
    frame_.solve = solver_.solve(config_.iterations);
}

const BoardFrame& BoardLayout::update(std::span<const BoardGroup> groups,
                                      const models::scene::OrbitCamera& camera, glm::vec2 screen) {
    if (screen != screen_ || groups.size() != previous_levels_.size()) {
        reset();
        previous_levels_.assign(groups.size(), -1);
        screen_ = screen;
    }
    SpringConfig spring = config_.spring;
    spring.screen = screen;
    solver_.set_config(spring);

    anchors_.clear();
    for (const BoardGroup& g : groups)
        if (g.anchor) anchors_.push_back(*g.anchor);
    project_anchors(camera, anchors_, screen, projected_);

    frame_.size = screen;
    frame_.fallbacks = 0;
    choose_levels(groups, screen);
    place(groups);
    // Fall back to lower levels while what is shown overlaps and shrinking still helps.
    while (frame_.solve.overlaps > 0 && frame_.fallbacks < config_.max_fallbacks) {
        const std::vector<int> before = frame_.lod.levels;
        budget_scale_ *= config_.fallback_factor;
        ++frame_.fallbacks;
        choose_levels(groups, screen);
        if (frame_.lod.levels == before) break;  // already as coarse as the budget makes them
        place(groups);
    }
    if (frame_.fallbacks == 0 && frame_.solve.overlaps == 0 && budget_scale_ < 1.0f) {
        if (++frames_without_overlap_ >= config_.recover_frames) {
            budget_scale_ = std::min(1.0f, budget_scale_ / config_.fallback_factor);
            frames_without_overlap_ = 0;
        }
    } else {
        frames_without_overlap_ = 0;
    }
    frame_.budget_scale = budget_scale_;
    frame_.fits = frame_.solve.overlaps == 0 && frame_.solve.fits;
    previous_levels_ = frame_.lod.levels;

    frame_.instruments.resize(groups.size());
    std::size_t anchored = 0;
    for (std::size_t g = 0; g < groups.size(); ++g) {
        PlacedInstrument& p = frame_.instruments[g];
        p.level = frame_.lod.levels[g];
        p.doi = groups[g].doi;
        p.rect = solver_.rect(g);
        p.anchored = groups[g].anchor.has_value();
        p.anchor = p.anchored ? projected_[anchored++] : models::scene::ScreenPoint{};
        p.leader = p.anchored ? leader_line(p.rect, p.anchor) : LeaderLine{};
    }
    return frame_;
}

}  // namespace fovea::layouts
