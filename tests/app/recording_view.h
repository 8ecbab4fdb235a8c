#pragma once
// A SessionView in front of a real session that records every command the window sends
// before passing it on: what a test sees of the GUI's command path.
// Thread contract: as SessionView; the records are for the test's thread.

#include <memory>
#include <utility>
#include <vector>

#include "runtime/session_view.h"

namespace fovea::testing {

class RecordingView final : public runtime::SessionView {
  public:
    explicit RecordingView(runtime::SessionView& session) : session_(session) {}

    const runtime::Project& project() const override { return session_.project(); }
    const models::SignalRegistry& registry() const override { return session_.registry(); }
    const std::vector<runtime::alarms::Rule>& alarm_rules() const override {
        return session_.alarm_rules();
    }
    std::size_t source_count() const override { return session_.source_count(); }
    const adapters::Source& source(std::size_t index) const override {
        return session_.source(index);
    }
    const models::ProcessModel& model() const override { return session_.model(); }
    std::shared_ptr<const runtime::alarms::AlarmSnapshot> alarm_snapshot() const override {
        return session_.alarm_snapshot();
    }
    std::shared_ptr<const runtime::doi::DoiSnapshot> doi_snapshot() const override {
        return session_.doi_snapshot();
    }
    runtime::EngineStats engine_stats() const override { return session_.engine_stats(); }

    void request(runtime::alarms::OperatorCommand command) override {
        requests.push_back(command);
        session_.request(std::move(command));
    }
    void set_focus(std::shared_ptr<const runtime::doi::FocusInput> focus) override {
        focus_posted.push_back(focus);
        session_.set_focus(std::move(focus));
    }
    void set_groups(std::vector<models::display::GroupConfig> groups) override {
        session_.set_groups(std::move(groups));
    }

    std::vector<runtime::alarms::OperatorCommand> requests;
    std::vector<std::shared_ptr<const runtime::doi::FocusInput>> focus_posted;

  private:
    runtime::SessionView& session_;
};

}  // namespace fovea::testing
