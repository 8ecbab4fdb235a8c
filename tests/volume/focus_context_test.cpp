// Focus+context styles: DOI picks focus or context, transitions are smooth in (passed)
// time, a selection is highlighted for about a second.
#include "instruments/volume/focus_context.h"

#include <gtest/gtest.h>

#include <glm/geometric.hpp>
#include <map>

#include "instruments/volume/renderer.h"
#include "models/volume/phantom.h"

using namespace fovea;
using namespace fovea::instruments::volume;

namespace {

constexpr std::int64_t kMs = 1'000'000;

ObjectStyle style(LocalMode m, glm::vec3 colour, float opacity) {
    ObjectStyle s;
    s.mode = m;
    s.colour = colour;
    s.opacity = opacity;
    return s;
}

}  // namespace

TEST(FocusContext, DoiPicksFocusWithASmoothTransition) {
    FocusContext fc({ObjectStyle{}, ObjectStyle{}});
    fc.link(1, style(LocalMode::Surface, {1, 0, 0}, 1.0f),
            style(LocalMode::Contour, {0.5f, 0.5f, 0.5f}, 0.3f), {"coolant_temp"});
    fc.step(0);
    EXPECT_EQ(fc.looks()[1].mix, 0.0f);
    EXPECT_EQ(fc.looks()[1].a.mode, LocalMode::Contour) << "context first";
    fc.set_doi(1, 0.9f);
    fc.step(200 * kMs);  // half of the 400 ms transition
    EXPECT_FLOAT_EQ(fc.focus_weight(1), 0.5f);
    EXPECT_FLOAT_EQ(fc.looks()[1].mix, 0.5f);  // smoothstep(0.5)
    EXPECT_TRUE(fc.animating());
    fc.step(300 * kMs);
    EXPECT_GT(fc.looks()[1].mix, 0.5f);
    EXPECT_LT(fc.looks()[1].mix, 1.0f);
    fc.step(400 * kMs);
    EXPECT_FLOAT_EQ(fc.looks()[1].mix, 1.0f);
    EXPECT_EQ(fc.looks()[1].b.mode, LocalMode::Surface);
    EXPECT_FALSE(fc.animating());
    // Hysteresis: 0.45 keeps focus, 0.4 returns to context.
    fc.set_doi(1, 0.45f);
    fc.step(1000 * kMs);
    EXPECT_FLOAT_EQ(fc.focus_weight(1), 1.0f);
    fc.set_doi(1, 0.4f);
    fc.step(1100 * kMs);
    EXPECT_FLOAT_EQ(fc.focus_weight(1), 0.75f);
    EXPECT_EQ(fc.signals(1), std::vector<std::string>{"coolant_temp"});
    EXPECT_FALSE(fc.linked(0));
}

TEST(FocusContext, AnObjectLinkedToSeveralSignalsTakesTheHighestOfTheirDois) {
    FocusContext fc({ObjectStyle{}, ObjectStyle{}, ObjectStyle{}});
    fc.link(1, ObjectStyle{}, ObjectStyle{}, {"exhaust_temp", "coolant_temp"});
    fc.link(2, ObjectStyle{}, ObjectStyle{}, {"oil_temp"});
    const std::map<std::string, float, std::less<>> doi{{"exhaust_temp", 0.2f},
                                                        {"coolant_temp", 0.9f}};
    auto doi_of = [&](std::string_view name) -> std::optional<float> {
        const auto it = doi.find(name);
        if (it == doi.end()) return std::nullopt;
        return it->second;
    };
    fc.set_signal_doi(doi_of);
    EXPECT_FLOAT_EQ(fc.doi(1), 0.9f)
        << "the coolant's interest wins, though the exhaust comes first";
    EXPECT_FLOAT_EQ(fc.doi(2), 0.0f) << "no DOI for oil_temp: unchanged";
    fc.set_doi(2, 0.7f);
    fc.set_signal_doi(doi_of);
    EXPECT_FLOAT_EQ(fc.doi(2), 0.7f);
}

TEST(FocusContext, SelectionIsHighlightedForAboutASecond) {
    FocusContext fc({ObjectStyle{}, style(LocalMode::Mip, {0.2f, 0.2f, 0.2f}, 0.2f)});
    fc.step(0);
    fc.select(1, 100 * kMs);
    fc.step(100 * kMs);
    const ObjectLook at_select = fc.looks()[1];
    EXPECT_FLOAT_EQ(at_select.a.opacity, 1.0f);
    EXPECT_GT(at_select.a.colour.r, 0.6f) << "lighter";
    fc.step(600 * kMs);
    const ObjectLook halfway = fc.looks()[1];
    EXPECT_LT(halfway.a.opacity, 1.0f);
    EXPECT_GT(halfway.a.opacity, 0.2f);
    fc.step(1150 * kMs);
    EXPECT_FLOAT_EQ(fc.looks()[1].a.opacity, 0.2f) << "over after one second";
    EXPECT_FALSE(fc.animating());
}

TEST(FocusContext, RenderedTransitionBlendsTheTwoRepresentatives) {
    const models::volume::Phantom cube = models::volume::make_cube_phantom(24, 6, 17, 100.0f);
    const auto rv = *RenderVolume::build(cube.intensity, &cube.labels, cube.table, {});
    std::vector<ObjectStyle> base(rv->objects().size());
    base[0].visible = false;
    FocusContext fc(base);
    ObjectStyle focus = default_style(*rv, 1, LocalMode::Mip), context = focus;
    focus.colour = {1, 0, 0};
    context.colour = {0, 0, 1};
    fc.link(1, focus, context);
    Scene scene = default_scene(*rv, LocalMode::Mip);
    scene.background = glm::vec4(0.0f);
    auto centre = [&](std::int64_t now) {
        fc.step(now);
        scene.looks = fc.looks();
        Image img;
        render(*rv, scene, 24, 24, img);
        const std::uint8_t* p = &img.rgba[(12 * 24 + 12) * 4];
        return glm::vec3(p[0], p[1], p[2]);
    };
    EXPECT_EQ(centre(0), glm::vec3(0, 0, 255));
    fc.set_doi(1, 1.0f);
    const glm::vec3 mid = centre(200 * kMs);
    EXPECT_NEAR(mid.r, 127.5f, 1.0f);
    EXPECT_NEAR(mid.b, 127.5f, 1.0f);
    EXPECT_EQ(centre(400 * kMs), glm::vec3(255, 0, 0));
}
