#pragma once
// Decodes CAN frames into signal values with one or more DBC databases.
//
// Everything a signal needs is computed once, when the decoder is built: the byte
// offset of one 8-byte load, the shift and mask, whether to byte-swap (Motorola),
// sign extension and float reinterpretation. Decoding a signal is then a memcpy, at
// most one byte swap, a shift, a mask and a multiply-add; no per-bit loop. Payloads up
// to 64 bytes and signals up to 64 bits at any bit position. Multiplexed signals
// (simple and extended, nested) are picked by one table lookup on the switch's value.
// A frame shorter than its message decodes the signals that fit; the rest are counted.
// In messages the DBC declares J1939 (ProtocolType "J1939" or VFrameFormat J1939PG), an
// unsigned integer signal of 2, 4 or a multiple of 8 bits carrying SAE J1939-71's error
// indicator or "not available" pattern decodes as NaN with a Bad quality (SensorFailure,
// NotAvailable), so a missing engine speed is not read as 8031.875 rpm. Only the DBC's
// declaration counts: the `j1939` option matches by PGN alone, because NMEA 2000 (also
// PGN-matched) reserves other patterns (its rules are not applied).
//
// Usage:
//   models::Diagnostics d;
//   auto db = load_dbc("car.dbc", d);
//   Decoder decoder({std::move(*db)}, {});
//   std::vector<DecodedValue> values(decoder.max_signals());
//   const std::size_t n = decoder.decode(frame, values);
//   decoder.signal(values[0].signal).name ...
// Thread contract: decode() updates the counters and uses scratch space, so one thread
// decodes with a decoder at a time; the metadata accessors are safe from any thread
// once the decoder is built.

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "adapters/can/dbc.h"
#include "adapters/can/frame.h"
#include "models/diagnostic.h"
#include "models/quality.h"

namespace fovea::adapters::can {

struct DecodedValue {
    std::uint32_t signal = 0;  // index into Decoder::signal()
    std::int64_t raw = 0;      // the raw integer (sign-extended when signed; the bits of a float)
    double value = 0.0;        // physical value: raw * factor + offset; NaN when quality is Bad
    models::Quality quality;   // Good unless a J1939 indicator says otherwise (above)
};

struct DecoderSignal {
    const DbcSignal* def = nullptr;
    const DbcMessage* message = nullptr;
    std::uint32_t message_index = 0;  // index into Decoder::message()
    std::uint16_t database = 0;       // index of the database it comes from
};

struct DecoderOptions {
    // Match extended frames by J1939 PGN for every database (also done, without this,
    // for databases with ProtocolType J1939 and messages with VFrameFormat J1939PG).
    bool j1939 = false;
};

struct DecodeStats {
    std::uint64_t frames = 0;           // frames given to decode()
    std::uint64_t decoded = 0;          // frames that matched a message
    std::uint64_t unknown = 0;          // no message has the frame's ID
    std::uint64_t ignored = 0;          // remote and error frames (no signals)
    std::uint64_t short_frames = 0;     // shorter than the message says (signals that fit decoded)
    std::uint64_t long_frames = 0;      // longer than the message says
    std::uint64_t signals = 0;          // values produced
    std::uint64_t signals_missing = 0;  // signals that did not fit in a short frame
};

class Decoder {
  public:
    enum class Result : std::uint8_t { Decoded, Unknown, Ignored };

    // Conflicts (two messages with the same ID or PGN across the databases: the first
    // wins) are reported to `diagnostics` as warnings.
    Decoder(std::vector<Database> databases, DecoderOptions options,
            models::Diagnostics* diagnostics = nullptr);
    ~Decoder();
    Decoder(Decoder&&) noexcept;
    Decoder& operator=(Decoder&&) noexcept;

    // Decodes `f` into `out` (which must hold max_signals() values); returns how many
    // values were written. `result` (optional) says whether the frame matched.
    std::size_t decode(const CanFrame& f, std::span<DecodedValue> out, Result* result = nullptr);

    // The index of the message a frame matches, or -1.
    int find(const CanFrame& f) const;
    std::size_t max_signals() const { return max_signals_; }
    std::size_t signal_count() const { return signals_.size(); }
    const DecoderSignal& signal(std::uint32_t i) const { return signals_[i]; }
    std::size_t message_count() const;
    const DbcMessage& message(std::uint32_t i) const;
    const std::vector<Database>& databases() const { return databases_; }
    // The value-table label of a decoded value, or nullptr.
    const std::string* label(const DecodedValue& v) const;
    const DecodeStats& stats() const { return stats_; }

    struct Compiled;  // detail, in decoder.cpp

  private:
    std::vector<Database> databases_;
    std::vector<DecoderSignal> signals_;
    std::vector<Compiled> messages_;
    std::vector<std::int32_t> standard_;   // 2048 entries: message index or -1
    std::vector<std::uint64_t> extended_;  // open addressing: key << 32 | (index + 1); 0 = empty
    std::uint32_t extended_mask_ = 0;
    bool any_pgn_ = false;
    std::size_t max_signals_ = 0;
    std::vector<std::uint64_t> switch_raw_;  // scratch: raw value of each switch of the message
    std::vector<std::uint8_t> switch_present_;
    DecodeStats stats_;
};

}  // namespace fovea::adapters::can
