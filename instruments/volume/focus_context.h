#pragma once
// Focus+context for the volume (thesis sections 1.4 and 2.3.3, Table 2.1): each object
// may be linked to signals; its degree of interest (DOI, in [0, 1], computed elsewhere
// from those signals) picks its focus or its context style, and the change is a smooth
// cross-fade over `transition_ns`. A selected object is highlighted (lighter colour,
// more opacity, section 1.4.3) for `highlight_ns`, fading out.
// Time is passed in. Thread contract: one owner thread (the GUI or a test); looks()
// returns plain data for the renderer.

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "instruments/volume/style.h"

namespace fovea::instruments::volume {

struct FocusContextSettings {
    std::int64_t transition_ns = 400'000'000;   // context <-> focus cross-fade
    std::int64_t highlight_ns = 1'000'000'000;  // selection highlight
    float focus_on = 0.5f;                      // DOI at or above: focus
    float focus_off = 0.4f;                     // DOI at or below: context (hysteresis in between)
};

class FocusContext {
  public:
    // `base`: one style per object, used by objects that are not linked.
    explicit FocusContext(std::vector<ObjectStyle> base, FocusContextSettings settings = {});

    // Object `object` switches between these two styles by its DOI (starts in context).
    void link(int object, ObjectStyle focus, ObjectStyle context,
              std::vector<std::string> signals = {});
    bool linked(int object) const;
    const std::vector<std::string>& signals(int object) const;
    void set_style(int object, ObjectStyle style);  // the base style of an unlinked object
    const ObjectStyle& base_style(int object) const {
        return objects_.at(static_cast<std::size_t>(object)).base;
    }

    void set_doi(int object, float doi);
    // Every linked object takes the highest DOI of its signals (a fuzzy OR, as the DOI
    // sources combine), whatever order they come in. `doi_of` gives a signal's DOI, or
    // nullopt when it has none yet; an object none of whose signals has one keeps its DOI.
    void set_signal_doi(const std::function<std::optional<float>(std::string_view)>& doi_of);
    float doi(int object) const { return objects_.at(static_cast<std::size_t>(object)).doi; }
    void select(int object, std::int64_t now_ns);

    // Advances transitions to `now_ns` (never backwards).
    void step(std::int64_t now_ns);
    // What to render at the time of the last step().
    std::vector<ObjectLook> looks() const;
    // Whether a transition or highlight is still running (keep rendering).
    bool animating() const;
    float focus_weight(int object) const {
        return objects_.at(static_cast<std::size_t>(object)).weight;
    }
    std::size_t size() const { return objects_.size(); }

  private:
    struct Entry {
        ObjectStyle base, focus, context;
        bool is_linked = false;
        std::vector<std::string> signals;
        float doi = 0.0f;
        bool in_focus = false;
        float weight = 0.0f;  // 0 context .. 1 focus, as shown
        std::int64_t selected_at = -1;
    };
    FocusContextSettings settings_;
    std::vector<Entry> objects_;
    std::int64_t now_ = 0;
    bool started_ = false;
};

// The selection highlight applied to a style, h in [0, 1].
ObjectStyle highlighted(ObjectStyle s, float h);

}  // namespace fovea::instruments::volume
