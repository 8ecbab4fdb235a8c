#pragma once
// A running project: the signal registry built from its sources and declarations, the
// sources themselves, the engine and its thread. What `fovea run` and the window share;
// the window sees it only as a SessionView (runtime/session_view.h).
// Thread contract: create/start/stop from one (the owning) thread; the SessionView
// members from any thread.

#include <chrono>
#include <condition_variable>
#include <filesystem>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <vector>

#include "adapters/source.h"
#include "models/diagnostic.h"
#include "models/expected.h"
#include "models/signal_registry.h"
#include "runtime/alarms/alarm_engine.h"
#include "runtime/clock.h"
#include "runtime/doi/doi_stage.h"
#include "runtime/engine.h"
#include "runtime/engine_thread.h"
#include "runtime/project.h"
#include "runtime/session_view.h"

namespace fovea::runtime {

class LateDataJournal;

struct SessionOptions {
    std::optional<double> sim_speed;   // overrides every sim bus's speed (0: full speed)
    std::int64_t sim_duration_ns = 0;  // stop simulators after this much data time (0: never)
    std::size_t queue_capacity = std::size_t{1} << 20;
    // Record live CAN buses into this folder (fovea run --record); overrides [record] dir.
    std::optional<std::filesystem::path> record_dir;
    // Replay: buses and devices define their signals but produce nothing; the caller
    // adds the log sources with add_source(). Data time follows the logs.
    bool sources_from_logs = false;
};

class Session final : public SessionView {
  public:
    // Builds the registry and the sources and checks every signal the project names.
    // Nothing is started; a failed create() leaves nothing behind.
    static models::Expected<std::unique_ptr<Session>, models::Diagnostics> create(
        const Project& project, const SessionOptions& options);
    // What every command that runs a project starts with: loads the project file, checks
    // it, and creates its session (not started). The errors of both steps, located.
    static models::Expected<std::unique_ptr<Session>, models::Diagnostics> open(
        const std::filesystem::path& project_file, const SessionOptions& options);
    ~Session() override;

    const Project& project() const override { return project_; }
    const models::SignalRegistry& registry() const override { return registry_; }
    Engine& engine() { return *engine_; }
    const Clock& clock() const { return *clock_; }
    const std::vector<std::unique_ptr<adapters::Source>>& sources() const { return sources_; }
    // The alarm engine and the DOI stage, engine observers from create() on.
    alarms::AlarmEngine& alarms() { return *alarms_; }
    doi::DoiStage& doi() { return *doi_; }
    // SessionView: what the window reads, and its commands (to the alarm engine and the
    // DOI stage).
    const std::vector<alarms::Rule>& alarm_rules() const override { return alarms_->rules(); }
    std::size_t source_count() const override { return sources_.size(); }
    const adapters::Source& source(std::size_t index) const override { return *sources_[index]; }
    const models::ProcessModel& model() const override { return engine_->model(); }
    std::shared_ptr<const alarms::AlarmSnapshot> alarm_snapshot() const override {
        return alarms_->snapshot();
    }
    std::shared_ptr<const doi::DoiSnapshot> doi_snapshot() const override {
        return doi_->snapshot();
    }
    EngineStats engine_stats() const override { return engine_->stats(); }
    void request(alarms::OperatorCommand command) override { alarms_->request(std::move(command)); }
    void set_focus(std::shared_ptr<const doi::FocusInput> focus) override {
        doi_->set_focus(std::move(focus));
    }
    void set_groups(std::vector<models::display::GroupConfig> groups) override {
        doi_->set_groups(groups);
    }

    // Before start() only (a replay's log sources).
    void add_source(std::unique_ptr<adapters::Source> source);

    // Observers must be added before start().
    void start();
    // Stops the sources, then lets the engine process everything they delivered.
    void stop();
    // Every source is finite and has delivered everything.
    bool finished() const;
    // Live buses or devices: data time is wall time, and the sources never finish.
    bool live() const { return live_; }

    // Owning thread, after start(): blocks until every source has finished, until
    // `stop_waiting()` holds (checked at the start and after each wake()), or until
    // `deadline`. True unless the deadline came first. Uses no CPU while it waits:
    // finishing sources and wake() notify it.
    bool wait_finished(std::chrono::steady_clock::time_point deadline =
                           std::chrono::steady_clock::time_point::max(),
                       const std::function<bool()>& stop_waiting = {});
    // Any thread (not a signal handler): makes wait_finished() check again (an interrupt,
    // a replay that reached its pause).
    void wake();

  private:
    explicit Session(Project project);

    Project project_;
    models::SignalRegistry registry_;
    std::vector<std::unique_ptr<adapters::Source>> sources_;
    std::unique_ptr<Clock> clock_;
    std::unique_ptr<Engine> engine_;
    std::unique_ptr<EngineThread> engine_thread_;
    std::unique_ptr<alarms::AlarmEngine> alarms_;
    std::unique_ptr<doi::DoiStage> doi_;
    std::unique_ptr<LateDataJournal> late_data_;  // with Sparkplug buses
    bool started_ = false;
    bool live_ = false;
    std::mutex wake_mutex_;
    std::condition_variable woken_;
};

}  // namespace fovea::runtime
