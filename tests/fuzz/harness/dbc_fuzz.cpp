// libFuzzer harness: the DBC parser and the decoder built from what it parsed must
// survive any input (no crash, no sanitizer report).
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "adapters/can/dbc.h"
#include "adapters/can/decoder.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    using namespace fovea::adapters::can;
    fovea::models::Diagnostics d;
    Database db =
        parse_dbc(std::string_view(reinterpret_cast<const char*>(data), size), "fuzz.dbc", d);
    Decoder decoder({std::move(db)}, {.j1939 = size % 2 == 0}, &d);
    std::vector<DecodedValue> values(decoder.max_signals());
    CanFrame f;
    for (std::size_t i = 0; i < f.data.size(); ++i)
        f.data[i] = data[size ? i % size : 0] ^ static_cast<std::uint8_t>(i);
    for (std::uint32_t m = 0; m < decoder.message_count(); ++m) {
        const auto& message = decoder.message(m);
        f.id = message.id;
        f.flags = message.extended ? CanFrame::kExtended : 0;
        f.len = static_cast<std::uint8_t>(message.size);
        decoder.decode(f, values);
        f.len = static_cast<std::uint8_t>(message.size / 2);  // short frame
        decoder.decode(f, values);
    }
    return 0;
}
