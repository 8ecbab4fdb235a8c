#pragma once
// What the window may see of a running session, and the one way it acts on it.
//
// Reads are of things that never change while the session lives (project, registry,
// alarm rules, the sources) or that are made to be read from another thread while the
// engine writes: the process model's rings (lock-free, sequence-checked), immutable
// snapshots of the alarms and of the DOI (swapped pointers), the engine's and the
// sources' counters. Commands (the operator's alarm actions, and the pointer, focus
// region and pins as a FocusInput) are queued for the engine thread, which takes them
// at its next tick; nothing here waits for the engine.
//
// Widgets depend on this and not on Engine, AlarmEngine, DoiStage or Session, so a
// replay can swap the session behind the same window (MainWindow::set_session). The
// window's sources are compiled with FOVEA_SESSION_VIEW_ONLY, under which
// runtime/engine.h and runtime/alarms/alarm_engine.h refuse to be included.
// Thread contract: every member from any thread; the view outlives no session.

#include <cstddef>
#include <memory>
#include <vector>

#include "adapters/source.h"
#include "models/process_model.h"
#include "models/signal_registry.h"
#include "runtime/alarms/rule.h"
#include "runtime/alarms/snapshot.h"
#include "runtime/doi/snapshot.h"
#include "runtime/engine_stats.h"
#include "runtime/project.h"

namespace fovea::runtime {

class SessionView {
  public:
    virtual ~SessionView() = default;

    // Fixed for the session's life.
    virtual const Project& project() const = 0;
    virtual const models::SignalRegistry& registry() const = 0;
    virtual const std::vector<alarms::Rule>& alarm_rules() const = 0;  // AlarmView order
    virtual std::size_t source_count() const = 0;
    virtual const adapters::Source& source(std::size_t index) const = 0;  // status, clocks

    // Written by the engine thread, read lock-free.
    virtual const models::ProcessModel& model() const = 0;
    virtual std::shared_ptr<const alarms::AlarmSnapshot> alarm_snapshot() const = 0;
    virtual std::shared_ptr<const doi::DoiSnapshot> doi_snapshot() const = 0;
    virtual EngineStats engine_stats() const = 0;

    // Commands, queued for the engine thread. An alarm command's outcome shows in a
    // later alarm snapshot (commands_applied, commands_rejected, last_rejection).
    virtual void request(alarms::OperatorCommand command) = 0;
    // The newest screen state replaces the previous one; the DOI stage reads it at its
    // next step.
    virtual void set_focus(std::shared_ptr<const doi::FocusInput> focus) = 0;
    // Edit mode's [[group]]s (issue #20): the DOI stage computes its group DOIs for these
    // from its next step on, so a group index (DoiSnapshot::groups, FocusInput::groups)
    // is then an index into `groups`. The project() above stays as the session began.
    virtual void set_groups(std::vector<models::display::GroupConfig> groups) = 0;
};

}  // namespace fovea::runtime
