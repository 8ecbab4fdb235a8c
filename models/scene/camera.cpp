#include "models/scene/camera.h"

#include <algorithm>
#include <cmath>

#include <glm/gtc/matrix_transform.hpp>
#include <glm/matrix.hpp>
#include <glm/trigonometric.hpp>

namespace fovea::models::scene {

namespace {

constexpr float kNearFraction = 0.05f;  // near plane at 5% of the eye distance
constexpr float kFarFactor = 20.0f;     // far plane at 20x the eye distance
constexpr float kMinDistance = 1e-3f;
constexpr float kMaxDistance = 1e6f;

float near_plane(float distance) {
    return distance * kNearFraction;
}
float far_plane(float distance) {
    return distance * kFarFactor;
}

}  // namespace

glm::vec3 OrbitCamera::eye() const {
    const float az = glm::radians(azimuth_deg);
    const float el = glm::radians(std::clamp(elevation_deg, -kMaxElevationDeg, kMaxElevationDeg));
    return target + distance * glm::vec3(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az),
                                         std::sin(el));
}

glm::vec3 OrbitCamera::forward() const {
    return glm::normalize(target - eye());
}

glm::mat4 OrbitCamera::view() const {
    return glm::lookAt(eye(), target, glm::vec3(0.0f, 0.0f, 1.0f));
}

glm::mat4 OrbitCamera::projection_matrix(float aspect) const {
    const float fov = glm::radians(std::clamp(fov_y_deg, 1.0f, 170.0f));
    if (projection == Projection::Perspective)
        return glm::perspective(fov, aspect, near_plane(distance), far_plane(distance));
    const float half_height = distance * std::tan(fov * 0.5f);
    const float half_width = half_height * aspect;
    return glm::ortho(-half_width, half_width, -half_height, half_height, near_plane(distance),
                      far_plane(distance));
}

glm::mat4 OrbitCamera::view_projection(glm::vec2 screen_size) const {
    const float aspect = screen_size.y > 0.0f ? screen_size.x / screen_size.y : 1.0f;
    return projection_matrix(aspect) * view();
}

void OrbitCamera::orbit(float d_azimuth_deg, float d_elevation_deg) {
    azimuth_deg = std::fmod(azimuth_deg + d_azimuth_deg, 360.0f);
    if (azimuth_deg < 0.0f) azimuth_deg += 360.0f;
    elevation_deg =
        std::clamp(elevation_deg + d_elevation_deg, -kMaxElevationDeg, kMaxElevationDeg);
}

void OrbitCamera::zoom(float factor) {
    if (!(factor > 0.0f)) return;  // also refuses NaN
    distance = std::clamp(distance * factor, kMinDistance, kMaxDistance);
}

void OrbitCamera::pan(glm::vec2 pixels, glm::vec2 screen_size) {
    if (!(screen_size.y > 0.0f)) return;
    const glm::vec3 ahead = forward();
    const glm::vec3 right = glm::normalize(glm::cross(ahead, glm::vec3(0.0f, 0.0f, 1.0f)));
    const glm::vec3 up = glm::cross(right, ahead);
    // World units per pixel at the target: the view height there over the screen's.
    const float half_fov = glm::radians(std::clamp(fov_y_deg, 1.0f, 170.0f)) * 0.5f;
    const float per_pixel = 2.0f * distance * std::tan(half_fov) / screen_size.y;
    target -= (right * pixels.x - up * pixels.y) * per_pixel;
}

void OrbitCamera::frame(const Bounds& bounds, float aspect, float fill) {
    if (bounds.empty()) return;
    target = bounds.centre();
    const float radius = std::max(bounds.radius(), kMinDistance);
    // The sphere's angular radius must be `fill` of the half field of view of the
    // narrower screen direction.
    const float half_fov_y = glm::radians(std::clamp(fov_y_deg, 1.0f, 170.0f)) * 0.5f;
    const float half_fov_x = std::atan(std::tan(half_fov_y) * std::max(aspect, 1e-3f));
    const float half = std::min(half_fov_x, half_fov_y) * std::clamp(fill, 0.05f, 1.0f);
    distance = std::clamp(radius / std::sin(half), kMinDistance, kMaxDistance);
}

ScreenPoint OrbitCamera::project(const glm::vec3& world, glm::vec2 screen_size) const {
    return Projector(*this, screen_size).project(world);
}

Projector::Projector(const OrbitCamera& camera, glm::vec2 screen_size)
    : view_(camera.view()),
      projection_(
          camera.projection_matrix(screen_size.y > 0.0f ? screen_size.x / screen_size.y : 1.0f)),
      screen_size_(screen_size),
      near_(near_plane(camera.distance)),
      far_(far_plane(camera.distance)) {}

ScreenPoint Projector::project(const glm::vec3& world) const {
    const glm::vec4 in_view = view_ * glm::vec4(world, 1.0f);
    const glm::vec4 clip = projection_ * in_view;
    ScreenPoint p;
    p.depth = -in_view.z;  // the camera looks down -z in view space
    p.in_front = p.depth >= near_ && p.depth <= far_;
    // Behind the eye the perspective divide mirrors the point; use |w| so a point
    // behind still lands on the side it is on (callers clamp it to the border).
    const float w = std::abs(clip.w) > 1e-12f ? std::abs(clip.w) : 1e-12f;
    const glm::vec2 ndc(clip.x / w, clip.y / w);
    p.pixel = {(ndc.x * 0.5f + 0.5f) * screen_size_.x, (0.5f - ndc.y * 0.5f) * screen_size_.y};
    p.on_screen = p.in_front && p.pixel.x >= 0.0f && p.pixel.x <= screen_size_.x &&
                  p.pixel.y >= 0.0f && p.pixel.y <= screen_size_.y;
    return p;
}

glm::vec3 Projector::at_pixel(glm::vec2 pixel, const glm::vec3& world) const {
    // At one view depth clip z and w are fixed (perspective and orthographic alike), so
    // the new clip point differs only in x and y.
    const glm::vec4 clip = projection_ * (view_ * glm::vec4(world, 1.0f));
    const glm::vec2 ndc(pixel.x / std::max(screen_size_.x, 1.0f) * 2.0f - 1.0f,
                        1.0f - pixel.y / std::max(screen_size_.y, 1.0f) * 2.0f);
    const glm::vec4 moved(ndc.x * clip.w, ndc.y * clip.w, clip.z, clip.w);
    const glm::vec4 back = glm::inverse(projection_ * view_) * moved;
    return glm::vec3(back) / back.w;
}

OrbitCamera opening_camera(const CameraSettings& settings, const Bounds& bounds, float aspect) {
    OrbitCamera camera;
    camera.azimuth_deg = settings.azimuth_deg;
    camera.elevation_deg = settings.elevation_deg;
    camera.fov_y_deg = settings.fov_y_deg;
    camera.projection = settings.projection;
    camera.frame(bounds, aspect, 0.95f);
    if (settings.target) camera.target = *settings.target;
    if (settings.distance) camera.distance = *settings.distance;
    return camera;
}

OrbitCamera plan_camera(const Bounds& bounds, float aspect, float fill) {
    OrbitCamera camera;
    camera.azimuth_deg = 270.0f;
    camera.elevation_deg = -OrbitCamera::kMaxElevationDeg;
    camera.projection = Projection::Orthographic;
    if (bounds.empty()) return camera;
    camera.target = bounds.centre();
    const glm::vec3 size = bounds.max - bounds.min;
    // The orthographic view is 2 * distance * tan(fov / 2) high (projection_matrix()).
    const float half_height =
        std::max({size.y * 0.5f, size.x * 0.5f / std::max(aspect, 1e-3f), kMinDistance}) /
        std::clamp(fill, 0.05f, 1.0f);
    const float half_fov = glm::radians(camera.fov_y_deg) * 0.5f;
    camera.distance = std::clamp(half_height / std::tan(half_fov), kMinDistance, kMaxDistance);
    return camera;
}

}  // namespace fovea::models::scene
