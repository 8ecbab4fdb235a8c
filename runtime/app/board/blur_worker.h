#pragma once
// The board's context blur off the GUI thread: a worker thread of its own composites
// each blurred frame the board prepared (BlurredFrame: the scene and every instrument
// already painted, because instruments cache on the thread that paints them) with
// semantic depth of field, draws the overlays, and hands the finished, immutable image
// back through a queued signal, as Qt's mandelbrot example and the volume panel do. So
// paintEvent only draws the last finished frame and never waits for a blur.
// The newest frame wins: at most one waits; a newer one replaces it. The blur's
// animation runs on the display times the frames carry, and its auto focus (all sharp
// once the operator is idle, 6.5) on the operator's activity they carry.
// Thread contract: construction, submit(), waiting() and destruction on the GUI thread;
// composited() from any thread; frame_ready is emitted on the worker thread (connect
// it with the default connection: it is queued to the receiver's thread). The
// destructor lets a frame in flight finish, drops a waiting one, and joins.

#include <QImage>
#include <QObject>
#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <mutex>
#include <optional>
#include <thread>

#include "instruments/sdof/board_blur.h"
#include "instruments/sdof/settings.h"
#include "runtime/app/board/board_painter.h"

namespace fovea::runtime::app::board {

class BlurWorker final : public QObject {
    Q_OBJECT
  public:
    struct Job {
        BlurredFrame frame;
        std::optional<models::display::SdofSettings> settings;      // when they changed
        std::optional<instruments::sdof::Calibration> calibration;  // when it changed
        std::int64_t activity_ns = -1;    // the operator's last input (display time); -1: none
        std::int64_t display_now_ns = 0;  // the blur's animation clock
        std::uint64_t epoch = 0;  // handed back with the frame (the receiver drops old ones)
    };

    BlurWorker(const models::display::SdofSettings& settings,
               const instruments::sdof::Calibration& calibration);
    ~BlurWorker() override;
    BlurWorker(const BlurWorker&) = delete;
    BlurWorker& operator=(const BlurWorker&) = delete;

    void submit(Job job);
    // A frame is waiting for the worker (it is busy with an earlier one).
    bool waiting() const;
    // Frames composited so far.
    std::uint64_t composited() const { return composited_.load(std::memory_order_relaxed); }
    // Tests: runs on the worker thread just before each frame is composited.
    void set_before_composite(std::function<void()> hook);

  Q_SIGNALS:
    void frame_ready(QImage frame, quint64 epoch, double composite_ms);

  private:
    void run();

    instruments::sdof::BoardBlur blur_;  // the worker thread's only
    mutable std::mutex mutex_;
    std::condition_variable wake_;
    std::optional<Job> waiting_;              // guarded by mutex_
    std::function<void()> before_composite_;  // guarded by mutex_
    bool quit_ = false;                       // guarded by mutex_
    std::atomic<std::uint64_t> composited_{0};
    std::thread thread_;  // last: started once everything it uses exists
};

}  // namespace fovea::runtime::app::board
