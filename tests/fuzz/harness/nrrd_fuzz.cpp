// libFuzzer harness for the nrrd volume reader (see volume_fuzz.h for what it checks).
#include "volume_fuzz.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    return fuzz_volume_reader(data, size, [](std::span<const std::uint8_t> bytes) {
        return fovea::models::volume::parse_nrrd(bytes, "fuzz", fuzz_empty_dir());
    });
}
