// The board's per-frame input copies a history window only for the levels that draw one
// (bars, gauges, their multi-instruments and traces): a group shown as a LED or numeric
// gets its values without a copy of its signals' last 10 s, and gets it back, whole,
// when a level that draws it is shown (BoardView reads again after the layout).

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "runtime/app/board/board_inputs.h"
#include "tests/board/board_fixture.h"

namespace fovea::runtime::app::board {
namespace {

using namespace board_fixture;

TEST(BoardInputs, HistoryIsCopiedOnlyForLevelsThatDrawIt) {
    auto session = demo_at(30 * kS);
    const std::int64_t t = session->engine().data_time();
    application();
    auto content = build_board_content(session->project(), session->registry());
    ASSERT_TRUE(content) << content.error().str();
    const std::size_t tyres = [&] {
        for (std::size_t g = 0; g < content->groups.size(); ++g)
            if (content->groups[g].name == "tyres") return g;
        return content->groups.size();
    }();
    ASSERT_LT(tyres, content->groups.size());
    const GroupContent& group = content->groups[tyres];  // led, numeric, multibar, bars
    EXPECT_EQ(history_drawn(group, 0, -1), 0) << "a LED draws no history";
    EXPECT_EQ(history_drawn(group, 1, -1), 0) << "nor a numeric";
    EXPECT_EQ(history_drawn(group, 3, -1), 10 * kS) << "bars do";
    EXPECT_EQ(history_drawn(group, 1, 3), 10 * kS) << "a transition from bars still draws them";
    EXPECT_EQ(history_drawn(group, -1, -1), group.history_ns);

    BoardInputs inputs(*content);
    std::vector<std::int64_t> windows(content->groups.size(), 0);
    inputs.gather(session->model(), nullptr, {}, t, windows);
    for (const auto& source : inputs.frame(tyres).sources) {
        EXPECT_TRUE(source.history.empty());
        EXPECT_FALSE(std::isnan(source.value)) << "values are read all the same";
    }
    inputs.widen_history(session->model(), tyres, history_drawn(group, 3, -1));
    std::vector<std::size_t> read;
    for (const auto& source : inputs.frame(tyres).sources) {
        EXPECT_FALSE(source.history.empty());
        if (!source.history.empty()) {
            EXPECT_GE(source.history.front().t_ns, t - 10 * kS);
            EXPECT_LE(source.history.back().t_ns, t);
        }
        read.push_back(source.history.size());
    }
    // The same as a gather that reads every level's window from the start.
    inputs.gather(session->model(), nullptr, {}, t);
    for (std::size_t i = 0; i < read.size(); ++i)
        EXPECT_EQ(inputs.frame(tyres).sources[i].history.size(), read[i]);
}

}  // namespace
}  // namespace fovea::runtime::app::board
