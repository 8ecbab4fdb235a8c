#include "runtime/app/board/anchor_occlusion.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <set>
#include <string>

#include "models/scene/obj_loader.h"
#include "tests/board/board_fixture.h"

namespace fovea::runtime::app::board {
namespace {

using namespace board_fixture;
using models::scene::OrbitCamera;

// tests/data/scene/cube.obj, the cube [-1, 1]^3.
AnchorOcclusion cube_occlusion() {
    const auto cube = models::scene::load_obj(std::filesystem::path(FOVEA_SOURCE_DIR) /
                                              "tests/data/scene/cube.obj")
                          .value();
    return AnchorOcclusion(models::scene::TriangleBvh(cube.mesh.vertices, cube.triangles));
}

// Looking at the cube's +x face from 6 units away.
OrbitCamera facing_plus_x() {
    OrbitCamera camera;
    camera.target = glm::vec3(0.0f);
    camera.distance = 6.0f;
    camera.azimuth_deg = 0.0f;
    camera.elevation_deg = 0.0f;
    return camera;
}

const std::vector<std::optional<glm::vec3>> kAnchors{
    glm::vec3(3.0f, 0.0f, 0.0f),   // in front
    glm::vec3(-3.0f, 0.3f, 0.0f),  // behind
    glm::vec3(1.0f, 0.5f, 0.5f),   // on the facing surface
    glm::vec3(-1.0f, 0.5f, 0.5f),  // on the far surface
    std::nullopt,                  // a group without an anchor
};

TEST(AnchorOcclusion, AnchorsBehindTheModelAreHiddenThoseInFrontOrOnItsSurfaceAreNot) {
    AnchorOcclusion occlusion = cube_occlusion();
    EXPECT_EQ(occlusion.hidden(facing_plus_x(), kAnchors), (std::vector<char>{0, 1, 0, 1, 0}));
}

TEST(AnchorOcclusion, OrthographicLooksAlongTheViewDirection) {
    AnchorOcclusion occlusion = cube_occlusion();
    OrbitCamera camera = facing_plus_x();
    camera.target = glm::vec3(0.0f, 3.0f, 0.0f);  // the eye at (6, 3, 0), off the cube's axis
    camera.projection = models::scene::Projection::Orthographic;
    // Behind the cube: the ray parallel to the view direction (y = 0.5) runs through it;
    // the one from the eye crosses x = 1 at y = 1.75 and x = -1 at y = 1.25, beside it.
    const std::vector<std::optional<glm::vec3>> anchors{glm::vec3(-4.0f, 0.5f, 0.0f)};
    EXPECT_EQ(occlusion.hidden(camera, anchors), std::vector<char>{1});
    camera.projection = models::scene::Projection::Perspective;
    EXPECT_EQ(occlusion.hidden(camera, anchors), std::vector<char>{0});
}

TEST(AnchorOcclusion, RecomputedOnlyWhenTheCameraOrAnAnchorMoved) {
    AnchorOcclusion occlusion = cube_occlusion();
    OrbitCamera camera = facing_plus_x();
    auto anchors = kAnchors;
    occlusion.hidden(camera, anchors);
    occlusion.hidden(camera, anchors);
    EXPECT_EQ(occlusion.recomputations(), 1u) << "the same frame again";

    camera.orbit(180.0f, 0.0f);  // round to the -x side: front and back swap
    EXPECT_EQ(occlusion.hidden(camera, anchors), (std::vector<char>{1, 0, 1, 0, 0}));
    EXPECT_EQ(occlusion.recomputations(), 2u);

    anchors[0] = glm::vec3(-3.0f, 0.0f, 0.0f);  // an anchor dragged round the cube
    EXPECT_EQ(occlusion.hidden(camera, anchors)[0], 0);
    EXPECT_EQ(occlusion.recomputations(), 3u);

    camera.zoom(0.5f);  // the eye moves: perspective rays change
    occlusion.hidden(camera, anchors);
    EXPECT_EQ(occlusion.recomputations(), 4u);
    anchors.pop_back();  // a group deleted
    occlusion.hidden(camera, anchors);
    EXPECT_EQ(occlusion.recomputations(), 5u);
}

TEST(AnchorOcclusion, WithoutAModelNothingIsHidden) {
    AnchorOcclusion none;
    EXPECT_EQ(none.hidden(facing_plus_x(), kAnchors), (std::vector<char>(kAnchors.size(), 0)));
    EXPECT_EQ(none.recomputations(), 0u);
}

// The anchors of `content`'s groups that its model hides from `camera`, by name.
std::set<std::string> hidden_anchors(BoardContent& content, const OrbitCamera& camera) {
    std::vector<std::optional<glm::vec3>> anchors;
    for (const auto& g : content.groups) anchors.push_back(g.anchor);
    const std::vector<char> hidden = content.occlusion.hidden(camera, anchors);
    std::set<std::string> names;
    for (std::size_t g = 0; g < content.groups.size(); ++g)
        if (hidden[g]) names.insert(content.groups[g].anchor_name);
    return names;
}

// The demo car's faces are its bonnet, boot lid, roof, windscreen and rear window; seen
// from above, what lies under them is hidden, the wheel hubs beside the body are not.
TEST(AnchorOcclusion, TheDemoCarHidesTheEngineUnderItsBonnetSeenFromAbove) {
    application();
    auto session = demo_at(1 * kS);
    auto content = build_board_content(session->project(), session->registry()).value();
    EXPECT_GT(content.occlusion.model().triangle_count(), 0u);
    OrbitCamera above;
    above.target = glm::vec3(0.0f, 0.0f, 0.5f);
    above.distance = 8.0f;
    above.azimuth_deg = 35.0f;
    above.elevation_deg = 60.0f;
    const auto hidden = hidden_anchors(content, above);
    EXPECT_TRUE(hidden.contains("engine"));
    EXPECT_FALSE(hidden.contains("wheel_rl"));  // on the near side, beside the body
}

// The golden: the demo car turned so that it is seen from behind and above. What lies
// under the bonnet (engine, battery), the windscreen (dashboard) and the roof (gearbox,
// axle centre) is drawn hollow with dashed leaders (the wheel speeds' orange diamond at
// the axle centre, the oil pressure's and the electrical leaders), the wheel hubs are
// not, and every instrument is placed as for a visible anchor.
TEST(AnchorOcclusion, TheDemoTurnedAboveShowsHiddenAnchorsDashed) {
    runtime::Project turned = demo_project();
    turned.camera.azimuth_deg = 140.0f;  // from behind on the left
    turned.camera.elevation_deg = 50.0f;
    auto session = simulated_until(turned, 100 * kS);
    auto view = board_for(*session);
    const QImage image = view->render_still(kSize, 1.0, session->engine().data_time());
    auto content = build_board_content(session->project(), session->registry()).value();
    EXPECT_EQ(hidden_anchors(content, view->camera()),
              (std::set<std::string>{"axle_centre", "battery", "dashboard", "engine", "gearbox"}));
    expect_sane_layout(*view);
    expect_matches_golden(image, "board_occluded_100s");
}

}  // namespace
}  // namespace fovea::runtime::app::board
