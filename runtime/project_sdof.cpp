// [sdof]: semantic depth of field (thesis chapter 6) for the signal overview panel and,
// if asked, the board: the blur function (t, h, b_max), its animation and auto-focus,
// and the compositor's passes and reduced-resolution threshold. The calibration of the
// display (least visible blur, least visible difference) is the user's setting, not the
// project's.

#include <fmt/format.h>

#include "runtime/detail/project_sections.h"

namespace fovea::runtime::detail {

void read_sdof(TomlReader& top, Project& p, const LoadContext& ctx) {
    const toml::table* t = top.table("sdof");
    if (!t) return;
    TomlReader r(*t, "[sdof]", ctx.file, ctx.diagnostics);
    SdofSettings& s = p.sdof;
    s.where = r.where();
    s.present = true;
    s.enabled = r.boolean("enabled").value_or(s.enabled);
    s.board = r.boolean("board").value_or(s.board);
    if (auto v = r.number("threshold")) {
        if (*v < 0.0 || *v > 1.0)
            r.error(*t->get("threshold"), "'threshold' in [sdof] is a relevance, from 0 to 1");
        else
            s.blur.threshold = static_cast<float>(*v);
    }
    if (auto v = r.number("step")) {
        if (*v < 0.0 || *v > 64.0)
            r.error(*t->get("step"), "'step' in [sdof] must be a blur of 0 to 64 pixels");
        else
            s.blur.step = static_cast<float>(*v);
    }
    if (auto v = r.number("max_blur")) {
        if (*v <= 0.0 || *v > 256.0)
            r.error(*t->get("max_blur"),
                    "'max_blur' in [sdof] must be a blur of more than 0 and at most 256 pixels");
        else
            s.blur.max_blur = static_cast<float>(*v);
    }
    if (s.blur.max_blur < s.blur.step) {
        const toml::node* at = t->get("max_blur") ? t->get("max_blur") : t->get("step");
        r.error(at ? *at : *t,
                fmt::format("'max_blur' in [sdof] ({} px) must be at least 'step' ({} px)",
                            s.blur.max_blur, s.blur.step));
    }
    if (auto d = r.duration("transition")) s.transition_ns = *d;
    s.auto_focus = r.boolean("auto_focus").value_or(s.auto_focus);
    if (auto d = r.duration("auto_focus_after")) {
        if (*d <= 0)
            r.error(*t->get("auto_focus_after"),
                    "'auto_focus_after' in [sdof] must be longer than zero");
        else
            s.auto_focus_after_ns = *d;
    }
    if (auto d = r.duration("window")) {
        if (*d <= 0)
            r.error(*t->get("window"), "'window' in [sdof] must be longer than zero");
        else
            s.window_ns = *d;
    }
    if (auto n = r.integer("passes")) {
        if (*n < 1 || *n > 3)
            r.error(*t->get("passes"),
                    "'passes' in [sdof] must be 1 (box), 2 (triangle) or 3 (close to a Gaussian)");
        else
            s.passes = static_cast<int>(*n);
    }
    if (auto v = r.number("reduce_above")) {
        if (*v < 0.0)
            r.error(*t->get("reduce_above"),
                    "'reduce_above' in [sdof] must be 0 (never) or a blur in pixels");
        else
            s.reduce_above = static_cast<float>(*v);
    }
    r.finish();
}

}  // namespace fovea::runtime::detail
