#include "models/quality.h"

#include <string>

namespace fovea::models {

std::string_view to_string(Severity s) {
    switch (s) {
        case Severity::Good:
            return "good";
        case Severity::Uncertain:
            return "uncertain";
        case Severity::Bad:
            return "bad";
    }
    return "invalid";
}

std::string_view to_string(QualityReason r) {
    switch (r) {
        case QualityReason::None:
            return "none";
        case QualityReason::Stale:
            return "stale";
        case QualityReason::LastUsable:
            return "last_usable";
        case QualityReason::EngineeringUnitsExceeded:
            return "out_of_range";
        case QualityReason::Transient:
            return "transient";
        case QualityReason::NoCommunication:
            return "no_communication";
        case QualityReason::SensorFailure:
            return "sensor_failure";
        case QualityReason::ConfigurationError:
            return "configuration_error";
        case QualityReason::DeviceFailure:
            return "device_failure";
        case QualityReason::NotAvailable:
            return "not_available";
    }
    return "invalid";
}

std::string format_quality(Quality q) {
    std::string out(to_string(q.severity));
    if (q.reason != QualityReason::None) {
        out += '/';
        out += to_string(q.reason);
    }
    return out;
}

}  // namespace fovea::models
