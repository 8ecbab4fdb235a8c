#pragma once
// A procedural engine phantom for the demo and the tests: an engine-like object whose
// labelled parts are the block (1, with four cylinder bores), the cylinder head (2),
// the exhaust manifold (3, hollow runners into a collector) and the coolant channels
// (4, galleries in the block rising into the head). Edges are anti-aliased over about
// one voxel so that gradients and isosurfaces are smooth. Deterministic; any thread.

#include "models/volume/volume.h"

namespace fovea::models::volume {

struct Phantom {
    Volume intensity;  // uint8 range: air 0, block 200, head 170, manifold 240, coolant 90
    Volume labels;     // 0 air, 1..4 the parts
    LabelTable table;  // names and colours of the parts
};

enum PhantomPart : int {
    kAir = 0,
    kBlock = 1,
    kCylinderHead = 2,
    kExhaustManifold = 3,
    kCoolantChannels = 4
};

// `size` voxels along each axis (at least 16); spacing 1 mm; on at most `threads`
// threads of the shared pool (models/parallel.h).
Phantom make_engine_phantom(int size, int threads = 2);

// A `size`^3 grid holding an axis-aligned cube of voxels [lo, hi] (inclusive, on every
// axis) of `value` in air, labelled 1; for numeric checks of the renderer.
Phantom make_cube_phantom(int size, int lo, int hi, float value, double spacing = 1.0);

}  // namespace fovea::models::volume
