#include "instruments/sdof/detail/composite_plan.h"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "instruments/sdof/detail/pixel_ops.h"

namespace fovea::instruments::sdof::detail {

Rect Rect::intersect(const Rect& o) const {
    return {std::max(x0, o.x0), std::max(y0, o.y0), std::min(x1, o.x1), std::min(y1, o.y1)};
}

Rect Rect::unite(const Rect& o) const {
    return {std::min(x0, o.x0), std::min(y0, o.y0), std::max(x1, o.x1), std::max(y1, o.y1)};
}

float quantise_blur(float b) {
    if (!(b > 1.0f) || !std::isfinite(b)) return 0.0f;
    const float q = std::round(std::min(b, kMaxBlur) * 16.0f) / 16.0f;
    return q > 1.0f ? q : 0.0f;
}

BlurSetup blur_setup(float b, int passes, float reduce_above) {
    BlurSetup s;
    while (reduce_above > 0.0f && b > reduce_above * static_cast<float>(s.factor) && s.factor < 8)
        s.factor *= 2;
    if (s.factor == 1) {
        s.kernel = pass_kernel(b, passes);
        s.margin = passes * s.kernel.reach();
        return s;
    }
    // Variance bookkeeping in full-resolution pixels squared, for content wider than a
    // block: box-downsampling by f moves each block's mass to its centre, which takes
    // away (f^2 - 1) / 12; bilinear upsampling spreads each sample over its two
    // neighbours, which adds phi (1 - phi) low pixels squared at phase phi. The
    // low-resolution passes supply the rest.
    const int f = s.factor;
    double phases = 0.0;
    for (int p = 0; p < f; ++p) {
        const double phi = upsample_tap(p, f).weight / 256.0;
        phases += phi * (1.0 - phi);
    }
    const double resample = -(f * f - 1.0) / 12.0 + f * phases;  // f^2 * mean over the f phases
    const double low = std::max(0.0, BoxKernel::of_size(b).variance() - resample) / (f * f);
    s.kernel = pass_kernel_for_variance(low, passes);
    // Two more low pixels: one for the downsampling blocks, one for the upsampling taps.
    s.margin = f * (passes * s.kernel.reach() + 2);
    return s;
}

namespace {

// Union-find over the candidates of one blur level.
std::uint32_t root(std::vector<std::uint32_t>& parent, std::uint32_t i) {
    while (parent[i] != i) i = parent[i] = parent[parent[i]];
    return i;
}

void add_buffer(const BlurSetup& setup, float blur, const Rect& area,
                std::span<const std::uint32_t> layers, Plan& plan) {
    BlurBuffer b;
    b.blur = blur;
    b.factor = setup.factor;
    b.kernel = fixed(setup.kernel);
    b.area = area;
    b.width = (area.x1 - area.x0 + setup.factor - 1) / setup.factor;
    b.height = (area.y1 - area.y0 + setup.factor - 1) / setup.factor;
    b.first_member = static_cast<std::uint32_t>(plan.members.size());
    b.member_count = static_cast<std::uint32_t>(layers.size());
    plan.members.insert(plan.members.end(), layers.begin(), layers.end());
    plan.buffers.push_back(b);
}

// Groups one blur level's candidates into buffers: footprints that overlap share one,
// unless the shared buffer would be mostly empty (more than twice their total area).
void group_level(std::span<Candidate> level, const BlurSetup& setup, float blur, Plan& plan) {
    auto& parent = plan.scratch.parent;
    auto& by_cluster = plan.scratch.by_cluster;
    auto& layers = plan.scratch.layers;
    std::sort(level.begin(), level.end(), [](const Candidate& a, const Candidate& b) {
        return a.padded.x0 != b.padded.x0 ? a.padded.x0 < b.padded.x0 : a.layer < b.layer;
    });
    parent.resize(level.size());
    std::iota(parent.begin(), parent.end(), 0u);
    for (std::size_t i = 0; i < level.size(); ++i)
        for (std::size_t j = i + 1; j < level.size() && level[j].padded.x0 < level[i].padded.x1;
             ++j)
            if (!level[i].padded.intersect(level[j].padded).empty())
                parent[root(parent, static_cast<std::uint32_t>(j))] =
                    root(parent, static_cast<std::uint32_t>(i));

    // Clusters in order of their first layer, members in input order.
    by_cluster.clear();
    for (std::uint32_t i = 0; i < level.size(); ++i) by_cluster.emplace_back(root(parent, i), i);
    std::sort(by_cluster.begin(), by_cluster.end(), [&](const auto& a, const auto& b) {
        return a.first != b.first ? a.first < b.first
                                  : level[a.second].layer < level[b.second].layer;
    });
    for (std::size_t start = 0; start < by_cluster.size();) {
        std::size_t end = start;
        Rect area = level[by_cluster[start].second].padded;
        std::int64_t sum = 0;
        layers.clear();
        for (; end < by_cluster.size() && by_cluster[end].first == by_cluster[start].first; ++end) {
            const Candidate& c = level[by_cluster[end].second];
            area = area.unite(c.padded);
            sum += c.padded.area();
            layers.push_back(c.layer);
        }
        if (layers.size() == 1 || area.area() <= 2 * sum) {
            add_buffer(setup, blur, area, layers, plan);
        } else {
            for (std::size_t k = start; k < end; ++k) {
                const Candidate& c = level[by_cluster[k].second];
                add_buffer(setup, blur, c.padded, std::span(&c.layer, 1), plan);
            }
        }
        start = end;
    }
}

}  // namespace

void make_plan(std::span<const Layer> layers, int frame_width, int frame_height,
               const CompositorConfig& config, Plan& plan) {
    plan.buffers.clear();
    plan.members.clear();
    plan.order.clear();
    plan.stats = {};
    const Rect frame{0, 0, frame_width, frame_height};

    auto& candidates = plan.scratch.candidates;
    auto& sharp = plan.scratch.sharp;
    candidates.clear();
    sharp.clear();
    for (std::uint32_t i = 0; i < layers.size(); ++i) {
        const Layer& l = layers[i];
        if (!l.pixels.pixels || l.pixels.width <= 0 || l.pixels.height <= 0) {
            ++plan.stats.empty;
            continue;
        }
        const Rect rect{l.x, l.y, l.x + l.pixels.width, l.y + l.pixels.height};
        const float b = quantise_blur(l.blur);
        if (b == 0.0f) {
            if (rect.intersect(frame).empty())
                ++plan.stats.outside;
            else
                sharp.push_back(i);
            continue;
        }
        const int m = blur_setup(b, config.passes, config.reduce_above).margin;
        const Rect padded{rect.x0 - m, rect.y0 - m, rect.x1 + m, rect.y1 + m};
        // Beyond the frame grown by the margin nothing can reach the frame.
        const Rect useful = padded.intersect({-m, -m, frame_width + m, frame_height + m});
        if (padded.intersect(frame).empty()) {
            ++plan.stats.outside;
            continue;
        }
        candidates.push_back({i, static_cast<std::uint32_t>(std::lround(b * 16.0f)), useful});
    }

    // Most blurred first.
    std::stable_sort(candidates.begin(), candidates.end(),
                     [](const Candidate& a, const Candidate& b) { return a.key > b.key; });
    for (std::size_t start = 0; start < candidates.size();) {
        std::size_t end = start;
        while (end < candidates.size() && candidates[end].key == candidates[start].key) ++end;
        const float blur = static_cast<float>(candidates[start].key) / 16.0f;
        const BlurSetup setup = blur_setup(blur, config.passes, config.reduce_above);
        group_level(std::span(candidates).subspan(start, end - start), setup, blur, plan);
        start = end;
    }

    std::size_t arena = 0;
    for (std::uint32_t i = 0; i < plan.buffers.size(); ++i) {
        BlurBuffer& b = plan.buffers[i];
        const auto align = [](std::size_t n) { return (n + 63) & ~std::size_t{63}; };
        b.offset = arena;
        arena = align(arena + static_cast<std::size_t>(b.width) * b.height * 4);
        if (b.factor > 1) {
            b.upsampled_offset = arena;
            arena = align(arena + static_cast<std::size_t>(b.width) * (b.area.y1 - b.area.y0) * 4);
            ++plan.stats.reduced;
        }
        plan.stats.pixels_filtered += static_cast<std::uint64_t>(b.width) * b.height;
        plan.order.push_back({true, i});
    }
    plan.arena_bytes = arena;
    plan.stats.buffers = static_cast<std::uint32_t>(plan.buffers.size());
    plan.stats.blurred = static_cast<std::uint32_t>(plan.members.size());
    plan.stats.sharp = static_cast<std::uint32_t>(sharp.size());
    for (std::uint32_t i : sharp) plan.order.push_back({false, i});
}

}  // namespace fovea::instruments::sdof::detail
