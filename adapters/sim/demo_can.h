#pragma once
// The demo vehicle on a CAN bus: the simulator's samples become the frames the demo DBC
// (models/demo/demo.dbc, built into the program) describes, and frames decode back to
// samples, so the demo runs the whole CAN pipeline. Values change only by the DBC's
// quantisation (its factors).
// Thread contract: one thread at a time (the decoder keeps counters).

#include <filesystem>
#include <memory>
#include <optional>
#include <span>
#include <string_view>
#include <vector>

#include "adapters/can/decoder.h"
#include "adapters/can/frame.h"
#include "adapters/sim/demo_vehicle.h"
#include "models/diagnostic.h"
#include "models/expected.h"

namespace fovea::adapters::sim {

// The text of the bundled demo DBC.
std::string_view demo_dbc_text();
// The DBC a simulated bus runs on: the file at `path`, or the bundled demo DBC when
// `path` is empty. Problems go to `diagnostics`; nullopt when the file cannot be read.
std::optional<can::Database> load_sim_dbc(const std::filesystem::path& path,
                                          models::Diagnostics& diagnostics);

class DemoCanLink {
  public:
    // Checks that `db` has every catalog signal (by name); the failure names the missing ones.
    static models::Expected<std::unique_ptr<DemoCanLink>> create(can::Database db);

    // Samples stamped with catalog indices (DemoVehicle built with ids 0..N-1), in time
    // order, to frames: one frame per message and time. Appends to `out`.
    void encode(std::span<const models::Sample> samples, std::vector<can::CanFrame>& out);
    // Frames to samples stamped with `ids[catalog index]`; appends to `out`.
    void decode(std::span<const can::CanFrame> frames, std::span<const models::SignalId> ids,
                std::vector<models::Sample>& out);

    can::Decoder& decoder() { return decoder_; }
    std::uint64_t clamped() const { return clamped_; }  // values outside what the DBC can carry

  private:
    DemoCanLink(can::Decoder decoder, std::vector<std::pair<std::uint32_t, std::uint32_t>> where,
                std::vector<std::uint32_t> catalog_of_signal);

    can::Decoder decoder_;
    std::vector<std::pair<std::uint32_t, std::uint32_t>>
        where_;                                     // catalog index -> (message, signal)
    std::vector<std::uint32_t> catalog_of_signal_;  // decoder signal -> catalog index
    std::vector<can::DecodedValue> values_;
    std::uint64_t clamped_ = 0;
};

}  // namespace fovea::adapters::sim
