#pragma once
// How each object of a segmented volume is drawn (thesis chapter 2): a local rendering
// mode per object, whose per-ray result (the object's representative on that ray
// segment) is merged with the others by the global mode. Plain data, any thread.

#include <cstdint>
#include <optional>
#include <string_view>
#include <vector>

#include <glm/vec3.hpp>

namespace fovea::instruments::volume {

enum class LocalMode {
    Dvr,       // alpha compositing with the object's transfer function
    Mip,       // maximum intensity projection
    LocalMip,  // the first local maximum above a threshold (thesis Fig. 3.3)
    Surface,   // shaded isosurface (Phong)
    Xray,      // value integration along the ray
    Contour,   // non-photorealistic contours, formulas 3.1-3.2
};
std::string_view to_string(LocalMode m);
std::optional<LocalMode> parse_local_mode(std::string_view s);  // dvr mip lmip surface xray contour

// How contour intensities I(P, V) = g(|grad|) * (1 - |n . V|)^n are combined along a
// segment (thesis section 3.2, Fig. 3.2 a-d).
enum class ContourVariant { Mip, LocalMip, DepthCued, AlphaBlended };
std::string_view to_string(ContourVariant v);
std::optional<ContourVariant> parse_contour_variant(std::string_view s);  // mip lmip depth blend

// Merging the object representatives along a ray (section 2.3.2).
enum class GlobalMode { Dvr, MipOfMip };
std::optional<GlobalMode> parse_global_mode(std::string_view s);  // dvr mip

enum class GradientEstimator {
    CentralDifferences,  // 6 neighbours
    Regression,          // 26 neighbours, inverse-distance weighted plane fit (thesis section 3.3)
};

// Values below are fractions of the volume's value range (0 = minimum, 1 = maximum) or
// of the largest gradient magnitude, so one style works on any volume.
struct ObjectStyle {
    LocalMode mode = LocalMode::Dvr;
    bool visible = true;
    glm::vec3 colour{0.8f, 0.8f, 0.8f};  // linear 0..1
    float opacity = 1.0f;                // the object-wide (global) opacity, section 2.3.4

    // DVR transfer function: opacity per voxel-length ramps from 0 at window_low to
    // dvr_alpha at window_high. Also the intensity window of MIP, local MIP and x-ray.
    float window_low = 0.1f;
    float window_high = 0.6f;
    float dvr_alpha = 0.2f;
    bool shaded = true;  // Phong shading of DVR samples

    float iso = -1.0f;            // surface: isovalue; below 0: the object's label boundary
    float lmip_threshold = 0.5f;  // local MIP (of values or of contour intensities)
    float xray_density = 4.0f;    // x-ray: 1 - exp(-density * integral / diagonal)

    // Contours: g() rises from 0 at gradient_low to 1 at gradient_high (Fig. 3.1).
    ContourVariant contour = ContourVariant::Mip;
    float gradient_low = 0.05f;
    float gradient_high = 0.3f;
    int contour_exponent = 4;  // n of formula 3.1 (section 3.4.4: about 4 is sharp enough)
    float depth_cue = 0.7f;    // depth-cued variant: weight falls to 1 - depth_cue at the back
    int level_lines = 0;       // every n-th slice drawn as a level line (0: off), Fig. 3.2e
    int level_axis = 2;        // slices perpendicular to index axis 0, 1 or 2
    glm::vec3 level_colour{1.0f, 0.75f, 0.2f};

    // Phong material.
    float ambient = 0.25f, diffuse = 0.7f, specular = 0.35f;
    float shininess = 24.0f;
};

// What an object looks like now: style `a`, or on the way to `b` (focus+context
// transitions): the representative is (1 - mix) * a + mix * b. mix = 0 costs nothing.
struct ObjectLook {
    ObjectStyle a;
    ObjectStyle b;
    float mix = 0.0f;
};

// A clipping plane in volume coordinates (the box [0, 1]^3 over the whole grid):
// points with dot(normal, p) > offset are cut away from the listed objects (all objects
// when the list is empty). The cut part vanishes, or is drawn in `clipped_style`.
struct ClipPlane {
    glm::vec3 normal{1, 0, 0};
    float offset = 0.5f;
    std::vector<int> objects;  // object indices (RenderVolume), empty: every object
    std::optional<ObjectStyle> clipped_style;
};

}  // namespace fovea::instruments::volume
