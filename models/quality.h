#pragma once
// Data quality of a sample, after OPC UA Part 8 (StatusCode severity) with the
// sub-codes a process monitor needs to explain *why* a value is not good.

#include <cstdint>
#include <string_view>

namespace fovea::models {

enum class Severity : std::uint8_t { Good = 0, Uncertain = 1, Bad = 2 };

enum class QualityReason : std::uint8_t {
    None = 0,
    Stale,  // Uncertain: no update within the expected period (OPC UA Uncertain_LastUsableValue's
            // cause)
    LastUsable,                // Uncertain: the source repeats its last usable value
    EngineeringUnitsExceeded,  // Uncertain: outside the signal's declared range
    Transient,                 // Uncertain: the device said it is busy; try again
    NoCommunication,           // Bad: link lost, device not answering
    SensorFailure,             // Bad: the source reports a failed sensor
    ConfigurationError,        // Bad: the map or database does not match the device
    DeviceFailure,             // Bad: the device answered with garbage or an internal error
    NotAvailable,  // Bad: the source says it has no value for it (J1939's "not available")
};

struct Quality {
    Severity severity = Severity::Good;
    QualityReason reason = QualityReason::None;

    static constexpr Quality good() { return {}; }
    static constexpr Quality uncertain(QualityReason r) { return {Severity::Uncertain, r}; }
    static constexpr Quality bad(QualityReason r) { return {Severity::Bad, r}; }

    constexpr bool is_good() const { return severity == Severity::Good; }
    constexpr bool is_bad() const { return severity == Severity::Bad; }
    friend constexpr bool operator==(Quality, Quality) = default;
};

std::string_view to_string(Severity s);
std::string_view to_string(QualityReason r);
// "good", "uncertain/stale", "bad/no_communication": stable text for CSV and journals.
std::string format_quality(Quality q);

}  // namespace fovea::models
