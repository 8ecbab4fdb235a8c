#pragma once
// Planning one composite: which layers are sharp, which blur buffers there are (layers
// of equal blur whose footprints touch share one), each buffer's resolution, kernel
// and place in the arena, and the back-to-front drawing order. Serial and cheap
// (O(n log n) in the number of layers); the caller's thread only.

#include <cstddef>
#include <cstdint>
#include <span>
#include <utility>
#include <vector>

#include "instruments/sdof/compositor.h"
#include "instruments/sdof/detail/box_kernels.h"

namespace fovea::instruments::sdof::detail {

// Half-open, frame coordinates.
struct Rect {
    int x0 = 0, y0 = 0, x1 = 0, y1 = 0;

    bool empty() const { return x1 <= x0 || y1 <= y0; }
    std::int64_t area() const { return empty() ? 0 : std::int64_t{x1 - x0} * (y1 - y0); }
    Rect intersect(const Rect& o) const;
    Rect unite(const Rect& o) const;
    bool touches(const Rect& o) const {
        return x0 <= o.x1 && o.x0 <= x1 && y0 <= o.y1 && o.y0 <= y1;
    }
};

struct BlurBuffer {
    float blur = 0.0f;
    int factor = 1;      // 1: full resolution; 2, 4, 8: reduced
    FixedKernel kernel;  // each pass, at the buffer's resolution
    Rect area;           // what the buffer covers, full-resolution frame coordinates
    int width = 0;       // at the buffer's resolution
    int height = 0;
    std::size_t offset = 0;            // of the filtered pixels in the arena
    std::size_t upsampled_offset = 0;  // reduced: width x area height, rows upsampled
    std::uint32_t first_member = 0;    // into Plan::members
    std::uint32_t member_count = 0;

    std::ptrdiff_t stride() const { return std::ptrdiff_t{4} * width; }
};

struct DrawItem {
    bool buffer = false;  // a BlurBuffer, or else a sharp layer
    std::uint32_t index = 0;
};

// A blurred layer before grouping.
struct Candidate {
    std::uint32_t layer = 0;
    std::uint32_t key = 0;  // quantised b in 1/16 pixel
    Rect padded;            // the layer grown by its blur margin, clipped to what can matter
};

struct Plan {
    std::vector<BlurBuffer> buffers;
    std::vector<std::uint32_t> members;  // layer indices, each buffer's in input order
    std::vector<DrawItem> order;         // back to front
    std::size_t arena_bytes = 0;
    CompositeStats stats;

    // Working storage of make_plan(), kept so that a steady scene allocates nothing.
    struct Scratch {
        std::vector<Candidate> candidates;
        std::vector<std::uint32_t> sharp, parent, layers;
        std::vector<std::pair<std::uint32_t, std::uint32_t>>
            by_cluster;  // (root, position in level)
    } scratch;
};

// The kernel and resolution for blur b: factor 1, 2, 4 or 8, and the per-pass kernel
// at that resolution, chosen so that downsampling, filtering and bilinear upsampling
// together spread as far as the full-resolution filter would.
struct BlurSetup {
    int factor = 1;
    BoxKernel kernel;
    int margin = 0;  // full-resolution pixels a layer's blur reaches beyond it
};
BlurSetup blur_setup(float b, int passes, float reduce_above);

// Rebuilds `plan` (its vectors are reused).
void make_plan(std::span<const Layer> layers, int frame_width, int frame_height,
               const CompositorConfig& config, Plan& plan);

// b rounded to the 1/16 pixel that decides which layers share a buffer, at most
// kMaxBlur (a larger blur would only cost memory: nothing is recognisable at 256 px);
// 0 when sharp.
inline constexpr float kMaxBlur = 256.0f;
float quantise_blur(float b);

}  // namespace fovea::instruments::sdof::detail
