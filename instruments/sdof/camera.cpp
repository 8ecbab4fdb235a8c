#include "instruments/sdof/camera.h"

#include <cmath>
#include <limits>

namespace fovea::instruments::sdof {

double blur_at_depth(const ThinLens& lens, double z, double z_focus) {
    const double D = lens.diameter, f = lens.focal_length;
    return std::abs(D * f * (z_focus - z) / (z_focus * (z - f)));
}

double depth_for_blur(const ThinLens& lens, double b, double z_focus) {
    const double D = lens.diameter, f = lens.focal_length;
    return (D + b) / (D / z_focus + b / f);
}

double focus_for_blur(const ThinLens& lens, double b, double z) {
    const double D = lens.diameter, f = lens.focal_length;
    const double denominator = (D + b) / z - b / f;
    // At or below zero the blur exceeds what focusing at infinity gives (D f / (z - f)).
    if (denominator <= 0.0) return std::numeric_limits<double>::infinity();
    return D / denominator;
}

}  // namespace fovea::instruments::sdof
