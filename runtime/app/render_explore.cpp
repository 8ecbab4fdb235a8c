#include "runtime/app/render_explore.h"

#include <QImage>
#include <QPainter>
#include <algorithm>
#include <vector>

#include <fmt/format.h>

#include "instruments/explore/brush.h"
#include "instruments/explore/brush_eval.h"
#include "instruments/explore/panel/plot_labels.h"
#include "instruments/explore/plot_renderer.h"
#include "runtime/app/cli.h"
#include "runtime/app/explore_items.h"
#include "runtime/session.h"

namespace fovea::runtime::app {

namespace explore = instruments::explore;

int render_explore_panel(const ExploreRender& r, const ReplayLogs& logs) {
    auto opened = runtime::Session::open(r.project, {.sources_from_logs = true});
    if (!opened) {
        fmt::print(stderr, "{}", opened.error().str());
        return kInputError;
    }
    const runtime::Project project = (*opened)->project();
    if (project.brushes.empty()) {
        fmt::print(stderr, "{}: error: --panel explore: the project has no [[brush]]\n",
                   project.file.string());
        return kInputError;
    }
    std::vector<explore::BrushNode> brushes;
    std::vector<std::string> signals, names;
    for (const auto& b : project.brushes) {
        auto parsed = explore::parse_brush(b.expr);  // the loader checked the syntax
        if (!parsed) return kInputError;
        for (const std::string& s : explore::brush_signals(*parsed))
            if (std::find(signals.begin(), signals.end(), s) == signals.end()) signals.push_back(s);
        brushes.push_back(std::move(*parsed));
        names.push_back(b.name);
    }
    auto items = replay_items(std::move(*opened), logs, signals, 100'000'000);
    if (!items) {
        fmt::print(stderr, "fovea render: {}\n", items.error());
        return kInputError;
    }
    const explore::ItemTable& table = items->table;
    std::vector<float> doi(table.size(), 0.0f);
    for (std::size_t k = 0; k < brushes.size(); ++k) {
        const auto bound = explore::BoundBrush::bind(brushes[k], table);
        if (!bound) {
            fmt::print(stderr, "{}: [[brush]] '{}': {}\n", project.file.string(), names[k],
                       bound.error().str());
            return kInputError;
        }
        const std::vector<float> part = bound->evaluate(table);
        for (std::size_t i = 0; i < doi.size(); ++i) doi[i] = std::min(1.0f, doi[i] + part[i]);
    }

    explore::PlotRequest request;
    request.table = &table;
    request.doi = doi;
    for (std::size_t c = 0; c < table.column_count(); ++c) request.axes.push_back({c});
    request.width = static_cast<int>(std::lround(r.size.width * r.dpr));
    request.height = static_cast<int>(std::lround(r.size.height * r.dpr));
    request.margins.bottom = 48;
    explore::PlotRenderer renderer;
    explore::Image plot;
    renderer.render(request, plot);
    QImage image = explore::to_qimage(plot);
    {
        QPainter painter(&image);
        const auto geometry = explore::plot_geometry(request.width, request.height,
                                                     request.axes.size(), request.margins);
        const auto maps = explore::axis_maps(table, request.axes, request.mapping);
        explore::paint_plot_labels(
            painter, geometry, table, request.axes, maps, request.style,
            {.brushes = names,
             .current_item = table.item_at(r.cursor_ns),
             .caption = fmt::format("{:.3f} s, {} items", static_cast<double>(r.cursor_ns) * 1e-9,
                                    table.size())});
    }
    image.setDevicePixelRatio(r.dpr);
    if (!image.save(QString::fromStdString(r.out), "PNG")) {
        fmt::print(stderr, "fovea render: cannot write '{}'\n", r.out);
        return kInputError;
    }
    fmt::print(stderr, "fovea render: {} at {:.3f} s, {} items on {} axes, {} brushes\n", r.out,
               static_cast<double>(r.cursor_ns) * 1e-9, table.size(), table.column_count(),
               brushes.size());
    return items->clean ? kOk : kInputError;
}

}  // namespace fovea::runtime::app
