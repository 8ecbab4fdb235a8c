// The board's groups change while its session runs on (edit mode, issue #20 item 5): a
// group added or removed by name rebuilds the board's per-group state (inputs, DOI, pins,
// levels, layout) and leaves what the other groups show as it was; a group the session
// was not opened with reads the session's signals and takes the operator's pins.

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "tests/board/board_fixture.h"

namespace fovea::runtime::app::board {
namespace {

using namespace board_fixture;

// What the board shows of each group after a still render: DOI, level and rectangle.
struct Shown {
    std::string name;
    float doi = 0.0f;
    int level = 0;
    layouts::Rect rect;
    std::size_t stage = 0;
};

std::vector<Shown> shown(BoardView& view, std::int64_t now_ns) {
    view.render_still(kSize, 1.0, now_ns);
    std::vector<Shown> out;
    for (std::size_t g = 0; g < view.content().groups.size(); ++g) {
        const auto& placed = view.frame().instruments.at(g);
        out.push_back({view.content().groups[g].name, view.group_doi(g), placed.level, placed.rect,
                       view.content().groups[g].project_group});
    }
    return out;
}

void expect_same(const std::vector<Shown>& before, const std::vector<Shown>& after) {
    ASSERT_EQ(before.size(), after.size());
    for (std::size_t g = 0; g < before.size(); ++g) {
        EXPECT_EQ(before[g].name, after[g].name);
        EXPECT_EQ(before[g].doi, after[g].doi) << before[g].name;
        EXPECT_EQ(before[g].level, after[g].level) << before[g].name;
        const layouts::Rect &a = before[g].rect, &b = after[g].rect;
        EXPECT_TRUE(a.x == b.x && a.y == b.y && a.w == b.w && a.h == b.h) << before[g].name;
        EXPECT_EQ(before[g].stage, after[g].stage) << before[g].name;
    }
}

// `project` with a copy of its group `from` named `name` (a group the session lacks).
GroupContent copied_group(runtime::Project project, const std::string& from,
                          const std::string& name, const models::SignalRegistry& registry) {
    for (const auto& g : project.groups)
        if (g.name == from) {
            auto copy = g;
            copy.name = name;
            project.groups.push_back(std::move(copy));
        }
    models::Diagnostics unknown;
    auto group = group_content(project, project.groups.size() - 1, registry, unknown);
    EXPECT_TRUE(unknown.empty()) << unknown.str();
    return group;
}

TEST(BoardGroups, AGroupAddedAndRemovedLeavesTheOthersDoiLevelsAndLayout) {
    auto session = demo_at(60 * kS);  // the tyres alarmed: DOI that differs by group
    const std::int64_t t = session->engine().data_time();
    auto view = board_for(*session);
    const auto before = shown(*view, t);
    const std::size_t groups = before.size();

    view->add_group(copied_group(session->project(), "oil", "oil_again", session->registry()),
                    groups);
    ASSERT_EQ(view->content().groups.size(), groups + 1);
    const auto added = shown(*view, t);
    for (std::size_t g = 0; g < groups; ++g)
        EXPECT_EQ(added[g].doi, before[g].doi) << before[g].name << ": its DOI is the stage's";
    const Shown& extra = added.back();
    EXPECT_EQ(extra.name, "oil_again");
    EXPECT_GE(extra.stage, session->project().groups.size())
        << "no stage group of the session's is read for a group it does not have";
    EXPECT_GT(extra.rect.w, 0.0f);
    expect_sane_layout(*view);

    view->remove_group("oil_again");
    expect_same(before, shown(*view, t));
}

TEST(BoardGroups, AGroupRemovedAndAddedBackIsTheSessionsGroupAgain) {
    auto session = demo_at(60 * kS);
    const std::int64_t t = session->engine().data_time();
    auto view = board_for(*session);
    const auto before = shown(*view, t);
    const std::size_t tyres = group_index(*view, "tyres");
    ASSERT_GT(before[tyres].doi, 0.5f) << "the alarmed tyres";

    view->remove_group("tyres");
    const auto removed = shown(*view, t);
    ASSERT_EQ(removed.size(), before.size() - 1);
    for (const auto& g : removed) EXPECT_NE(g.name, "tyres");
    expect_sane_layout(*view);

    models::Diagnostics unknown;
    const auto& project = session->project();
    std::size_t index = 0;
    while (project.groups[index].name != "tyres") ++index;
    view->add_group(group_content(project, index, session->registry(), unknown), tyres);
    // Its alarm DOI is the stage's again, by name: the view looks as before the removal.
    expect_same(before, shown(*view, t));
}

TEST(BoardGroups, AGroupTheSessionLacksTakesThePinsOfItsSignals) {
    auto session = demo_at(30 * kS);
    const std::int64_t t = session->engine().data_time();
    auto view = board_for(*session);
    view->add_group(copied_group(session->project(), "oil", "oil_again", session->registry()), 0);
    const std::size_t extra = group_index(*view, "oil_again");
    ASSERT_EQ(extra, 0u);
    view->render_still(kSize, 1.0, t);
    const float unpinned = view->group_doi(extra);
    view->set_pinned_signals({*session->registry().find("oil_pressure")});
    view->render_still(kSize, 1.0, t);
    EXPECT_TRUE(view->group_pinned(extra));
    EXPECT_GT(view->group_doi(extra), unpinned);
    EXPECT_FLOAT_EQ(view->group_doi(extra), 1.0f);
}

TEST(BoardGroups, AGroupOfANameShownAlreadyOrUnknownChangesNothing) {
    auto session = demo_at(30 * kS);
    const std::int64_t t = session->engine().data_time();
    auto view = board_for(*session);
    const auto before = shown(*view, t);
    models::Diagnostics unknown;
    view->add_group(group_content(session->project(), 0, session->registry(), unknown), 3);
    view->remove_group("no_such_group");
    expect_same(before, shown(*view, t));
}

}  // namespace
}  // namespace fovea::runtime::app::board
