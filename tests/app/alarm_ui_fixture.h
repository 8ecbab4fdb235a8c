#pragma once
// The demo scenario for the alarm widgets: the demo project in a Session with the
// simulator at full speed up to a data time, every sample processed, then the session's
// threads stopped so the test thread owns the engine. Operator commands still go
// through AlarmEngine::request() exactly as the window sends them; advance() lets the
// engine take them by stepping it forward in data time (AlarmEngine drains its request
// queue at every tick), as the engine thread would.
//
// The expected alarm states come from the alarm engine's golden journal of the same
// scenario (tests/alarms/golden/demo_journal.csv), read at test time.

#include <gtest/gtest.h>

#include <QApplication>
#include <QFont>
#include <QImage>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <sstream>
#include <string>
#include <thread>

#include "runtime/alarms/alarm_state.h"
#include "runtime/app/gui/alarm_feed.h"
#include "runtime/app/gui/palette.h"
#include "runtime/project.h"
#include "runtime/session.h"
#include "tests/support/golden.h"
#include "tests/support/qt_application.h"

// gtest prints QStrings as text.
inline void PrintTo(const QString& s, std::ostream* os) {
    *os << '"' << s.toStdString() << '"';
}

namespace fovea::runtime::app::gui::testing {

namespace fs = std::filesystem;
inline constexpr std::int64_t kMs = 1'000'000;
inline constexpr std::int64_t kS = 1'000'000'000;

inline QApplication& application() {
    static QApplication* app = [] {
        QApplication* a = &fovea::testing::qt_application("alarm_ui_tests");
        a->setStyle("Fusion");
        a->setPalette(control_room_palette());
        a->setFont(QFont("DejaVu Sans", 10));
        return a;
    }();
    return *app;
}

inline runtime::Project demo_project() {
    auto p = runtime::load_project(fs::path(FOVEA_SOURCE_DIR) / "models/demo/demo.toml");
    if (!p) throw std::runtime_error(p.error().str());
    return std::move(*p);
}

class DemoAlarms {
  public:
    // The demo vehicle at full speed until data time `at`.
    explicit DemoAlarms(std::int64_t at, runtime::Project project = demo_project()) {
        application();
        runtime::SessionOptions options;
        options.sim_speed = 0.0;
        options.sim_duration_ns = at;
        auto created = runtime::Session::create(project, options);
        if (!created) throw std::runtime_error(created.error().str());
        session_ = std::move(*created);
        session_->start();
        while (!session_->finished()) std::this_thread::sleep_for(std::chrono::milliseconds(2));
        session_->stop();  // everything delivered is processed; the engine is ours now
        feed_ = std::make_unique<AlarmFeed>(*session_);
        feed_->set_operator_name("tester");
        feed_->update(data_time());
    }

    runtime::Session& session() { return *session_; }
    AlarmFeed& feed() { return *feed_; }
    std::int64_t data_time() { return session_->engine().stats().data_time_ns; }
    const runtime::alarms::AlarmView& view(const std::string& alarm) {
        return feed_->snapshot().alarms.at(rule(alarm));
    }
    std::uint32_t rule(const std::string& alarm) {
        const auto r = session_->alarms().find(alarm);
        if (!r) throw std::runtime_error("no alarm " + alarm);
        return *r;
    }
    // Moves data time on by `dt` without new data (inputs go stale after 3 periods),
    // which lets the alarm engine take queued commands, then updates the feed.
    void advance(std::int64_t dt = kMs) {
        session_->engine().step(data_time() + dt);
        feed_->update(data_time());
    }

  private:
    std::unique_ptr<runtime::Session> session_;
    std::unique_ptr<AlarmFeed> feed_;
};

// Each alarm's state at data time `t` by the golden journal (normal when it has no row).
inline std::map<std::string, runtime::alarms::AlarmState> journal_states_at(std::int64_t t) {
    const fs::path path = fs::path(FOVEA_SOURCE_DIR) / "tests/alarms/golden/demo_journal.csv";
    std::ifstream in(path);
    if (!in) throw std::runtime_error("cannot read " + path.string());
    std::map<std::string, runtime::alarms::AlarmState> states;
    std::string line;
    std::getline(in, line);  // header: time,signal,rule,from,to,...
    while (std::getline(in, line)) {
        std::vector<std::string> fields;
        std::stringstream row(line);
        for (std::string f; fields.size() < 5 && std::getline(row, f, ',');) fields.push_back(f);
        if (fields.size() < 5 || fields[2].empty()) continue;  // flood rows name no rule
        if (std::llround(std::stod(fields[0]) * 1e9) > t) break;
        for (std::size_t s = 0; s < runtime::alarms::kStateCount; ++s) {
            const auto state = static_cast<runtime::alarms::AlarmState>(s);
            if (runtime::alarms::to_string(state) == fields[4]) states[fields[2]] = state;
        }
    }
    return states;
}

// Pixels whose channels differ by more than 40 levels, as a fraction (1 when the sizes
// differ).
using ::fovea::testing::differing_fraction;

// Saves a picture to <build>/tests/alarm_ui_out/, only to look at.
inline void save_for_looking(const QImage& image, const std::string& name) {
    const fs::path out = fs::path(FOVEA_BINARY_DIR) / "tests/alarm_ui_out" / (name + ".png");
    fs::create_directories(out.parent_path());
    image.save(QString::fromStdString(out.string()));
}

// Saves the picture to <build>/tests/alarm_ui_out/ (to look at) and compares it with
// tests/app/golden/NAME.png by the policy of tests/support/golden_policy.h
// (FOVEA_UPDATE_GOLDEN=1 rewrites the golden file).
inline void expect_matches_golden(const QImage& image, const std::string& name) {
    const fs::path out = fs::path(FOVEA_BINARY_DIR) / "tests/alarm_ui_out" / (name + ".png");
    EXPECT_GOLDEN_IMAGE(
        image, {.golden = fs::path(FOVEA_SOURCE_DIR) / "tests/app/golden" / (name + ".png"),
                .shown = out});
    if (std::getenv("FOVEA_ZOOM")) {  // 3x tiles of 400 px, for looking at the details
        for (int x = 0, i = 0; x < image.width(); x += 400, ++i)
            image.copy(x, 0, std::min(400, image.width() - x), std::min(240, image.height()))
                .scaled(1200, 720, Qt::KeepAspectRatio, Qt::FastTransformation)
                .save(QString::fromStdString(
                    (out.parent_path() / (name + "_zoom" + std::to_string(i) + ".png")).string()));
    }
}

}  // namespace fovea::runtime::app::gui::testing
