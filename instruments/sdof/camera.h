#pragma once
// The camera models of SDOF (thesis section 6.3.3) for a thin lens of effective
// diameter D and focal length f. The photo-realistic camera keeps one focus distance
// for the whole image and moves each item to the depth that gives it its blur (2D
// SDOF, eqs. 6.1 and 6.2); the adaptive camera refocuses for every item at its own
// depth (3D SDOF, eqs. 6.3 and 6.4). Fovea's compositor is an adaptive camera: each
// layer is blurred by its own b. These functions let a 3D view (the board's model)
// translate between depth and blur. Pure functions, any thread; lengths in one unit
// (blur diameters come out in that unit on the image plane).

namespace fovea::instruments::sdof {

struct ThinLens {
    double diameter = 1.0;      // D
    double focal_length = 1.0;  // f; depths must lie beyond it (z > f)
};

// Eq. 6.1: the blur diameter of a point at depth z when the lens is focused at
// z_focus: |D f (z_focus - z) / (z_focus (z - f))|.
double blur_at_depth(const ThinLens& lens, double z, double z_focus);

// Eq. 6.2: the depth in front of the focus plane (f < z <= z_focus) at which an item
// gets blur b: (D + b) / (D / z_focus + b / f).
double depth_for_blur(const ThinLens& lens, double b, double z_focus);

// Eq. 6.4: where the adaptive camera must focus so that an item at depth z gets blur b
// (the focus plane lies behind the item): D / ((D + b) / z - b / f). Returns infinity
// when no finite focus distance gives that much blur.
double focus_for_blur(const ThinLens& lens, double b, double z);

}  // namespace fovea::instruments::sdof
