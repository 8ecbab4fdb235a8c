#pragma once
// SDOF on the board: the application paints each instrument into its own layer (a
// QImage, transparent around it) and lets this draw them over the board, context
// instruments blurred by their DOI and instruments in focus sharp and on top. The
// blur of every layer comes either from a DepthOfField (animated, auto-focus) or
// straight from a blur function (a still render).
// Thread contract: one thread at a time, the one that owns the compositor and the
// DepthOfField (in the window the board's blur worker, in a still render the caller);
// the images must not change during the call.

#include <cstdint>
#include <memory>
#include <span>

#include <QImage>
#include <QPoint>

#include "instruments/sdof/blur_function.h"
#include "instruments/sdof/compositor.h"
#include "instruments/sdof/depth_of_field.h"
#include "instruments/sdof/settings.h"

namespace fovea::instruments::sdof {

struct InstrumentLayer {
    const QImage* image = nullptr;  // best Format_RGBA8888_Premultiplied (others are converted)
    QPoint position;                // of the image's top-left pixel on the board
    float doi = 1.0f;               // relevance r in [0, 1]
};

// Draws the layers over `board` with blur[i] pixels of blur for layer i (missing
// entries are sharp). A board in another format is converted and converted back.
CompositeStats draw_instruments(QImage& board, std::span<const InstrumentLayer> layers,
                                std::span<const float> blur, Compositor& compositor);

// The same with each layer's blur taken from its DOI through `dof` at display time
// `now_ns` (keep calling while dof.animating()).
CompositeStats draw_instruments(QImage& board, std::span<const InstrumentLayer> layers,
                                DepthOfField& dof, std::int64_t now_ns, Compositor& compositor);

// A still picture: b = blur(doi), adapted to the calibration.
CompositeStats draw_instruments(QImage& board, std::span<const InstrumentLayer> layers,
                                const BlurFunction& blur, const Calibration& calibration,
                                Compositor& compositor);

// The board's SDOF as one object for the application: the compositor and the blur
// animation, configured by the project's [sdof] (settings.board switches it: off, every
// layer is drawn sharp, as the board would draw it without SDOF).
class BoardBlur {
  public:
    explicit BoardBlur(const models::display::SdofSettings& settings,
                       const Calibration& calibration = {});

    void set_settings(const models::display::SdofSettings& settings);
    void set_calibration(const Calibration& calibration);
    const models::display::SdofSettings& settings() const { return settings_; }
    void note_activity(std::int64_t display_now_ns) { dof_.note_activity(display_now_ns); }

    // One display tick: each layer blurred by its DOI, animated at `display_now_ns`.
    CompositeStats draw(QImage& board, std::span<const InstrumentLayer> layers,
                        std::int64_t display_now_ns);
    // A still picture (`fovea render`): no animation, no auto-focus.
    CompositeStats draw_still(QImage& board, std::span<const InstrumentLayer> layers);
    // True while a layer's blur is moving: keep redrawing.
    bool animating() const { return settings_.board && dof_.animating(); }

  private:
    models::display::SdofSettings settings_;
    Calibration calibration_;
    DepthOfField dof_;
    std::unique_ptr<Compositor> compositor_;  // remade when threads or passes change
};

}  // namespace fovea::instruments::sdof
