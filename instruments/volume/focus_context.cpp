#include "instruments/volume/focus_context.h"

#include <algorithm>
#include <cassert>

#include <glm/common.hpp>

namespace fovea::instruments::volume {

FocusContext::FocusContext(std::vector<ObjectStyle> base, FocusContextSettings settings)
    : settings_(settings) {
    objects_.resize(base.size());
    for (std::size_t i = 0; i < base.size(); ++i) objects_[i].base = std::move(base[i]);
}

void FocusContext::link(int object, ObjectStyle focus, ObjectStyle context,
                        std::vector<std::string> signals) {
    Entry& e = objects_.at(static_cast<std::size_t>(object));
    e.focus = std::move(focus);
    e.context = std::move(context);
    e.is_linked = true;
    e.signals = std::move(signals);
}

bool FocusContext::linked(int object) const {
    return objects_.at(static_cast<std::size_t>(object)).is_linked;
}

const std::vector<std::string>& FocusContext::signals(int object) const {
    return objects_.at(static_cast<std::size_t>(object)).signals;
}

void FocusContext::set_style(int object, ObjectStyle style) {
    objects_.at(static_cast<std::size_t>(object)).base = std::move(style);
}

void FocusContext::set_signal_doi(
    const std::function<std::optional<float>(std::string_view)>& doi_of) {
    for (std::size_t o = 0; o < objects_.size(); ++o) {
        std::optional<float> highest;
        for (const std::string& signal : objects_[o].signals)
            if (const auto doi = doi_of(signal)) highest = std::max(highest.value_or(0.0f), *doi);
        if (highest) set_doi(static_cast<int>(o), *highest);
    }
}

void FocusContext::set_doi(int object, float doi) {
    Entry& e = objects_.at(static_cast<std::size_t>(object));
    e.doi = std::clamp(doi, 0.0f, 1.0f);
    // Hysteresis: a DOI hovering at the threshold does not make the style flicker.
    if (e.doi >= settings_.focus_on)
        e.in_focus = true;
    else if (e.doi <= settings_.focus_off)
        e.in_focus = false;
}

void FocusContext::select(int object, std::int64_t now_ns) {
    objects_.at(static_cast<std::size_t>(object)).selected_at = now_ns;
}

void FocusContext::step(std::int64_t now_ns) {
    if (!started_) {
        started_ = true;
        now_ = now_ns;
    }
    const std::int64_t dt = std::max<std::int64_t>(now_ns - now_, 0);
    now_ = std::max(now_, now_ns);
    const float delta = settings_.transition_ns > 0
                            ? static_cast<float>(dt) / static_cast<float>(settings_.transition_ns)
                            : 1.0f;
    for (Entry& e : objects_) {
        const float target = e.in_focus ? 1.0f : 0.0f;
        e.weight = e.weight < target ? std::min(target, e.weight + delta)
                                     : std::max(target, e.weight - delta);
    }
}

std::vector<ObjectLook> FocusContext::looks() const {
    std::vector<ObjectLook> out;
    out.reserve(objects_.size());
    for (const Entry& e : objects_) {
        ObjectLook look;
        if (e.is_linked) {
            // Smoothstep on the linear ramp: the fade starts and ends gently.
            const float w = e.weight * e.weight * (3.0f - 2.0f * e.weight);
            look.a = e.context;
            look.b = e.focus;
            look.mix = w;
        } else {
            look.a = e.base;
        }
        if (e.selected_at >= 0 && now_ >= e.selected_at &&
            now_ - e.selected_at < settings_.highlight_ns) {
            const float h = 1.0f - static_cast<float>(now_ - e.selected_at) /
                                       static_cast<float>(settings_.highlight_ns);
            look.a = highlighted(look.a, h);
            if (look.mix > 0.0f) look.b = highlighted(look.b, h);
        }
        out.push_back(std::move(look));
    }
    return out;
}

bool FocusContext::animating() const {
    for (const Entry& e : objects_) {
        if (e.weight != (e.in_focus ? 1.0f : 0.0f)) return true;
        if (e.selected_at >= 0 && now_ - e.selected_at < settings_.highlight_ns) return true;
    }
    return false;
}

ObjectStyle highlighted(ObjectStyle s, float h) {
    h = std::clamp(h, 0.0f, 1.0f);
    s.visible = true;
    s.colour = glm::mix(s.colour, glm::vec3(1.0f), 0.6f * h);
    s.opacity = s.opacity + (1.0f - s.opacity) * h;
    s.dvr_alpha = s.dvr_alpha + (std::max(s.dvr_alpha, 0.6f) - s.dvr_alpha) * h;
    return s;
}

}  // namespace fovea::instruments::volume
