#include "models/signal_registry.h"

namespace fovea::models {

Expected<SignalId> SignalRegistry::add(SignalInfo info) {
    if (info.name.empty()) return unexpected(Diagnostic{.message = "signal name is empty"});
    if (by_name_.contains(info.name))
        return unexpected(Diagnostic{.message = "signal '" + info.name + "' is defined twice"});
    const auto id = static_cast<SignalId>(signals_.size());
    by_name_.emplace(info.name, id);
    signals_.push_back(std::move(info));
    return id;
}

std::optional<SignalId> SignalRegistry::find(std::string_view name) const {
    const auto it = by_name_.find(name);
    if (it == by_name_.end()) return std::nullopt;
    return it->second;
}

}  // namespace fovea::models
