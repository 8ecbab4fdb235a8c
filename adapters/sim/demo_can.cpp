#include "adapters/sim/demo_can.h"

#include <algorithm>
#include <string>

#include "adapters/can/encoder.h"

namespace fovea::adapters::sim {

std::optional<can::Database> load_sim_dbc(const std::filesystem::path& path,
                                          models::Diagnostics& diagnostics) {
    if (path.empty()) return can::parse_dbc(demo_dbc_text(), "demo.dbc (built in)", diagnostics);
    return can::load_dbc(path, diagnostics);
}

DemoCanLink::DemoCanLink(can::Decoder decoder,
                         std::vector<std::pair<std::uint32_t, std::uint32_t>> where,
                         std::vector<std::uint32_t> catalog_of_signal)
    : decoder_(std::move(decoder)),
      where_(std::move(where)),
      catalog_of_signal_(std::move(catalog_of_signal)),
      values_(decoder_.max_signals()) {}

models::Expected<std::unique_ptr<DemoCanLink>> DemoCanLink::create(can::Database db) {
    const auto catalog = demo_signals();
    std::vector<std::pair<std::uint32_t, std::uint32_t>> where(catalog.size(), {~0u, ~0u});
    std::string missing;
    for (std::size_t i = 0; i < catalog.size(); ++i) {
        for (std::size_t m = 0; m < db.messages.size(); ++m)
            for (std::size_t s = 0; s < db.messages[m].signals.size(); ++s)
                if (db.messages[m].signals[s].name == catalog[i].name)
                    where[i] = {static_cast<std::uint32_t>(m), static_cast<std::uint32_t>(s)};
        if (where[i].first == ~0u)
            missing += (missing.empty() ? "" : ", ") + std::string(catalog[i].name);
    }
    if (!missing.empty())
        return models::unexpected(
            models::Diagnostic{models::Diagnostic::Level::Error, db.file, 0, 0,
                               "the simulator's DBC lacks the signals " + missing});
    const std::string file = db.file;
    can::Decoder decoder({std::move(db)}, {});
    std::vector<std::uint32_t> catalog_of(decoder.signal_count(), ~0u);
    for (std::uint32_t k = 0; k < decoder.signal_count(); ++k)
        for (std::size_t i = 0; i < catalog.size(); ++i)
            if (decoder.signal(k).def->name == catalog[i].name)
                catalog_of[k] = static_cast<std::uint32_t>(i);
    return std::unique_ptr<DemoCanLink>(
        new DemoCanLink(std::move(decoder), std::move(where), std::move(catalog_of)));
}

void DemoCanLink::encode(std::span<const models::Sample> samples, std::vector<can::CanFrame>& out) {
    const auto& db = decoder_.databases().front();
    // Frames of the current time, one per message, in order of first signal.
    std::vector<std::pair<std::uint32_t, std::size_t>> open;  // (message, index in out)
    std::int64_t t = samples.empty() ? 0 : samples.front().t_ns;
    for (const auto& s : samples) {
        if (s.t_ns != t) open.clear(), t = s.t_ns;
        const auto [m, sig] = where_[s.signal];
        auto it = std::find_if(open.begin(), open.end(), [&](auto& o) { return o.first == m; });
        if (it == open.end()) {
            const auto& message = db.messages[m];
            can::CanFrame f;
            f.t_ns = s.t_ns;
            f.id = message.id;
            f.flags = message.extended ? can::CanFrame::kExtended : 0;
            f.len = static_cast<std::uint8_t>(message.size);
            out.push_back(f);
            open.emplace_back(m, out.size() - 1);
            it = open.end() - 1;
        }
        if (!can::encode_signal(db.messages[m].signals[sig], s.value,
                                std::span<std::uint8_t, 64>(out[it->second].data)))
            ++clamped_;
    }
}

void DemoCanLink::decode(std::span<const can::CanFrame> frames,
                         std::span<const models::SignalId> ids, std::vector<models::Sample>& out) {
    for (const auto& f : frames) {
        const std::size_t n = decoder_.decode(f, values_);
        for (std::size_t k = 0; k < n; ++k) {
            const std::uint32_t i = catalog_of_signal_[values_[k].signal];
            out.push_back({f.t_ns, values_[k].value, ids[i], values_[k].quality});
        }
    }
}

}  // namespace fovea::adapters::sim
