#include "runtime/authoring/log_survey.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include <fmt/format.h>

#include "adapters/can/log_reader.h"

namespace fovea::runtime::authoring {

namespace can = adapters::can;

namespace {

// The median gap of one message's frames when they come regularly until `log_end` (the
// last frame of the logs), else 0.
std::int64_t regular_period(std::vector<std::int64_t>& times, std::int64_t log_end) {
    if (times.size() < kMinFramesForPeriod) return 0;
    std::sort(times.begin(), times.end());  // several logs may interleave
    std::vector<std::int64_t> gaps;
    gaps.reserve(times.size() - 1);
    for (std::size_t i = 1; i < times.size(); ++i) gaps.push_back(times[i] - times[i - 1]);
    auto at = [&](double q) {
        auto nth =
            gaps.begin() + static_cast<std::ptrdiff_t>(q * static_cast<double>(gaps.size() - 1));
        std::nth_element(gaps.begin(), nth, gaps.end());
        return *nth;
    };
    const std::int64_t median = at(0.5);
    const std::int64_t p90 = at(0.9);
    const std::int64_t longest = *std::max_element(gaps.begin(), gaps.end());
    // A burst (the frames of one NMEA 2000 fast packet, 10 ms apart) is no period: its
    // stale alarm would have fired in the log itself, at the first pause or after the
    // last frame.
    if (median <= 0 || p90 > 2 * median || longest > kMaxGapInPeriods * median ||
        log_end - times.back() > kMaxGapInPeriods * median)
        return 0;
    return median;
}

}  // namespace

models::Expected<LogSurvey, models::Diagnostics> survey_logs(
    can::Decoder& decoder, std::span<const std::filesystem::path> logs,
    models::Diagnostics& warnings) {
    LogSurvey survey;
    survey.messages.resize(decoder.message_count());
    survey.signals.resize(decoder.signal_count());
    std::vector<std::vector<std::int64_t>> times(decoder.message_count());
    std::int64_t log_end = std::numeric_limits<std::int64_t>::min();
    std::vector<can::DecodedValue> values(decoder.max_signals());
    std::array<can::CanFrame, 512> batch;
    models::Diagnostics errors;
    for (const auto& path : logs) {
        auto reader = can::open_log(path);
        if (!reader) {
            errors.add(reader.error());
            continue;
        }
        while (const std::size_t n = (*reader)->read(batch)) {
            const auto& names = (*reader)->bus_names();
            for (std::size_t f = 0; f < n; ++f) {
                const can::CanFrame& frame = batch[f];
                ++survey.frames;
                log_end = std::max(log_end, frame.t_ns);
                const int message = decoder.find(frame);
                const std::size_t decoded = decoder.decode(frame, values);
                if (message < 0) {
                    const std::pair<std::uint32_t, bool> id{frame.id, frame.extended()};
                    if (!frame.error() && survey.unmatched.size() < kUnmatchedKept &&
                        std::find(survey.unmatched.begin(), survey.unmatched.end(), id) ==
                            survey.unmatched.end())
                        survey.unmatched.push_back(id);
                    continue;
                }
                ++survey.matched;
                if (frame.bus < names.size()) ++survey.matched_on[names[frame.bus]];
                ++survey.messages[static_cast<std::size_t>(message)].frames;
                times[static_cast<std::size_t>(message)].push_back(frame.t_ns);
                for (std::size_t i = 0; i < decoded; ++i) {
                    const double v = values[i].value;
                    if (!std::isfinite(v)) continue;
                    SignalSurvey& s = survey.signals[values[i].signal];
                    s.min = s.values == 0 ? v : std::min(s.min, v);
                    s.max = s.values == 0 ? v : std::max(s.max, v);
                    ++s.values;
                }
            }
        }
        for (const auto& name : (*reader)->bus_names())
            if (std::find(survey.interfaces.begin(), survey.interfaces.end(), name) ==
                survey.interfaces.end())
                survey.interfaces.push_back(name);
        warnings.append((*reader)->diagnostics());
        if (const auto error = (*reader)->io_error())
            errors.error(path.string(), 0, 0,
                         fmt::format("reading the log failed part way: {}", error.message()));
    }
    if (errors.has_errors()) return models::unexpected(std::move(errors));
    for (std::size_t m = 0; m < times.size(); ++m)
        survey.messages[m].period_ns = regular_period(times[m], log_end);
    return survey;
}

}  // namespace fovea::runtime::authoring
