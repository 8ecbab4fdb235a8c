#pragma once
// The sample log, the CSV Fovea writes with `--samples` (SampleLogWriter) and replays
// (SampleLogSource), one row per sample after a header line:
//   time,signal,value,unit,quality
//   12.345678,engine_speed,812.5,rpm,good
// time: data time in seconds with six decimals, exact (no floating point on the way);
// value: shortest round-trip form; quality: as models::format_quality() writes it
// ("uncertain/stale"). A session whose samples can arrive late (a Sparkplug bus: store
// and forward) writes a sixth field, `arrival`, which says "late" on a sample that
// arrived late and is empty on the others:
//   time,signal,value,unit,quality,arrival
//   12.345678,car7.engine_speed,812.5,rpm,good,
//   3.000000,car7.engine_speed,790,rpm,good,late
// Readers take both headers; every row has its header's number of fields. Fields are
// quoted (RFC 4180) only when they hold a comma, a quote or a line break. Both
// directions of every field are here, so that the writer and the reader cannot drift
// apart. Any thread.

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <fmt/format.h>

#include "models/quality.h"

namespace fovea::adapters::replay {

inline constexpr std::string_view kSampleLogHeader = "time,signal,value,unit,quality";
inline constexpr std::string_view kSampleLogArrivalHeader =
    "time,signal,value,unit,quality,arrival";
inline constexpr std::string_view kLateArrival = "late";
// Field positions in a row.
enum SampleLogColumn : std::size_t {
    kTimeColumn,
    kSignalColumn,
    kValueColumn,
    kUnitColumn,
    kQualityColumn,
    kSampleLogColumns,  // without the arrival field
    kArrivalColumn = kSampleLogColumns,
    kSampleLogArrivalColumns
};

// Whether a log says how each sample arrived (its header's sixth field).
enum class ArrivalColumn : bool { Without, With };
// The number of fields a row has under `header`; nullopt: not a sample log's header.
std::optional<std::size_t> sample_log_fields(std::string_view header);

// "12.345678": t_ns in seconds, six decimals (rounded to the microsecond).
void append_seconds(fmt::memory_buffer& out, std::int64_t t_ns);
// "12.345678" (up to nine decimals, optionally negative) to ns, exactly.
std::optional<std::int64_t> parse_seconds(std::string_view text);

// A CSV field, quoted only when it must be.
void append_csv_field(fmt::memory_buffer& out, std::string_view field);
// Splits one line into RFC 4180 fields; `columns` gets the 1-based column where each
// field starts (for located messages). False: an unterminated or misplaced quote.
bool split_csv(std::string_view line, std::vector<std::string>& fields, std::vector<int>& columns);

// The inverse of models::format_quality().
std::optional<models::Quality> parse_quality(std::string_view text);

}  // namespace fovea::adapters::replay
