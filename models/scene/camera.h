#pragma once
// An orbit camera around a target point: the operator rotates the model and the
// anchored instruments follow (thesis 7.3.1). World axes as in the project file:
// z up; azimuth turns about z starting from +x, elevation lifts the eye above the
// x-y plane. Screen coordinates are pixels with the origin at the top-left corner and
// y pointing down, as the painter uses them.
// Thread contract: a value type; the GUI thread owns the one it edits, copies are free.

#include <optional>

#include <glm/mat4x4.hpp>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include "models/location.h"
#include "models/scene/mesh.h"

namespace fovea::models::scene {

enum class Projection { Perspective, Orthographic };

// A world point as the camera sees it.
struct ScreenPoint {
    glm::vec2 pixel{0.0f};   // top-left origin, y down
    float depth = 0.0f;      // distance along the view direction (world units); < 0 behind the eye
    bool in_front = false;   // between the near and far planes
    bool on_screen = false;  // in_front and inside the viewport
};

class OrbitCamera {
  public:
    static constexpr float kMaxElevationDeg = 89.0f;  // lookAt degenerates at the poles

    glm::vec3 target{0.0f};
    float distance = 8.0f;  // eye to target, world units
    float azimuth_deg = 35.0f;
    float elevation_deg = 25.0f;
    float fov_y_deg = 35.0f;  // perspective; also sets the orthographic scale (below)
    Projection projection = Projection::Perspective;

    glm::vec3 eye() const;
    glm::vec3 forward() const;  // unit vector from the eye to the target
    glm::mat4 view() const;
    // Near and far planes follow the distance (5% and 20x), so zooming never clips the
    // model. Orthographic uses the view height the perspective frustum has at the
    // target, so switching projection keeps the model's size on screen.
    glm::mat4 projection_matrix(float aspect) const;
    glm::mat4 view_projection(glm::vec2 screen_size) const;

    // Turns the eye about the target; elevation is clamped to +-kMaxElevationDeg and
    // azimuth wrapped to [0, 360).
    void orbit(float d_azimuth_deg, float d_elevation_deg);
    // Multiplies the distance (factor < 1 comes closer); clamped to a sane range.
    void zoom(float factor);
    // Moves the target in the view plane so that the picture follows a pointer dragged
    // by `pixels` (at the target's depth): how a 2D board is moved instead of turned.
    void pan(glm::vec2 pixels, glm::vec2 screen_size);
    // Aims at the centre of `bounds` from a distance at which the bounding sphere fills
    // `fill` of the smaller screen dimension.
    void frame(const Bounds& bounds, float aspect, float fill = 0.8f);

    ScreenPoint project(const glm::vec3& world, glm::vec2 screen_size) const;
};

// The camera's matrices computed once, for projecting many points in one frame.
class Projector {
  public:
    Projector(const OrbitCamera& camera, glm::vec2 screen_size);
    ScreenPoint project(const glm::vec3& world) const;
    // The point at the depth of `world` (in the plane through it facing the camera)
    // that projects to `pixel`: where a point dragged on screen goes.
    glm::vec3 at_pixel(glm::vec2 pixel, const glm::vec3& world) const;

  private:
    glm::mat4 view_;
    glm::mat4 projection_;
    glm::vec2 screen_size_;
    float near_ = 0.0f;
    float far_ = 0.0f;
};

// [camera]: the view a board opens with. Without `distance` or `target` the camera
// frames the model (and the anchors) instead.
struct CameraSettings {
    Location where;
    float azimuth_deg = 35.0f;    // about z, from +x
    float elevation_deg = 25.0f;  // above the x-y plane
    float fov_y_deg = 35.0f;
    Projection projection = Projection::Perspective;
    std::optional<float> distance;
    std::optional<glm::vec3> target;

    bool operator==(const CameraSettings&) const = default;
};

// The camera `settings` describe, aimed at `bounds` for what they leave open (an empty
// `bounds` keeps the default target and distance).
OrbitCamera opening_camera(const CameraSettings& settings, const Bounds& bounds, float aspect);

// A 2D board seen straight on: its x to the right and its y down, as a 2D board's
// pixels are written (origin top left), orthographic, so one board pixel is the same size
// everywhere; `bounds` (z = 0) centred and filling `fill` of the screen. The eye looks
// up from below the plane (elevation -kMaxElevationDeg, azimuth 270): seen from above,
// a y-down plane would be mirrored. The 1 degree the pole leaves tilts the plane by
// less than 0.02 % of its height.
OrbitCamera plan_camera(const Bounds& bounds, float aspect, float fill = 0.8f);

}  // namespace fovea::models::scene
