#include "instruments/sdof/signal_overview.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace fovea::instruments::sdof {

namespace {
// A window's dead front is dropped once it is this long and more than half the buffer,
// so trimming costs O(1) per sample on average.
constexpr std::size_t kCompactAfter = 4096;
}  // namespace

SignalOverview::SignalOverview(const models::ProcessModel& model,
                               const models::display::SdofSettings& settings,
                               const Calibration& calibration)
    : model_(&model),
      settings_(settings),
      calibration_(calibration),
      dof_(depth_of_field_config(settings, calibration)),
      renderer_(std::make_unique<OverviewRenderer>(compositor_config(settings))) {}

void SignalOverview::set_settings(const models::display::SdofSettings& settings) {
    const CompositorConfig old = compositor_config(settings_), now = compositor_config(settings);
    if (old.threads != now.threads || old.passes != now.passes ||
        old.reduce_above != now.reduce_above)
        renderer_ = std::make_unique<OverviewRenderer>(now);
    settings_ = settings;
    dof_.set_config(depth_of_field_config(settings_, calibration_));
}

void SignalOverview::set_model(const models::ProcessModel& model) {
    model_ = &model;
    read_until_ns_.reset();  // the next update reads every window afresh
}

void SignalOverview::set_calibration(const Calibration& calibration) {
    calibration_ = calibration;
    dof_.set_config(depth_of_field_config(settings_, calibration_));
}

void SignalOverview::read_model(std::int64_t now) {
    const std::size_t n = model_->size();
    const std::int64_t window = std::max<std::int64_t>(1, settings_.window_ns);
    const std::int64_t from = now - window;
    const bool reread = !read_until_ns_ || now < *read_until_ns_ || window != read_window_ns_ ||
                        windows_.size() != n;
    windows_.resize(n);
    for (models::SignalId id = 0; id < n; ++id) {
        Window& w = windows_[id];
        const auto& history = model_->history(id);
        // A merge (late samples inserted into the past) moved entries to other indices.
        if (reread || history.merges() != w.merges) {
            w.merges = history.merges();
            w.begin = 0;
            const auto got = history.read_window(from, now, w.samples);
            w.next_index = got.first_index + w.samples.size();
            continue;
        }
        // By ring index, not time: samples may share a time stamp.
        const std::uint64_t written = history.written();
        if (written > w.next_index) {
            const std::uint64_t first = history.read(
                w.next_index, static_cast<std::size_t>(written - w.next_index), fresh_);
            std::size_t taken = 0;
            while (taken < fresh_.size() && fresh_[taken].t_ns <= now) ++taken;
            w.samples.insert(w.samples.end(), fresh_.begin(),
                             fresh_.begin() + static_cast<std::ptrdiff_t>(taken));
            w.next_index = first + taken;
        }
        while (w.begin < w.samples.size() && w.samples[w.begin].t_ns < from) ++w.begin;
        if (w.begin >= kCompactAfter && w.begin * 2 > w.samples.size()) {
            w.samples.erase(w.samples.begin(),
                            w.samples.begin() + static_cast<std::ptrdiff_t>(w.begin));
            w.begin = 0;
        }
    }
    read_until_ns_ = now;
    read_window_ns_ = window;
}

void SignalOverview::make_tiles(std::span<const float> doi) {
    const auto& registry = model_->registry();
    const std::size_t n = windows_.size();
    tiles_.resize(n);
    relevance_.resize(n);
    for (models::SignalId id = 0; id < n; ++id) {
        const models::SignalInfo& info = registry.info(id);
        // Missing or NaN DOI is relevant: a gap upstream never hides a signal.
        const float r =
            id < doi.size() && !std::isnan(doi[id]) ? std::clamp(doi[id], 0.0f, 1.0f) : 1.0f;
        relevance_[id] = r;
        const Window& w = windows_[id];
        tiles_[id] = {.name = info.name,
                      .unit = info.unit,
                      .group = info.group,
                      .min = info.min,
                      .max = info.max,
                      .history = std::span(w.samples).subspan(w.begin),
                      .quality = model_->current_quality(id),
                      .relevance = r};
    }
}

OverviewOptions SignalOverview::options(std::int64_t data_now_ns, QSize size) const {
    return {.width = size.width(),
            .height = size.height(),
            .now_ns = data_now_ns,
            .window_ns = std::max<std::int64_t>(1, settings_.window_ns),
            .focus_threshold = settings_.blur.threshold};
}

QImage SignalOverview::update(std::span<const float> doi, std::int64_t data_now_ns,
                              std::int64_t display_now_ns, QSize size) {
    read_model(data_now_ns);
    make_tiles(doi);
    if (settings_.enabled) {
        const auto b = dof_.update(relevance_, display_now_ns);
        blur_.assign(b.begin(), b.end());
    } else {
        blur_.assign(tiles_.size(), 0.0f);
    }
    if (size.isEmpty()) return {};
    OverviewOptions o = options(data_now_ns, size);
    o.repaint_budget = repaint_per_tick_;
    return renderer_->render(tiles_, blur_, o);
}

QImage SignalOverview::render_still(std::span<const float> doi, std::int64_t data_now_ns,
                                    QSize size) {
    read_model(data_now_ns);
    make_tiles(doi);
    blur_.assign(tiles_.size(), 0.0f);
    if (settings_.enabled) {
        const Adapted adapted = adapt(blur_function(settings_), calibration_, relevance_);
        for (std::size_t i = 0; i < tiles_.size(); ++i) blur_[i] = adapted.blur(relevance_[i]);
    }
    if (size.isEmpty()) return {};
    return renderer_->render(tiles_, blur_, options(data_now_ns, size));
}

std::optional<models::SignalId> SignalOverview::signal_at(QPoint p) const {
    const int i = renderer_->tile_at(p);
    if (i < 0) return std::nullopt;
    return static_cast<models::SignalId>(i);
}

QImage render_overview(const models::ProcessModel& model, std::span<const float> doi,
                       std::int64_t data_now_ns, QSize size,
                       const models::display::SdofSettings& settings,
                       const Calibration& calibration) {
    SignalOverview overview(model, settings, calibration);
    return overview.render_still(doi, data_now_ns, size);
}

}  // namespace fovea::instruments::sdof
