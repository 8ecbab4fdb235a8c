#include "instruments/volume/render_volume.h"

#include <algorithm>
#include <atomic>
#include <charconv>
#include <cmath>
#include <unordered_map>

#include <glm/geometric.hpp>

#include "models/parallel.h"
#include "models/volume/volume.h"

namespace fovea::instruments::volume {

namespace {

// Runs body(z0, z1) over [0, n) split into `threads` contiguous ranges, on at most
// `threads` threads of the shared pool.
template <class F>
void parallel_slabs(int n, int threads, F&& body) {
    const int t = std::clamp(threads, 1, std::max(1, n));
    models::parallel_for(static_cast<std::size_t>(t), t, [&](std::size_t u, int) {
        const int i = static_cast<int>(u);
        body(n * i / t, n * (i + 1) / t);
    });
}

glm::vec3 hue_colour(std::size_t i) {
    // Golden-ratio hues: neighbouring labels get clearly different colours.
    const float h = std::fmod(0.13f + 0.618034f * static_cast<float>(i), 1.0f) * 6.0f;
    const float x = 1.0f - std::abs(std::fmod(h, 2.0f) - 1.0f);
    glm::vec3 c = h < 1   ? glm::vec3(1, x, 0)
                  : h < 2 ? glm::vec3(x, 1, 0)
                  : h < 3 ? glm::vec3(0, 1, x)
                  : h < 4 ? glm::vec3(0, x, 1)
                  : h < 5 ? glm::vec3(x, 0, 1)
                          : glm::vec3(1, 0, x);
    return 0.25f + 0.7f * c;
}

// The gradient of the normalised intensity at voxel (i, j, k), per mm.
struct GradientKernel {
    const std::uint16_t* f;
    glm::ivec3 n;
    glm::vec3 inv_spacing;
    GradientEstimator estimator;

    float at(int i, int j, int k) const {
        i = std::clamp(i, 0, n.x - 1), j = std::clamp(j, 0, n.y - 1), k = std::clamp(k, 0, n.z - 1);
        return f[(static_cast<std::size_t>(k) * n.y + j) * n.x + i] * (1.0f / 65535.0f);
    }
    glm::vec3 operator()(int i, int j, int k) const {
        if (estimator == GradientEstimator::CentralDifferences)
            return glm::vec3(at(i + 1, j, k) - at(i - 1, j, k), at(i, j + 1, k) - at(i, j - 1, k),
                             at(i, j, k + 1) - at(i, j, k - 1)) *
                   0.5f * inv_spacing;
        // Neumann, Csebfalvi et al. (thesis ref. [102]): a weighted least-squares plane
        // over the 26-neighbourhood; with symmetric weights w = 1/|d| the normal
        // equations decouple into g_x = sum(w d_x f) / sum(w d_x^2), and likewise y, z.
        constexpr float w1 = 1.0f, w2 = 0.70710678f, w3 = 0.57735027f;
        constexpr float norm = 2.0f * (w1 + 4.0f * w2 + 4.0f * w3);
        glm::vec3 g(0.0f);
        for (int dz = -1; dz <= 1; ++dz)
            for (int dy = -1; dy <= 1; ++dy)
                for (int dx = -1; dx <= 1; ++dx) {
                    const int r2 = dx * dx + dy * dy + dz * dz;
                    if (r2 == 0) continue;
                    const float w = r2 == 1 ? w1 : r2 == 2 ? w2 : w3;
                    g += (w * at(i + dx, j + dy, k + dz)) * glm::vec3(dx, dy, dz);
                }
        return g / norm * inv_spacing;
    }
};

}  // namespace

models::Expected<std::shared_ptr<const RenderVolume>, std::string> RenderVolume::build(
    const models::volume::Volume& intensity, const models::volume::Volume* labels,
    const models::volume::LabelTable& table, const BuildOptions& options) {
    using models::unexpected;
    const auto& d = intensity.dims;
    if (d[0] < 2 || d[1] < 2 || d[2] < 2)
        return unexpected(
            std::string("volume rendering needs at least 2 voxels along each axis, got ") +
            std::to_string(d[0]) + "x" + std::to_string(d[1]) + "x" + std::to_string(d[2]));
    if (intensity.voxels.size() != intensity.size())
        return unexpected(std::string("volume holds no voxels"));
    if (labels && !labels->same_grid(intensity))
        return unexpected(std::string("the label map (") + std::to_string(labels->dims[0]) + "x" +
                          std::to_string(labels->dims[1]) + "x" + std::to_string(labels->dims[2]) +
                          ") is not on the grid of the volume (" + std::to_string(d[0]) + "x" +
                          std::to_string(d[1]) + "x" + std::to_string(d[2]) + ")");
    auto rv = std::make_shared<RenderVolume>();
    rv->dims_ = {d[0], d[1], d[2]};
    rv->spacing_ = glm::vec3(intensity.spacing[0], intensity.spacing[1], intensity.spacing[2]);
    const auto [lo, hi] = intensity.range();
    rv->vmin_ = lo;
    rv->vmax_ = hi > lo ? hi : lo + 1.0f;
    const std::size_t count = intensity.size();
    rv->intensity_.resize(count);
    const float scale = 65535.0f / (rv->vmax_ - rv->vmin_);
    for (std::size_t i = 0; i < count; ++i)
        rv->intensity_[i] =
            static_cast<std::uint16_t>(std::lround((intensity.voxels[i] - rv->vmin_) * scale));

    // Objects: the distinct label values, ascending; without a map, background and one object.
    std::vector<int> values =
        labels ? models::volume::distinct_labels(*labels) : std::vector<int>{0, 1};
    if (values.size() > 65535) return unexpected(std::string("more than 65535 distinct labels"));
    std::unordered_map<int, std::uint16_t> index_of;
    for (std::size_t i = 0; i < values.size(); ++i) {
        VolumeObject o;
        o.label = values[i];
        o.value_min = 1.0f;
        o.value_max = 0.0f;
        if (const models::volume::Label* l = table.find(values[i])) {
            o.name = l->name;
            o.colour = glm::vec3(l->rgba[0], l->rgba[1], l->rgba[2]) / 255.0f;
        } else {
            o.name = values[i] == 0 ? "background" : "label " + std::to_string(values[i]);
            o.colour = hue_colour(i);
        }
        index_of.emplace(values[i], static_cast<std::uint16_t>(i));
        rv->objects_.push_back(std::move(o));
    }
    rv->objects_map_.resize(count);
    for (std::size_t i = 0; i < count; ++i) {
        const std::uint16_t obj = labels
                                      ? index_of[static_cast<int>(std::lround(labels->voxels[i]))]
                                      : (rv->intensity_[i] > 0 ? 1 : 0);
        rv->objects_map_[i] = obj;
        VolumeObject& o = rv->objects_[obj];
        const float v = rv->intensity_[i] * (1.0f / 65535.0f);
        ++o.voxels;
        o.value_min = std::min(o.value_min, v);
        o.value_max = std::max(o.value_max, v);
    }
    rv->compute_sample_maxima();
    rv->compute_gradients(options.gradients, options.threads);
    rv->compute_bricks(options.threads);
    rv->add_borders();
    rv->store_objects_by_brick();
    return std::shared_ptr<const RenderVolume>(std::move(rv));
}

void RenderVolume::compute_gradients(GradientEstimator estimator, int threads) {
    const GradientKernel kernel{intensity_.data(), dims_, 1.0f / spacing_, estimator};
    // Scale from a 2x-subsampled pass; components beyond it are clamped.
    std::vector<float> maxima(static_cast<std::size_t>(std::max(threads, 1)), 0.0f);
    std::atomic<int> slot{0};
    parallel_slabs(dims_.z, threads, [&](int z0, int z1) {
        float m = 0.0f;
        for (int k = z0; k < z1; k += 2)
            for (int j = 0; j < dims_.y; j += 2)
                for (int i = 0; i < dims_.x; i += 2) m = std::max(m, glm::length(kernel(i, j, k)));
        maxima[static_cast<std::size_t>(slot++)] = m;
    });
    gradient_max_ = std::max(*std::max_element(maxima.begin(), maxima.end()), 1e-6f);
    gradients_.resize(intensity_.size() * 4);
    const float to_q = 127.0f / gradient_max_;
    parallel_slabs(dims_.z, threads, [&](int z0, int z1) {
        for (int k = z0; k < z1; ++k)
            for (int j = 0; j < dims_.y; ++j)
                for (int i = 0; i < dims_.x; ++i) {
                    const glm::vec3 g = glm::clamp(kernel(i, j, k) * to_q, -127.0f, 127.0f);
                    std::int8_t* out =
                        &gradients_[((static_cast<std::size_t>(k) * dims_.y + j) * dims_.x + i) *
                                    4];
                    out[0] = static_cast<std::int8_t>(std::lround(g.x));
                    out[1] = static_cast<std::int8_t>(std::lround(g.y));
                    out[2] = static_cast<std::int8_t>(std::lround(g.z));
                    const float mag = std::min(glm::length(g) / 127.0f, 1.0f);
                    out[3] = static_cast<std::int8_t>(
                        static_cast<std::uint8_t>(std::lround(mag * 255.0f)));
                }
    });
}

void RenderVolume::compute_bricks(int threads) {
    brick_dims_ = (dims_ + kBrick - 1) / kBrick;
    const std::size_t nb = static_cast<std::size_t>(brick_dims_.x) * brick_dims_.y * brick_dims_.z;
    bricks_.assign(nb, {});
    std::vector<std::vector<std::uint16_t>> lists(nb);
    parallel_slabs(brick_dims_.z, threads, [&](int bz0, int bz1) {
        std::vector<std::uint32_t> seen(objects_.size(), 0xffffffffu);
        for (int bz = bz0; bz < bz1; ++bz)
            for (int by = 0; by < brick_dims_.y; ++by)
                for (int bx = 0; bx < brick_dims_.x; ++bx) {
                    const std::size_t b =
                        (static_cast<std::size_t>(bz) * brick_dims_.y + by) * brick_dims_.x + bx;
                    const glm::ivec3 c0 = glm::ivec3(bx, by, bz) * kBrick;
                    const glm::ivec3 c1 = glm::min(c0 + kBrick, dims_) - 1;
                    // Trilinear samples inside the brick read one voxel beyond it.
                    const glm::ivec3 a0 = glm::max(c0 - 1, glm::ivec3(0)),
                                     a1 = glm::min(c1 + 1, dims_ - 1);
                    std::uint16_t lo = 65535, hi = 0;
                    std::uint8_t gmax = 0;
                    for (int k = a0.z; k <= a1.z; ++k)
                        for (int j = a0.y; j <= a1.y; ++j)
                            for (int i = a0.x; i <= a1.x; ++i) {
                                const std::size_t v =
                                    (static_cast<std::size_t>(k) * dims_.y + j) * dims_.x + i;
                                lo = std::min(lo, intensity_[v]);
                                hi = std::max(hi, intensity_[v]);
                                gmax = std::max(gmax,
                                                static_cast<std::uint8_t>(gradients_[v * 4 + 3]));
                                const bool core = i >= c0.x && i <= c1.x && j >= c0.y &&
                                                  j <= c1.y && k >= c0.z && k <= c1.z;
                                const std::uint16_t obj = objects_map_[v];
                                if (core && seen[obj] != b) {
                                    seen[obj] = static_cast<std::uint32_t>(b);
                                    lists[b].push_back(obj);
                                }
                            }
                    bricks_[b].min = lo;
                    bricks_[b].max = hi;
                    bricks_[b].gradient_max = gmax;
                }
    });
    for (std::size_t b = 0; b < nb; ++b) {
        bricks_[b].first = static_cast<std::uint32_t>(brick_objects_.size());
        bricks_[b].count = static_cast<std::uint16_t>(lists[b].size());
        brick_objects_.insert(brick_objects_.end(), lists[b].begin(), lists[b].end());
        const std::size_t count = lists[b].size();
        if (count < 2 || count > kMaxMaskedObjects) continue;
        const glm::ivec3 at(static_cast<int>(b % brick_dims_.x),
                            static_cast<int>(b / brick_dims_.x % brick_dims_.y),
                            static_cast<int>(b / brick_dims_.x / brick_dims_.y));
        const glm::ivec3 c0 = at * kBrick, c1 = glm::min(c0 + kBrick, dims_);
        LabelMask planes[2] = {};
        for (int k = c0.z; k < c1.z; ++k)
            for (int j = c0.y; j < c1.y; ++j)
                for (int i = c0.x; i < c1.x; ++i) {
                    const std::size_t v = (static_cast<std::size_t>(k) * dims_.y + j) * dims_.x + i;
                    const auto place = static_cast<unsigned>(
                        std::find(lists[b].begin(), lists[b].end(), objects_map_[v]) -
                        lists[b].begin());
                    const int bit = (i - c0.x) + kBrick * ((j - c0.y) + kBrick * (k - c0.z));
                    for (unsigned p = 0; p < 2; ++p)
                        if (place >> p & 1u)
                            planes[p][static_cast<std::size_t>(bit >> 6)] |= std::uint64_t{1}
                                                                             << (bit & 63);
                }
        bricks_[b].labels = static_cast<std::uint32_t>(label_masks_.size());
        label_masks_.push_back(planes[0]);
        if (count > 2) label_masks_.push_back(planes[1]);
    }
}

namespace {

// `grid` (dims n, `components` values per voxel) with a one-voxel border copying its
// faces, edges and corners: the clamp-to-edge a trilinear read would otherwise do.
template <class T>
std::vector<T> with_border(const std::vector<T>& grid, glm::ivec3 n, int components) {
    const std::size_t c = static_cast<std::size_t>(components);
    const std::size_t sy = static_cast<std::size_t>(n.x) + 2,
                      sz = sy * (static_cast<std::size_t>(n.y) + 2);
    std::vector<T> out(sz * (static_cast<std::size_t>(n.z) + 2) * c);
    for (int k = -1; k <= n.z; ++k)
        for (int j = -1; j <= n.y; ++j) {
            const int jc = std::clamp(j, 0, n.y - 1), kc = std::clamp(k, 0, n.z - 1);
            const T* src = &grid[(static_cast<std::size_t>(kc) * n.y + jc) * n.x * c];
            T* dst =
                &out[(static_cast<std::size_t>(j + 1) * sy + static_cast<std::size_t>(k + 1) * sz) *
                     c];
            std::copy(src, src + c, dst);
            std::copy(src, src + static_cast<std::size_t>(n.x) * c, dst + c);
            std::copy(src + (static_cast<std::size_t>(n.x) - 1) * c,
                      src + static_cast<std::size_t>(n.x) * c,
                      dst + (static_cast<std::size_t>(n.x) + 1) * c);
        }
    return out;
}

}  // namespace

void RenderVolume::add_borders() {
    intensity_ = with_border(intensity_, dims_, 1);
    gradients_ = with_border(gradients_, dims_, 4);
    // The cell bound, separably: the larger of two neighbours along x, then y, then z
    // (the cells of the last bordered row, column and slice are never read).
    const auto* magnitude = reinterpret_cast<const std::uint8_t*>(gradients_.data()) + 3;
    const std::size_t count = intensity_.size(), sy = stride_y(), sz = stride_z();
    gradient_bound_.resize(count);
    for (std::size_t v = 0; v + 1 < count; ++v)
        gradient_bound_[v] = std::max(magnitude[v * 4], magnitude[(v + 1) * 4]);
    for (std::size_t v = 0; v + sy < count; ++v)
        gradient_bound_[v] = std::max(gradient_bound_[v], gradient_bound_[v + sy]);
    for (std::size_t v = 0; v + sz < count; ++v)
        gradient_bound_[v] = std::max(gradient_bound_[v], gradient_bound_[v + sz]);
}

void RenderVolume::store_objects_by_brick() {
    const std::size_t bricks = bricks_.size();
    std::vector<std::uint16_t> by_brick(bricks * kBrickVoxels + 1, 0);
    std::size_t v = 0;
    for (int k = 0; k < dims_.z; ++k)
        for (int j = 0; j < dims_.y; ++j)
            for (int i = 0; i < dims_.x; ++i) by_brick[object_slot(i, j, k)] = objects_map_[v++];
    objects_map_ = std::move(by_brick);
}

void RenderVolume::compute_sample_maxima() {
    // A sample whose nearest voxel belongs to object o interpolates voxels within one
    // step of it, so a separable 3^3 max filter bounds every sample of o. MIP segments
    // that reach this bound cannot grow and stop sampling.
    std::vector<std::uint16_t> a(intensity_.begin(), intensity_.end()), b(intensity_.size());
    const std::size_t sy = static_cast<std::size_t>(dims_.x),
                      sz = sy * static_cast<std::size_t>(dims_.y);
    const std::size_t strides[3] = {1, sy, sz};
    for (int axis = 0; axis < 3; ++axis) {
        const std::size_t st = strides[axis];
        for (int k = 0; k < dims_.z; ++k)
            for (int j = 0; j < dims_.y; ++j)
                for (int i = 0; i < dims_.x; ++i) {
                    const std::size_t v = i + j * sy + k * sz;
                    const int c = axis == 0 ? i : axis == 1 ? j : k, n = dims_[axis];
                    std::uint16_t m = a[v];
                    if (c > 0) m = std::max(m, a[v - st]);
                    if (c + 1 < n) m = std::max(m, a[v + st]);
                    b[v] = m;
                }
        std::swap(a, b);
    }
    for (auto& o : objects_) o.sample_max = 0.0f;
    for (std::size_t v = 0; v < a.size(); ++v) {
        VolumeObject& o = objects_[objects_map_[v]];
        o.sample_max = std::max(o.sample_max, a[v] * (1.0f / 65535.0f));
    }
}

int RenderVolume::object_index(int label) const {
    for (std::size_t i = 0; i < objects_.size(); ++i)
        if (objects_[i].label == label) return static_cast<int>(i);
    return -1;
}

int RenderVolume::find_object(std::string_view label_or_name) const {
    int label = 0;
    const auto r =
        std::from_chars(label_or_name.data(), label_or_name.data() + label_or_name.size(), label);
    if (r.ec == std::errc() && r.ptr == label_or_name.data() + label_or_name.size())
        return object_index(label);
    for (std::size_t i = 0; i < objects_.size(); ++i)
        if (objects_[i].name == label_or_name) return static_cast<int>(i);
    return -1;
}

}  // namespace fovea::instruments::volume
