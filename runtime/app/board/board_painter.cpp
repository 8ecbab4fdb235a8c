#include "runtime/app/board/board_painter.h"

#include <algorithm>
#include <cmath>
#include <numeric>

#include <QPainterPath>

#include "instruments/sdof/board_blur.h"
#include "instruments/style.h"

#include "runtime/app/gui/palette.h"

namespace fovea::runtime::app::board {

namespace {

using gui::Colours;

void paint_wireframe(QPainter& p, QSizeF size, const models::scene::Mesh& mesh,
                     const models::scene::OrbitCamera& camera) {
    if (mesh.edges.empty()) return;
    const glm::vec2 screen(static_cast<float>(size.width()), static_cast<float>(size.height()));
    const models::scene::Projector projector(camera, screen);
    std::vector<models::scene::ScreenPoint> points(mesh.vertices.size());
    std::transform(mesh.vertices.begin(), mesh.vertices.end(), points.begin(),
                   [&](const glm::vec3& v) { return projector.project(v); });
    // Context, not focus: a thin, muted line, fainter with depth.
    const float near = camera.distance - mesh.bounds().radius();
    const float span = std::max(2.0f * mesh.bounds().radius(), 1e-3f);
    QPen pen(Colours::context());
    pen.setWidthF(1.0);
    pen.setCosmetic(true);
    for (const auto& e : mesh.edges) {
        const auto& a = points[e[0]];
        const auto& b = points[e[1]];
        if (!a.in_front || !b.in_front) continue;
        const float depth = (a.depth + b.depth) * 0.5f;
        const float fade = std::clamp((depth - near) / span, 0.0f, 1.0f);
        QColor c = Colours::context();
        c.setAlphaF(0.55f - 0.35f * fade);
        pen.setColor(c);
        p.setPen(pen);
        p.drawLine(QPointF(a.pixel.x, a.pixel.y), QPointF(b.pixel.x, b.pixel.y));
    }
}

// The backdrop over its pixels as the camera shows them: a 2D board is seen straight on
// (plan_camera), so its corners' projections span the picture.
void paint_backdrop(QPainter& p, QSizeF size, const Backdrop& backdrop,
                    const models::scene::OrbitCamera& camera) {
    const glm::vec2 screen(static_cast<float>(size.width()), static_cast<float>(size.height()));
    const models::scene::Projector projector(camera, screen);
    const auto top_left = projector.project({0.0f, 0.0f, 0.0f});
    const auto bottom_right = projector.project({static_cast<float>(backdrop.size.width()),
                                                 static_cast<float>(backdrop.size.height()), 0.0f});
    const QRectF target(QPointF(top_left.pixel.x, top_left.pixel.y),
                        QPointF(bottom_right.pixel.x, bottom_right.pixel.y));
    p.save();
    p.setRenderHint(QPainter::SmoothPixmapTransform, true);
    p.drawImage(target.normalized(), backdrop.muted);
    p.restore();
}

// The anchor dot: a circle, or a diamond when the group is in alarm (shape twin of
// the colour), and the leader line to the instrument. An anchor the model hides from the
// camera keeps its colour and shape but is drawn hollow with a dashed leader: hidden is
// said by form, not by a muted colour, since ISA-101 keeps colour for state and an
// alarm behind the model must stay as salient as one in front of it.
void paint_anchor(QPainter& p, const layouts::PlacedInstrument& placed, models::AlarmPriority alarm,
                  bool hidden) {
    if (!placed.anchored || !placed.anchor.on_screen) return;
    const QColor colour = alarm == models::AlarmPriority::None
                              ? Colours::context()
                              : instruments::style::alarm_color(alarm);
    if (placed.leader.drawn) {
        QPen pen(colour, alarm == models::AlarmPriority::None ? 1.0 : 1.6,
                 hidden ? Qt::DashLine : Qt::SolidLine);
        pen.setCosmetic(true);
        p.setPen(pen);
        p.drawLine(QPointF(placed.leader.from.x, placed.leader.from.y),
                   QPointF(placed.leader.to.x, placed.leader.to.y));
    }
    const QPointF c(placed.anchor.pixel.x, placed.anchor.pixel.y);
    if (hidden) {
        QPen outline(colour, 1.2);
        outline.setCosmetic(true);
        p.setPen(outline);
        p.setBrush(Qt::NoBrush);
    } else {
        p.setPen(Qt::NoPen);
        p.setBrush(colour);
    }
    if (alarm == models::AlarmPriority::None) {
        p.drawEllipse(c, 3.0, 3.0);
    } else {
        QPainterPath diamond;
        diamond.moveTo(c + QPointF(0, -5));
        diamond.lineTo(c + QPointF(5, 0));
        diamond.lineTo(c + QPointF(0, 5));
        diamond.lineTo(c + QPointF(-5, 0));
        diamond.closeSubpath();
        p.drawPath(diamond);
    }
}

// A pin: a small filled circle on a stem at the instrument's top-right corner.
void paint_pin(QPainter& p, const QRectF& r) {
    const QPointF head = r.topRight() + QPointF(-7, 7);
    p.setPen(QPen(Colours::text(), 1.2));
    p.drawLine(head, head + QPointF(-5, 5));
    p.setBrush(Colours::text());
    p.drawEllipse(head, 3.0, 3.0);
}

void paint_lens(QPainter& p, const layouts::FocusArea& lens) {
    QPen pen(Colours::dim_text(), 1.0, Qt::DashLine);
    pen.setCosmetic(true);
    p.setPen(pen);
    p.setBrush(Qt::NoBrush);
    p.drawEllipse(QPointF(lens.centre.x, lens.centre.y), lens.outer_radius, lens.outer_radius);
}

void paint_fit_warning(QPainter& p, QSizeF size) {
    const QString text =
        QStringLiteral("Not every instrument fits: showing lower levels of detail");
    p.setPen(Colours::low());
    p.drawText(QRectF(0, size.height() - 24, size.width(), 20), Qt::AlignCenter,
               QStringLiteral("! ") + text);
}

void paint_scene(QPainter& p, QSizeF size, const BoardPaintInput& in) {
    p.fillRect(QRectF(QPointF(0, 0), size), Colours::background());
    p.setRenderHint(QPainter::Antialiasing, true);
    p.setRenderHint(QPainter::TextAntialiasing, true);
    if (in.content.backdrop) paint_backdrop(p, size, *in.content.backdrop, in.camera);
    paint_wireframe(p, size, in.content.mesh, in.camera);
    const std::size_t n = std::min(in.content.groups.size(), in.frame.instruments.size());
    std::vector<std::optional<glm::vec3>> anchors(n);
    for (std::size_t g = 0; g < n; ++g) anchors[g] = in.content.groups[g].anchor;
    const std::vector<char>& hidden = in.content.occlusion.hidden(in.camera, anchors);
    for (std::size_t g = 0; g < n; ++g)
        paint_anchor(p, in.frame.instruments[g], in.inputs.group_alarm(g), hidden[g] != 0);
}

// Low interest first, so the focus is drawn on top wherever two still touch.
std::vector<std::size_t> paint_order(const BoardPaintInput& in) {
    std::vector<std::size_t> order(std::min(in.content.groups.size(), in.frame.instruments.size()));
    std::iota(order.begin(), order.end(), 0);
    std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
        return in.frame.instruments[a].doi < in.frame.instruments[b].doi;
    });
    return order;
}

QRectF instrument_rect(const BoardPaintInput& in, std::size_t g) {
    const auto& r = in.frame.instruments[g].rect;
    return {r.x, r.y, r.w, r.h};
}

void paint_instrument(QPainter& p, const BoardPaintInput& in, std::size_t g, const QRectF& rect) {
    auto& tree = *in.content.groups[g].tree;
    const auto frame = in.inputs.frame(g);
    const auto level = static_cast<std::size_t>(std::max(0, in.frame.instruments[g].level));
    const LevelTransition tr = g < in.transitions.size() ? in.transitions[g] : LevelTransition{};
    if (tr.from >= 0 && tr.t < 1.0 && static_cast<std::size_t>(tr.from) != level)
        tree.paint_transition(p, rect, frame, static_cast<std::size_t>(tr.from), level, tr.t);
    else
        tree.paint(p, rect, frame, level);
}

// Each instrument in a layer of its own with a margin its blur can spread into, low
// interest first (the compositor draws the blurred ones first, the sharp ones over them).
InstrumentLayers paint_layers(const BoardPaintInput& in, qreal dpr, int margin) {
    InstrumentLayers out;
    const std::vector<std::size_t> order = paint_order(in);
    out.images.reserve(order.size());
    for (std::size_t g : order) {
        const QRectF rect = instrument_rect(in, g);
        const QPoint origin(static_cast<int>(std::floor(rect.x() * dpr)) - margin,
                            static_cast<int>(std::floor(rect.y() * dpr)) - margin);
        const QSize pixels(static_cast<int>(std::ceil(rect.width() * dpr)) + 2 * margin + 1,
                           static_cast<int>(std::ceil(rect.height() * dpr)) + 2 * margin + 1);
        QImage& layer = out.images.emplace_back(pixels, QImage::Format_RGBA8888_Premultiplied);
        layer.fill(Qt::transparent);
        layer.setDevicePixelRatio(dpr);
        {
            QPainter p(&layer);
            p.setRenderHint(QPainter::Antialiasing, true);
            p.setRenderHint(QPainter::TextAntialiasing, true);
            p.translate(-QPointF(origin) / dpr);
            paint_instrument(p, in, g, rect);
        }
        out.origins.push_back(origin);
        out.doi.push_back(in.frame.instruments[g].doi);
    }
    return out;
}

void draw_overlays(QImage& image, QSizeF size, const BoardOverlays& overlays) {
    QPainter p(&image);
    p.setRenderHint(QPainter::Antialiasing, true);
    paint_overlays(p, size, overlays);
}

}  // namespace

std::vector<instruments::sdof::InstrumentLayer> InstrumentLayers::views() const {
    std::vector<instruments::sdof::InstrumentLayer> layers;
    layers.reserve(images.size());
    for (std::size_t i = 0; i < images.size(); ++i)
        layers.push_back({&images[i], origins[i], doi[i]});
    return layers;
}

BoardOverlays overlays_of(const BoardPaintInput& in) {
    BoardOverlays o;
    for (std::size_t g = 0; g < std::min(in.pinned.size(), in.frame.instruments.size()); ++g)
        if (in.pinned[g]) o.pins.push_back(instrument_rect(in, g));
    o.lens = in.lens;
    o.fit_notice = !in.frame.fits || in.frame.fallbacks > 0 || in.frame.budget_scale < 1.0f;
    return o;
}

void paint_overlays(QPainter& p, QSizeF size, const BoardOverlays& overlays) {
    for (const QRectF& pinned : overlays.pins) paint_pin(p, pinned);
    if (overlays.lens) paint_lens(p, *overlays.lens);
    if (overlays.fit_notice) paint_fit_warning(p, size);
}

int layer_margin(const models::display::SdofSettings& settings) {
    return static_cast<int>(std::ceil(settings.blur.max_blur * 3.0f));
}

void paint_board(QPainter& p, QSizeF size, const BoardPaintInput& in) {
    paint_scene(p, size, in);
    for (std::size_t g : paint_order(in)) paint_instrument(p, in, g, instrument_rect(in, g));
    paint_overlays(p, size, overlays_of(in));
}

void paint_board(QImage& image, QSizeF size, const BoardPaintInput& in) {
    if (!in.blur || !in.blur->settings().board) {
        QPainter p(&image);
        paint_board(p, size, in);
        return;
    }
    {
        QPainter p(&image);
        paint_scene(p, size, in);
    }
    const InstrumentLayers layers =
        paint_layers(in, image.devicePixelRatio(), layer_margin(in.blur->settings()));
    in.blur->draw_still(image, layers.views());
    draw_overlays(image, size, overlays_of(in));
}

BlurredFrame prepare_blurred_frame(QSizeF size, qreal dpr, const BoardPaintInput& in,
                                   const models::display::SdofSettings& settings) {
    BlurredFrame frame;
    frame.size = size;
    frame.board = QImage((size * dpr).toSize(), QImage::Format_ARGB32_Premultiplied);
    frame.board.setDevicePixelRatio(dpr);
    {
        QPainter p(&frame.board);
        paint_scene(p, size, in);
    }
    frame.layers = paint_layers(in, dpr, layer_margin(settings));
    frame.overlays = overlays_of(in);
    return frame;
}

void finish_blurred_frame(BlurredFrame& frame, instruments::sdof::BoardBlur& blur,
                          std::int64_t display_now_ns) {
    blur.draw(frame.board, frame.layers.views(), display_now_ns);
    draw_overlays(frame.board, frame.size, frame.overlays);
}

}  // namespace fovea::runtime::app::board
