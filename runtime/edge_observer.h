#pragma once
// `fovea edge`: what the engine accepts, and what the alarm engine journals, handed to
// the Sparkplug edge publisher (adapters/sparkplug/edge_publisher.h).
// Thread contract: engine thread only (an EngineObserver and a JournalListener).

#include <span>

#include <fmt/format.h>

#include "adapters/sparkplug/edge_publisher.h"
#include "runtime/alarms/journal.h"
#include "runtime/engine.h"

namespace fovea::runtime {

class EdgeObserver final : public EngineObserver, public alarms::JournalListener {
  public:
    EdgeObserver(adapters::sparkplug::EdgePublisher& publisher,
                 const std::vector<alarms::Rule>& rules, const models::SignalRegistry& registry)
        : publisher_(publisher), rules_(rules), registry_(registry) {}

    void on_samples(std::span<const models::Sample> samples) override {
        publisher_.publish(samples);
    }
    // The same row the --alarms journal writes (journal.h).
    void on_journal(const alarms::JournalEntry& entry) override {
        fmt::memory_buffer row;
        alarms::JournalCsvWriter::format_row(row, entry, rules_, registry_);
        publisher_.publish_alarm(fmt::to_string(row));
    }

  private:
    adapters::sparkplug::EdgePublisher& publisher_;
    const std::vector<alarms::Rule>& rules_;
    const models::SignalRegistry& registry_;
};

}  // namespace fovea::runtime
