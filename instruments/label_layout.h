#pragma once
// Placement of actual-value displays along one axis (a bar's scale, a gauge's arc in
// arc length): each display wants to sit at its value, displays never overlap
// (thesis 7.2.2), and the total displacement stays small. Pure function, any thread.

#include <span>
#include <vector>

namespace fovea::instruments {

// Returns one centre per desired centre (same order). Consecutive centres, in order of
// their desired positions, are at least `extent` apart; every centre lies within
// [lo + extent/2, hi - extent/2] when that fits. Labels that collide form a cluster
// centred on the mean of their wishes (least squares), clusters merge until none
// overlap, then clusters are pushed inside the bounds.
std::vector<double> place_labels(std::span<const double> desired, double extent, double lo,
                                 double hi);

}  // namespace fovea::instruments
