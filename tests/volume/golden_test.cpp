// Golden images of every local mode, both global modes and clipping on the engine
// phantom (tests/data/volume/golden/*.png, each looked at when it was made).
// FOVEA_UPDATE_GOLDEN=1 rewrites them instead of comparing; compared by the policy of
// tests/support/golden_policy.h.
#include <cstdlib>
#include <filesystem>
#include <functional>

#include <gtest/gtest.h>

#include "instruments/volume/png.h"
#include "instruments/volume/renderer.h"
#include "models/volume/phantom.h"
#include "tests/support/files.h"
#include "tests/support/golden_policy.h"

namespace fs = std::filesystem;
using namespace fovea;
using namespace fovea::instruments::volume;

namespace {

fs::path golden_dir() {
    return fovea::testing::test_data() / "volume" / "golden";
}

const RenderVolume& phantom() {
    static const std::shared_ptr<const RenderVolume> rv = [] {
        const models::volume::Phantom ph = models::volume::make_engine_phantom(96);
        return *RenderVolume::build(ph.intensity, &ph.labels, ph.table, {.threads = 2});
    }();
    return *rv;
}

struct Case {
    const char* name;
    std::function<void(Scene&)> setup;
};

void all(Scene& s, LocalMode m) {
    for (std::size_t o = 1; o < s.looks.size(); ++o)
        s.looks[o].a = default_style(phantom(), static_cast<int>(o), m);
}

const Case kCases[] = {
    {"dvr", [](Scene& s) { all(s, LocalMode::Dvr); }},
    {"mip", [](Scene& s) { all(s, LocalMode::Mip); }},
    {"lmip", [](Scene& s) { all(s, LocalMode::LocalMip); }},
    {"surface", [](Scene& s) { all(s, LocalMode::Surface); }},
    {"xray", [](Scene& s) { all(s, LocalMode::Xray); }},
    {"contour_mip", [](Scene& s) { all(s, LocalMode::Contour); }},
    {"contour_lmip",
     [](Scene& s) {
         all(s, LocalMode::Contour);
         for (auto& l : s.looks) l.a.contour = ContourVariant::LocalMip, l.a.lmip_threshold = 0.3f;
     }},
    {"contour_depth",
     [](Scene& s) {
         all(s, LocalMode::Contour);
         for (auto& l : s.looks) l.a.contour = ContourVariant::DepthCued;
     }},
    {"contour_blend",
     [](Scene& s) {
         all(s, LocalMode::Contour);
         for (auto& l : s.looks) l.a.contour = ContourVariant::AlphaBlended;
     }},
    {"contour_level_lines",
     [](Scene& s) {
         all(s, LocalMode::Contour);
         for (auto& l : s.looks) l.a.level_lines = 12;
     }},
    {"global_mip_of_mip",
     [](Scene& s) {
         all(s, LocalMode::Mip);
         s.global = GlobalMode::MipOfMip;
     }},
    {"mixed_focus_context",
     [](Scene& s) {
         // Table 2.1: coolant in focus as an opaque surface, the rest as context.
         const RenderVolume& rv = phantom();
         s.looks[models::volume::kBlock].a =
             default_style(rv, models::volume::kBlock, LocalMode::Contour);
         s.looks[models::volume::kBlock].a.colour = glm::vec3(0.75f);
         s.looks[models::volume::kCylinderHead].a =
             default_style(rv, models::volume::kCylinderHead, LocalMode::Mip);
         s.looks[models::volume::kCylinderHead].a.colour = glm::vec3(0.6f);
         s.looks[models::volume::kCylinderHead].a.opacity = 0.35f;
         s.looks[models::volume::kExhaustManifold].a =
             default_style(rv, models::volume::kExhaustManifold, LocalMode::Dvr);
         s.looks[models::volume::kCoolantChannels].a =
             default_style(rv, models::volume::kCoolantChannels, LocalMode::Surface);
     }},
    {"clip_block",
     [](Scene& s) {
         all(s, LocalMode::Surface);
         s.clip_planes.push_back(
             {.normal = {0, -1, 0},
              .offset = -0.5f,
              .objects = {models::volume::kBlock, models::volume::kCylinderHead}});
     }},
    {"clip_block_as_contour",
     [](Scene& s) {
         all(s, LocalMode::Surface);
         ObjectStyle cut = default_style(phantom(), models::volume::kBlock, LocalMode::Contour);
         cut.colour = glm::vec3(0.8f);
         s.clip_planes.push_back(
             {.normal = {0, -1, 0},
              .offset = -0.5f,
              .objects = {models::volume::kBlock, models::volume::kCylinderHead},
              .clipped_style = cut});
     }},
};

class Golden : public ::testing::TestWithParam<Case> {};

}  // namespace

TEST_P(Golden, MatchesTheReferenceImage) {
    const Case& c = GetParam();
    Scene scene = default_scene(phantom(), LocalMode::Dvr);
    scene.camera.yaw_deg = -55.0f;
    scene.camera.pitch_deg = 20.0f;
    scene.camera.zoom = 1.5f;
    scene.background = glm::vec4(0.05f, 0.05f, 0.07f, 1.0f);
    c.setup(scene);
    Image img;
    render(phantom(), scene, 160, 160, img, {.threads = 2});
    const fs::path file = golden_dir() / (std::string(c.name) + ".png");
    if (fovea::testing::updating_goldens()) {
        fs::create_directories(golden_dir());
        const auto written = write_png(file, img.width, img.height, img.rgba);
        ASSERT_TRUE(written) << written.error().str();
        GTEST_SKIP() << "wrote " << file;
    }
    const auto golden = read_png(file);
    ASSERT_TRUE(golden) << golden.error().str();
    ASSERT_EQ(golden->width, img.width);
    ASSERT_EQ(golden->height, img.height);
    const std::vector<std::uint8_t>& ref = golden->rgba;
    // kVolumeTolerance (tests/support/golden_policy.h): few pixels may differ noticeably,
    // and the mean difference must stay small.
    const auto diff =
        fovea::testing::diff_rgba8(ref, img.rgba, fovea::testing::kVolumeTolerance.channel);
    EXPECT_TRUE(diff.within(fovea::testing::kVolumeTolerance)) << c.name << ": " << diff.str();
    // A picture that is all background is no test: the phantom must be visible.
    std::size_t lit = 0;
    for (std::size_t i = 0; i < ref.size(); i += 4) lit += ref[i] + ref[i + 1] + ref[i + 2] > 60;
    EXPECT_GT(lit, ref.size() / 4 / 20) << c.name << " shows too little";
}

INSTANTIATE_TEST_SUITE_P(EnginePhantom, Golden, ::testing::ValuesIn(kCases),
                         [](const auto& p) { return std::string(p.param.name); });
