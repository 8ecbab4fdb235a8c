#pragma once
// The body of the log reader harnesses: a reader must read any input to its end without a
// crash, deliver only valid frames, count every record as a frame, skipped or malformed,
// and locate what it rejects (a line for text formats, an offset inside the input for
// binary ones).
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string_view>
#include <vector>

#include "adapters/can/log_reader.h"

inline int fuzz_log_reader(const std::uint8_t* data, std::size_t size,
                           fovea::adapters::can::LogFormat format) {
    using namespace fovea::adapters::can;
    auto reader =
        read_log_memory(std::string_view(reinterpret_cast<const char*>(data), size), format);
    std::vector<CanFrame> frames(64);
    std::uint64_t n = 0;
    while (const std::size_t got = reader->read(frames)) {
        for (std::size_t i = 0; i < got; ++i)
            if (frames[i].len > 64 || frames[i].bus >= reader->bus_names().size()) std::abort();
        n += got;
    }
    const auto& s = reader->stats();
    if (n != s.frames || s.frames + s.skipped + s.malformed != s.records) std::abort();
    for (const auto& d : reader->diagnostics().items()) {
        if (is_binary(format) && (d.offset < 0 || static_cast<std::uint64_t>(d.offset) > size))
            std::abort();
        if (!is_binary(format) && d.line <= 0) std::abort();
    }
    return 0;
}
