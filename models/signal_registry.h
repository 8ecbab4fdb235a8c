#pragma once
// Names every signal of a project and gives it a dense id.
// Thread contract: filled while the project is loaded (one thread), then only read;
// reading a registry that no longer changes is safe from any thread.

#include <cstdint>
#include <limits>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

#include "models/expected.h"
#include "models/sample.h"

namespace fovea::models {

struct SignalInfo {
    std::string name;  // unique in the project, e.g. "coolant_temp"
    std::string unit;  // e.g. "degC"; empty for dimensionless
    double min = -std::numeric_limits<double>::infinity();  // declared range
    double max = std::numeric_limits<double>::infinity();
    std::string source;                   // bus or device that produces it
    std::int64_t expected_period_ns = 0;  // cycle time; 0 = event driven, never stale
    std::string description;
    // What it arrives in: the CAN message, the Modbus device and poll, the Sparkplug node
    // (empty when nothing groups it). The signal overview lists signals by it.
    std::string group;
};

class SignalRegistry {
  public:
    // Fails when the name is empty or already taken; the message names the signal.
    Expected<SignalId> add(SignalInfo info);

    std::optional<SignalId> find(std::string_view name) const;
    const SignalInfo& info(SignalId id) const { return signals_.at(id); }
    SignalInfo& mutable_info(SignalId id) { return signals_.at(id); }
    std::size_t size() const { return signals_.size(); }
    std::span<const SignalInfo> all() const { return signals_; }

  private:
    struct NameHash {
        using is_transparent = void;
        std::size_t operator()(std::string_view s) const {
            return std::hash<std::string_view>{}(s);
        }
    };
    std::vector<SignalInfo> signals_;
    std::unordered_map<std::string, SignalId, NameHash, std::equal_to<>> by_name_;
};

}  // namespace fovea::models
