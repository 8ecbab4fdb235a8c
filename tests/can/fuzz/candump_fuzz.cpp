// libFuzzer harness: the candump reader must read any input to its end without a crash,
// count every line, and locate what it rejects.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string_view>

#include "adapters/can/log_reader.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    using namespace fovea::adapters::can;
    auto reader = read_log_memory(std::string_view(reinterpret_cast<const char*>(data), size),
                                  LogFormat::Candump);
    std::vector<CanFrame> frames(64);
    std::uint64_t n = 0;
    while (const std::size_t got = reader->read(frames)) {
        for (std::size_t i = 0; i < got; ++i)
            if (frames[i].len > 64 || frames[i].bus >= reader->bus_names().size()) std::abort();
        n += got;
    }
    const auto& s = reader->stats();
    if (n != s.frames || s.frames + s.skipped + s.malformed != s.lines) std::abort();
    return 0;
}
