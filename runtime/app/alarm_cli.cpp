#include "runtime/app/alarm_cli.h"

#include <cerrno>
#include <cstring>

#include <fmt/format.h>

#include "runtime/duration.h"

namespace fovea::app {

std::unique_ptr<JournalFile> JournalFile::open(runtime::Session& session, const std::string& path,
                                               std::string& error) {
    std::unique_ptr<JournalFile> j(new JournalFile);
    j->file_ = path == "-" ? stdout : std::fopen(path.c_str(), "wb");
    if (!j->file_) {
        error = fmt::format("cannot write '{}': {}", path, std::strerror(errno));
        return nullptr;
    }
    j->writer_ = std::make_unique<alarms::JournalCsvWriter>(session.alarms().rules(),
                                                            session.registry(), j->file_);
    session.alarms().add_listener(*j->writer_);
    return j;
}

JournalFile::~JournalFile() {
    if (writer_) writer_->flush();
    if (file_ && file_ != stdout) std::fclose(file_);
}

bool JournalFile::finish() {
    return writer_->flush();
}

void print_alarm_summary(runtime::Session& session) {
    // The engine thread has stopped: its state is ours to read.
    auto& engine = session.alarms();
    engine.publish();
    const auto s = engine.snapshot();
    const auto& rules = engine.rules();
    std::size_t not_normal = 0;
    for (std::size_t r = 0; r < rules.size(); ++r) {
        const auto& v = s->alarms[r];
        if (v.state == alarms::AlarmState::Normal && !v.active) continue;
        ++not_normal;
        const double age =
            v.activated_ns >= 0 ? static_cast<double>(s->t_ns - v.activated_ns) * 1e-9 : 0.0;
        fmt::print(stderr, "fovea: alarm '{}' ({}): {}{}{}{}\n", rules[r].name,
                   runtime::to_string(rules[r].priority), alarms::to_string(v.state),
                   v.active ? fmt::format(", active for {:.1f} s", age) : "",
                   v.questionable ? ", questionable" : "", v.first_out ? ", first-out" : "");
    }
    const auto& k = s->kpis;
    const std::string window =
        runtime::format_duration(session.project().alarm_settings.kpi_window_ns);
    fmt::print(
        stderr,
        "fovea: alarms: {} rules, {} not normal; {} annunciated ({:.1f} per {}, peak {} in {}); "
        "{} flood(s), {:.1f} s in flood; {} chattered; {} standing ({} long-standing)\n",
        rules.size(), not_normal, k.annunciated, k.average_per_window, window, k.peak_in_window,
        window, k.floods, static_cast<double>(k.time_in_flood_ns) * 1e-9, k.chattered, s->standing,
        s->long_standing);
    if (s->shelving_write_errors)
        fmt::print(stderr, "fovea: alarms: {} shelving file writes failed, last: {}\n",
                   s->shelving_write_errors, s->last_shelving_error);
}

}  // namespace fovea::app
