#include "adapters/sparkplug/payload.h"

#include <cmath>
#include <limits>

#include <google/protobuf/arena.h>

#include "sparkplug_b.pb.h"

namespace fovea::adapters::sparkplug {

namespace pb = org::eclipse::tahu::protobuf;
using models::Quality;
using models::QualityReason;
using models::Severity;

namespace {

constexpr std::int64_t kNsPerMs = 1'000'000;
// Property keys (payload.h).
constexpr const char* kQuality = "Quality";
constexpr const char* kTimestampNanos = "timestampNanos";
constexpr const char* kUnit = "engUnit";
constexpr const char* kLow = "engLow";
constexpr const char* kHigh = "engHigh";
constexpr const char* kPeriod = "expectedPeriodNs";
constexpr const char* kDescription = "description";

// Splits Fovea's nanoseconds into the wire's milliseconds and the remainder; times
// before the epoch cannot be sent (uint64), so they are clamped to it.
std::uint64_t to_ms(std::int64_t t_ns, std::uint32_t& nanos) {
    if (t_ns < 0) t_ns = 0;
    nanos = static_cast<std::uint32_t>(t_ns % kNsPerMs);
    return static_cast<std::uint64_t>(t_ns / kNsPerMs);
}

void add_property(pb::Payload_PropertySet& set, const char* key, DataType type,
                  const auto& assign) {
    set.add_keys(key);
    pb::Payload_PropertyValue* v = set.add_values();
    v->set_type(static_cast<std::uint32_t>(type));
    assign(*v);
}

void write_properties(const Metric& m, std::uint32_t nanos, pb::Payload_Metric& out) {
    const bool any = nanos != 0 || !m.quality.is_good() || m.unit || m.low || m.high ||
                     m.period_ns || m.description;
    if (!any) return;
    pb::Payload_PropertySet& set = *out.mutable_properties();
    if (!m.quality.is_good())
        add_property(set, kQuality, DataType::Int32, [&](auto& v) {
            v.set_int_value(static_cast<std::uint32_t>(opc_quality(m.quality)));
        });
    if (nanos != 0)
        add_property(set, kTimestampNanos, DataType::UInt32,
                     [&](auto& v) { v.set_int_value(nanos); });
    if (m.unit)
        add_property(set, kUnit, DataType::String, [&](auto& v) { v.set_string_value(*m.unit); });
    if (m.low)
        add_property(set, kLow, DataType::Double, [&](auto& v) { v.set_double_value(*m.low); });
    if (m.high)
        add_property(set, kHigh, DataType::Double, [&](auto& v) { v.set_double_value(*m.high); });
    if (m.period_ns)
        add_property(set, kPeriod, DataType::UInt64,
                     [&](auto& v) { v.set_long_value(static_cast<std::uint64_t>(*m.period_ns)); });
    if (m.description)
        add_property(set, kDescription, DataType::String,
                     [&](auto& v) { v.set_string_value(*m.description); });
}

void write_value(const WireValue& value, pb::Payload_Metric& out) {
    std::visit(
        [&](const auto& v) {
            using T = std::decay_t<decltype(v)>;
            if constexpr (std::is_same_v<T, std::uint32_t>) out.set_int_value(v);
            if constexpr (std::is_same_v<T, std::uint64_t>) out.set_long_value(v);
            if constexpr (std::is_same_v<T, float>) out.set_float_value(v);
            if constexpr (std::is_same_v<T, double>) out.set_double_value(v);
            if constexpr (std::is_same_v<T, bool>) out.set_boolean_value(v);
            if constexpr (std::is_same_v<T, std::string>) out.set_string_value(v);
        },
        value);
}

std::optional<double> property_number(const pb::Payload_PropertyValue& v) {
    switch (v.value_case()) {
        case pb::Payload_PropertyValue::kIntValue:
            return numeric_value(WireValue{v.int_value()},
                                 v.type() == static_cast<std::uint32_t>(DataType::Int32)
                                     ? DataType::Int32
                                     : DataType::UInt32);
        case pb::Payload_PropertyValue::kLongValue:
            return numeric_value(WireValue{v.long_value()},
                                 v.type() == static_cast<std::uint32_t>(DataType::Int64)
                                     ? DataType::Int64
                                     : DataType::UInt64);
        case pb::Payload_PropertyValue::kFloatValue:
            return v.float_value();
        case pb::Payload_PropertyValue::kDoubleValue:
            return v.double_value();
        default:
            return std::nullopt;
    }
}

// Reads the properties Fovea knows; others are left alone (a peer may send its own).
void read_properties(const pb::Payload_PropertySet& set, Metric& m, std::int64_t& nanos) {
    const int n = std::min(set.keys_size(), set.values_size());
    for (int i = 0; i < n; ++i) {
        const std::string& key = set.keys(i);
        const pb::Payload_PropertyValue& v = set.values(i);
        const auto number = property_number(v);
        if (key == kQuality && number) {
            m.quality = from_opc_quality(static_cast<std::int64_t>(*number));
        } else if (key == kTimestampNanos && number && *number >= 0 && *number < kNsPerMs) {
            nanos = static_cast<std::int64_t>(*number);
        } else if (key == kUnit && v.has_string_value()) {
            m.unit = v.string_value();
        } else if (key == kLow && number) {
            m.low = *number;
        } else if (key == kHigh && number) {
            m.high = *number;
        } else if (key == kPeriod && number && *number >= 0) {
            m.period_ns = static_cast<std::int64_t>(*number);
        } else if (key == kDescription && v.has_string_value()) {
            m.description = v.string_value();
        }
    }
}

WireValue read_value(const pb::Payload_Metric& m) {
    switch (m.value_case()) {
        case pb::Payload_Metric::kIntValue:
            return m.int_value();
        case pb::Payload_Metric::kLongValue:
            return m.long_value();
        case pb::Payload_Metric::kFloatValue:
            return m.float_value();
        case pb::Payload_Metric::kDoubleValue:
            return m.double_value();
        case pb::Payload_Metric::kBooleanValue:
            return m.boolean_value();
        case pb::Payload_Metric::kStringValue:
            return m.string_value();
        default:  // bytes, data sets, templates, extensions: not a signal's value
            return std::monostate{};
    }
}

// A payload's messages (one per metric, its properties and their keys) come from one
// arena, freed at once: an NDATA of 1000 metrics was some 5000 heap allocations and
// frees each way (the control room's ingest profile, docs/deployment.md).
google::protobuf::ArenaOptions arena_options() {
    google::protobuf::ArenaOptions o;
    o.start_block_size = 64 * 1024;
    o.max_block_size = 1024 * 1024;
    return o;
}

// Milliseconds that fit Fovea's int64 nanoseconds (until the year 2262).
constexpr std::uint64_t kMaxMs =
    static_cast<std::uint64_t>(std::numeric_limits<std::int64_t>::max() / kNsPerMs - 1);

}  // namespace

bool is_numeric(DataType t) {
    return (t >= DataType::Int8 && t <= DataType::Boolean);
}

std::string_view to_string(DataType t) {
    static constexpr std::string_view names[] = {
        "Unknown", "Int8",  "Int16",  "Int32",   "Int64",  "UInt8",    "UInt16", "UInt32",
        "UInt64",  "Float", "Double", "Boolean", "String", "DateTime", "Text"};
    const auto i = static_cast<std::size_t>(t);
    return i < std::size(names) ? names[i] : "another type";
}

std::optional<double> numeric_value(const WireValue& v, DataType type) {
    switch (type) {
        case DataType::Int8:
        case DataType::Int16:
        case DataType::Int32:
            if (const auto* i = std::get_if<std::uint32_t>(&v))
                return static_cast<double>(static_cast<std::int32_t>(*i));
            return std::nullopt;
        case DataType::UInt8:
        case DataType::UInt16:
        case DataType::UInt32:
            if (const auto* i = std::get_if<std::uint32_t>(&v)) return static_cast<double>(*i);
            return std::nullopt;
        case DataType::Int64:
            if (const auto* i = std::get_if<std::uint64_t>(&v))
                return static_cast<double>(static_cast<std::int64_t>(*i));
            return std::nullopt;
        case DataType::UInt64:
            if (const auto* i = std::get_if<std::uint64_t>(&v)) return static_cast<double>(*i);
            return std::nullopt;
        case DataType::Float:
            if (const auto* f = std::get_if<float>(&v)) return static_cast<double>(*f);
            return std::nullopt;
        case DataType::Double:
            if (const auto* d = std::get_if<double>(&v)) return *d;
            return std::nullopt;
        case DataType::Boolean:
            if (const auto* b = std::get_if<bool>(&v)) return *b ? 1.0 : 0.0;
            return std::nullopt;
        default:
            return std::nullopt;
    }
}

void encode(const Payload& payload, std::string& out) {
    google::protobuf::Arena arena(arena_options());
    pb::Payload& message = *google::protobuf::Arena::CreateMessage<pb::Payload>(&arena);
    std::uint32_t unused_nanos = 0;
    if (payload.t_ns) message.set_timestamp(to_ms(*payload.t_ns, unused_nanos));
    if (payload.seq) message.set_seq(*payload.seq);
    message.mutable_metrics()->Reserve(static_cast<int>(payload.metrics.size()));
    for (const Metric& m : payload.metrics) {
        pb::Payload_Metric& wire = *message.add_metrics();
        if (!m.name.empty()) wire.set_name(m.name);
        if (m.alias) wire.set_alias(*m.alias);
        std::uint32_t nanos = 0;
        if (m.t_ns) wire.set_timestamp(to_ms(*m.t_ns, nanos));
        if (m.datatype != DataType::Unknown)
            wire.set_datatype(static_cast<std::uint32_t>(m.datatype));
        if (m.is_historical) wire.set_is_historical(true);
        if (m.is_null) wire.set_is_null(true);
        write_properties(m, nanos, wire);
        if (!m.is_null) write_value(m.value, wire);
    }
    out.clear();
    message.SerializeToString(&out);
}

std::string encode(const Payload& payload) {
    std::string out;
    encode(payload, out);
    return out;
}

models::Expected<Payload, std::string> decode(std::span<const std::uint8_t> bytes) {
    if (bytes.size() > static_cast<std::size_t>(std::numeric_limits<int>::max()))
        return models::unexpected(std::string("payload larger than 2 GiB"));
    google::protobuf::Arena arena(arena_options());
    pb::Payload& message = *google::protobuf::Arena::CreateMessage<pb::Payload>(&arena);
    if (!message.ParseFromArray(bytes.data(), static_cast<int>(bytes.size())))
        return models::unexpected(
            "not a Sparkplug B payload (" + std::to_string(bytes.size()) +
            " bytes that protobuf cannot parse: truncated, or a field of the wrong wire type)");
    Payload payload;
    if (message.has_timestamp()) {
        if (message.timestamp() > kMaxMs)
            return models::unexpected("payload timestamp " + std::to_string(message.timestamp()) +
                                      " ms is out of range");
        payload.t_ns = static_cast<std::int64_t>(message.timestamp()) * kNsPerMs;
    }
    if (message.has_seq()) payload.seq = message.seq();
    payload.metrics.reserve(static_cast<std::size_t>(message.metrics_size()));
    for (const pb::Payload_Metric& wire : message.metrics()) {
        Metric& m = payload.metrics.emplace_back();
        if (wire.has_name()) m.name = wire.name();
        if (wire.has_alias()) m.alias = wire.alias();
        if (wire.has_datatype()) m.datatype = static_cast<DataType>(wire.datatype());
        m.is_historical = wire.is_historical();
        m.is_null = wire.is_null();
        std::int64_t nanos = 0;
        if (wire.has_properties()) read_properties(wire.properties(), m, nanos);
        if (wire.has_timestamp()) {
            if (wire.timestamp() > kMaxMs)
                return models::unexpected("metric timestamp " + std::to_string(wire.timestamp()) +
                                          " ms is out of range");
            m.t_ns = static_cast<std::int64_t>(wire.timestamp()) * kNsPerMs + nanos;
        }
        if (!m.is_null) m.value = read_value(wire);
    }
    return payload;
}

std::int32_t opc_quality(Quality q) {
    switch (q.severity) {
        case Severity::Good:
            return 0xC0;
        case Severity::Uncertain:
            switch (q.reason) {
                case QualityReason::Stale:
                case QualityReason::LastUsable:
                    return 0x44;  // last usable value
                case QualityReason::EngineeringUnitsExceeded:
                    return 0x54;  // EU units exceeded
                case QualityReason::Transient:
                    return 0x58;  // sub-normal
                default:
                    return 0x40;
            }
        case Severity::Bad:
            switch (q.reason) {
                case QualityReason::ConfigurationError:
                    return 0x04;
                case QualityReason::DeviceFailure:
                    return 0x0C;
                case QualityReason::SensorFailure:
                    return 0x10;
                case QualityReason::NoCommunication:
                    return 0x18;  // comm failure
                case QualityReason::NotAvailable:
                    return 0x1C;  // out of service: the source provides no value
                default:
                    return 0x00;
            }
    }
    return 0x00;
}

Quality from_opc_quality(std::int64_t code) {
    const std::int64_t status = code & 0xFC;  // the limit bits (LL) say nothing here
    if ((status & 0xC0) == 0xC0) return Quality::good();
    if ((status & 0xC0) == 0x40) {
        switch (status) {
            case 0x44:
                return Quality::uncertain(QualityReason::LastUsable);
            case 0x54:
                return Quality::uncertain(QualityReason::EngineeringUnitsExceeded);
            case 0x58:
                return Quality::uncertain(QualityReason::Transient);
            default:
                return {Severity::Uncertain, QualityReason::None};
        }
    }
    switch (status) {
        case 0x04:
            return Quality::bad(QualityReason::ConfigurationError);
        case 0x08:  // not connected
        case 0x18:  // comm failure
            return Quality::bad(QualityReason::NoCommunication);
        case 0x0C:
            return Quality::bad(QualityReason::DeviceFailure);
        case 0x10:
            return Quality::bad(QualityReason::SensorFailure);
        case 0x1C:
            return Quality::bad(QualityReason::NotAvailable);
        default:
            return {Severity::Bad, QualityReason::None};
    }
}

}  // namespace fovea::adapters::sparkplug
