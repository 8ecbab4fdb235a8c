#pragma once
// Engine checkpoints (issue #21 item 2): the state of a session's engine, alarm engine and
// DOI stage at a data time, taken while a replay plays and restored into a fresh session
// of the same project, whose log source then continues from the logs' index
// (adapters::can::LogSourceConfig::resume). From there on the restored session gives the
// same journal rows, samples and snapshots as the replay that took the checkpoint.
//
// What a checkpoint holds: everything the further output depends on. The rules read
// their own state (newest values, rate histories, timers; all in the alarm state), not
// the rings; the rings keep `history_ns` before the checkpoint for what the window
// shows (board traces, overview sparklines: history_window()), and each signal's
// newest sample always.
// Thread contract: take_checkpoint() on the engine thread (from an observer's
// on_time() at a tick boundary) or while the session is stopped; restore_checkpoint()
// before the restoring session starts; Checkpointer's at_or_before() from any thread.

#include <cstdint>
#include <limits>
#include <memory>
#include <mutex>
#include <optional>
#include <vector>

#include "runtime/engine.h"
#include "runtime/session.h"

namespace fovea::runtime {

struct Checkpoint {
    std::int64_t t_ns = 0;  // data time: every sample before it is in, none at or after
    // The ring history before t_ns that `engine` holds (besides each signal's newest sample;
    // a kept checkpoint, runtime/checkpoint_file.h: 0). A window seeking to T restores one at
    // or before T - (history_window() - history_ns), so its rings are full at T.
    std::int64_t history_ns = 0;
    std::shared_ptr<const Engine::Saved> engine;
    std::shared_ptr<const alarms::AlarmEngine::Saved> alarms;
    std::shared_ptr<const doi::DoiStage::Saved> doi;
};

Checkpoint take_checkpoint(Session& session, std::int64_t history_ns);
// On a session of the same project, not started, that has processed nothing.
void restore_checkpoint(Session& session, const Checkpoint& checkpoint);

// How much ring history a checkpoint of `project` keeps: the longest a board group's
// trace or history ([[group]] and level history) or an overview sparkline ([sdof] window) looks
// back.
std::int64_t history_window(const Project& project);

// Takes a checkpoint every `every_ns` of data time while a session plays, at the first
// engine tick at or after each multiple. Add it to the engine after Session::create()
// (so after the alarm engine and the DOI stage, whose tick it then sees done). Memory
// stays bounded: beyond `max_count` checkpoints every other one goes and the spacing
// doubles, so a long log is covered end to end, more coarsely (leaner checkpoints added from
// a kept file do not count).
class Checkpointer final : public EngineObserver {
  public:
    struct Options {
        std::int64_t every_ns = 10'000'000'000;
        std::int64_t history_ns = 60'000'000'000;
        std::size_t max_count = 64;
        // The rings hold every sample from this data time on (a session restored from a
        // checkpoint: its time less its history): a checkpoint holds no more history than that.
        std::int64_t rings_from_ns = std::numeric_limits<std::int64_t>::min();
    };
    // `earlier`: checkpoints of another session of the same project and logs (a window's
    // replay before a seek back), kept beside the new ones.
    Checkpointer(Session& session, Options options, std::vector<Checkpoint> earlier = {});

    void on_time(std::int64_t t_ns) override;  // engine thread
    // Any thread: checkpoints of another replay of the same project and logs (a kept file's),
    // beside the taken ones. At a time both have, the one with more history stays; a
    // checkpoint taken later at a time that has a leaner one replaces it.
    void add(std::vector<Checkpoint> more);

    // Any thread: the latest checkpoint at or before t_ns; all of them, by time.
    std::optional<Checkpoint> at_or_before(std::int64_t t_ns) const;
    std::vector<Checkpoint> all() const;
    std::size_t size() const;

  private:
    // mutex_ held: every other checkpoint of this one's history or more goes (leaner ones,
    // added, stay and do not count).
    void thin_out();
    std::size_t own_count() const;       // mutex_ held
    void insert(Checkpoint checkpoint);  // mutex_ held

    Session& session_;
    const Options options_;
    const std::int64_t tick_ns_;
    std::int64_t every_ns_;
    std::int64_t next_;
    mutable std::mutex mutex_;
    std::vector<Checkpoint> taken_;  // by time, one per time; guarded by mutex_
};

}  // namespace fovea::runtime
