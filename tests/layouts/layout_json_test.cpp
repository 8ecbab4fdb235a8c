#include "layouts/layout_json.h"

#include <gtest/gtest.h>

#include <limits>

namespace fovea::layouts {
namespace {

TEST(LayoutJson, WritesTheAgreedShapeExactly) {
    const std::vector<LayoutEntry> entries{
        {"coolant", 2, 0.75f, Rect{10.5f, 20, 120, 80}, true, {64.25f, 90}},
        {"parked", 0, 0.0f, Rect{1800, 5, 40, 20}, false, {}},
    };
    EXPECT_EQ(layout_json({1920, 1080}, entries),
              "{\"size\": [1920, 1080], \"instruments\": [\n"
              "  {\"group\": \"coolant\", \"level\": 2, \"doi\": 0.75, \"rect\": [10.5, 20, 120, "
              "80], \"anchor\": [64.25, 90]},\n"
              "  {\"group\": \"parked\", \"level\": 0, \"doi\": 0, \"rect\": [1800, 5, 40, 20], "
              "\"anchor\": null}\n"
              "]}\n");
}

TEST(LayoutJson, EmptyLayout) {
    EXPECT_EQ(layout_json({640, 480}, {}), "{\"size\": [640, 480], \"instruments\": []}\n");
}

TEST(LayoutJson, EscapesNamesAndNullsNonFiniteNumbers) {
    const float nan = std::numeric_limits<float>::quiet_NaN();
    const std::vector<LayoutEntry> entries{
        {"a\"b\\c\n\x01", 1, nan, Rect{0.1f, 0, 1, 1}, true, {nan, 1}}};
    EXPECT_EQ(layout_json({1, 1}, entries),
              "{\"size\": [1, 1], \"instruments\": [\n"
              "  {\"group\": \"a\\\"b\\\\c\\n\\u0001\", \"level\": 1, \"doi\": null, \"rect\": "
              "[0.1, 0, 1, 1], \"anchor\": [null, 1]}\n"
              "]}\n");
}

TEST(LayoutJson, FromABoardFrameUsesTheGroupNamesInOrder) {
    BoardFrame frame;
    frame.size = {800, 600};
    frame.instruments.resize(2);
    frame.instruments[0].rect = {1, 2, 3, 4};
    frame.instruments[0].level = 1;
    frame.instruments[0].doi = 0.5f;
    frame.instruments[0].anchored = true;
    frame.instruments[0].anchor.pixel = {7, 8};
    std::vector<glm::vec2> sizes{{10, 10}};
    const std::vector<BoardGroup> groups{{"first", 0.5f, sizes, glm::vec3(0)},
                                         {"second", 0.0f, sizes, std::nullopt}};
    const std::string json = layout_json(frame, groups);
    EXPECT_NE(json.find("{\"group\": \"first\", \"level\": 1, \"doi\": 0.5, \"rect\": [1, 2, 3, "
                        "4], \"anchor\": [7, 8]}"),
              std::string::npos)
        << json;
    EXPECT_NE(json.find("{\"group\": \"second\", \"level\": 0"), std::string::npos) << json;
    EXPECT_NE(json.find("\"anchor\": null}"), std::string::npos) << json;
}

}  // namespace
}  // namespace fovea::layouts
