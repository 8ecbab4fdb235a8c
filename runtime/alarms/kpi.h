#pragma once
// Alarm system performance after EEMUA 191 (3rd ed., section 6 and annex: "alarms per
// 10 minutes", floods, chattering, standing alarms) as rolling counts over data time.
//
//  - rate: annunciations (an alarm reaching the operator unacknowledged: activation,
//    re-alarm, or coming back from shelving/suppression while active) in the last
//    window (10 minutes by default), its peak, and the average per window so far;
//  - flood: begins when the window holds more than flood_start annunciations, ends when
//    it holds fewer than flood_end; the first alarm of the flood (the oldest
//    annunciation in the window when it began) is the first-out;
//  - chattering: an alarm annunciated chatter_count times within chatter_window.
// Windows are half-open, (t - window, t]: an annunciation at a leaves at a + window,
// exactly, so the result does not depend on how often the tracker is advanced.
// Pure and single-threaded: the alarm engine drives it on the engine thread.

#include <cstdint>
#include <deque>
#include <limits>
#include <vector>

#include "runtime/alarms/alarm_config.h"
#include "runtime/alarms/rule.h"

namespace fovea::runtime::alarms {

struct KpiEvent {
    enum class Kind : std::uint8_t { FloodStart, FloodEnd, FirstOut, ChatterStart, ChatterEnd };
    Kind kind;
    std::int64_t t_ns;
    std::uint32_t rule;   // FirstOut, Chatter*: the alarm
    std::uint32_t count;  // annunciations in the window (flood) or the alarm's chatter count
};

struct KpiView {
    std::uint64_t annunciated = 0;  // since start
    std::uint32_t in_window = 0;    // in the last kpi window
    std::uint32_t peak_in_window = 0;
    double average_per_window = 0.0;  // annunciated / (observed time / window)
    std::int64_t observed_ns = 0;     // data time since the first callback
    bool flood = false;
    std::int64_t flood_since_ns = 0;
    std::uint32_t first_out_rule = kNoRule;  // of the current or last flood
    std::uint32_t floods = 0;
    std::int64_t time_in_flood_ns = 0;  // closed floods plus the current one
    std::uint32_t chattering_now = 0;   // alarms chattering now
    std::uint32_t chattered = 0;        // alarms that chattered at some time
};

class KpiTracker {
  public:
    KpiTracker(const AlarmSettings& settings, std::size_t rules);

    static constexpr std::int64_t kNever = std::numeric_limits<std::int64_t>::max();

    // Call in time order. Expire first: advance(t) before annunciated(..., t).
    void annunciated(std::uint32_t rule, std::int64_t t_ns, std::vector<KpiEvent>& out);
    // Earliest time something leaves a window (kNever: nothing will).
    std::int64_t next_expiry() const;
    // Applies every expiry at or before t_ns, stamping events with their exact times.
    void advance(std::int64_t t_ns, std::vector<KpiEvent>& out);
    void observe(std::int64_t t_ns);  // data time seen (for the average)

    bool chattering(std::uint32_t rule) const { return chattering_[rule]; }
    bool flood() const { return flood_; }
    std::uint64_t annunciations(std::uint32_t rule) const { return per_rule_[rule]; }
    KpiView view(std::int64_t now_ns) const;

    // A checkpoint file's (runtime/checkpoint_file.cpp): every member but the settings,
    // read into a tracker built from the same settings.
    template <class Archive>
    void serialize(Archive& ar, unsigned) {
        ar& window_& chatter_& chatter_count_& chattering_& chattered_& per_rule_& annunciated_&
            peak_& chattering_now_& chattered_total_& flood_& flood_since_& first_out_& floods_&
                closed_flood_ns_& started_& first_t_& last_t_;
    }

  private:
    struct Entry {
        std::int64_t t_ns;
        std::uint32_t rule;
        template <class Archive>
        void serialize(Archive& ar, unsigned) {
            ar& t_ns& rule;
        }
    };
    AlarmSettings settings_;
    std::deque<Entry> window_;   // annunciations in the KPI window
    std::deque<Entry> chatter_;  // annunciations in the chatter window
    std::vector<std::uint32_t> chatter_count_;
    std::vector<char> chattering_;
    std::vector<char> chattered_;
    std::vector<std::uint64_t> per_rule_;
    std::uint64_t annunciated_ = 0;
    std::uint32_t peak_ = 0;
    std::uint32_t chattering_now_ = 0;
    std::uint32_t chattered_total_ = 0;
    bool flood_ = false;
    std::int64_t flood_since_ = 0;
    std::uint32_t first_out_ = kNoRule;
    std::uint32_t floods_ = 0;
    std::int64_t closed_flood_ns_ = 0;
    bool started_ = false;
    std::int64_t first_t_ = 0;
    std::int64_t last_t_ = 0;
};

}  // namespace fovea::runtime::alarms
